// Cost against error of the diffusion pipeline (issue 9, section 3; render/diffusion_renderer.h).
//   BM_Octree/EPS_x1000/N: one exitance query of the irradiance octree over N illumination
//     points on the skin sphere (radius 10 mm, a constant environment), against the brute force
//     (EPS 0); counters: speedup (brute-force time / this time, both measured here on the same
//     shading points) and relMSE (mean over shading points and channels of
//     ((M - M_brute) / M_brute)^2).
//   BM_RenderModel/MODEL: a 32 x 32 render of the skin sphere, physical configuration, table
//     profiles, spacing 0.5 mfp, epsilon 0.05 (the shading stage is what differs by model).
//   BM_ThreeLayer/CONFIG: the same scene with three layers (top, middle, bottom) of per-layer
//     models, the thesis's way to trade time for accuracy.
// Run: build/bench/bench_diffusion --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "render/diffusion_renderer.h"
#include "render/subsurface_exitance.h"
#include "scene/scene_file.h"

namespace {

using namespace sssval;
using namespace sssval::render;

const scene::Scene& SkinSphere() {
    static const scene::Scene s = [] {
        scene::Scene scene = scene::ReadScene("skin-sphere");
        scene.camera.width = 32;
        scene.camera.height = 32;
        return scene;
    }();
    return s;
}

const RenderScene& PreparedSkinSphere() {
    static const RenderScene scene(SkinSphere());
    return scene;
}

// The sphere's area is 4 pi 100 mm^2; N points need spacing sqrt(area / N), in mfp of the
// smallest top-layer mean free path (skin1 blue, 1 / (0.0719... + 1.5...) ~ 0.67 mm).
double SpacingMfpFor(double points) {
    const double area = 4.0 * 3.14159265358979 * 100.0;
    const OpticalParams blue = [] {
        OpticalParams p;
        const auto& m = *SkinSphere().objects[0].translucent;
        p.sigma_a = m.channels[2].sigma_a;
        p.sigma_s = m.channels[2].sigma_s;
        return p;
    }();
    return std::sqrt(area / points) / blue.MeanFreePath();
}

void BM_Octree(benchmark::State& state) {
    const double epsilon = state.range(0) / 1000.0;
    const double points = static_cast<double>(state.range(1));
    const RenderScene& scene = PreparedSkinSphere();
    SubsurfaceOptions o;
    o.spacing_mfp = SpacingMfpFor(points);
    o.irradiance_samples = 4;
    const SubsurfaceExitance sss(
        scene, 0, PhysicalMaterial(*SkinSphere().objects[0].translucent, "dipole"), o);
    // Shading points: 64 map points (they lie on the surface).
    std::vector<Vec3> shading;
    for (std::size_t i = 0; i < 64; ++i)
        shading.push_back(sss.Map().points[i * sss.Map().points.size() / 64].position);
    auto brute_start = std::chrono::steady_clock::now();
    std::vector<Exitance> brute;
    for (const Vec3& x : shading) brute.push_back(sss.At(x, 0.0));
    const double brute_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - brute_start).count() /
        shading.size();
    double sq = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < shading.size(); ++i) {
        const Exitance e = sss.At(shading[i], epsilon);
        for (int c = 0; c < 3; ++c) {
            const double b = brute[i].front[kTop][c] + brute[i].back[kTop][c];
            const double a = e.front[kTop][c] + e.back[kTop][c];
            if (b > 0.0) {
                sq += (a - b) * (a - b) / (b * b);
                ++n;
            }
        }
    }
    std::size_t k = 0;
    std::uint64_t nodes = 0;
    for (auto _ : state) {
        const Exitance e = sss.At(shading[k++ % shading.size()], epsilon);
        nodes += e.nodes_visited;
        benchmark::DoNotOptimize(e.front[kTop][0]);
    }
    state.counters["points"] = static_cast<double>(sss.Map().points.size());
    state.counters["relMSE"] = n > 0 ? sq / n : 0.0;
    state.counters["nodes"] = static_cast<double>(nodes) / state.iterations();
    state.counters["brute_s"] = brute_seconds;
    state.counters["speedup"] = benchmark::Counter(
        brute_seconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Octree)
    ->ArgsProduct({{0, 20, 50, 100, 200, 500}, {10000, 100000}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Octree)
    ->ArgsProduct({{20, 50, 200, 500}, {1000000}})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(200);

void RenderWith(benchmark::State& state, const std::vector<SssLayer>& layers) {
    const RenderScene& scene = PreparedSkinSphere();
    SwissMaterial m = PhysicalMaterial(*SkinSphere().objects[0].translucent, "dipole");
    for (std::size_t l = 0; l < layers.size(); ++l) m.layers[l] = layers[l];
    DiffusionRenderOptions o;
    o.subsurface.spacing_mfp = 0.5;
    o.subsurface.irradiance_samples = 8;
    o.subsurface.threads = 1;
    o.pixel_samples = 1;
    double shading = 0.0;
    for (auto _ : state) {
        const DiffusionRender r = RenderDiffusion(scene, {m}, o);
        shading += r.stats.shading_seconds;
        benchmark::DoNotOptimize(r.masked_mean[0][0]);
    }
    state.counters["shading_s"] = shading / state.iterations();
}

void BM_RenderModel(benchmark::State& state, std::string model) {
    SssLayer top = PhysicalMaterial(*SkinSphere().objects[0].translucent, model).layers[kTop];
    RenderWith(state, {top});
}
BENCHMARK_CAPTURE(BM_RenderModel, dipole, std::string("dipole"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderModel, bd, std::string("bd"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderModel, qd, std::string("qd"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderModel, pbd, std::string("pbd"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderModel, burley, std::string("burley"))->Unit(benchmark::kMillisecond);

void BM_ThreeLayer(benchmark::State& state, std::string top, std::string rest) {
    const auto& medium = *SkinSphere().objects[0].translucent;
    std::vector<SssLayer> layers;
    for (int l = 0; l < kSssLayers; ++l) {
        SssLayer layer = PhysicalMaterial(medium, l == kTop ? top : rest).layers[kTop];
        layer.weight = l == kTop ? 0.6 : 0.2;
        layers.push_back(layer);
    }
    RenderWith(state, layers);
}
BENCHMARK_CAPTURE(BM_ThreeLayer, dipole_dipole, std::string("dipole"), std::string("dipole"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ThreeLayer, qd_dipole, std::string("qd"), std::string("dipole"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ThreeLayer, qd_qd, std::string("qd"), std::string("qd"))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
