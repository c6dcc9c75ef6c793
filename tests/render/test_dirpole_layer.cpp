// The directional dipole as a layer of the diffusion pipeline (render/subsurface_exitance.h,
// docs/rendering.md#directional-layers-dirpole), on the flat box of test_diffusion_renderer.cpp
// (40 x 4 x 40 mm, sigma_t' = 1 /mm, alpha' = 0.9, eta 1.3), against integrals of the model
// itself done here (docs/formulas.md#19-directional-dipole, eq. 19.8), never against the MC:
//   (a) one directional light at normal incidence: the dirpole render equals the render of its
//       own Rd(r) reduction registered as a radial model;
//   (b) at 60 degrees the exitance is E_t times the plane integral of Rd(x, y; 60 deg), and
//       across a shadow edge it follows the integral of Rd(x, y; 60 deg) over the lit half-plane
//       (where the normal-incidence profile is 40 % off);
//   (c) under two lights the map's mean refracted direction is what the layer uses, and how far
//       that is from evaluating each light on its own (the number docs/rendering.md quotes);
//   and a curved, multi-face scene (skin-sun45) renders finite, bitwise the same for any thread
//   count.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/fresnel.h"
#include "core/quadrature.h"
#include "diffusion/dirpole.h"
#include "diffusion/profile.h"
#include "diffusion_scenes.h"
#include "render/diffusion_renderer.h"
#include "render/illumination_map.h"
#include "render/surface_irradiance.h"
#include "scene/scene_file.h"

namespace sssval::render {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEta = 1.3;
constexpr double kDeg = kPi / 180.0;

OpticalParams BoxMedium() {
    OpticalParams p;
    p.sigma_a = 0.1;
    p.sigma_s = 0.9;
    p.eta = kEta;
    return p;
}

DirpoleCoeffs BoxCoeffs() {
    return DeriveDirpole(BoxMedium(), MomentMethod::Exact);
}

// A directional light travelling towards +x, theta from the vertical (-y), irradiance 1 on a
// surface facing it: the top face (normal +y) sees E = cos theta.
scene::Light Sun(double theta_deg) {
    scene::Light light;
    light.kind = scene::Light::Kind::kDirectional;
    light.direction = {std::sin(theta_deg * kDeg), -std::cos(theta_deg * kDeg), 0.0};
    light.irradiance = {1.0, 1.0, 1.0};
    return light;
}

scene::Scene BoxUnder(const std::vector<double>& angles_deg) {
    scene::Scene s = test::FlatBoxScene({40.0, 4.0, 40.0}, 0.1, 0.9, kEta);
    s.lights.clear();
    for (double a : angles_deg) s.lights.push_back(Sun(a));
    return s;
}

// E_t on the top face under Sun(theta): cos theta (1 - F_r(cos theta; 1/eta)).
double TransmittedIrradiance(double theta_deg) {
    const double mu = std::cos(theta_deg * kDeg);
    return mu * (1.0 - FresnelReflectance(mu, 1.0 / kEta));
}

// The model's Rd(x, y; theta) on the plane (eq. 19.8), the beam travelling towards +x as the
// scene's lights do.
double Rd(double x, double y, double theta) {
    static const DirpoleCoeffs c = BoxCoeffs();
    return RdDirpolePlane(x, y, theta, c).value;
}

// int over the plane of Rd(x, y; theta): rings by an adaptive rule, 64 angles per ring by the
// trapezoid rule (the map is smooth and periodic in the angle: exponential convergence; the
// normal-incidence case checks it against the library's 1-D total below).
double PlaneTotal(double theta) {
    auto ring = [&](double r) {
        double sum = 0.0;
        for (int k = 0; k < 64; ++k) {
            const double phi = 2.0 * kPi * (k + 0.5) / 64;
            sum += Rd(r * std::cos(phi), r * std::sin(phi), theta);
        }
        return r * sum * (2.0 * kPi / 64);
    };
    const QuadratureResult q = IntegratePiecewise(ring, {0.0, 0.5, 2.0, 8.0}, true, 1e-9);
    REQUIRE(q.converged);
    return q.value;
}

// G(u) = int Rd(u, y; theta) dy over the line at distance u along the beam (symmetric in y).
double LineIntegral(double u, double theta) {
    auto f = [&](double y) { return Rd(u, y, theta); };
    const QuadratureResult q = IntegratePiecewise(f, {0.0, 0.25, 1.0, 4.0}, true, 1e-9);
    return 2.0 * q.value;
}

// The exitance per unit E_t at x_o (along the beam) when the half-plane x > 0 is lit:
// int over x_i > 0 of Rd(x_o - x_i, y; theta) = int_{-inf}^{x_o} G(u) du.
double HalfPlane(double x_o, double theta) {
    auto back = [&](double t) { return LineIntegral(std::min(x_o, 0.0) - t, theta); };
    double value = IntegrateToInfinity(back, 0.0, 1e-7).value;
    if (x_o > 0.0)
        value += Integrate([&](double u) { return LineIntegral(u, theta); }, 0.0, x_o, 1e-7).value;
    return value;
}

// The top layer's front exitance (channel G) at shading points x_o on the top face (y = 2).
std::vector<double> Exitances(const scene::Scene& s, const std::string& model,
                              const std::vector<Vec3>& points, double spacing_mfp = 0.25,
                              std::uint64_t* directional = nullptr) {
    const RenderScene scene(s);
    const SwissMaterial m = PhysicalMaterial(*s.objects[0].translucent, model);
    SubsurfaceOptions o;
    o.spacing_mfp = spacing_mfp;
    o.threads = 2;
    const SubsurfaceExitance sss(scene, 0, m, o);
    std::vector<double> out;
    for (const Vec3& x : points) {
        const Exitance e = sss.At(x, {0.0, 1.0, 0.0}, 0.01);
        CHECK(e.single_front[1] == 0.0);  // a model of the total light: single scattering off
        if (directional) *directional += e.directional_evaluations;
        out.push_back(e.front[kTop][1]);
    }
    return out;
}

// The 3 x 3 grid of shading points of test_diffusion_renderer.cpp's flat box.
std::vector<Vec3> CentrePoints() {
    std::vector<Vec3> points;
    for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j) points.push_back({0.37 * i, 2.0, 0.37 * j});
    return points;
}

