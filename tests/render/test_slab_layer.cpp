// A layer with a thickness (render/subsurface_exitance.h): a flat slab of that thickness under
// uniform light, far from its edges, gives the exitance E_t R_total on the lit face's side when
// lit from the camera's side (front) and E_t T_total there when lit from below (back), with the
// slab model's own totals (diffusion/) and, for the classical multipole, the independent
// numbers of docs/formulas.md#7-multipole (sigma_s' = 1, sigma_a = 0.01 mm^-1, eta = 1.3, d = 1 mm:
// R_tot 0.371138, T_tot 0.594469 with 10 image pairs; the library's automatic pole count moves
// R_tot by 2e-4 relative), and for QD those of docs/formulas.md#106-canonical-qd. Measured, against
// the model's own totals, at 9 points about the centre (40 mm box, spacing 0.25 mfp): qd 1.1 %
// front, 1.5 % back; multipole 1.7 % / 0.8 % (sigma_a 0.1, d 2) and 1.7 % / 4.6 % (the
// docs/formulas.md#7-multipole slab, whose T peaks within 0.01 mm of r = 0).
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "core/fresnel.h"
#include "diffusion/profile.h"
#include "diffusion_scenes.h"
#include "render/subsurface_exitance.h"

namespace sssval::render {
namespace {

constexpr double kMus = 1.0, kEta = 1.3;

struct Slab {
    const char* model;
    double mua, thickness;
};

struct SlabExitance {
    double front_worst = 0.0, back_worst = 0.0;  // relative errors, worst of 9 points
    double front_mean = 0.0, back_mean = 0.0;    // over the 9 points
    double other_side = 0.0;                     // largest exitance of the unlit side
};

// The box is 40 mm wide (the slab profiles fall as e^(-0.73 r): e^-14 at the edges), 1 mm
// thick, top face at y = 0.5 facing the camera (front); the light travels along -y (lit from
// above, front) or +y (lit from below, back). Shading points: a 3 x 3 grid of 0.37 mm about the
// centre of the top face.
SlabExitance Measure(const Slab& slab, bool from_below) {
    const char* model = slab.model;
    const double kThickness = slab.thickness, kMua = slab.mua;
    scene::Scene s = test::FlatBoxScene({40.0, kThickness, 40.0}, kMua, kMus, kEta);
    if (from_below) s.lights[0].direction = {0.0, 1.0, 0.0};
    const RenderScene scene(s);
    SwissMaterial m = PhysicalMaterial(*s.objects[0].translucent, model);
    m.layers[kTop].thickness = kThickness;
    m.single_scattering = false;
    SubsurfaceOptions o;
    o.spacing_mfp = 0.25;
    o.threads = 2;
    const SubsurfaceExitance sss(scene, 0, m, o);
    OpticalParams p;
    p.sigma_a = kMua;
    p.sigma_s = kMus;
    p.eta = kEta;
    p.thickness = kThickness;
    const auto profile = MakeProfile(model, p);
    const double et = 1.0 - FresnelReflectance(1.0, 1.0 / kEta);
    const double r_total = profile->TotalReflectance().value;
    const double t_total = profile->TotalTransmittance().value;
    SlabExitance out;
    for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j) {
            const Exitance e = sss.At({0.37 * i, 0.5 * kThickness, 0.37 * j}, 0.01);
            const double front = e.front[kTop][1], back = e.back[kTop][1];
            if (from_below) {
                out.back_worst = std::max(out.back_worst, std::abs(back / (et * t_total) - 1.0));
                out.back_mean += back / (9.0 * et);
                out.other_side = std::max(out.other_side, std::abs(front));
            } else {
                out.front_worst = std::max(out.front_worst, std::abs(front / (et * r_total) - 1.0));
                out.front_mean += front / (9.0 * et);
                out.other_side = std::max(out.other_side, std::abs(back));
            }
        }
    return out;
}

// The slab lit from the front, then from the back.
std::pair<SlabExitance, SlabExitance> MeasureBothSides(const Slab& slab) {
    return {Measure(slab, false), Measure(slab, true)};
}

std::string Describe(const SlabExitance& front, const SlabExitance& back) {
    std::ostringstream out;
    out << "front worst " << front.front_worst << " mean " << front.front_mean << "; back worst "
        << back.back_worst << " mean " << back.back_mean;
    return out.str();
}

}  // namespace

