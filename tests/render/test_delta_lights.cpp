// Point and directional lights in the MC renderer (render/delta_lights.h,
// docs/rendering.md#25-delta-lights), against references that are not the renderer:
//   - the refracted beam's irradiance conserves energy (quadrature over a plane inside);
//   - a wide slab or half-space under a directional light at theta_i, seen by an orthographic
//     camera at theta_o: the pixel radiance is E cos theta_i (dRd/dOmega)(theta_o) / cos theta_o
//     with dRd/dOmega the plane-parallel MC's angle-resolved reflectance (mc::Simulate, the
//     kernel of `sssval mc --incidence-angle`), azimuth-averaged; likewise the transmitted side;
//   - reciprocity, a far point light against a directional one, determinism.
// Statistical checks allow 4 combined standard errors: a false-failure rate of 6e-5 per check.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "core/fresnel.h"
#include "mc/results.h"
#include "mc/simulation.h"
#include "render/delta_lights.h"
#include "render_test_scenes.h"
#include "scene/scene_file.h"

namespace sssval::render {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

struct Medium1 {
    double mua = 0.1, mus = 0.9, g = 0.5, eta = 1.4;
};

std::string Vec(const Vec3& v) {
    return test::NumArray(v.x, v.y, v.z);
}

// A box of width 60 mm and the given thickness, top face at y = 0; an orthographic camera
// looking at the origin from polar angle theta_o (azimuth 0, the x-y plane) with a 2 mm view;
// the lights' JSON. Lit from above unless `below`.
scene::Scene SlabScene(double thickness, const Medium1& m, double theta_o,
                       const std::string& lights, int pixels = 4) {
    const Vec3 eye{50.0 * std::sin(theta_o), 50.0 * std::cos(theta_o), 0.0};
    const std::string json =
        R"({"camera": {"type": "orthographic", "position": )" + Vec(eye) +
        R"(, "look_at": [0, 0, 0], "up": [0, 0, 1], "view_width": 2, "width": )" +
        std::to_string(pixels) + R"(, "height": )" + std::to_string(pixels) + R"(}, "lights": [)" +
        lights + R"(], "objects": [{"name": "slab", "shape": {"type": "box", "size": [60, )" +
        test::Num(thickness) + R"(, 60]}, "transform": {"translate": [0, )" +
        test::Num(-0.5 * thickness) + R"(, 0]}, "material": )" +
        test::MediumJson(m.mua, m.mus, m.g, m.eta) + "}]}";
    return scene::ParseScene(json, "delta-test");
}

// A directional light arriving from polar angle theta (from +y; from -y when `below`) and
// azimuth phi about y, with irradiance e.
std::string Directional(double theta, double phi, double e, bool below = false) {
    const Vec3 to_light{std::sin(theta) * std::cos(phi), std::cos(theta) * (below ? -1.0 : 1.0),
                        std::sin(theta) * std::sin(phi)};
    return R"({"type": "directional", "direction": )" + Vec(-1.0 * to_light) +
           R"(, "irradiance": )" + test::Num(e) + "}";
}

// The azimuth average of a directional light: 9 lights at phi = k pi / 8 with trapezoid weights
// (the 16-point periodic trapezoid rule, by the BRDF's symmetry phi -> -phi), total irradiance e.
// The rule is exact for the Fourier modes below 16 of the BRDF in phi; for g = 0.5 the rest is
// of order g^16 ~ 2e-5, far below the statistical tolerance.
std::string AzimuthRing(double theta, double e, bool below = false) {
    std::string lights;
    for (int k = 0; k <= 8; ++k) {
        const double w = (k == 0 || k == 8) ? 1.0 / 16.0 : 1.0 / 8.0;
        lights += (k ? ", " : "") + Directional(theta, k * kPi / 8.0, e * w, below);
    }
    return lights;
}

struct Value {
    double mean = 0.0, error = 0.0;
};

// The plane-parallel MC's azimuth-averaged dR/dOmega (or dT/dOmega) at the exit angle bin
// containing theta_o (18 bins of 5 degrees), for a pencil beam at theta_i.
Value McAngular(double thickness, const Medium1& m, double theta_i, double theta_o,
                bool transmitted, std::uint64_t photons) {
    mc::SimulationConfig c;
    c.stack.n_above = 1.0;
    c.stack.n_below = 1.0;
    c.stack.layers = {mc::Layer{m.mua, m.mus, m.g, m.eta, thickness}};
    c.source.polar_angle = theta_i;
    c.tallies.radial = {1.0, 1};
    c.tallies.alpha_bins = 18;
    c.seed = 11;
    const mc::Results r = mc::Summarize(mc::Simulate(c, 0, photons, 2), c);
    const int bin = static_cast<int>(theta_o / (0.5 * kPi / 18.0));
    const mc::Estimate e = transmitted ? r.tt_alpha[bin] : r.rd_alpha[bin];
    return {e.mean, e.std_error};
}

Value Rendered(const scene::Scene& s, std::uint64_t spp, AovMean* out = nullptr) {
    const RenderScene scene(s);
    const McRenderSums sums = test::Render(scene, spp, 3, 2);
    const AovMean m = MaskedMean(sums, kBeauty);
    if (out) *out = m;
    return {m.mean[1], m.std_error[1]};
}

// The renderer's radiance against E cos theta_i (dX/dOmega) / cos theta_o, within 4 sigma.
void CheckAgainstMc(const Value& rendered, const Value& mc, double theta_i, double theta_o) {
    const double scale = std::cos(theta_i) / std::cos(theta_o);
    const double expected = scale * mc.mean, expected_error = scale * mc.error;
    const double sigma = std::hypot(rendered.error, expected_error);
    INFO("rendered " << rendered.mean << " +- " << rendered.error << ", MC " << expected << " +- "
                     << expected_error << " (" << (rendered.mean - expected) / sigma << " sigma)");
    CHECK(expected > 0.0);
    CHECK(std::abs(rendered.mean - expected) < 4.0 * sigma);
}

}  // namespace

