// Splitting at the first refraction (docs/rendering.md#28-splitting-at-the-first-refraction,
// McRenderOptions::split_first_refraction): the path's first entry into a translucent object
// traced by both outcomes, against the random Fresnel choice (an independent estimate of the
// same image), for a grey object (the kernel's walk) and a chromatic one
// (render/chromatic_walk.h); the variance it removes; and reproducibility.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "tests/render/render_test_scenes.h"

using namespace sssval;
using namespace sssval::render;
using namespace sssval::render::test;

namespace {

// tests/blender/grey-sphere.json's scene, smaller: a sphere under a sky over the upper
// hemisphere above a grey Lambert floor (the reflections seen on the floor meet the sphere
// again: walks on the reflected branch), a grey or a chromatic medium.
scene::Scene SphereOverFloor(int pixels, bool chromatic) {
    const std::string material =
        chromatic ? R"({"type": "translucent", "mua": [0.03, 0.05, 0.1], "mus": [0.5, 0.8, 1.2],
                        "g": [0.3, 0.5, 0.6], "eta": 1.4})"
                  : test::MediumJson(0.05, 0.8, 0.5, 1.4);
    return scene::ParseScene(
        R"({"camera": {"type": "pinhole", "position": [0, 6, 40], "look_at": [0, 0, 0],
            "up": [0, 1, 0], "fov_deg": 13, "width": )" +
            std::to_string(pixels) + R"(, "height": )" + std::to_string(pixels) + R"(},
          "environment": {"type": "constant", "radiance": 1, "upper_hemisphere_only": true,
                          "up": [0, 1, 0]},
          "objects": [{"name": "sphere", "shape": {"type": "sphere", "radius": 4},
                       "material": )" +
            material + R"(},
            {"name": "floor", "shape": {"type": "box", "size": [60, 1, 60]},
             "transform": {"translate": [0, -4.51, 0]},
             "material": {"type": "lambert", "albedo": 0.5}}]})",
        "sphere-over-floor.json");
}

McRenderSums RenderWith(const RenderScene& scene, bool split, std::uint64_t spp, std::uint64_t seed,
                        int threads) {
    McRenderOptions options;
    options.seed = seed;
    options.threads = threads;
    options.split_first_refraction = split;
    return RenderWithOptions(scene, options, spp);
}

// The mean over the object's pixels of each pixel's per-sample variance.
double MeanPixelVariancePerSample(const McRenderSums& s, RadianceAov aov, std::size_t c) {
    const AovMean m = MaskedMean(s, aov);
    std::size_t covered = 0;
    for (std::size_t p = 0; p < static_cast<std::size_t>(s.width) * s.height; ++p)
        if (s.geometry[p * 5] > 0.0) ++covered;
    // MaskedMean's se^2 = sum of the pixels' se^2 / covered^2; a pixel's se^2 = var / n.
    return m.std_error[c] * m.std_error[c] * static_cast<double>(covered) *
           static_cast<double>(s.samples);
}

}  // namespace

TEST_CASE("Splitting at the first refraction equals the random Fresnel choice",
          "[render][mc][split-refraction]") {
    // Two independent estimators of the same image (different seeds) per medium: the image
    // means over the object of six AOVs per channel, z = difference / sqrt(se_a^2 + se_b^2).
    // 2 media x 18 comparisons at |z| <= 4: false failures with probability
    // 36 x 6.3e-5 = 2.3e-3 (the grey medium's three channels are equal, so fewer in truth).
    for (const bool chromatic : {false, true}) {
        const RenderScene scene(SphereOverFloor(8, chromatic));
        const std::uint64_t n = 384;
        const McRenderSums a = RenderWith(scene, true, n, 41, 0);
        const McRenderSums b = RenderWith(scene, false, n, 42, 0);
        for (const RadianceAov aov :
             {kBeauty, kSurface, kSubsurface, kUnscattered, kMultiple, kFront}) {
            const AovMean x = MaskedMean(a, aov), y = MaskedMean(b, aov);
            for (std::size_t c = 0; c < 3; ++c) {
                const double se = std::hypot(x.std_error[c], y.std_error[c]);
                INFO((chromatic ? "chromatic, " : "grey, ")
                     << AovName(aov) << " channel " << c << ": split " << x.mean[c] << " +- "
                     << x.std_error[c] << ", random choice " << y.mean[c] << " +- "
                     << y.std_error[c]);
                CHECK(std::abs(x.mean[c] - y.mean[c]) <= 4.0 * se);
                // Power: a 6 % difference of the whole and a 20 % one of the reflection.
                if (aov == kBeauty) CHECK(4.0 * se < 0.06 * y.mean[c]);
                if (aov == kSurface) CHECK(4.0 * se < 0.20 * y.mean[c]);
            }
        }
        // What it is for: the reflection's per-sample variance falls (it is no longer a
        // Bernoulli outcome; measured 0.14x, asked 0.25x), and the grey sphere's whole
        // (measured 0.87x, asked 0.93x: the ratio of two variance estimates of 64 pixels x 384
        // samples is good to about 2 %, so 4 of its standard errors; the chromatic one's,
        // 0.94x in R, is not asked).
        for (std::size_t c = 0; c < 3; ++c) {
            INFO((chromatic ? "chromatic" : "grey")
                 << " channel " << c << ": per-sample variance of beauty split "
                 << MeanPixelVariancePerSample(a, kBeauty, c) << ", random choice "
                 << MeanPixelVariancePerSample(b, kBeauty, c) << "; of surface split "
                 << MeanPixelVariancePerSample(a, kSurface, c) << ", random choice "
                 << MeanPixelVariancePerSample(b, kSurface, c));
            CHECK(MeanPixelVariancePerSample(a, kSurface, c) <
                  0.25 * MeanPixelVariancePerSample(b, kSurface, c));
            if (!chromatic)
                CHECK(MeanPixelVariancePerSample(a, kBeauty, c) <
                      0.93 * MeanPixelVariancePerSample(b, kBeauty, c));
        }
    }
}

TEST_CASE(
    "Splitting at the first refraction: bitwise the same for any thread count and split into "
    "passes",
    "[render][mc][split-refraction]") {
    McRenderOptions options;
    options.split_first_refraction = true;
    for (const bool chromatic : {false, true})
        CheckBitwiseOverThreadsAndPasses(RenderScene(SphereOverFloor(6, chromatic)), options);
}