// dirpole's own normal-incidence reduction Rd(r) (eq. 19.9) as a radial model of the total light.
class RadialDirpole final : public Profile {
  public:
    explicit RadialDirpole(const OpticalParams& p) : c_(DeriveDirpole(p, MomentMethod::Exact)) {}
    Evaluation Reflectance(double r) const override { return {RdDirpole(r, c_), kValid}; }
    Evaluation TotalReflectance() const override {
        return {RdDirpoleTotal(c_, 1e-10).value, kValid};
    }

  private:
    DirpoleCoeffs c_;
};

struct RadialDirpoleRegistered {
    RadialDirpoleRegistered() {
        RegisterModel(ModelInfo{"dirpole-radial", "dirpole's Rd(r) as a radial profile (test)",
                                LightPart::kTotal, false,
                                [](const OpticalParams& p, const ModelOptions&) {
                                    return std::make_unique<RadialDirpole>(p);
                                },
                                "test", "dirpole-radial-test"});
    }
    ~RadialDirpoleRegistered() { UnregisterModel("dirpole-radial"); }
};

DiffusionRender RenderBox(const scene::Scene& s, const std::string& model, int threads = 2) {
    const RenderScene scene(s);
    std::vector<std::optional<SwissMaterial>> materials;
    for (const scene::Object& o : s.objects)
        materials.push_back(o.translucent ? std::optional(PhysicalMaterial(*o.translucent, model))
                                          : std::nullopt);
    DiffusionRenderOptions options;
    options.subsurface.spacing_mfp = 0.25;
    options.subsurface.irradiance_samples = 4;
    options.subsurface.threads = threads;
    options.pixel_samples = 2;
    return RenderDiffusion(scene, materials, options);
}

}  // namespace

