// Spot lights in both renderers (scene/spot_cone.h, docs/rendering.md#spot-lights), against
// references that are not the renderer:
//   - a spot whose cone holds every lit point renders as the point light, bitwise (MC and
//     diffusion): its factor is exactly 1 there, a product by 1 is exact, and a spot draws no
//     random numbers, so every camera path and every irradiance sample is the same;
//   - a spot aimed away from the object renders exactly 0 (and the same spot aimed at it not);
//   - the falloff itself: the irradiance either renderer computes on a surface point equals
//     I c(theta) cos / d^2 with c the closed-form smoothstep, to rounding;
//   - a narrow spot on a half-space at normal incidence against the plane-parallel MC's
//     Rd(r, alpha) (mc::Simulate with a flat beam of the spot's footprint; the derivation is at
//     the test);
//   - 1 and 2 threads bitwise.
// The statistical check allows 4 combined standard errors per ring: a false-failure rate of
// 6e-5 per ring, 2e-4 for the test's three rings.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/fresnel.h"
#include "mc/results.h"
#include "mc/simulation.h"
#include "mc/source.h"
#include "render/delta_lights.h"
#include "render/diffusion_renderer.h"
#include "render/surface_irradiance.h"
#include "render/swiss_material.h"
#include "render_test_scenes.h"
#include "scene/scene_file.h"
#include "scene/spot_cone.h"

namespace sssval::render {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

std::string Vec(const Vec3& v) {
    return test::NumArray(v.x, v.y, v.z);
}

std::string Spot(const Vec3& at, const Vec3& axis, double intensity, double width, double start) {
    return R"({"type": "spot", "position": )" + Vec(at) + R"(, "direction": )" + Vec(axis) +
           R"(, "intensity": )" + test::Num(intensity) + R"(, "cone_half_angle_deg": )" +
           test::Num(width) + R"(, "falloff_start_deg": )" + test::Num(start) + "}";
}

std::string Point(const Vec3& at, double intensity) {
    return R"({"type": "point", "position": )" + Vec(at) + R"(, "intensity": )" +
           test::Num(intensity) + "}";
}

// A translucent box (width x thickness x width mm, top face at y = 0; mua 0.1, mus 0.9, g 0.5,
// eta 1.4: 1 mm mean free path) seen by an orthographic camera from polar angle theta_o
// (azimuth 0) with a view of `view` mm and `pixels` square; the lights' JSON.
scene::Scene BoxScene(double width, double thickness, double theta_o, double view, int pixels,
                      const std::string& lights) {
    const Vec3 eye{50.0 * std::sin(theta_o), 50.0 * std::cos(theta_o), 0.0};
    const std::string json =
        R"({"camera": {"type": "orthographic", "position": )" + Vec(eye) +
        R"(, "look_at": [0, 0, 0], "up": [0, 0, 1], "view_width": )" + test::Num(view) +
        R"(, "width": )" + std::to_string(pixels) + R"(, "height": )" + std::to_string(pixels) +
        R"(}, "lights": [)" + lights +
        R"(], "objects": [{"name": "box", "shape": {"type": "box", )" + R"("size": [)" +
        test::Num(width) + ", " + test::Num(thickness) + ", " + test::Num(width) +
        R"(]}, "transform": {"translate": [0, )" + test::Num(-0.5 * thickness) +
        R"(, 0]}, "material": )" + test::MediumJson(0.1, 0.9, 0.5, 1.4) + "}]}";
    return scene::ParseScene(json, "spot-test");
}

DiffusionRender Diffusion(const RenderScene& scene, int threads = 2) {
    std::vector<std::optional<SwissMaterial>> materials;
    for (const scene::Object& o : scene.Scene().objects)
        materials.push_back(o.translucent ? std::optional(PhysicalMaterial(*o.translucent, "bd"))
                                          : std::nullopt);
    DiffusionRenderOptions options;
    options.subsurface.spacing_mfp = 1.0;
    options.subsurface.irradiance_samples = 4;
    options.subsurface.threads = threads;
    options.pixel_samples = 2;
    return RenderDiffusion(scene, materials, options);
}

// The spot 4 mm above the centre of a 20 mm box's top face: its farthest corner is 74.2
// degrees off the vertical, so a cone starting at 80 degrees holds every lit point.
constexpr double kHeight = 4.0;
scene::Scene WideBox(const std::string& lights) {
    return BoxScene(20.0, 6.0, 30.0 * kDeg, 12.0, 12, lights);
}

}  // namespace