TEST_CASE("delta lights: the refracted beam conserves energy", "[render][delta]") {
    const double eta = 1.4;
    // Directional: the power T_F E cos_i per unit area of the face crosses it inside.
    for (double theta : {0.0, 30.0, 60.0, 85.0}) {
        const Vec3 w{std::sin(theta * kDeg), -std::cos(theta * kDeg), 0.0};
        const auto beam = RefractDirectional(w, {0.0, 1.0, 0.0}, eta);
        REQUIRE(beam);
        const double t = 1.0 - FresnelReflectance(std::cos(theta * kDeg), 1.0 / eta);
        CHECK(beam->spread * beam->cos_t == Approx(t * std::cos(theta * kDeg)).epsilon(1e-12));
        CHECK(std::sqrt(1.0 - beam->cos_i * beam->cos_i) ==
              Approx(eta * std::sqrt(1.0 - beam->cos_t * beam->cos_t)).epsilon(1e-12));
    }
    CHECK_FALSE(RefractDirectional({0.0, 1.0, 0.0}, {0.0, 1.0, 0.0}, eta));
    // Point light 1 mm above the plane y = 0: the irradiance across the refracted rays, times
    // cos_t, integrated over a plane 0.5 mm (and 3 mm) inside, is the transmitted power
    // I 2 pi int_0^1 T_F(mu) dmu. The plane integral is a midpoint rule in t, rho = t / (1 - t)
    // (1e5 nodes; smooth integrand: error ~1e-9), as is the reference's.
    const Vec3 light{0.0, 1.0, 0.0};
    double transmitted = 0.0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        const double mu = (i + 0.5) / n;
        transmitted += 2.0 * kPi * (1.0 - FresnelReflectance(mu, 1.0 / eta)) / n;
    }
    for (double depth : {0.5, 3.0}) {
        double through = 0.0;
        for (int i = 0; i < n; ++i) {
            const double t = (i + 0.5) / n, rho = t / (1.0 - t),
                         jacobian = 1.0 / ((1 - t) * (1 - t));
            const auto beam = RefractPoint(light, {rho, -depth, 0.0}, {0.0, 1.0, 0.0}, 0.0, eta);
            REQUIRE(beam);
            through += 2.0 * kPi * rho * beam->spread * beam->cos_t * jacobian / n;
        }
        INFO("depth " << depth);
        CHECK(through == Approx(transmitted).epsilon(1e-5));
    }
    // Snell's law at the root, and the ray lands on v.
    const Vec3 v{2.0, -0.7, 0.5};
    const auto beam = RefractPoint(light, v, {0.0, 1.0, 0.0}, 0.0, eta);
    REQUIRE(beam);
    CHECK(std::abs(beam->entry.y) < 1e-15);
    CHECK(std::sqrt(1.0 - beam->cos_i * beam->cos_i) ==
          Approx(eta * std::sqrt(1.0 - beam->cos_t * beam->cos_t)).epsilon(1e-12));
    const Vec3 landed = beam->entry + beam->inside * beam->direction;
    CHECK(Length(landed - v) < 1e-12);
    // Directly below the light: the paraxial limit, I T_F(0) / (h_l + h_v / eta)^2.
    const auto below = RefractPoint(light, {0.0, -0.7, 0.0}, {0.0, 1.0, 0.0}, 0.0, eta);
    REQUIRE(below);
    CHECK(below->spread ==
          Approx((1.0 - FresnelReflectance(1.0, 1.0 / eta)) / std::pow(1.0 + 0.7 / eta, 2))
              .epsilon(1e-12));
    CHECK_FALSE(RefractPoint({0.0, -1.0, 0.0}, v, {0.0, 1.0, 0.0}, 0.0, eta));  // light inside
}

