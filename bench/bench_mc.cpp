// Monte Carlo throughput and efficiency (issue 3, section 5): photons/s, interaction steps/s
// and efficiency 1 / (wall time x variance of total Rd) for
//   - the rendering case: semi-infinite, albedo 0.99, g = 0, eta = 1.3, mu_t = 1 / mm,
//     Rd(r) in 2000 bins of 0.01 mm (MCML 1.2.2: ~122,500 photons/s/core, 18 M steps/s/core);
//   - van de Hulst's matched slab and Giovanelli's half-space (tests/mc/test_published.cpp);
//   - MCML's 7-layer skin model with and without MCML's absorption and exit-angle tallies
//     (MCML 1.2.2: ~27,000 photons/s/core with them, issue 28 goal 1);
// on 1 and 2 threads, plus every estimator/boundary/roulette combination on the rendering case
// (the measurement behind the defaults, mc/README.md).
//
// Run: build-dir/bench/bench_mc --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Counters: photons_per_s and steps_per_s are totals over all threads (wall time), per_core
// divides by the thread count, per_cpu_s is photons per second of process CPU time (what one
// core does even on a loaded machine); var_rd is the per-photon variance of total Rd
// (N x stderr^2); efficiency = 1 / (wall x stderr^2).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>

#include "bench/bench_cases.h"
#include "mc/results.h"
#include "mc/simulation.h"

using namespace sssval::mc;

namespace {

using sssval::bench::ProcessCpuSeconds;
using sssval::bench::RenderingCase;

SimulationConfig VanDeHulstCase() {
    SimulationConfig c;
    c.stack.layers = {Layer{1.0, 9.0, 0.75, 1.0, 0.2}};
    c.tallies.radial = {2.0, 200};
    return c;
}

SimulationConfig GiovanelliCase() {
    SimulationConfig c;
    c.stack.layers = {Layer{1.0, 9.0, 0.0, 1.5, sssval::kInfinity}};
    c.tallies.radial = {2.0, 200};
    return c;
}

// MCML's 7-layer skin model at 600 nm (Meglinsky and Matcher, the input GPU-MCML benchmarks
// with; g 0.76-0.95, mu_s up to 100 / mm, 0.02-1.62 mm layers) with the tallies its .mci asks
// for: A(z) in 500 bins of 0.02 mm, A(r, z) and Rd, Tt(r, alpha) on 200 radial bins of 0.1 mm
// and 30 exit-angle bins (issue 28 goal 1); the physics and grid `sssval mc --mci` runs for that
// file (which converts the cm figures by dividing, so its coefficients differ in the last bit).
SimulationConfig SkinCase(bool mcml_tallies) {
    SimulationConfig c;
    c.stack.n_above = 1.0;
    c.stack.n_below = 1.0;
    // Layer{mu_a, mu_s (1 / mm), g, n, thickness (mm)}: the .mci's cm figures times 10.
    c.stack.layers = {Layer{0.02, 100.0, 0.9, 1.53, 0.02}, Layer{0.015, 40.0, 0.85, 1.34, 0.08},
                      Layer{0.07, 30.0, 0.8, 1.4, 0.1},    Layer{0.1, 35.0, 0.9, 1.39, 0.08},
                      Layer{0.07, 20.0, 0.76, 1.4, 1.62},  Layer{0.1, 35.0, 0.95, 1.39, 0.2},
                      Layer{0.03, 15.0, 0.8, 1.44, 5.9}};
    c.tallies.radial = {20.0, 200};
    if (mcml_tallies) {
        c.tallies.z_bins = 500;
        c.tallies.dz = 0.02;
        c.tallies.alpha_bins = 30;
    }
    return c;
}

void Run(benchmark::State& state, const SimulationConfig& config, std::uint64_t photons) {
    const int threads = static_cast<int>(state.range(0));
    double seconds = 0.0, cpu_seconds = 0.0, variance = 0.0;
    std::uint64_t events = 0;
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        const double cpu_start = ProcessCpuSeconds();
        const Tally tally = Simulate(config, 0, photons, threads);
        cpu_seconds += ProcessCpuSeconds() - cpu_start;
        const auto stop = std::chrono::steady_clock::now();
        state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
        seconds += std::chrono::duration<double>(stop - start).count();
        const Results r = Summarize(tally, config);
        variance = r.rd_total.std_error * r.rd_total.std_error * static_cast<double>(photons);
        events = tally.events();
    }
    const double iterations = static_cast<double>(state.iterations());
    const double wall = seconds / iterations;
    state.counters["photons_per_s"] = static_cast<double>(photons) / wall;
    state.counters["per_core"] = static_cast<double>(photons) / wall / threads;
    state.counters["steps_per_s"] = static_cast<double>(events) / wall;
    state.counters["per_cpu_s"] = static_cast<double>(photons) * iterations / cpu_seconds;
    state.counters["var_rd"] = variance;
    // 1 / (wall x variance of the run's total Rd), with variance = var_rd / photons.
    state.counters["efficiency"] = static_cast<double>(photons) / (wall * variance);
}

void BM_Rendering(benchmark::State& state) {
    Run(state, RenderingCase(), 200'000);
}
void BM_VanDeHulst(benchmark::State& state) {
    Run(state, VanDeHulstCase(), 2'000'000);
}
void BM_Giovanelli(benchmark::State& state) {
    Run(state, GiovanelliCase(), 1'000'000);
}

// The skin case on one thread (arg 0), with MCML's tallies (arg 1 = 1) and with Rd(r) alone
// (arg 1 = 0): the difference is what the A(z), A(r, z) and alpha tallies cost.
void BM_SkinMcml(benchmark::State& state) {
    Run(state, SkinCase(state.range(1) == 1), 20'000);
}

// Rendering case in every mode on one thread: arg 1 = estimator (0 weighted, 1 analog),
// arg 2 = boundary (0 split, 1 random), arg 3 = roulette (0 default 0.3/0.6, 1 MCML 1e-4/0.1).
void BM_RenderingModes(benchmark::State& state) {
    SimulationConfig c = RenderingCase();
    c.estimator = state.range(1) == 0 ? Estimator::kWeighted : Estimator::kAnalog;
    c.boundary = state.range(2) == 0 ? BoundaryMode::kSplit : BoundaryMode::kRandom;
    if (state.range(3) == 1) c.roulette = {1e-4, 0.1};
    state.SetLabel(std::string(ToString(c.estimator)) + "/" + ToString(c.boundary) + "/roulette " +
                   (state.range(3) == 1 ? "1e-4,0.1" : "0.3,0.6"));
    Run(state, c, 100'000);
}

}  // namespace

BENCHMARK(BM_Rendering)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VanDeHulst)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Giovanelli)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SkinMcml)->ArgsProduct({{1}, {0, 1}})->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderingModes)
    ->ArgsProduct({{1}, {0, 1}, {0, 1}, {0, 1}})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