TEST_CASE("slab layer (qd): front exitance E_t R_total, back exitance E_t T_total",
          "[diffrender]") {
    // docs/formulas.md#106-canonical-qd's slab: sigma_s' = 1, sigma_a = 0.01 mm^-1, eta 1.3, d = 1
    // mm.
    const Slab slab{"qd", 0.01, 1.0};
    const auto [front, back] = MeasureBothSides(slab);
    INFO(Describe(front, back));
    // The quadrature error of the points at 0.25 mfp: measured 1.1 % (front), 1.5 % (back).
    CHECK(front.front_worst < 0.02);
    CHECK(back.back_worst < 0.025);
    CHECK(front.other_side == 0.0);  // nothing lights the bottom
    CHECK(back.other_side == 0.0);   // the top is in the slab's shadow
    // Independent: QD at s = golden ratio is ~ 0.98114 x the exact extended-source slab
    // (docs/formulas.md#106-canonical-qd: R_tot 0.311810, T_tot 0.286752); measured 0.306, 0.283.
    CHECK(front.front_mean == Approx(0.98114 * 0.311810).epsilon(0.02));
    CHECK(back.back_mean == Approx(0.98114 * 0.286752).epsilon(0.025));
}

TEST_CASE("slab layer (multipole): front exitance E_t R_total, back exitance E_t T_total",
          "[diffrender][slow]") {
    // sigma_a = 0.1 and d = 2 mfp (the source lies 1 mfp inside either face); measured worst
    // 1.7 % (front), 0.8 % (back). Slow (~45 s): the slab multipole costs ~0.1 ms per
    // evaluation, and the disc-mean kernel tables evaluate it directly ~1e5 times per profile.
    const Slab slab{"multipole", 0.1, 2.0};
    const auto [front, back] = MeasureBothSides(slab);
    INFO(Describe(front, back));
    CHECK(front.front_worst < 0.02);
    CHECK(back.back_worst < 0.02);
    CHECK(front.other_side == 0.0);
    CHECK(back.other_side == 0.0);
}

TEST_CASE("slab layer (multipole, docs/formulas.md §7 slab)", "[diffrender][slow]") {
    // sigma_a = 0.01, d = 1 mm: R_tot 0.371138, T_tot 0.594469 (10 image pairs,
    // docs/formulas.md#7-multipole; the library's automatic pole count moves R_tot by 2e-4). The
    // real source lies 0.01 mm above the far face, so T is peaked far below the points' spacing:
    // measured back-lit worst 4.6 % (mean 0.585), front-lit 1.7 % (mean 0.372). Slow: the weakly
    // absorbing slab needs many images per evaluation (about a minute).
    const Slab slab{"multipole", 0.01, 1.0};
    const auto [front, back] = MeasureBothSides(slab);
    INFO(Describe(front, back));
    CHECK(front.front_worst < 0.02);
    CHECK(back.back_worst < 0.06);
    CHECK(front.front_mean == Approx(0.371138).epsilon(0.02));
    CHECK(back.back_mean == Approx(0.594469).epsilon(0.03));
}

TEST_CASE("slab layer: a semi-infinite model with a thickness is rejected", "[diffrender]") {
    const scene::Scene s = test::FlatBoxScene({4.0, 1.0, 4.0}, 0.01, kMus, kEta);
    const RenderScene scene(s);
    SwissMaterial m = PhysicalMaterial(*s.objects[0].translucent, "bd");
    m.layers[kTop].thickness = 1.0;
    SubsurfaceOptions o;
    o.spacing_mfp = 1.0;
    CHECK_THROWS_WITH(SubsurfaceExitance(scene, 0, m, o),
                      Catch::Contains("layer 'top'") && Catch::Contains("semi-infinite"));
}

}  // namespace sssval::render