TEST_CASE("dirpole layer, normal incidence: the render of its own Rd(r) as a radial profile",
          "[diffrender][dirpole]") {
    // Under one light along the normal of a flat face every entry direction is -n, so
    // S_d(x_i, -n; x_o) is Rd(|x_o - x_i|) exactly; the layer multiplies it by the kernel's
    // disc-mean correction K_0 / Rd_0 of the same radial table. The renders then differ by the
    // radial table's interpolation error only (render/profile_table.h: ~1e-6 for the smooth
    // models), not by the quadrature error of the points (the same points, kernel and near
    // field on both sides). Measured 2026-12-24: see the INFO line; bound 1e-5.
    const RadialDirpoleRegistered registered;
    const scene::Scene s = BoxUnder({0.0});
    const DiffusionRender directional = RenderBox(s, "dirpole");
    const DiffusionRender radial = RenderBox(s, "dirpole-radial");
    // The directional path ran, and only there.
    CHECK(directional.stats.directional_evaluations > 0);
    CHECK(radial.stats.directional_evaluations == 0);
    const std::vector<float>& a = directional.image.Layer("sss").mean;
    const std::vector<float>& b = radial.image.Layer("sss").mean;
    REQUIRE(a.size() == b.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        REQUIRE(b[i] > 0.0f);
        worst = std::max(worst, std::abs(static_cast<double>(a[i]) / b[i] - 1.0));
    }
    INFO("worst relative difference per pixel " << worst);
    CHECK(worst < 1e-5);
    for (int c = 0; c < 3; ++c)
        CHECK_THAT(directional.masked_mean[kDiffSss][c],
                   Catch::Matchers::WithinRel(radial.masked_mean[kDiffSss][c], 1e-5));
}

TEST_CASE("dirpole layer at 60 degrees: E_t times the plane integral of Rd(x, y; 60 deg)",
          "[diffrender][dirpole]") {
    const double total0 = PlaneTotal(0.0), total60 = PlaneTotal(60.0 * kDeg);
    // The quadrature here against the library's own 1-D total at normal incidence.
    REQUIRE_THAT(total0,
                 Catch::Matchers::WithinRel(RdDirpoleTotal(BoxCoeffs(), 1e-10).value, 1e-7));
    // What the test resolves: the model reflects 9 % more at 60 degrees than at normal incidence.
    CHECK(total60 / total0 > 1.08);
    std::uint64_t evaluations = 0;
    const std::vector<double> m0 = Exitances(BoxUnder({0.0}), "dirpole", CentrePoints());
    const std::vector<double> m60 =
        Exitances(BoxUnder({60.0}), "dirpole", CentrePoints(), 0.25, &evaluations);
    CHECK(evaluations > 0);
    const double et0 = TransmittedIrradiance(0.0), et60 = TransmittedIrradiance(60.0);
    double worst = 0.0, worst_ratio = 0.0;
    for (std::size_t i = 0; i < m60.size(); ++i) {
        worst = std::max(worst, std::abs(m60[i] / (et60 * total60) - 1.0));
        // The ratio to the same point's normal-incidence value: the points' quadrature error is
        // common to both and cancels, the direction dependence does not.
        const double ratio = (m60[i] / et60) / (m0[i] / et0);
        worst_ratio = std::max(worst_ratio, std::abs(ratio / (total60 / total0) - 1.0));
    }
    // Bounds: the radial models' quadrature error at these points is 1.5-1.7 %
    // (test_diffusion_renderer.cpp); the ratio's is what is left of it, not much less: the
    // points' error depends on the map's shape. Measured 2026-12-24: 1.8 % and 2.2 %; a
    // direction-blind layer would be 9 % off the ratio.
    INFO("worst relative error " << worst << ", of the ratio to normal incidence " << worst_ratio);
    CHECK(worst < 0.025);
    CHECK(worst_ratio < 0.03);
}

