// The MC renderer's speed (issue 8, section 5): the built-in skin sphere at 256 x 256, and
// the time it needs to reach a relMSE of 1 % (eps = 1e-2, docs/rendering.md#4-error-maps).
//
// The expected relMSE of an unbiased render with per-pixel variance s_p^2 / N is
// mean_p (s_p^2 / N) / (r_p^2 + eps), so one render of N samples gives the relMSE at N from
// its own standard errors, and relMSE scales as 1 / N (tests/render: slope -1): the time to
// 1 % is time(N) x relMSE(N) / 0.01.
#include <benchmark/benchmark.h>

#include <chrono>

#include "render/mc_renderer.h"
#include "scene/scene_file.h"

namespace {

using namespace sssval;

void BM_RenderSkinSphere(benchmark::State& state) {
    scene::Scene s = scene::ReadScene("skin-sphere");
    s.camera.width = s.camera.height = 256;
    const render::RenderScene scene(s);
    render::McRenderOptions options;
    options.threads = static_cast<int>(state.range(0));
    const std::uint64_t spp = 4;
    double seconds = 0.0, relmse = 0.0;
    std::uint64_t steps = 0;
    for (auto _ : state) {
        render::McRenderSums sums(256, 256);
        const auto start = std::chrono::steady_clock::now();
        render::RenderMcPass(scene, options, spp, sums);
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        state.SetIterationTime(seconds);
        const render::AovImage image = render::McRenderImage(sums);
        const auto& mean = image.Layer("beauty").mean;
        const auto& error = image.Layer("beauty").std_error;
        double sum = 0.0;
        for (std::size_t i = 0; i < mean.size(); ++i)
            sum += double(error[i]) * error[i] / (double(mean[i]) * mean[i] + 1e-2);
        relmse = sum / mean.size();
        steps = sums.steps;
    }
    state.counters["spp"] = static_cast<double>(spp);
    state.counters["relmse"] = relmse;
    state.counters["seconds_to_1pct_relmse"] = seconds * relmse / 0.01;
    state.counters["steps_per_s"] = static_cast<double>(steps) / seconds;
}
BENCHMARK(BM_RenderSkinSphere)->Arg(1)->Arg(2)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
