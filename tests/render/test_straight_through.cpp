// The light seen straight through a chromatic medium by its expectation
// (docs/rendering.md#27-light-straight-through-by-its-expectation, McRenderOptions::
// straight_through_expected): against the sampled paths that pass (an independent estimate of
// the same image), with and without the area lights reached from inside, with a surface behind
// part of the object (where the exit ray meets it the flight is sampled as before); and
// reproducibility.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "tests/render/render_test_scenes.h"

using namespace sssval;
using namespace sssval::render;
using namespace sssval::render::test;

namespace {

// A chromatic slab (10 x 10 x 1.5 mm, thin enough that much light passes unscattered) seen by
// a pinhole camera on +z, a quad light behind it, the environment, and (blocked) a Lambert
// plate behind its left half, between the slab and the light.
scene::Scene ThinSlab(int pixels, bool plate) {
    std::string json = R"({"camera": {"type": "pinhole", "position": [0, 0, 30],
        "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 22, "width": )" +
                       std::to_string(pixels) + R"(, "height": )" + std::to_string(pixels) +
                       R"(},
      "environment": {"type": "constant", "radiance": 0.2},
      "lights": [{"type": "quad", "corner": [-4, -4, -5], "edge_u": [8, 0, 0],
                  "edge_v": [0, 8, 0], "radiance": [6, 5, 4]}],
      "objects": [{"name": "slab", "shape": {"type": "box", "size": [10, 10, 1.5]},
        "material": {"type": "translucent", "mua": [0.05, 0.1, 0.3], "mus": [0.5, 0.9, 1.6],
                     "g": 0.4, "eta": 1.4}})";
    if (plate)
        json += R"(, {"name": "plate", "shape": {"type": "box", "size": [5, 12, 0.5]},
        "transform": {"translate": [-3, 0, -2.5]},
        "material": {"type": "lambert", "albedo": [0.6, 0.5, 0.4]}})";
    json += "]}";
    return scene::ParseScene(json, "thin-slab.json");
}

McRenderSums RenderWith(const RenderScene& scene, bool expected, bool inside, std::uint64_t spp,
                        std::uint64_t seed, int threads) {
    McRenderOptions options;
    options.seed = seed;
    options.threads = threads;
    options.straight_through_expected = expected;
    options.area_lights_from_inside = inside;
    return RenderWithOptions(scene, options, spp);
}

// The variance of the object's mean (MaskedMean) times the samples per pixel: what one sample
// per pixel would give that mean (test_split_refraction.cpp's measure is per pixel instead).
double ImageMeanVariancePerSample(const McRenderSums& s, RadianceAov aov, std::size_t c) {
    const AovMean m = MaskedMean(s, aov);
    return m.std_error[c] * m.std_error[c] * static_cast<double>(s.samples);
}

}  // namespace

TEST_CASE("Straight-through light by its expectation equals the paths that pass",
          "[render][mc][straight-through]") {
    // Two independent estimators of the same image (different seeds) per scene and setting:
    // the image means over the object of seven AOVs per channel, z = difference /
    // sqrt(se_a^2 + se_b^2). 4 cases x 21 comparisons at |z| <= 4: false failures with
    // probability 84 x 6.3e-5 = 5.3e-3.
    for (const bool plate : {false, true})
        for (const bool inside : {false, true}) {
            const RenderScene scene(ThinSlab(8, plate));
            const std::uint64_t n_expected = 512, n_sampled = 1024;
            const McRenderSums a = RenderWith(scene, true, inside, n_expected, 41, 0);
            const McRenderSums b = RenderWith(scene, false, inside, n_sampled, 42, 0);
            for (const RadianceAov aov :
                 {kBeauty, kUnscattered, kSubsurface, kSingle, kMultiple, kFront, kBack}) {
                const AovMean x = MaskedMean(a, aov), y = MaskedMean(b, aov);
                for (std::size_t c = 0; c < 3; ++c) {
                    const double se = std::hypot(x.std_error[c], y.std_error[c]);
                    INFO((plate ? "plate, " : "")
                         << (inside ? "lights from inside, " : "") << AovName(aov) << " channel "
                         << c << ": expected " << x.mean[c] << " +- " << x.std_error[c]
                         << ", sampled " << y.mean[c] << " +- " << y.std_error[c]);
                    CHECK(std::abs(x.mean[c] - y.mean[c]) <= 4.0 * se);
                    // Power: a 10 % difference of the whole and of the unscattered light.
                    if (aov == kBeauty || aov == kUnscattered) CHECK(4.0 * se < 0.10 * y.mean[c]);
                }
            }
            // What it is for: the unscattered light's per-sample variance falls (measured
            // 20-100x without the plate; asked: 4x, and 1.5x with the plate over half).
            for (std::size_t c = 0; c < 3; ++c)
                CHECK(ImageMeanVariancePerSample(a, kUnscattered, c) <
                      (plate ? 1.0 / 1.5 : 0.25) * ImageMeanVariancePerSample(b, kUnscattered, c));
        }
}

TEST_CASE(
    "Straight-through light by its expectation: bitwise the same for any thread count and "
    "split into passes",
    "[render][mc][straight-through]") {
    McRenderOptions options;
    options.straight_through_expected = true;
    options.area_lights_from_inside = true;
    CheckBitwiseOverThreadsAndPasses(RenderScene(ThinSlab(6, true)), options);
}
