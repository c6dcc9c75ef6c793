// Cost of the diffusion profiles (issue 2, section 5): nanoseconds per Rd(r) evaluation of
// every registered model after its precomputation, and the precomputation (MakeProfile)
// itself, on the skin1 red channel of Jensen et al. 2001 (sigma_s' = 0.74, sigma_a = 0.032
// /mm, eta = 1.3, g = 0; docs/formulas.md#103-jensen-2001-media), with r spread geometrically over
// 0.01..10 mm. The thesis found QD 5x slower than the dipole in rendering; BM_Rd/qd vs BM_Rd/dipole
// is where we stand. Run: scripts/bench.sh BUILD_DIR (median of 5 repetitions).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "diffusion/profile.h"

namespace {

using namespace sssval;

OpticalParams Skin1Red() {
    return FromReduced(0.032, 0.74, 1.3);
}

// 256 radii from 0.01 to 10 mm, geometric, visited in a scrambled order so that no model's
// cost is flattered by a predictable access pattern.
std::vector<double> Radii() {
    constexpr int kCount = 256;
    std::vector<double> radii(kCount);
    for (int i = 0; i < kCount; ++i) {
        const int k = (i * 97) % kCount;  // 97 is coprime with 256: a permutation
        radii[static_cast<size_t>(i)] = 0.01 * std::pow(1000.0, k / (kCount - 1.0));
    }
    return radii;
}

void BenchReflectance(benchmark::State& state, std::string model) {
    const auto profile = MakeProfile(model, Skin1Red());
    const std::vector<double> radii = Radii();
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(profile->Reflectance(radii[i]).value);
        i = (i + 1) & 255;
    }
    state.SetItemsProcessed(state.iterations());
}

void BenchPrecompute(benchmark::State& state, std::string model) {
    const OpticalParams params = Skin1Red();
    for (auto _ : state) {
        auto profile = MakeProfile(model, params);
        benchmark::DoNotOptimize(profile.get());
    }
}

void BenchTotal(benchmark::State& state, std::string model) {
    const auto profile = MakeProfile(model, Skin1Red());
    for (auto _ : state) benchmark::DoNotOptimize(profile->TotalReflectance().value);
}

}  // namespace

int main(int argc, char** argv) {
    for (const ModelInfo& model : AllModels()) {
        const std::string name(model.name);
        benchmark::RegisterBenchmark(("BM_Rd/" + name).c_str(), BenchReflectance, name);
    }
    // Precomputation: QD builds its Gaussians, PBD its depth samples; the others are shown
    // for scale.
    for (const ModelInfo& model : AllModels()) {
        const std::string name(model.name);
        benchmark::RegisterBenchmark(("BM_Precompute/" + name).c_str(), BenchPrecompute, name);
    }
    for (const ModelInfo& model : AllModels()) {
        const std::string name(model.name);
        benchmark::RegisterBenchmark(("BM_Total/" + name).c_str(), BenchTotal, name);
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
