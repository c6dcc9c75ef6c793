// The MC renderer against references that are not its own output
// (docs/rendering.md#2-mc-ground-truth): the white furnace, slab reciprocity with the
// plane-parallel MC, the single-scattering AOV
// against quadrature, determinism, and scale invariance.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/fresnel.h"
#include "core/quadrature.h"
#include "mc/results.h"
#include "mc/simulation.h"
#include "tests/render/render_test_scenes.h"
#include "tests/support/tolerances.h"

using namespace sssval;
using namespace sssval::render;
using render::test::MediumJson;
using render::test::Num;
using render::test::Render;

namespace {

scene::Scene Scene(const std::string& json) {
    return scene::ParseScene(json, "test-scene.json");
}

// A sphere of radius r at the origin, in a constant environment, seen by an orthographic camera
// along -z over a view of width `view`.
std::string SphereScene(double radius, const std::string& material, double view, int pixels,
                        double environment = 1.0) {
    return R"({"camera": {"type": "orthographic", "position": [0, 0, )" + Num(4 * radius) +
           R"(], "look_at": [0, 0, 0], "up": [0, 1, 0], "view_width": )" + Num(view) +
           R"(, "width": )" + std::to_string(pixels) + R"(, "height": )" + std::to_string(pixels) +
           R"(},
      "environment": {"type": "constant", "radiance": )" +
           Num(environment) + R"(},
      "objects": [{"name": "ball", "shape": {"type": "sphere", "radius": )" +
           Num(radius) + R"(}, "material": )" + material + "}]}";
}

}  // namespace

TEST_CASE("White furnace: an albedo-1 object in a constant environment renders L everywhere",
          "[render][mc]") {
    // docs/rendering.md#2-mc-ground-truth identity 1. With albedo 1 the weighted walk never loses
    // weight (w stays 1, below no roulette threshold) and every path that enters leaves again, so
    // each sample is exactly L: the check is exact, not statistical.
    const double eta = GENERATE(1.0, 1.5);
    const double radiance = 0.75;
    const RenderScene scene(
        Scene(SphereScene(2.0, MediumJson(0.0, 3.0, 0.9, eta), 5.0, 12, radiance)));
    const McRenderSums sums = Render(scene, 4);
    const AovImage image = McRenderImage(sums);
    CHECK(sums.lost_paths == 0);
    for (int y = 0; y < image.Height(); ++y)
        for (int x = 0; x < image.Width(); ++x)
            for (int c = 0; c < 3; ++c)
                REQUIRE(image.Mean("beauty", x, y)[static_cast<std::size_t>(c)] ==
                        Approx(radiance).epsilon(1e-6));
    // Light really went through the medium: most of the sphere's pixels are multiple scattering.
    const AovMean multiple = MaskedMean(sums, kMultiple);
    CHECK(multiple.mean[0] > 0.3 * radiance);
    CHECK(sums.steps > 1000);
}

TEST_CASE("The AOVs add up: beauty = surface + subsurface + unscattered + opaque + background",
          "[render][mc]") {
    const RenderScene scene(Scene(SphereScene(2.0, MediumJson(0.2, 2.0, 0.5, 1.4), 3.0, 8)));
    const McRenderSums sums = Render(scene, 8);
    const std::size_t pixels = 64;
    for (std::size_t p = 0; p < pixels; ++p)
        for (int c = 0; c < 3; ++c) {
            auto v = [&](int aov) { return sums.sum[sums.Index(p, aov, c)]; };
            const double covered = sums.geometry[p * 5] > 0.0 ? 1.0 : 0.0;
            if (covered == 0.0) continue;  // background pixels see the environment directly
            CHECK(v(kSubsurface) == Approx(v(kSingle) + v(kMultiple)).epsilon(1e-12));
            CHECK(v(kSubsurface) == Approx(v(kFront) + v(kBack)).epsilon(1e-12));
            // The multiply scattered part of each side, as the diffusion pipeline's sss_front
            // and sss_back (docs/rendering.md#like-for-like-pairs).
            CHECK(v(kMultiple) == Approx(v(kMultipleFront) + v(kMultipleBack)).epsilon(1e-12));
            CHECK(v(kMultipleFront) <= v(kFront));
            CHECK(v(kMultipleBack) <= v(kBack));
        }
    const AovMean beauty = MaskedMean(sums, kBeauty), surface = MaskedMean(sums, kSurface);
    // The Fresnel reflection of a constant environment at eta 1.4 over the visible disc: between
    // the normal-incidence value and 1.
    CHECK(surface.mean[0] > FresnelReflectance(1.0, 1.0 / 1.4) * 0.9);
    CHECK(beauty.mean[0] > surface.mean[0]);
}

TEST_CASE("Slab reciprocity: the render of a wide slab equals L (R_specular + Rd) of the layer MC",
          "[render][mc]") {
    // docs/rendering.md#2-mc-ground-truth identity 2: an orthographic camera at polar angle theta
    // sees a box 200 mm (about 190 mfp and 34 diffusion lengths) wide, 4 mm thick, under a sky of
    // radiance 1 over the upper hemisphere: by Helmholtz reciprocity the pixel radiance is
    // R_specular(theta) + Rd(theta) of `sssval mc --incidence-angle theta` for the same slab. Two
    // independent Monte Carlo codes, traced in opposite directions; |difference| <= 4 combined
    // sigma (two-sided 6e-5 false-failure rate per case, 2e-4 for the three angles).
    const double theta_deg = GENERATE(0.0, 45.0, 75.0);
    const double theta = theta_deg * std::numbers::pi / 180.0;
    const double mua = 0.05, mus = 1.0, g = 0.5, eta = 1.4, thickness = 4.0;
    const double d = 50.0;
    const std::string json =
        R"({"camera": {"type": "orthographic", "position": [0, )" + Num(2.0 + d * std::cos(theta)) +
        ", " + Num(d * std::sin(theta)) +
        R"(], "look_at": [0, 2, 0], "up": [1, 0, 0], "view_width": 0.5, "width": 2, "height": 2},
      "environment": {"type": "constant", "radiance": 1, "upper_hemisphere_only": true,
                      "up": [0, 1, 0]},
      "objects": [{"name": "slab", "shape": {"type": "box", "size": [200, 4, 200]},
                   "material": )" +
        MediumJson(mua, mus, g, eta) + "}]}";
    const RenderScene scene(Scene(json));
    const McRenderSums sums = Render(scene, 6000);
    const AovMean rendered = MaskedMean(sums, kBeauty);

    mc::SimulationConfig config;
    config.stack.layers = {mc::Layer{mua, mus, g, eta, thickness}};
    config.source.polar_angle = theta;
    config.seed = 7;
    const mc::Results mc = mc::Summarize(mc::Simulate(config, 0, 200000, 0), config);
    const double expected = mc.r_specular.mean + mc.rd_total.mean;
    const double sigma = std::hypot(mc.r_specular.std_error, mc.rd_total.std_error);
    INFO("theta " << theta_deg << ": render " << rendered.mean[0] << " +- " << rendered.std_error[0]
                  << ", layer MC " << expected << " +- " << sigma);
    CHECK(std::abs(rendered.mean[0] - expected) <= 4.0 * std::hypot(rendered.std_error[0], sigma));
}

TEST_CASE("The single AOV of an index-matched sphere equals first-order transport by quadrature",
          "[render][mc]") {
    // docs/rendering.md#2-mc-ground-truth identity 4. Camera ray along the axis of a sphere of
    // radius R (eta 1, so no refraction and no Fresnel), constant environment L = 1. Light
    // scattered exactly once at depth t (axial coordinate z = t - R) towards direction cosine mu to
    // the axis leaves after
    // s(z, mu) = -z mu + sqrt(R^2 - z^2 (1 - mu^2)):
    //   L_1 = integral_0^2R sigma_s e^(-sigma_t t) integral_-1^1 2 pi p_HG(mu) e^(-sigma_t s) dmu
    //   dt.
    // The tessellated sphere (9,680 flat triangles) is within 2e-4 R of the true one. 4 sigma.
    const double R = 2.0, mua = 0.4, mus = 0.6, g = 0.5;
    const double mut = mua + mus;
    const RenderScene scene(Scene(SphereScene(R, MediumJson(mua, mus, g, 1.0), 0.02, 1)));
    const McRenderSums sums = Render(scene, 400000);
    const AovMean single = MaskedMean(sums, kSingle);
    auto hg = [g](double mu) {
        return (1 - g * g) / (4 * std::numbers::pi * std::pow(1 + g * g - 2 * g * mu, 1.5));
    };
    const double expected =
        Integrate(
            [&](double t) {
                const double z = t - R;
                const double inner =
                    Integrate(
                        [&](double mu) {
                            const double s = -z * mu + std::sqrt(R * R - z * z * (1 - mu * mu));
                            return 2 * std::numbers::pi * hg(mu) * std::exp(-mut * s);
                        },
                        -1.0, 1.0, 1e-12)
                        .value;
                return mus * std::exp(-mut * t) * inner;
            },
            0.0, 2 * R, 1e-10)
            .value;
    INFO("single: render " << single.mean[0] << " +- " << single.std_error[0] << ", quadrature "
                           << expected);
    CHECK(std::abs(single.mean[0] - expected) <= 4.0 * single.std_error[0]);
    CHECK(single.std_error[0] < 0.01 * expected);  // the test has the power to see 4 % errors
}

TEST_CASE("Renders are bitwise the same for any thread count and any split into passes",
          "[render][mc]") {
    const RenderScene scene(Scene(SphereScene(2.0, MediumJson(0.05, 2.0, 0.8, 1.3), 5.0, 9)));
    const McRenderSums one = Render(scene, 6, 3, 1);
    const McRenderSums two = Render(scene, 6, 3, 2);
    McRenderSums split(9, 9);
    McRenderOptions options;
    options.seed = 3;
    options.threads = 3;
    RenderMcPass(scene, options, 1, split);
    RenderMcPass(scene, options, 5, split);
    CHECK(one.sum == two.sum);
    CHECK(one.sum2 == two.sum2);
    CHECK(one.geometry == two.geometry);
    CHECK(one.sum == split.sum);
    CHECK(one.sum2 == split.sum2);
    CHECK(one.odd_sum == two.odd_sum);  // the half images too
    CHECK(one.odd_sum2 == two.odd_sum2);
    CHECK(one.odd_sum == split.odd_sum);
    CHECK(one.odd_sum2 == split.odd_sum2);
    CHECK(one.steps == split.steps);
    const McRenderSums other_seed = Render(scene, 6, 4, 2);
    CHECK(other_seed.sum != one.sum);
}

TEST_CASE("The two half images average to the full image and are independent", "[render][mc]") {
    // docs/rendering.md#2-mc-ground-truth, half images. Their weighted mean is the full mean to
    // rounding: the halves and the full image are floats, the even sums a double subtraction,
    // so they agree within a few float ulps (4e-7 relative, plus 1e-30 absolute for zeros).
    const RenderScene scene(Scene(SphereScene(2.0, MediumJson(0.05, 2.0, 0.8, 1.3), 5.0, 24)));
    for (const std::uint64_t spp : {std::uint64_t{5}, std::uint64_t{16}}) {
        const AovImage image = McRenderImage(Render(scene, spp, 7, 2));
        const double n = static_cast<double>(spp), n1 = static_cast<double>(spp / 2), n0 = n - n1;
        for (int a = 0; a < kRadianceAovs; ++a) {
            const std::string name = AovName(static_cast<RadianceAov>(a));
            REQUIRE(image.HasLayer(name + "_half0"));
            REQUIRE(image.HasLayer(name + "_half1"));
            const auto& full = image.Layer(name).mean;
            const auto& h0 = image.Layer(name + "_half0").mean;
            const auto& h1 = image.Layer(name + "_half1").mean;
            std::size_t bad = 0;
            for (std::size_t i = 0; i < full.size(); ++i) {
                const double average = (n0 * h0[i] + n1 * h1[i]) / n;
                if (!(std::abs(average - full[i]) <= 4e-7 * std::abs(full[i]) + 1e-30)) ++bad;
            }
            INFO(name << " at " << spp << " spp");
            CHECK(bad == 0);
        }
    }
    // Independence: Var(h0 - h1) = sigma^2 / n0 + sigma^2 / n1 = 4 sigma^2 / n for even n, and
    // the full stderr^2 estimates sigma^2 / n, so over the pixels sum (h0 - h1)^2 / sum 4 se^2
    // is 1 for independent halves (0 for equal ones, 2 for anticorrelated ones). Its standard
    // deviation is estimated from the same pixels (delta method on the ratio of two sums); the
    // check at 4 sigma fails falsely with probability ~6e-5 for normal sums (the test is
    // seeded: one fixed outcome).
    const AovImage image = McRenderImage(Render(scene, 16, 11, 2));
    const auto& h0 = image.Layer("beauty_half0").mean;
    const auto& h1 = image.Layer("beauty_half1").mean;
    const auto& se = image.Layer("beauty").std_error;
    std::vector<double> d2, v;
    for (std::size_t i = 0; i < h0.size(); ++i) {
        if (!(se[i] > 0)) continue;
        d2.push_back((double(h0[i]) - h1[i]) * (double(h0[i]) - h1[i]));
        v.push_back(4.0 * double(se[i]) * se[i]);
    }
    REQUIRE(d2.size() > 300);
    double sd = 0, sv = 0;
    for (std::size_t i = 0; i < d2.size(); ++i) sd += d2[i], sv += v[i];
    const double ratio = sd / sv;
    double var = 0;  // of sum (d2 - ratio v), per pixel independent
    for (std::size_t i = 0; i < d2.size(); ++i)
        var += (d2[i] - ratio * v[i]) * (d2[i] - ratio * v[i]);
    const double sigma = std::sqrt(var) / sv;
    INFO("sum (h0-h1)^2 / sum 4 se^2 = " << ratio << " +- " << sigma << " over " << d2.size()
                                         << " pixels");
    CHECK(std::abs(ratio - 1.0) <= 4.0 * sigma);
    CHECK(sigma < 0.15);  // the power to tell independent (1) from equal (0) halves
}

TEST_CASE("A one-sample render has no half images", "[render][mc]") {
    const RenderScene scene(Scene(SphereScene(2.0, MediumJson(0.05, 2.0, 0.8, 1.3), 5.0, 4)));
    const AovImage image = McRenderImage(Render(scene, 1));
    CHECK(image.HasLayer("beauty"));
    CHECK_FALSE(image.HasLayer("beauty_half0"));
}

TEST_CASE("Scale invariance: the scene scaled by s with coefficients / s renders the same image",
          "[render][mc]") {
    // The same random numbers drive both renders, so the two means differ only where rounding
    // flips a decision: far below one standard error (a units bug would not be).
    const McRenderSums base =
        Render(RenderScene(Scene(SphereScene(2.0, MediumJson(0.05, 2.0, 0.8, 1.3), 5.0, 6))), 32);
    const AovMean reference = MaskedMean(base, kBeauty);
    for (double s : {1e-3, 1e3}) {
        const RenderScene scaled(
            Scene(SphereScene(2.0 * s, MediumJson(0.05 / s, 2.0 / s, 0.8, 1.3), 5.0 * s, 6)));
        const AovMean m = MaskedMean(Render(scaled, 32), kBeauty);
        INFO("scale " << s << ": " << m.mean[0] << " vs " << reference.mean[0]);
        CHECK(std::abs(m.mean[0] - reference.mean[0]) <= 0.5 * reference.std_error[0]);
    }
}

TEST_CASE("A sphere under a point light: lit from the camera's side, all of it subsurface",
          "[render][mc]") {
    // render/delta_lights.h (tested against the plane-parallel MC in test_delta_lights.cpp): on
    // a curved mesh every lit triangle is its own plane; the light reaches the camera only
    // through the medium, entering on the camera's side.
    scene::Scene s = Scene(SphereScene(2.0, MediumJson(0.05, 2.0, 0.8, 1.3), 5.0, 4, 0.0));
    scene::Light point;
    point.kind = scene::Light::Kind::kPoint;
    point.position = {0, 0, 10};  // beside the camera (on +z)
    point.intensity = {1, 1, 1};
    s.lights.push_back(point);
    const RenderScene scene(s);
    const McRenderSums sums = Render(scene, 4, 1, 2);
    const AovMean beauty = MaskedMean(sums, kBeauty), sss = MaskedMean(sums, kSubsurface);
    const AovMean front = MaskedMean(sums, kFront), back = MaskedMean(sums, kBack);
    for (int c = 0; c < 3; ++c) {
        CHECK(beauty.mean[c] > 0.0);
        CHECK(sss.mean[c] == Approx(beauty.mean[c]).epsilon(1e-12));
        CHECK(front.mean[c] + back.mean[c] == Approx(sss.mean[c]).epsilon(1e-12));
        CHECK(front.mean[c] > 10.0 * back.mean[c]);
    }
}

TEST_CASE("relMSE against a long reference falls as 1/spp", "[render][mc][slow]") {
    // docs/rendering.md#2-mc-ground-truth identity 5. relMSE = mean (t - r)^2 / (r^2 + 1e-2) over
    // 1024 pixels of the skin sphere at 4, 16 and 64 spp against an independent 2048-spp reference;
    // the log-log slope is -1 within 0.1. The reference's own noise adds 64/2048 = 3 % at the last
    // point (a slope shift of -0.01); each relMSE has ~4 % noise over 1024 pixels (slope +-0.03).
    scene::Scene s = scene::ReadScene("skin-sphere");
    s.camera.width = s.camera.height = 32;
    const RenderScene scene(s);
    const AovImage reference = McRenderImage(Render(scene, 2048, 99));
    std::vector<double> log_spp, log_relmse;
    for (std::uint64_t spp : {4, 16, 64}) {
        const AovImage test = McRenderImage(Render(scene, spp, 1));
        const auto& t = test.Layer("beauty").mean;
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
