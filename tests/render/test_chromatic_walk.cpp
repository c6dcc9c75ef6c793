// One camera path for all channels (docs/rendering.md#21-one-path-for-all-channels): a grey
// object's three channels are one walk and come out bitwise equal; a chromatic object's walk
// (render/chromatic_walk.h: a channel picked for every flight and scattering samples it, every
// channel is weighted by MIS over the channels) agrees, channel by channel, with the grey render of
// that channel's medium alone, which the plane-parallel kernel walks (an independent estimator,
// itself checked by the furnace and slab reciprocity in test_mc_renderer.cpp); a chromatic albedo-1
// furnace keeps the channel sum of every sample exactly; and the images are bitwise the same for
// any thread count.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "render/chromatic_walk.h"
#include "tests/render/render_test_scenes.h"
#include "tests/support/tolerances.h"

using namespace sssval;
using namespace sssval::render;
using render::test::CheckBitwiseOverThreadsAndPasses;
using render::test::MediumJson;
using render::test::Num;
using render::test::Render;

namespace {

std::string Triple(const scene::Rgb& v) {
    return render::test::NumArray(v[0], v[1], v[2]);
}

std::string ChromaticMaterial(const scene::Rgb& mua, const scene::Rgb& mus, const scene::Rgb& g,
                              double eta) {
    return R"({"type": "translucent", "mua": )" + Triple(mua) + R"(, "mus": )" + Triple(mus) +
           R"(, "g": )" + Triple(g) + R"(, "eta": )" + Num(eta) + "}";
}

// A 4 mm cube at the origin on a Lambert floor (albedo `floor`) in a constant environment
// `environment`, seen by a pinhole camera from above the floor: paths meet the medium, the
// floor, and the medium again after a bounce. A cube has 6 face planes: the delta light's next
// events (a construction per plane, render/delta_lights.h) stay cheap.
std::string CubeOnFloor(const std::string& material, const std::string& floor, double environment,
                        int pixels) {
    return R"({"camera": {"type": "pinhole", "position": [3, 4, 12], "look_at": [0, 0, 0],
                 "up": [0, 1, 0], "fov_deg": 24, "width": )" +
           std::to_string(pixels) + R"(, "height": )" + std::to_string(pixels) + R"(},
      "environment": {"type": "constant", "radiance": )" +
           Num(environment) + R"(},
      "objects": [{"name": "cube", "shape": {"type": "box", "size": [4, 4, 4]}, "material": )" +
           material + R"(},
                  {"name": "floor", "shape": {"type": "box", "size": [30, 1, 30]},
                   "transform": {"translate": [0, -2.51, 0]},
                   "material": {"type": "lambert", "albedo": )" +
           floor + "}}]}";
}

scene::Scene WithPointLight(scene::Scene s, const scene::Rgb& intensity) {
    scene::Light point;
    point.kind = scene::Light::Kind::kPoint;
    point.position = {3, 6, 4};
    point.intensity = intensity;
    s.lights.push_back(point);
    return s;
}

scene::Scene Parse(const std::string& json) {
    return scene::ParseScene(json, "test-scene.json");
}

}  // namespace

TEST_CASE("PickChannel picks channel c with probability q_c / S and never one of q = 0",
          "[render][mc][chromatic]") {
    const scene::Rgb t{0.5, 0.0, 1.5};
    CHECK(PickChannel(t, 2.0, 0.0) == 0);
    CHECK(PickChannel(t, 2.0, 0.2499) == 0);
    CHECK(PickChannel(t, 2.0, 0.25) == 2);  // skips the empty channel 1
    CHECK(PickChannel(t, 2.0, 0.999999) == 2);
    // Rounding that puts u S at or past the sum falls to the last positive channel.
    CHECK(PickChannel({0.25, 0.75, 0.0}, 1.0, 1.0) == 1);
    CHECK(PickChannel({1.0, 0.0, 0.0}, 1.0, 1.0) == 0);
}

TEST_CASE("A grey object renders three bitwise-equal channels (one walk for all)",
          "[render][mc][chromatic]") {
    // Grey medium, grey floor, grey environment and a grey point light (delta-light next events
    // inside the medium and shadow rays at the floor): the channels share one path, so every
    // sum of every AOV is the same double in R, G and B. Exact.
    const RenderScene scene(WithPointLight(
        Parse(CubeOnFloor(MediumJson(0.05, 1.5, 0.6, 1.4), "0.5", 0.8, 10)), {2.0, 2.0, 2.0}));
    const McRenderSums sums = Render(scene, 6, 5, 2);
    REQUIRE(MaskedMean(sums, kMultiple).mean[0] > 0.0);
    REQUIRE(MaskedMean(sums, kOpaque).mean[0] >= 0.0);
    for (std::size_t i = 0; i < sums.sum.size(); i += 3) {
        REQUIRE(sums.sum[i] == sums.sum[i + 1]);
        REQUIRE(sums.sum[i] == sums.sum[i + 2]);
        REQUIRE(sums.sum2[i] == sums.sum2[i + 1]);
        REQUIRE(sums.sum2[i] == sums.sum2[i + 2]);
        REQUIRE(sums.odd_sum[i] == sums.odd_sum[i + 2]);
    }
}

TEST_CASE("A chromatic object's channels equal the grey renders of each channel's medium",
          "[render][mc][chromatic]") {
    // The chromatic walk (each flight's and scattering's channel picked by throughput x albedo,
    // MIS weights over the channels; the g differ, so the phase functions weigh in) against three
    // renders of one channel's medium in all channels, which the plane-parallel kernel walks (one
    // weight, no mixture). Same scene otherwise, with a point light (next events inside the medium
    // weighted per channel) and a coloured floor. Different seeds: independent estimates. Compared:
    // the image means over the object's pixels of beauty, single and multiple, z = difference /
    // sqrt(se_a^2 + se_b^2) (pixels independent: each has its own Philox streams). 9 comparisons at
    // |z| <= 4: false failures with probability 9 x 6.3e-5 = 6e-4.
    const scene::Rgb mua{0.02, 0.08, 0.3}, mus{1.2, 2.0, 2.6}, g{0.0, 0.5, 0.8};
    const double eta = 1.4;
    const scene::Rgb floor{0.7, 0.5, 0.3}, light{3.0, 2.0, 1.0};
    const std::string floor_json = Triple(floor);
    const std::uint64_t spp = 96;
    const RenderScene chromatic(WithPointLight(
        Parse(CubeOnFloor(ChromaticMaterial(mua, mus, g, eta), floor_json, 0.7, 12)), light));
    const McRenderSums a = Render(chromatic, 3 * spp, 21, 0);
    const double k = 4.0;
    for (int c = 0; c < 3; ++c) {
        const std::size_t cc = static_cast<std::size_t>(c);
        const RenderScene grey(WithPointLight(
            Parse(CubeOnFloor(MediumJson(mua[cc], mus[cc], g[cc], eta), floor_json, 0.7, 12)),
            light));
        const McRenderSums b = Render(grey, spp, 22, 0);
        for (const RadianceAov aov : {kBeauty, kSingle, kMultiple}) {
            const AovMean ma = MaskedMean(a, aov), mb = MaskedMean(b, aov);
            const double se = std::hypot(ma.std_error[cc], mb.std_error[cc]);
            INFO("channel " << c << ", " << AovName(aov) << ": chromatic " << ma.mean[cc] << " +- "
                            << ma.std_error[cc] << ", grey " << mb.mean[cc] << " +- "
                            << mb.std_error[cc]);
            CHECK(std::abs(ma.mean[cc] - mb.mean[cc]) <= k * se);
            // Power: the test resolves a 5 % difference of beauty.
            if (aov == kBeauty) CHECK(k * se < 0.05 * mb.mean[cc]);
        }
    }
}

TEST_CASE("A chromatic albedo-1 furnace: every sample's channel sum is 3 L, each channel L",
          "[render][mc][chromatic]") {
    // docs/rendering.md#21-one-path-for-all-channels: with albedo 1 in every channel each
    // channel's transport equals its density (f_c = p_c), so sum_c q_c W_c = 1 for every walk
    // (every event keeps sum_c q_c w_c: render/chromatic_walk.h's bound with beta = 1);
    // the path enters with throughput 1 in every channel (q = 1/3 each) and leaves to the
    // environment (a convex object alone), so each sample's R + G + B is 3 L to rounding
    // (checked per pixel to a relative 1e-9, the rounding of a few hundred rescaled updates);
    // each channel alone is L only in expectation (checked within 4 se per channel over the
    // object: false failures 3 x 6.3e-5).
    const double radiance = 0.75;
    const std::string json =
        R"({"camera": {"type": "orthographic", "position": [0, 0, 8], "look_at": [0, 0, 0],
            "up": [0, 1, 0], "view_width": 5, "width": 10, "height": 10},
            "environment": {"type": "constant", "radiance": )" +
        Num(radiance) + R"(},
            "objects": [{"name": "ball", "shape": {"type": "sphere", "radius": 2}, "material": )" +
        ChromaticMaterial({0, 0, 0}, {1.0, 2.5, 4.0}, {0.0, 0.6, 0.9}, 1.5) + "}]}";
    // With the straight-through light by its expectation (on by default) the identity holds in
    // expectation only: the scored part and the renormalised collisions split the channels
    // differently per sample (docs/rendering.md#27-light-straight-through-by-its-expectation);
    // it is the plain walk's property.
    const RenderScene scene(Parse(json));
    McRenderOptions options;
    options.seed = 3;
    options.straight_through_expected = false;
    McRenderSums sums(scene.Camera().Width(), scene.Camera().Height());
    RenderMcPass(scene, options, 16, sums);
    CHECK(sums.lost_paths == 0);
    const double n = static_cast<double>(sums.samples);
    for (std::size_t p = 0; p < static_cast<std::size_t>(sums.width * sums.height); ++p) {
        const double total = sums.sum[sums.Index(p, kBeauty, 0)] +
                             sums.sum[sums.Index(p, kBeauty, 1)] +
                             sums.sum[sums.Index(p, kBeauty, 2)];
        REQUIRE(total / n == Approx(3.0 * radiance).epsilon(1e-9));
    }
    const AovMean beauty = MaskedMean(sums, kBeauty), multiple = MaskedMean(sums, kMultiple);
    for (std::size_t c = 0; c < 3; ++c) {
        INFO("channel " << c << ": " << beauty.mean[c] << " +- " << beauty.std_error[c]);
        CHECK(std::abs(beauty.mean[c] - radiance) <= 4.0 * beauty.std_error[c]);
        CHECK(beauty.std_error[c] > 0.0);  // the channels really differ per sample
        CHECK(multiple.mean[c] > 0.3 * radiance);
    }
}

TEST_CASE("A chromatic render is bitwise the same for any thread count and split into passes",
          "[render][mc][chromatic]") {
    const RenderScene scene(WithPointLight(
        Parse(
            CubeOnFloor(ChromaticMaterial({0.02, 0.08, 0.3}, {1.2, 2.0, 2.6}, {0.0, 0.5, 0.8}, 1.4),
                        "[0.7, 0.5, 0.3]", 0.7, 7)),
        {3.0, 2.0, 1.0}));
    CheckBitwiseOverThreadsAndPasses(scene, McRenderOptions{});
    const McRenderSums one = Render(scene, 4, 9, 2);
    CHECK(one.paths == 4u * 7u * 7u);  // one path per sample and pixel
    CHECK(Render(scene, 4, 10, 2).sum != one.sum);
}

TEST_CASE("A channel of throughput 0 (a black floor channel) enters a chromatic object as 0",
          "[render][mc][chromatic]") {
    // After the floor (albedo 0 in blue) the path enters the cube with blue throughput 0: blue
    // is never picked and its weight is 0, not 0 x inf (render/chromatic_walk.h). Every
    // sum stays finite, and blue's opaque light (only through the floor) is exactly 0.
    const RenderScene scene(Parse(
        CubeOnFloor(ChromaticMaterial({0.02, 0.08, 0.3}, {1.2, 2.0, 2.6}, {0.0, 0.5, 0.8}, 1.4),
                    "[0.7, 0.5, 0.0]", 0.7, 8)));
    const McRenderSums sums = Render(scene, 8, 4, 2);
    for (std::size_t i = 0; i < sums.sum.size(); ++i) {
        REQUIRE(std::isfinite(sums.sum[i]));
        REQUIRE(std::isfinite(sums.sum2[i]));
    }
    CHECK(MaskedMean(sums, kOpaque).mean[2] == 0.0);
    CHECK(MaskedMean(sums, kOpaque).mean[0] > 0.0);
}