TEST_CASE("spot lights: a cone holding every lit point renders as the point light, bitwise",
          "[render][spot]") {
    const Vec3 at{0.0, kHeight, 0.0};
    const RenderScene point(WideBox(Point(at, 5.0)));
    const RenderScene spot(WideBox(Spot(at, {0.0, -1.0, 0.0}, 5.0, 89.0, 80.0)));
    const McRenderSums a = test::Render(point, 8, 3, 2);
    const McRenderSums b = test::Render(spot, 8, 3, 2);
    CHECK(MaskedMean(a, kBeauty).mean[1] > 0.0);
    CHECK(a.sum == b.sum);
    CHECK(a.sum2 == b.sum2);
    const DiffusionRender da = Diffusion(point), db = Diffusion(spot);
    CHECK(da.masked_mean[kDiffBeauty][1] > 0.0);
    for (const AovLayer& layer : da.image.Layers()) {
        INFO(layer.name);
        CHECK(layer.mean == db.image.Layer(layer.name).mean);
    }
}

TEST_CASE("spot lights: a spot aimed away from the object renders 0 in both renderers",
          "[render][spot]") {
    const Vec3 at{0.0, kHeight, 0.0};
    for (const Vec3& axis : {Vec3{0.0, 1.0, 0.0}, Vec3{1.0, 0.4, 0.0}}) {
        // Up: every point of the box is more than 90 degrees off the axis; sideways, tilted
        // 21.8 degrees up: every lit point more than 43 degrees off it (the nearest, the edge
        // point (10, 0, 0), is 21.8 degrees below the horizontal), beyond the 30-degree cone.
        INFO("axis " << Vec(axis));
        const RenderScene off(WideBox(Spot(at, axis, 5.0, 30.0, 20.0)));
        const McRenderSums sums = test::Render(off, 8, 3, 2);
        for (double v : sums.sum) REQUIRE(v == 0.0);
        const DiffusionRender d = Diffusion(off);
        for (const AovLayer& layer : d.image.Layers()) {
            if (layer.name == "mask" || layer.name == "normal" || layer.name == "depth") continue;
            INFO(layer.name);
            for (float v : layer.mean) REQUIRE(v == 0.0f);
        }
    }
    // Not vacuous: the same spot aimed down lights the box in both.
    const RenderScene on(WideBox(Spot(at, {0.0, -1.0, 0.0}, 5.0, 30.0, 20.0)));
    CHECK(MaskedMean(test::Render(on, 8, 3, 2), kBeauty).mean[1] > 0.0);
    CHECK(Diffusion(on).masked_mean[kDiffBeauty][1] > 0.0);
}

TEST_CASE("spot lights: the irradiance on a surface is I c(theta) cos / d^2, c the smoothstep",
          "[render][spot]") {
    // A spot 5 mm above a floor (a Lambert box, top face y = 0) tilted 20 degrees from the
    // vertical, width 35, falloff start 15 degrees: points along x cross the whole profile.
    // The MC's Lambert next event (DeltaLights::LambertIrradiance) and the diffusion
    // pipeline's irradiance (IrradianceAt, E and the Fresnel-transmitted E_t at eta 1.4) against
    // the closed form written out here, to rounding.
    const double width = 35.0, start = 15.0, tilt = 20.0 * kDeg;
    const Vec3 at{0.0, 5.0, 0.0}, axis{std::sin(tilt), -std::cos(tilt), 0.0};
    const std::string json =
        R"({"camera": {"position": [0, 30, 30], "look_at": [0, 0, 0], "fov_deg": 30, "width": 4,
            "height": 4}, "lights": [)" +
        Spot(at, axis, 7.0, width, start) +
        R"(], "objects": [{"name": "floor", "shape": {"type": "box", "size": [60, 2, 60]},
            "transform": {"translate": [0, -1, 0]},
            "material": {"type": "lambert", "albedo": 0.5}}]})";
    const RenderScene scene(scene::ParseScene(json, "spot-floor"));
    const DeltaLights delta(scene);
    const Vec3 up{0.0, 1.0, 0.0};
    int ramp_points = 0, lit_points = 0;
    for (int i = 0; i <= 200; ++i) {
        const Vec3 x{-4.0 + 0.08 * i, 0.0, 0.3};
        const Vec3 to = x - at;
        const double d = Length(to);
        const double cos_theta = Dot(to, axis) / d;
        double c = 1.0;
        if (cos_theta <= std::cos(width * kDeg)) {
            c = 0.0;
        } else if (cos_theta < std::cos(start * kDeg)) {
            const double t = (cos_theta - std::cos(width * kDeg)) /
                             (std::cos(start * kDeg) - std::cos(width * kDeg));
            c = t * t * (3.0 - 2.0 * t);
            ++ramp_points;
        }
        if (c > 0.0) ++lit_points;
        const double cos_x = -to.y / d;
        const double expected = 7.0 * c * cos_x / (d * d);
        INFO("x " << x.x << ", cos theta " << cos_theta << ", c " << c);
        std::uint64_t rays = 0;
        const scene::Rgb mc = delta.LambertIrradiance(x, up, rays);
        mc::PhotonRng rng(1, static_cast<std::uint64_t>(i));
        const SurfaceIrradiance e = IrradianceAt(scene, x, up, 1.4, 1, rng, rays);
        const double transmit = 1.0 - FresnelReflectance(cos_x, 1.0 / 1.4);
        for (int k = 0; k < 3; ++k) {
            CHECK(std::abs(mc[k] - expected) <= 1e-12 * std::abs(expected) + 1e-15);
            CHECK(std::abs(e.surface[k] - expected) <= 1e-12 * std::abs(expected) + 1e-15);
            CHECK(std::abs(e.transmitted[k] - expected * transmit) <=
                  1e-12 * std::abs(expected) + 1e-15);
        }
    }
    CHECK(ramp_points >= 20);  // the line crosses the ramp on both sides
    CHECK(lit_points < 201);   // and leaves the cone
}

