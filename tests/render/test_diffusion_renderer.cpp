// The diffusion pipeline end to end (render/subsurface_exitance.h, diffusion_renderer.h):
// a large flat box under uniform directional light gives M = E_t Rd_total(model) away from the
// edges for every model; sss_front + sss_back = sss; the physical configuration of the skin
// sphere has no NaN and is bitwise the same for any thread count.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/fresnel.h"
#include "diffusion/profile.h"
#include "diffusion/single_scattering.h"
#include "diffusion_scenes.h"
#include "render/diffusion_renderer.h"
#include "scene/scene_file.h"

namespace sssval::render {

namespace {

struct FlatBoxCase {
    const char* model;
    double tolerance;
};

// Quadrature error of the stratified points at spacing 0.25 mfp (disc-mean kernel and
// near-field renormalisation, profile_table.h, subsurface_exitance.h), at 9 shading points
// (a 3 x 3 grid of spacing 0.37 mm about the centre, on the diagonal where the top face's two
// triangles meet, so that they fall anywhere relative to the points). Measured worst of the 9
// (40 mm box): dipole and multipole 1.7 %, the others below 1.5 %, burley 1.5 %, single
// scattering 2.6 % (without the two measures: 9 % qd, 61 % single scattering).
void CheckFlatBox(const FlatBoxCase& c) {
    // sigma_t' = 1 mm^-1 (1 mfp = 1 mm), alpha' = 0.9 (sigma_tr ~ 0.55 mm^-1): 20 mm from the
    // centre to an edge is e^-11 of the profile's weight.
    const double eta = 1.3;
    const scene::Scene s = test::FlatBoxScene({40.0, 4.0, 40.0}, 0.1, 0.9, eta);
    const RenderScene scene(s);
    const double et = 1.0 - FresnelReflectance(1.0, 1.0 / eta);
    OpticalParams p;
    p.sigma_a = 0.1;
    p.sigma_s = 0.9;
    p.eta = eta;
    SwissMaterial m = PhysicalMaterial(*s.objects[0].translucent, c.model);
    SubsurfaceOptions o;
    o.spacing_mfp = 0.25;
    o.threads = 2;
    const SubsurfaceExitance sss(scene, 0, m, o);
    const double total = MakeProfile(c.model, p)->TotalReflectance().value;
    const double single_total = RdSingleScatteringTotal(p);
    const bool has_single = std::string(c.model) != "burley";  // burley's profile holds it
    double worst = 0.0, worst_single = 0.0;
    for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j) {
            const Exitance e = sss.At({0.37 * i, 2.0, 0.37 * j}, 0.01);
            worst = std::max(worst, std::abs(e.front[kTop][1] / (et * total) - 1.0));
            CHECK(e.back[kTop][1] == 0.0);  // every lit point is front-facing
            if (has_single)
                worst_single =
                    std::max(worst_single, std::abs(e.single_front[1] / (et * single_total) - 1.0));
            else
                CHECK(e.single_front[1] == 0.0);
        }
    INFO(c.model << ": worst relative error " << worst << ", single " << worst_single);
    CHECK(worst < c.tolerance);
    CHECK(worst_single < 0.035);
}

}  // namespace

TEST_CASE("flat box under directional light: M = E_t Rd_total (bd, burley)", "[diffrender]") {
    CheckFlatBox({"bd", 0.02});
    CheckFlatBox({"burley", 0.025});
}

TEST_CASE("flat box under directional light: M = E_t Rd_total, every model", "[diffrender][slow]") {
    for (const FlatBoxCase& c : {FlatBoxCase{"dipole", 0.02}, FlatBoxCase{"qd", 0.02},
                                 FlatBoxCase{"pbd", 0.02}, FlatBoxCase{"multipole", 0.02}})
        CheckFlatBox(c);
}

namespace {

DiffusionRender RenderSmall(const char* name, int threads, const char* model,
                            double thickness = kInfinity) {
    scene::Scene s = scene::ReadScene(name);
    s.camera.width = 16;
    s.camera.height = 16;
    const RenderScene scene(s);
    std::vector<std::optional<SwissMaterial>> materials;
    for (const scene::Object& o : s.objects)
        materials.push_back(o.translucent ? std::optional(PhysicalMaterial(*o.translucent, model))
                                          : std::nullopt);
    for (auto& m : materials)
        if (m) m->layers[kTop].thickness = thickness;
    DiffusionRenderOptions options;
    options.subsurface.spacing_mfp = 1.0;
    options.subsurface.irradiance_samples = 8;
    options.subsurface.threads = threads;
    options.pixel_samples = 2;
    return RenderDiffusion(scene, materials, options);
}

}  // namespace

