// Area lights occlude (RenderScene::Occluded, docs/rendering.md#1-scene-conventions): an area
// light is an emitter with geometry, opaque from both sides; a camera path that meets one ends
// there, so every shadow ray of both renderers stops at one too: a delta light's next event
// through the boundary (render/delta_lights.h) and at a Lambert point, another area light's
// next event from a Lambert point, and the diffusion pipeline's irradiance. Each check is exact
// (no statistics): the same paths with the same random numbers, the lights either blocked or
// not.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "render/diffusion_renderer.h"
#include "render/swiss_material.h"
#include "render_test_scenes.h"
#include "scene/scene_file.h"

namespace sssval::render {
namespace {

// A translucent slab (20 x 4 x 20 mm, top face y = 0; mua 0.1, mus 0.9, g 0.5, eta 1.4) under
// a directional light straight down, seen straight down by an orthographic camera 1 mm above it
// (below everything put over the slab); `extra` adds lights (after the directional one) and
// objects (after the slab).
scene::Scene Slab(const std::string& extra_lights, const std::string& extra_objects) {
    const std::string json =
        R"({"camera": {"type": "orthographic", "position": [0, 1, 0], "look_at": [0, 0, 0],
            "up": [0, 0, -1], "view_width": 16, "width": 16, "height": 16},
          "lights": [{"type": "directional", "direction": [0, -1, 0], "irradiance": 1})" +
        extra_lights + R"(],
          "objects": [{"name": "slab", "shape": {"type": "box", "size": [20, 4, 20]},
                       "transform": {"translate": [0, -2, 0]},
                       "material": )" +
        test::MediumJson(0.1, 0.9, 0.5, 1.4) + "}" + extra_objects + "]}";
    return scene::ParseScene(json, "occlusion-test");
}

// A black (radiance 0) quad light 2 mm above the slab over x in [x0, x1], z in [-15, 15],
// emitting downwards.
std::string BlackQuad(double x0, double x1) {
    return R"(, {"type": "quad", "corner": [)" + test::Num(x0) + R"(, 2, -15], "edge_u": [)" +
           test::Num(x1 - x0) + R"(, 0, 0], "edge_v": [0, 0, 30], "radiance": 0})";
}

std::vector<double> Beauty(const McRenderSums& sums) {
    std::vector<double> out;
    for (std::size_t p = 0; p < static_cast<std::size_t>(sums.width * sums.height); ++p)
        out.push_back(sums.sum[sums.Index(p, kBeauty, 1)]);
    return out;
}

DiffusionRender Diffusion(const RenderScene& scene) {
    std::vector<std::optional<SwissMaterial>> materials;
    for (const scene::Object& o : scene.Scene().objects)
        materials.push_back(o.translucent ? std::optional(PhysicalMaterial(*o.translucent, "bd"))
                                          : std::nullopt);
    DiffusionRenderOptions options;
    options.subsurface.spacing_mfp = 1.0;
    options.subsurface.irradiance_samples = 4;
    options.subsurface.threads = 2;
    options.pixel_samples = 2;
    return RenderDiffusion(scene, materials, options);
}

void CheckClose(const std::vector<double>& a, const std::vector<double>& b, double relative) {
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        INFO("pixel " << i << ": " << a[i] << " and " << b[i]);
        CHECK(std::abs(a[i] - b[i]) <= relative * std::max(std::abs(a[i]), std::abs(b[i])));
    }
}

}  // namespace