// The reference. A spot h above a half-space, pointing straight down, with a hard edge at
// theta_w (falloff start = width), lights the disc of radius R = h tan theta_w with the
// irradiance I cos^3 theta / h^2 = I / h^2 (1 - O(theta_w^2)), every ray within theta_w of the
// normal, total power Phi = I Omega (Omega = SpotCone::SolidAngle). The plane-parallel MC's
// flat beam of radius R at normal incidence (mc::SourceKind::kFlatBeam) is that footprint with
// the rays exactly normal: its Rd(r, alpha) (per mm^2 per sr, per incident photon, entry
// Fresnel included, mc::Results::rd_r_alpha; azimuth-averaged about the beam's centre) gives
// the radiance an orthographic camera at theta_o sees, averaged over a ring |rho| in
// [r_lo, r_hi) about the spot's foot:
//   <L>_ring = Phi <Rd(r, theta_o)>_ring / cos theta_o
// (the whole set-up is symmetric about the axis, so averaging the camera's view over the ring's
// azimuths is averaging the exit azimuth, which the MC's bins do). What differs: the rays' tilt,
// up to theta_w off the normal and radially outward, whose first-order effect cancels around
// the axis and leaves O(theta_w R / l) ~ 0.2 % for h = 500 mm, R = 1 mm, l = 1 mm; the
// irradiance's cos^3 theta, 2e-6; the Fresnel transmittance's change over theta_w, 1e-7; and
// the MC's 5-degree angle bin about theta_o (its centre), about 0.1 %. All well below the
// standard errors. Each ring takes the pixels whose centre ray meets the surface in it, and the
// MC is averaged over those pixels' footprints.
void CheckNarrowSpot(std::uint64_t spp, std::uint64_t photons, double precision) {
    const double h = 500.0, radius = 1.0, theta_o = 32.5 * kDeg;
    const double width = std::atan(radius / h) / kDeg;
    const scene::SpotCone cone = scene::SpotCone::FromDegrees({0.0, -1.0, 0.0}, width, width);
    const double intensity = 1.0 / cone.SolidAngle();  // Phi = 1
    const int pixels = 48;
    const scene::Scene s = BoxScene(60.0, 30.0, theta_o, 6.0, pixels,
                                    Spot({0.0, h, 0.0}, {0.0, -1.0, 0.0}, intensity, width, width));
    const RenderScene scene(s);
    const McRenderSums sums = test::Render(scene, spp, 5, 2);

    mc::SimulationConfig c;
    c.stack.n_above = 1.0;
    c.stack.n_below = 1.0;
    c.stack.layers = {mc::Layer{0.1, 0.9, 0.5, 1.4, kInfinity}};
    c.source.kind = mc::SourceKind::kFlatBeam;
    c.source.radius = radius;
    c.tallies.radial = {3.0, 30};
    c.tallies.alpha_bins = 18;
    c.seed = 17;
    const mc::Results r = mc::Summarize(mc::Simulate(c, 0, photons, 2), c);
    const int alpha_bin = static_cast<int>(theta_o / (0.5 * kPi / 18.0));

    // Where on the surface the ray through pixel (px, py) at (a, b) lands.
    auto landing = [&](int px, int py, double a, double b) {
        const Ray ray = scene.Camera().Generate(px, py, a, b);
        const Vec3 p = ray.origin + (-ray.origin.y / ray.direction.y) * ray.direction;
        return std::hypot(p.x, p.z);
    };
    constexpr int kSub = 16;           // footprint points per pixel and axis
    constexpr double kBinWidth = 0.1;  // c.tallies.radial: 30 bins over 3 mm
    for (const auto& [r_lo, r_hi] :
         {std::pair{0.2, 0.6}, std::pair{1.2, 1.6}, std::pair{2.0, 2.8}}) {
        // The pixels whose centre ray lands in the ring. The render: their mean (pixels are
        // independent: errors add in quadrature). The MC: the mean over the same pixels of the
        // MC's binned Rd(r, theta_o) averaged over each pixel's footprint (kSub^2 points), a
        // weighted sum of its bins (a photon leaves through one bin only, so their errors add
        // in quadrature, slightly overstating the sum's). The footprints make the two averages
        // over the same area, whatever the pixels cut out of the ring.
        std::vector<double> weight(r.rd_r_alpha.size(), 0.0);
        double total = 0.0, total_var = 0.0;
        int count = 0;
        for (int py = 0; py < pixels; ++py)
            for (int px = 0; px < pixels; ++px) {
                const double centre = landing(px, py, 0.5, 0.5);
                if (!(centre >= r_lo && centre < r_hi)) continue;
                const std::size_t pixel = static_cast<std::size_t>(py) * pixels + px;
                const double n = static_cast<double>(spp);
                const double mean = sums.sum[sums.Index(pixel, kBeauty, 1)] / n;
                const double second = sums.sum2[sums.Index(pixel, kBeauty, 1)] / n;
                total += mean;
                total_var += std::max(0.0, second - mean * mean) / (n - 1.0);
                ++count;
                for (int i = 0; i < kSub; ++i)
                    for (int j = 0; j < kSub; ++j) {
                        const double rho = landing(px, py, (i + 0.5) / kSub, (j + 0.5) / kSub);
                        const auto bin = static_cast<std::size_t>(rho / kBinWidth);
                        REQUIRE(bin < weight.size());
                        weight[bin] += 1.0 / (kSub * kSub);
                    }
            }
        REQUIRE(count > 50);
        double sum = 0.0, var = 0.0;
        for (std::size_t i = 0; i < weight.size(); ++i) {
            const mc::Estimate& e = r.rd_r_alpha[i][static_cast<std::size_t>(alpha_bin)];
            sum += weight[i] * e.mean;
            var += weight[i] * weight[i] * e.std_error * e.std_error;
        }
        const double expected = sum / count / std::cos(theta_o);
        const double expected_error = std::sqrt(var) / count / std::cos(theta_o);
        const double rendered = total / count, rendered_error = std::sqrt(total_var) / count;
        const double sigma = std::hypot(rendered_error, expected_error);
        INFO("ring [" << r_lo << ", " << r_hi << "): " << count << " pixels, rendered " << rendered
                      << " +- " << rendered_error << ", MC " << expected << " +- " << expected_error
                      << " (" << (rendered - expected) / sigma << " sigma)");
        CHECK(expected > 0.0);
        CHECK(std::abs(rendered - expected) < 4.0 * sigma);
        CHECK(sigma < precision * expected);  // the check has teeth
    }
}