TEST_CASE("dirpole layer at 60 degrees across a shadow edge: Rd(x, y; 60 deg) over the lit half",
          "[diffrender][dirpole]") {
    // An opaque plate whose top face is 7.5 mm above the box's (its upper edge, which the rays
    // rising towards the light graze, casts the shadow) makes a straight edge along z at x = 0:
    // the half x > 0 is lit, the beam travels towards +x, so the shadowed side x < 0 receives
    // the light the model scatters backwards (up to 2.4x less than forwards).
    scene::Scene s = BoxUnder({60.0});
    const double a = -7.5 * std::tan(60.0 * kDeg);  // the plate's edge; its shadow's at x = 0
    scene::Object plate;
    plate.name = "plate";
    plate.shape.kind = scene::Shape::Kind::kBox;
    plate.shape.size = {a + 40.0, 1.0, 80.0};
    plate.transform.translate = {0.5 * (a - 40.0), 9.0, 0.0};  // y from 8.5 to 9.5
    plate.lambert = scene::LambertMaterial{};
    s.objects.push_back(plate);
    const std::vector<double> xs = {-1.0, -0.5, 0.5, 1.0};
    std::vector<Vec3> points;
    for (double x : xs)
        for (double z : {-0.37, 0.0, 0.37}) points.push_back({x, 2.0, z});
    const std::vector<double> m = Exitances(s, "dirpole", points);
    const double et = TransmittedIrradiance(60.0);
    double worst = 0.0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
        const double mean = (m[3 * i] + m[3 * i + 1] + m[3 * i + 2]) / 3.0;
        const double expected = et * HalfPlane(xs[i], 60.0 * kDeg);
        // What a direction-blind layer would give: the normal-incidence profile over the half.
        const double blind = et * HalfPlane(xs[i], 0.0);
        INFO("x_o " << xs[i] << ": render " << mean << ", model " << expected
                    << ", normal-incidence profile " << blind);
        worst = std::max(worst, std::abs(mean / expected - 1.0));
        CHECK(std::abs(mean / expected - 1.0) < 0.05);
        if (xs[i] < 0.0) CHECK(std::abs(blind / expected - 1.0) > 0.25);  // what the test resolves
    }
    // Bound 5 %: the points near an irradiance step add the edge's own discretisation to the
    // flat box's 1.5-2 % (measured 2026-12-24: see the INFO lines).
    INFO("worst " << worst);
}