TEST_CASE("area lights shadow a delta light in both renderers", "[render][occlusion]") {
    // A black quad light over the whole slab: nothing of the directional light gets through.
    // (Before area lights occluded, both renderers lit the slab through it.)
    const RenderScene open(Slab("", ""));
    const RenderScene covered(Slab(BlackQuad(-15.0, 15.0), ""));
    const McRenderSums lit = test::Render(open, 8, 3, 2);
    CHECK(MaskedMean(lit, kBeauty).mean[1] > 0.0);
    const McRenderSums black = test::Render(covered, 8, 3, 2);
    for (double v : black.sum) REQUIRE(v == 0.0);
    CHECK(Diffusion(open).masked_mean[kDiffBeauty][1] > 0.0);
    const DiffusionRender dark = Diffusion(covered);  // (kept: Layer() refers into it)
    for (float v : dark.image.Layer("beauty").mean) REQUIRE(v == 0.0f);

    // Half covered (x < 0), the black quad light shadows exactly as a black Lambert plate with
    // the same footprint on its lower face: the light arrives straight down, so the shadow is
    // that footprint in both, and a camera path that leaves the slab and meets either ends
    // there with nothing added (the camera, below both, sees neither). The images agree to
    // rounding (the plate's rays are Embree's, the light's analytic; a point within rounding of
    // the edge x = 0 could go either way: none does here).
    const RenderScene quad(Slab(BlackQuad(-15.0, 0.0), ""));
    const RenderScene plate(
        Slab("", R"(, {"name": "plate", "shape": {"type": "box", "size": [15, 0.5, 30]},
                       "transform": {"translate": [-7.5, 2.25, 0]},
                       "material": {"type": "lambert", "albedo": 0}})"));
    const std::vector<double> q = Beauty(test::Render(quad, 8, 3, 2));
    const std::vector<double> p = Beauty(test::Render(plate, 8, 3, 2));
    CheckClose(q, p, 1e-9);
    const std::vector<double> all = Beauty(lit);
    double shadowed = 0.0, full = 0.0;
    for (std::size_t i = 0; i < q.size(); ++i) {
        shadowed += q[i];
        full += all[i];
    }
    CHECK(shadowed > 0.0);
    CHECK(shadowed < 0.8 * full);  // the shadow is there
    const DiffusionRender dq = Diffusion(quad), dp = Diffusion(plate);
    const std::vector<float>& a = dq.image.Layer("beauty").mean;
    const std::vector<float>& b = dp.image.Layer("beauty").mean;
    CheckClose(std::vector<double>(a.begin(), a.end()), std::vector<double>(b.begin(), b.end()),
               1e-6);
}

TEST_CASE("an area light shadows another area light's next event from a Lambert point",
          "[render][occlusion]") {
    // A Lambert floor (top y = 0), a bright quad light at y = 10 (6 x 6 mm, facing down), a
    // black one at y = 5 (40 x 40 mm) between them; an orthographic camera at y = 3 looking
    // down sees only the floor. Every light path from the bright light to the floor crosses
    // the black one: the floor is black in both renderers. Without the black light it is lit.
    auto floor = [](const std::string& black) {
        const std::string json =
            R"({"camera": {"type": "orthographic", "position": [0, 3, 0], "look_at": [0, 0, 0],
                "up": [0, 0, -1], "view_width": 10, "width": 8, "height": 8},
              "lights": [{"type": "quad", "corner": [-3, 10, -3], "edge_u": [6, 0, 0],
                          "edge_v": [0, 0, 6], "radiance": 5})" +
            black + R"(],
              "objects": [{"name": "floor", "shape": {"type": "box", "size": [60, 2, 60]},
                           "transform": {"translate": [0, -1, 0]},
                           "material": {"type": "lambert", "albedo": 0.8}}]})";
        return scene::ParseScene(json, "occlusion-floor");
    };
    const RenderScene open(floor(""));
    const RenderScene covered(floor(R"(, {"type": "quad", "corner": [-20, 5, -20],
        "edge_u": [40, 0, 0], "edge_v": [0, 0, 40], "radiance": 0})"));
    double lit = 0.0;
    for (double v : Beauty(test::Render(open, 8, 3, 2))) lit += v;
    CHECK(lit > 0.0);
    const McRenderSums black = test::Render(covered, 8, 3, 2);
    for (double v : black.sum) REQUIRE(v == 0.0);
    CHECK(Diffusion(open).masked_mean[kDiffBeauty][1] > 0.0);
    const DiffusionRender dark = Diffusion(covered);  // (kept: Layer() refers into it)
    for (float v : dark.image.Layer("beauty").mean) REQUIRE(v == 0.0f);
}

}  // namespace sssval::render