TEST_CASE(
    "delta lights: a half-space under a directional light at normal incidence matches "
    "the plane-parallel MC's angle-resolved reflectance",
    "[render][delta]") {
    const Medium1 m;
    for (double theta_o : {12.5 * kDeg, 42.5 * kDeg, 67.5 * kDeg}) {
        INFO("theta_o " << theta_o / kDeg);
        const Value rendered =
            Rendered(SlabScene(30.0, m, theta_o, Directional(0.0, 0.0, 2.0)), 512);
        const Value mc = McAngular(kInfinity, m, 0.0, theta_o, false, 400000);
        CheckAgainstMc({rendered.mean / 2.0, rendered.error / 2.0}, mc, 0.0, theta_o);
    }
}

TEST_CASE(
    "delta lights: oblique incidence on a half-space matches the plane-parallel MC "
    "(azimuth-averaged)",
    "[render][delta]") {
    const Medium1 m;
    for (const auto& [theta_i, theta_o] :
         {std::pair{45.0 * kDeg, 27.5 * kDeg}, std::pair{60.0 * kDeg, 57.5 * kDeg}}) {
        INFO("theta_i " << theta_i / kDeg << ", theta_o " << theta_o / kDeg);
        const Value rendered =
            Rendered(SlabScene(30.0, m, theta_o, AzimuthRing(theta_i, 1.0)), 256);
        const Value mc = McAngular(kInfinity, m, theta_i, theta_o, false, 400000);
        CheckAgainstMc(rendered, mc, theta_i, theta_o);
    }
}

TEST_CASE("delta lights: a slab's transmitted side matches the plane-parallel MC",
          "[render][delta]") {
    // 2 mm slab lit from below at normal incidence, camera above at 32.5 degrees (no ballistic
    // light there: it leaves at 0). The slab's reflection is checked from the lit side.
    const Medium1 m;
    const double theta_o = 32.5 * kDeg;
    const Value through =
        Rendered(SlabScene(2.0, m, theta_o, Directional(0.0, 0.0, 1.0, true)), 512);
    CheckAgainstMc(through, McAngular(2.0, m, 0.0, theta_o, true, 400000), 0.0, theta_o);
    const Value back = Rendered(SlabScene(2.0, m, theta_o, Directional(0.0, 0.0, 1.0)), 512);
    CheckAgainstMc(back, McAngular(2.0, m, 0.0, theta_o, false, 400000), 0.0, theta_o);
}

// A thin, high-index, half-absorbing slab (eta 2: 11 % internal reflection at normal incidence;
// 1 mm, albedo 0.5, so single scattering is a large part): the light entering the top reflects
// off the bottom (and the top again) before it scatters. Without those paths (the reflection
// chains of render/delta_lights.cpp) the reflection comes out 8 % low and the transmission 2 %
// (measured: -3.8 and -4.1 sigma at 512 spp and 4e5 photons).
void CheckReflectionChains(std::uint64_t spp, std::uint64_t photons) {
    Medium1 m;
    m.mua = 0.6;
    m.mus = 0.6;
    m.g = 0.3;
    m.eta = 2.0;
    for (const auto& [theta_i, theta_o] :
         {std::pair{0.0, 37.5 * kDeg}, std::pair{50.0 * kDeg, 22.5 * kDeg}}) {
        INFO("theta_i " << theta_i / kDeg << ", theta_o " << theta_o / kDeg);
        const std::string light =
            theta_i == 0.0 ? Directional(0.0, 0.0, 1.0) : AzimuthRing(theta_i, 1.0);
        const std::string below =
            theta_i == 0.0 ? Directional(0.0, 0.0, 1.0, true) : AzimuthRing(theta_i, 1.0, true);
        CheckAgainstMc(Rendered(SlabScene(1.0, m, theta_o, light), spp),
                       McAngular(1.0, m, theta_i, theta_o, false, photons), theta_i, theta_o);
        CheckAgainstMc(Rendered(SlabScene(1.0, m, theta_o, below), spp),
                       McAngular(1.0, m, theta_i, theta_o, true, photons), theta_i, theta_o);
    }
}

