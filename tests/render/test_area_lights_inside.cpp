// Quad and disc lights reached from inside a medium (docs/rendering.md#26-area-lights-from-inside):
// next-event estimation from every scattering event through the boundary, against the estimator
// it replaces (the paths that leave the medium and hit the light, McRenderOptions::
// area_lights_from_inside = false), an independent estimate of the same image; and
// reproducibility.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "mc/rng.h"
#include "render/delta_lights.h"
#include "tests/render/render_test_scenes.h"

using namespace sssval;
using namespace sssval::render;
using namespace sssval::render::test;

namespace {

// A chromatic slab (10 x 10 x 2 mm, its faces at z = +-1) facing a pinhole camera on +z, lit
// from behind by a quad light (8 x 8 mm at z = -5, emitting towards +z), from the side by a disc
// light (radius 2 mm at x = 9, facing -x) and dimly by the environment.
scene::Scene BackLitSlab(int pixels) {
    const std::string json = R"({"camera": {"type": "pinhole", "position": [0, 0, 30],
        "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 22, "width": )" +
                             std::to_string(pixels) + R"(, "height": )" + std::to_string(pixels) +
                             R"(},
      "environment": {"type": "constant", "radiance": 0.1},
      "lights": [
        {"type": "quad", "corner": [-4, -4, -5], "edge_u": [8, 0, 0], "edge_v": [0, 8, 0],
         "radiance": [6, 5, 4]},
        {"type": "disc", "position": [9, 0, 0], "radius": 2, "normal": [-1, 0, 0],
         "radiance": 3}],
      "objects": [{"name": "slab", "shape": {"type": "box", "size": [10, 10, 2]},
        "material": {"type": "translucent", "mua": [0.02, 0.06, 0.2], "mus": [1.5, 2.0, 3.0],
                     "g": 0.3, "eta": 1.4}}]})";
    return scene::ParseScene(json, "test-scene.json");
}

McRenderSums RenderWith(const RenderScene& scene, bool inside, std::uint64_t spp,
                        std::uint64_t seed, int threads) {
    McRenderOptions options;
    options.seed = seed;
    options.threads = threads;
    options.area_lights_from_inside = inside;
    return RenderWithOptions(scene, options, spp);
}

}  // namespace

TEST_CASE("Quad and disc lights from inside equal the paths that leave and hit them",
          "[render][mc][area-lights]") {
    // Two independent estimators of the same image (different seeds): the image means over the
    // object of six AOVs per channel, z = difference / sqrt(se_a^2 + se_b^2) (pixels are
    // independent). 18 comparisons at |z| <= 4: false failures with probability 18 x 6.3e-5 =
    // 1.1e-3.
    const RenderScene scene(BackLitSlab(8));
    const std::uint64_t n_inside = 384, n_hits = 1536;
    const McRenderSums inside = RenderWith(scene, true, n_inside, 31, 0);
    const McRenderSums hits = RenderWith(scene, false, n_hits, 32, 0);
    for (const RadianceAov aov : {kBeauty, kSubsurface, kSingle, kMultiple, kFront, kBack}) {
        const AovMean a = MaskedMean(inside, aov), b = MaskedMean(hits, aov);
        for (std::size_t c = 0; c < 3; ++c) {
            const double se = std::hypot(a.std_error[c], b.std_error[c]);
            INFO(AovName(aov) << " channel " << c << ": from inside " << a.mean[c] << " +- "
                              << a.std_error[c] << ", by hits " << b.mean[c] << " +- "
                              << b.std_error[c]);
            CHECK(std::abs(a.mean[c] - b.mean[c]) <= 4.0 * se);
            // Power: a 10 % difference of the whole and of the back-lit light is seen.
            if (aov == kBeauty || aov == kBack) CHECK(4.0 * se < 0.10 * b.mean[c]);
        }
    }
    // The light through the slab is what the estimator is for: its per-sample variance
    // (se^2 x spp) is lower (measured about 4x lower; asked: at least 2x).
    const AovMean a = MaskedMean(inside, kBack), b = MaskedMean(hits, kBack);
    for (std::size_t c = 0; c < 3; ++c)
        CHECK(a.std_error[c] * a.std_error[c] * static_cast<double>(n_inside) <
              0.5 * b.std_error[c] * b.std_error[c] * static_cast<double>(n_hits));
}

TEST_CASE("Area lights from inside: bitwise the same for any thread count and split into passes",
          "[render][mc][area-lights]") {
    McRenderOptions options;
    options.area_lights_from_inside = true;
    CheckBitwiseOverThreadsAndPasses(RenderScene(BackLitSlab(6)), options);
}