TEST_CASE("dirpole layer under two lights: the map's mean refracted direction, and its error",
          "[diffrender][dirpole]") {
    // The illumination map stores per point the E_t-weighted mean of the refracted directions
    // (render/illumination_map.h). Checked here on one top-face point against the directions
    // built independently by Snell's law, then used by the layer: under lights at theta_1 and
    // theta_2 the flat box's exitance is (E_t1 + E_t2) T(theta_m), T the plane integral and
    // theta_m the outside angle of the mean direction, where evaluating each light on its own
    // would give E_t1 T(theta_1) + E_t2 T(theta_2). The difference is the approximation's
    // error, quoted in docs/rendering.md#directional-layers-dirpole.
    struct Case {
        double theta1, theta2;
    };
    for (const Case& c : {Case{0.0, 60.0}, Case{-60.0, 60.0}}) {
        const scene::Scene s = BoxUnder({c.theta1, c.theta2});
        const double e1 = TransmittedIrradiance(c.theta1), e2 = TransmittedIrradiance(c.theta2);
        // The mean refracted direction inside, by Snell's law on the top face (normal +y).
        auto refracted = [](double theta_deg) {
            const double s_t = std::sin(theta_deg * kDeg) / kEta;
            return Vec3{s_t, -std::sqrt(1.0 - s_t * s_t), 0.0};
        };
        const Vec3 mean = Normalized(e1 * refracted(c.theta1) + e2 * refracted(c.theta2));
        {
            const RenderScene scene(s);
            IlluminationMapOptions o;
            o.spacing = 2.0;
            o.threads = 1;
            const IlluminationMap map = BuildIlluminationMap(scene, 0, o);
            bool seen = false;
            for (const IlluminationPoint& p : map.points) {
                if (!(p.normal.y > 0.5) || std::abs(p.position.x) > 15.0) continue;
                seen = true;
                for (int ch = 0; ch < 3; ++ch) {
                    CHECK_THAT(p.direction[ch].x, Catch::Matchers::WithinAbs(mean.x, 1e-12));
                    CHECK_THAT(p.direction[ch].y, Catch::Matchers::WithinAbs(mean.y, 1e-12));
                    CHECK_THAT(p.direction[ch].z, Catch::Matchers::WithinAbs(0.0, 1e-12));
                }
                break;
            }
            CHECK(seen);
        }
        const double theta_m = std::asin(std::min(1.0, kEta * std::abs(mean.x)));  // outside
        const double t1 = PlaneTotal(std::abs(c.theta1) * kDeg),
                     t2 = PlaneTotal(std::abs(c.theta2) * kDeg), tm = PlaneTotal(theta_m);
        const double predicted = (e1 + e2) * tm / (e1 * t1 + e2 * t2);  // mean / separate
        const std::vector<double> both = Exitances(s, "dirpole", CentrePoints());
        const std::vector<double> one = Exitances(BoxUnder({c.theta1}), "dirpole", CentrePoints());
        const std::vector<double> two = Exitances(BoxUnder({c.theta2}), "dirpole", CentrePoints());
        double mean_ratio = 0.0;
        for (std::size_t i = 0; i < both.size(); ++i) {
            const double ratio = both[i] / (one[i] + two[i]);
            // The points' quadrature error, partly common to the three renders (as in the 60
            // degree ratio above): measured 2026-12-24 up to 1.7 %.
            CHECK(std::abs(ratio / predicted - 1.0) < 0.025);
            mean_ratio += ratio / static_cast<double>(both.size());
        }
        INFO("lights at " << c.theta1 << " and " << c.theta2 << " deg: mean direction "
                          << theta_m / kDeg << " deg outside; mean-direction / per-light "
                          << mean_ratio << " (predicted " << predicted << ")");
        CHECK(std::abs(predicted - 1.0) > 0.005);
        if (c.theta1 == -60.0) CHECK(mean_ratio < 0.95);  // the 8 % the mean direction loses
    }
}

TEST_CASE("dirpole layer on skin-sun45: finite, lit from both sides, bitwise across threads",
          "[diffrender][dirpole]") {
    scene::Scene s = scene::ReadScene("skin-sun45");
    s.camera.width = 12;
    s.camera.height = 12;
    const RenderScene scene(s);
    std::vector<std::optional<SwissMaterial>> materials = {
        PhysicalMaterial(*s.objects[0].translucent, "dirpole")};
    DiffusionRenderOptions options;
    options.subsurface.spacing_mfp = 1.0;
    options.subsurface.irradiance_samples = 4;
    options.pixel_samples = 1;
    options.subsurface.threads = 1;
    const DiffusionRender one = RenderDiffusion(scene, materials, options);
    options.subsurface.threads = 3;
    const DiffusionRender three = RenderDiffusion(scene, materials, options);
    for (const AovLayer& layer : one.image.Layers()) {
        INFO(layer.name);
        for (float v : layer.mean) REQUIRE(std::isfinite(v));
        REQUIRE(layer.mean == three.image.Layer(layer.name).mean);
    }
    CHECK(one.masked_mean[kDiffSssFront][0] > 0.0);
    CHECK(one.masked_mean[kDiffSssBack][0] > 0.0);  // light through faces turned away
    CHECK(one.masked_mean[kDiffSingle][0] == 0.0);  // total light: no separate single term
}

}  // namespace sssval::render