TEST_CASE("delta lights: internal reflections between the entry and the first scattering",
          "[render][delta]") {
    CheckReflectionChains(1024, 1500000);
}

TEST_CASE("delta lights: internal reflections, 0.4 % precision", "[render][delta][slow]") {
    // Measured: -1.1, -0.7, 0.0 and +0.9 sigma (sigma 0.4-0.6 %); ~25 s on a shared machine.
    CheckReflectionChains(4096, 8000000);
}

TEST_CASE("delta lights: reciprocity, swapping theta_i and theta_o keeps the BRDF",
          "[render][delta]") {
    // f_r = L / (E cos theta_i), light and camera in one plane on opposite sides (phi = pi).
    const Medium1 m;
    const double a = 20.0 * kDeg, b = 55.0 * kDeg;
    const Value ab = Rendered(SlabScene(30.0, m, b, Directional(a, kPi, 1.0)), 1024);
    const Value ba = Rendered(SlabScene(30.0, m, a, Directional(b, kPi, 1.0)), 1024);
    const double f_ab = ab.mean / std::cos(a), f_ba = ba.mean / std::cos(b);
    const double sigma = std::hypot(ab.error / std::cos(a), ba.error / std::cos(b));
    INFO("f_r " << f_ab << " and " << f_ba << " +- " << sigma);
    CHECK(f_ab > 0.0);
    CHECK(std::abs(f_ab - f_ba) < 4.0 * sigma);
}

TEST_CASE("delta lights: a far point light equals a directional light of the same irradiance",
          "[render][delta]") {
    // The same camera paths (same seed) see both lights: the images differ only by the point
    // light's finite distance, here 1e5 mm (relative O(depth / distance) ~ 1e-5).
    const Medium1 m;
    const double theta_i = 35.0 * kDeg, distance = 1e5;
    const Vec3 at{distance * std::sin(theta_i), distance * std::cos(theta_i), 0.0};
    const std::string point = R"({"type": "point", "position": )" + Vec(at) + R"(, "intensity": )" +
                              test::Num(distance * distance) + "}";
    const Value p = Rendered(SlabScene(30.0, m, 40.0 * kDeg, point), 16);
    const Value d = Rendered(SlabScene(30.0, m, 40.0 * kDeg, Directional(theta_i, 0.0, 1.0)), 16);
    CHECK(p.mean > 0.0);
    CHECK(p.mean == Approx(d.mean).epsilon(1e-3));
}

TEST_CASE("delta lights: one and two threads render bitwise the same, and passes split freely",
          "[render][delta]") {
    const Medium1 m;
    const std::string lights = Directional(30.0 * kDeg, 0.3, 1.0) +
                               R"(, {"type": "point", "position": [3, 4, 1], "intensity": 20})";
    const RenderScene scene(SlabScene(3.0, m, 20.0 * kDeg, lights, 3));
    const McRenderSums one = test::Render(scene, 6, 9, 1);
    const McRenderSums two = test::Render(scene, 6, 9, 2);
    CHECK(one.sum == two.sum);
    CHECK(one.sum2 == two.sum2);
    McRenderOptions options;
    options.seed = 9;
    options.threads = 2;
    McRenderSums split(scene.Camera().Width(), scene.Camera().Height());
    RenderMcPass(scene, options, 2, split);
    RenderMcPass(scene, options, 4, split);
    CHECK(split.sum == one.sum);
    CHECK(split.sum2 == one.sum2);
    CHECK(MaskedMean(one, kBeauty).mean[0] > 0.0);
}

