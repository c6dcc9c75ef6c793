// RunMcRender's passes (render/mc_render_run.h): a small image renders in longer passes than a
// large one, and every schedule must still end a pass at every power of two, where a target
// error is checked. So a target render stops at the first power of two that meets its target,
// with the image of a fixed-spp render of that many samples, bit for bit.
#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>

#include "render/mc_render_run.h"
#include "render/render_scene.h"
#include "scene/scene_file.h"

using namespace sssval;

namespace {

render::McRenderOutcome Render(const render::RenderScene& prepared, const scene::Scene& s,
                               std::uint64_t spp, double target) {
    render::McRenderOptions options;
    options.threads = 2;
    render::McRenderStop stop;
    stop.spp = spp;
    stop.target_rel_error = target;
    render::McRenderControl control;
    control.handle_signals = false;
    return render::RunMcRender(prepared, options, stop,
                               render::McRenderSums(s.camera.width, s.camera.height), 0.0, control,
                               nlohmann::json::object());
}

bool IsPowerOfTwo(std::uint64_t n) {
    return n != 0 && (n & (n - 1)) == 0;
}

}  // namespace

TEST_CASE("Render passes end at every power of two and hold 2^18 paths once long") {
    constexpr std::uint64_t kGoal = 5000;  // not a power of two: the last pass is cut short
    for (const std::uint64_t pixels :
         {1ull, 64ull, 512ull, 1000ull, 4096ull, 16384ull, 20000ull, 1ull << 20}) {
        CAPTURE(pixels);
        std::uint64_t done = 0, passes = 0, longest = 0;
        while (done < kGoal) {
            const std::uint64_t end = render::McRenderPassEnd(done, kGoal, pixels);
            REQUIRE(end > done);
            REQUIRE(end <= kGoal);
            const std::uint64_t step = end - done;
            // Doubling from 1 until the long length, so no power of two is stepped over.
            for (std::uint64_t p = done + 1; p < end; ++p) CHECK_FALSE(IsPowerOfTwo(p));
            if (end < kGoal && done > 0 && step < done) {
                // A long pass: 16 spp at least, 1024 at most, and 2^18 paths unless 16 or 1024.
                CHECK(IsPowerOfTwo(step));
                CHECK(step >= 16);
                CHECK(step <= 1024);
                if (step > 16 && step < 1024) CHECK(step * pixels >= (1u << 18));
                if (step > 16) CHECK(step / 2 * pixels < (1u << 18));
                longest = std::max(longest, step);
            }
            done = end;
            ++passes;
        }
        CHECK(done == kGoal);
        // The shortest power of two of at least 2^18 paths, within [16, 1024].
        const std::uint64_t want =
            std::clamp<std::uint64_t>(std::bit_ceil(((1u << 18) + pixels - 1) / pixels), 16, 1024);
        CHECK(longest == want);
        CHECK(passes < 600);
    }
}

TEST_CASE("A target render stops at the first power of two that meets it, as a fixed-spp one") {
    // 8 x 8 pixels: passes of up to 1024 spp; 32 x 16: up to 512 (the rule in the header).
    for (const auto& [width, height] : {std::pair{8, 8}, std::pair{32, 16}}) {
        CAPTURE(width, height);
        scene::Scene s = scene::ReadScene("skin-sphere");
        s.camera.width = width;
        s.camera.height = height;
        const render::RenderScene prepared(s);
        // The target is the error of a 32-spp render: deterministic, and met by 32 at the latest.
        const render::McRenderOutcome at32 = Render(prepared, s, 32, 0.0);
        const double target = at32.worst_rel_error;
        REQUIRE(target > 0.0);
        std::uint64_t first = 0;
        for (std::uint64_t p = 4; p <= 32 && first == 0; p *= 2)
            if (Render(prepared, s, p, 0.0).worst_rel_error <= target) first = p;
        REQUIRE(first != 0);

        const render::McRenderOutcome targeted = Render(prepared, s, 4096, target);
        CHECK(targeted.stop_reason == "target_rel_error");
        CHECK(targeted.sums.samples == first);
        const render::McRenderOutcome fixed = Render(prepared, s, first, 0.0);
        CHECK(targeted.sums.sum == fixed.sums.sum);  // bitwise
        CHECK(targeted.sums.sum2 == fixed.sums.sum2);
        CHECK(targeted.sums.odd_sum == fixed.sums.odd_sum);
        CHECK(targeted.sums.geometry == fixed.sums.geometry);
    }
}