TEST_CASE("skin sphere, physical configuration: finite and bitwise stable across threads",
          "[diffrender]") {
    const DiffusionRender one = RenderSmall("skin-sphere", 1, "bd");
    const DiffusionRender three = RenderSmall("skin-sphere", 3, "bd");
    for (const AovLayer& layer : one.image.Layers()) {
        INFO(layer.name);
        for (float v : layer.mean) REQUIRE(std::isfinite(v));
        REQUIRE(layer.mean == three.image.Layer(layer.name).mean);
    }
    const auto& m = one.masked_mean;
    for (int c = 0; c < 3; ++c) {
        CHECK(m[kDiffSss][c] > 0.0);
        CHECK(m[kDiffSingle][c] > 0.0);
        CHECK(m[kDiffDiffuse][c] == 0.0);
        CHECK(m[kDiffSpec1][c] == 0.0);
        CHECK(m[kDiffSssMiddle][c] == 0.0);
    }
    // Physical configuration: beauty = sss + single where the object covers the whole pixel.
    const AovImage& im = one.image;
    int full = 0;
    for (int y = 0; y < im.Height(); ++y)
        for (int x = 0; x < im.Width(); ++x) {
            if (im.Mean("mask", x, y)[0] != 1.0f) continue;
            ++full;
            const RgbF b = im.Mean("beauty", x, y), s = im.Mean("sss", x, y),
                       g = im.Mean("single", x, y);
            for (int c = 0; c < 3; ++c) REQUIRE(b[c] == Approx(s[c] + g[c]).epsilon(1e-6));
        }
    CHECK(full > 50);
    CHECK(one.stats.points > 0);
    CHECK(one.stats.nodes_visited > 0);
}

TEST_CASE("backlit disc: sss_front + sss_back = sss, both present", "[diffrender]") {
    const DiffusionRender r = RenderSmall("backlit-disc", 2, "dipole");
    const AovLayer& sss = r.image.Layer("sss");
    const AovLayer& front = r.image.Layer("sss_front");
    const AovLayer& back = r.image.Layer("sss_back");
    const AovLayer& top = r.image.Layer("sss_top");
    for (std::size_t i = 0; i < sss.mean.size(); ++i) {
        // float images of double sums: agree to float rounding.
        REQUIRE(std::abs(front.mean[i] + back.mean[i] - sss.mean[i]) <=
                1e-6f * sss.mean[i] + 1e-30f);
        REQUIRE(top.mean[i] == sss.mean[i]);
    }
    for (int c = 0; c < 3; ++c) {
        CHECK(r.masked_mean[kDiffSssFront][c] > 0.0);
        CHECK(r.masked_mean[kDiffSssBack][c] > 0.0);
        CHECK(r.masked_mean[kDiffSssFront][c] + r.masked_mean[kDiffSssBack][c] ==
              Approx(r.masked_mean[kDiffSss][c]).epsilon(1e-12));
    }
}

}  // namespace sssval::render

namespace sssval::render {

TEST_CASE("thickness auto on a thick object: bitwise the semi-infinite render",
          "[diffrender][thickness]") {
    // docs/rendering.md#auto-thickness. The skin sphere's chord along every normal is 2R = 20 mm,
    // above 8 transport mfp of its red channel (10.4 mm): every shading point takes the
    // semi-infinite profiles, unchanged. The thickness rays were traced (more rays).
    const DiffusionRender semi = RenderSmall("skin-sphere", 2, "qd");
    const DiffusionRender thick = RenderSmall("skin-sphere", 2, "qd@auto-thickness");
    for (const AovLayer& layer : semi.image.Layers()) {
        INFO(layer.name);
        REQUIRE(layer.mean == thick.image.Layer(layer.name).mean);
    }
    CHECK(thick.stats.rays > semi.stats.rays);
}

TEST_CASE("thickness auto on the backlit disc: the 2 mm slab, not the semi-infinite medium",
          "[diffrender][thickness]") {
    // The disc is 2 mm thick (1.5-3 transport mfp) and its visible face is flat: the measured
    // thickness is 2 mm at every shading point, so auto renders the layer of "thickness": 2 up
    // to the interpolation between the grid's thicknesses (slab_profile_grid.h; its measured
    // error bound, tests/render/test_slab_profile_grid.cpp, is below 1 %: 2 % here). The
    // semi-infinite render's back-lit light is far off (-40 % against the MC,
    // docs/guide/validate-render.md).
    const DiffusionRender slab = RenderSmall("backlit-disc", 2, "qd", 2.0);
    const DiffusionRender automatic = RenderSmall("backlit-disc", 2, "qd@auto-thickness");
    const DiffusionRender semi = RenderSmall("backlit-disc", 2, "qd");
    for (int c = 0; c < 3; ++c) {
        INFO("channel " << c);
        const double want_back = slab.masked_mean[kDiffSssBack][c];
        const double want_front = slab.masked_mean[kDiffSssFront][c];
        CHECK(automatic.masked_mean[kDiffSssBack][c] == Approx(want_back).epsilon(0.02));
        CHECK(automatic.masked_mean[kDiffSssFront][c] == Approx(want_front).epsilon(0.02));
        CHECK(std::abs(semi.masked_mean[kDiffSssBack][c] / want_back - 1.0) > 0.1);
    }
}

}  // namespace sssval::render