namespace {

// A skin-like disc (radius 6, 2 mm thick, axis z: its caps are fans of 48 triangles, which
// get a grid) with a Lambert block beside it (so shadow rays are traced), lit by a quad light
// behind it, a disc light beside it (its side facets can then carry light), a point light and
// a directional light at oblique angles.
scene::Scene LitDisc(bool convex_alone) {
    std::string json = R"({"camera": {"type": "pinhole", "position": [0, 0, 30],
        "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 30, "width": 4, "height": 4},
      "lights": [
        {"type": "quad", "corner": [-4, -3, -6], "edge_u": [8, 0, 0], "edge_v": [0, 7, 0],
         "radiance": [6, 5, 4]},
        {"type": "disc", "position": [9, 1, 0.5], "radius": 2, "normal": [-1, -0.2, 0],
         "radiance": 3},
        {"type": "point", "position": [-3, 5, 8], "intensity": [40, 30, 20]},
        {"type": "directional", "direction": [0.3, -0.2, -0.93], "irradiance": 2}],
      "objects": [{"name": "disc", "shape": {"type": "disc", "radius": 6, "thickness": 2,
                                            "resolution": 48},
        "transform": {"rotate_deg": [90, 0, 0]},
        "material": {"type": "translucent", "mua": [0.03, 0.1, 0.3], "mus": [1.2, 1.5, 2.0],
                     "g": 0.2, "eta": 1.4}})";
    if (!convex_alone)
        json += R"(, {"name": "block", "shape": {"type": "box", "size": [2, 2, 2]},
        "transform": {"translate": [-9, 0, 3]}, "material": {"type": "lambert", "albedo": 0.5}})";
    json += "]}";
    return scene::ParseScene(json, "lit-disc.json");
}

}  // namespace

TEST_CASE("Inside next events: the light and grid shortcuts change no sum",
          "[render][mc][area-lights]") {
    // DeltaLights with its shortcuts (per light only the planes it can lie above, the caps'
    // triangle grids; docs/rendering.md#26-area-lights-from-inside) against the same
    // construction visiting every plane and every triangle: at seeded points throughout the
    // disc (many near its faces and rim, where refraction points fall near triangle edges),
    // the in-scattered light of every light, the reflection chains included, must be bitwise
    // the same, and so must the rays traced.
    for (const bool alone : {true, false}) {
        const RenderScene scene(LitDisc(alone));
        const DeltaLights fast(scene, true, true), every(scene, true, false);
        mc::PhotonRng points(7, alone ? 1 : 2, 0);
        int lit = 0;
        for (int i = 0; i < 4000; ++i) {
            // Radius and height skewed towards the rim and the faces.
            const double r = 6.0 * std::sqrt(1.0 - std::pow(points.Uniform(), 3.0));
            const double phi = 2.0 * std::numbers::pi * points.Uniform();
            const double z =
                (1.0 - std::pow(points.Uniform(), 3.0)) * (points.Uniform() < 0.5 ? -1.0 : 1.0);
            const Vec3 v{0.999 * r * std::cos(phi), 0.999 * r * std::sin(phi), 0.999 * z};
            const Vec3 incident = Normalized(
                Vec3{points.Uniform() - 0.5, points.Uniform() - 0.5, points.Uniform() - 0.5});
            scene::Rgb a[2], b[2];
            std::uint64_t rays_a = 0, rays_b = 0;
            mc::PhotonRng rng_a(3, static_cast<std::uint64_t>(i), kReflectionStreamBlock);
            mc::PhotonRng rng_b(3, static_cast<std::uint64_t>(i), kReflectionStreamBlock);
            fast.InScattered(0, v, incident, a, rng_a, rays_a);
            every.InScattered(0, v, incident, b, rng_b, rays_b);
            INFO("point " << i << " (" << v.x << ", " << v.y << ", " << v.z << ")");
            for (int side = 0; side < 2; ++side)
                for (std::size_t c = 0; c < 3; ++c) REQUIRE(a[side][c] == b[side][c]);
            REQUIRE(rays_a == rays_b);
            REQUIRE(rng_a.Uniform() == rng_b.Uniform());  // the same draws
            if (a[0][0] > 0.0 && a[1][0] > 0.0) ++lit;
        }
        // Power: most points receive light from both sides' lights.
        CHECK(lit > 2000);
    }
}