TEST_CASE(
    "spot lights: a narrow spot on a half-space at normal incidence matches the plane-parallel "
    "MC's Rd(r, alpha)",
    "[render][spot]") {
    CheckNarrowSpot(64, 1000000, 0.05);
}

TEST_CASE("spot lights: a narrow spot on a half-space, 1 % precision", "[render][spot][slow]") {
    CheckNarrowSpot(1024, 8000000, 0.015);
}

TEST_CASE("spot lights: one and two threads render bitwise the same", "[render][spot]") {
    const std::string lights = Spot({1.0, 5.0, -0.5}, {-0.2, -1.0, 0.1}, 20.0, 25.0, 10.0) + ", " +
                               Spot({-3.0, 4.0, 2.0}, {0.5, -1.0, 0.0}, 10.0, 40.0, 40.0);
    const RenderScene scene(BoxScene(12.0, 3.0, 20.0 * kDeg, 8.0, 6, lights));
    const McRenderSums one = test::Render(scene, 6, 9, 1);
    const McRenderSums two = test::Render(scene, 6, 9, 2);
    CHECK(MaskedMean(one, kBeauty).mean[0] > 0.0);
    CHECK(one.sum == two.sum);
    CHECK(one.sum2 == two.sum2);
    const DiffusionRender a = Diffusion(scene, 1), b = Diffusion(scene, 2);
    CHECK(a.image.Layer("beauty").mean == b.image.Layer("beauty").mean);
}

}  // namespace sssval::render