TEST_CASE("delta lights: the exit and shadow queries agree with the convex shortcuts",
          "[render][delta]") {
    // A convex object alone skips both queries (render/delta_lights.h). The same half-space as
    // an L-shaped prism (a 5 x 5 mm column cut from a far corner: not convex, so every
    // contribution asks Embree for the exit face), and with a second object far away (shadow
    // rays): the camera paths near the centre never reach the corner, so the images agree with
    // the box's to rounding.
    const Medium1 m;
    const std::filesystem::path obj =
        std::filesystem::temp_directory_path() / "sssval-delta-lights-l-prism.obj";
    {
        // Cross-section in x-z (clockwise seen from +y: the faces list it reversed), extruded over
        // y in [-30, 0].
        const double xz[6][2] = {{-30, -30}, {-30, 30}, {25, 30}, {25, 25}, {30, 25}, {30, -30}};
        std::ofstream out(obj);
        for (double y : {0.0, -30.0})
            for (const auto& p : xz) out << "v " << p[0] << " " << y << " " << p[1] << "\n";
        for (int k = 1; k < 5; ++k) {  // top (1-6) and bottom (7-12) fans from vertex 1
            out << "f 1 " << k + 1 << " " << k + 2 << "\n";
            out << "f 7 " << k + 8 << " " << k + 7 << "\n";
        }
        for (int k = 0; k < 6; ++k) {  // sides
            const int a = k + 1, b = (k + 1) % 6 + 1;
            out << "f " << a << " " << b + 6 << " " << b << "\n";
            out << "f " << a << " " << a + 6 << " " << b + 6 << "\n";
        }
    }
    const double theta_o = 30.0 * kDeg;
    const std::string light = Directional(40.0 * kDeg, 2.0, 1.0);
    const scene::Scene box = SlabScene(30.0, m, theta_o, light);
    scene::Scene prism = box;
    prism.objects[0].shape.kind = scene::Shape::Kind::kMeshFile;
    prism.objects[0].shape.path = obj.string();
    prism.objects[0].transform = {};
    scene::Scene pair = box;
    pair.objects.push_back(box.objects[0]);
    pair.objects[1].name = "far";
    pair.objects[1].transform.translate = {500.0, 0.0, 0.0};
    AovMean a, b, c;
    Rendered(box, 16, &a);
    Rendered(prism, 16, &b);
    Rendered(pair, 16, &c);
    std::filesystem::remove(obj);
    for (int k = 0; k < 3; ++k) {
        CHECK(a.mean[k] > 0.0);
        CHECK(b.mean[k] == Approx(a.mean[k]).epsilon(1e-9));
        CHECK(c.mean[k] == Approx(a.mean[k]).epsilon(1e-9));
    }
}

TEST_CASE("delta lights: relMSE against a long reference falls as 1/spp (skin-sun45)",
          "[render][delta][slow]") {
    // As docs/rendering.md#2-mc-ground-truth identity 5 for area lights: relMSE = mean
    // (t - r)^2 / (r^2 + 1e-2) over 1024 pixels at 4, 16 and 64 spp against an independent
    // 2048-spp reference, log-log slope -1 within 0.1 (the reference's noise shifts it by about
    // -0.01, each relMSE's own noise by +-0.03). The reflection chains' random choices and
    // every delta-light estimate are bounded, so the variance is finite and falls as 1/spp.
    scene::Scene s = scene::ReadScene("skin-sun45");
    s.camera.width = s.camera.height = 32;
    const RenderScene scene(s);
    const AovImage reference = McRenderImage(test::Render(scene, 2048, 99));
    std::vector<double> log_spp, log_relmse;
    for (std::uint64_t spp : {4, 16, 64}) {
        const AovImage t_image = McRenderImage(test::Render(scene, spp, 1));
        const auto& t = t_image.Layer("beauty").mean;
        const auto& r = reference.Layer("beauty").mean;
        double sum = 0.0;
        for (std::size_t i = 0; i < t.size(); ++i)
            sum += (t[i] - r[i]) * double(t[i] - r[i]) / (double(r[i]) * r[i] + 1e-2);
        log_spp.push_back(std::log(double(spp)));
        log_relmse.push_back(std::log(sum / t.size()));
    }
    const double slope = (log_relmse[2] - log_relmse[0]) / (log_spp[2] - log_spp[0]);
    INFO("slope " << slope);
    CHECK(std::abs(slope + 1.0) <= 0.1);
}

}  // namespace sssval::render
