// The typical incidence of an object's light (render/illumination_map.h TypicalIncidenceDeg,
// docs/formulas.md#the-typical-incidence-of-a-rendered-layer): exact under one directional light
// (a pyramid whose lit faces all see it at 60 degrees; a flat box, whose lit side pulls it,
// against the sum over the map's own points of the exact Fresnel-weighted cosines), and under a
// uniform environment against cos = 2/3 (eta = 1) and the Fresnel-weighted quadrature (eta 1.3),
// in standard errors of the map's cosine samples; the same for any thread count; none without
// light.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <numbers>

#include "core/fresnel.h"
#include "diffusion_scenes.h"
#include "render/illumination_map.h"
#include "scene/triangle_mesh.h"

namespace sssval::render {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// A square pyramid on y = 0 (half base b), apex up at height b sqrt(3): each of the four side
// faces has its outward normal 60 degrees from +y; the base faces -y.
std::shared_ptr<const scene::TriangleMesh> Pyramid(double b) {
    auto mesh = std::make_shared<scene::TriangleMesh>();
    const double h = b * std::sqrt(3.0);
    mesh->vertices = {{-b, 0.0, -b}, {b, 0.0, -b}, {b, 0.0, b}, {-b, 0.0, b}, {0.0, h, 0.0}};
    mesh->triangles = {{1, 4, 2}, {2, 4, 3}, {3, 4, 0}, {0, 4, 1}, {0, 1, 2}, {0, 2, 3}};
    mesh->name = "pyramid";
    return mesh;
}

scene::Scene PyramidScene(double eta) {
    scene::Scene s = test::FlatBoxScene({1.0, 1.0, 1.0}, 0.1, 1.0, eta);  // light along -y
    s.objects[0].shape.kind = scene::Shape::Kind::kMeshFile;
    s.objects[0].shape.mesh = Pyramid(3.0);
    return s;
}

// The integral of f over [0, 1]: 16-point Gauss-Legendre (nodes by Newton on P_16) on each of
// 16 equal pieces.
template <class F>
double Integrate01(F f) {
    constexpr int kN = 16, kPieces = 16;
    double nodes[kN], weights[kN];
    for (int i = 0; i < kN; ++i) {
        double x = std::cos(std::numbers::pi * (i + 0.75) / (kN + 0.5)), dp = 1.0;
        for (int it = 0; it < 50; ++it) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= kN; ++k) {
                const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = kN * (x * p1 - p0) / (x * x - 1.0);
            const double dx = p1 / dp;
            x -= dx;
            if (std::abs(dx) < 1e-15) break;
        }
        nodes[i] = x;
        weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
    double sum = 0.0;
    for (int piece = 0; piece < kPieces; ++piece) {
        const double a = static_cast<double>(piece) / kPieces, h = 0.5 / kPieces;
        for (int i = 0; i < kN; ++i) sum += h * weights[i] * f(a + h * (1.0 + nodes[i]));
    }
    return sum;
}

}  // namespace

TEST_CASE("typical incidence: one directional light at 60 degrees on a pyramid is 60 degrees",
          "[illum][incidence]") {
    for (const double eta : {1.0, 1.3}) {
        const scene::Scene s = PyramidScene(eta);
        const RenderScene scene(s);
        IlluminationMapOptions o;
        o.spacing = 0.3;
        o.threads = 2;
        const IlluminationMap map = BuildIlluminationMap(scene, 0, o);
        // The lit faces: E_t = cos 60 (1 - F_r(cos 60)) per unit area, over the four sides.
        double lit_area = 0.0;
        for (const IlluminationPoint& p : map.points)
            if (p.normal.y > 0.0) lit_area += p.area;
        const double et = 0.5 * (1.0 - FresnelReflectance(0.5, 1.0 / eta));
        CHECK(map.transmitted_power[0] == Approx(lit_area * et).epsilon(1e-13));
        for (int c = 0; c < 3; ++c) {
            const std::optional<double> theta = TypicalIncidenceDeg(map, c);
            REQUIRE(theta.has_value());
            CHECK(std::abs(*theta - 60.0) < 1e-9);  // to rounding
        }
    }
}

TEST_CASE("typical incidence: a flat box under a directional light at 60 degrees",
          "[illum][incidence]") {
    // The top face sees the light at 60 degrees, the +x side at 30: the statistic is the
    // Fresnel-transmitted power's mean cosine over the map's points, computed here from the
    // points' normals alone.
    scene::Scene s = test::FlatBoxScene({8.0, 2.0, 8.0}, 0.1, 1.0, 1.4);
    const double t = 60.0 / kDeg;
    s.lights[0].direction = {-std::sin(t), -std::cos(t), 0.0};
    const RenderScene scene(s);
    IlluminationMapOptions o;
    o.spacing = 0.4;
    const IlluminationMap map = BuildIlluminationMap(scene, 0, o);
    const Vec3 w = {std::sin(t), std::cos(t), 0.0};  // towards the light
    double power = 0.0, moment = 0.0;
    for (const IlluminationPoint& p : map.points) {
        const double mu = Dot(p.normal, w);
        if (!(mu > 1e-12)) continue;  // dark, or grazing to rounding (the +-z sides)
        const double e = p.area * mu * (1.0 - FresnelReflectance(mu, 1.0 / 1.4));
        power += e;
        moment += e * mu;
    }
    const double expected = std::acos(moment / power) * kDeg;
    CAPTURE(expected);
    CHECK(expected > 50.0);  // the side at 30 degrees pulls it below 60
    CHECK(expected < 59.0);
    CHECK(*TypicalIncidenceDeg(map, 1) == Approx(expected).epsilon(1e-12));
}

TEST_CASE("typical incidence: a uniform environment gives the cosine-weighted mean",
          "[illum][incidence]") {
    // Uniform radiance L over every direction, on a convex box (no face occludes another):
    // cos = int T(mu) mu^2 dmu / int T(mu) mu dmu, T = 1 - F_r; 2/3 for eta = 1
    // (docs/formulas.md#the-typical-incidence-of-a-rendered-layer). The map estimates it from
    // N = points x samples cosine-weighted directions, each with X = T(mu) and Y = T(mu) mu;
    // the ratio's standard error is sqrt(E[(Y - R X)^2] / N) / E[X] (delta method), with the
    // expectations over the sampling density 2 mu, by quadrature.
    for (const double eta : {1.0, 1.3}) {
        CAPTURE(eta);
        scene::Scene s = test::FlatBoxScene({6.0, 2.0, 6.0}, 0.1, 1.0, eta);
        s.lights.clear();
        s.environment.kind = scene::Environment::Kind::kConstant;
        s.environment.radiance = {1.0, 0.5, 2.0};
        const RenderScene scene(s);
        IlluminationMapOptions o;
        o.spacing = 0.3;
        o.irradiance_samples = 16;
        o.seed = 7;
        const IlluminationMap map = BuildIlluminationMap(scene, 0, o);
        auto transmit = [eta](double mu) { return 1.0 - FresnelReflectance(mu, 1.0 / eta); };
        const double ex = Integrate01([&](double mu) { return transmit(mu) * 2.0 * mu; });
        const double ey = Integrate01([&](double mu) { return transmit(mu) * mu * 2.0 * mu; });
        const double r = ey / ex;
        if (eta == 1.0) CHECK(r == Approx(2.0 / 3.0).epsilon(1e-13));
        const double var = Integrate01([&](double mu) {
            const double d = transmit(mu) * (mu - r);
            return d * d * 2.0 * mu;
        });
        const double n = static_cast<double>(map.points.size()) * o.irradiance_samples;
        const double se = std::sqrt(var / n) / ex;
        CAPTURE(r, se, n);
        // The channels differ only in L: the same cosines, the same ratio (to rounding).
        const double theta0 = *TypicalIncidenceDeg(map, 0);
        CHECK(*TypicalIncidenceDeg(map, 2) == Approx(theta0).epsilon(1e-12));
        const double cos_mean = std::cos(theta0 / kDeg);
        // 4.5 standard errors: a false failure about once in 1.5e5 runs (and the seed is fixed).
        CHECK(std::abs(cos_mean - r) < 4.5 * se);
        CHECK(se < 0.003);  // the check is tight: the angle within about 0.6 degrees
    }
}

// Its sums are the same for any thread count: test_illumination_map.cpp, with the map's.
TEST_CASE("typical incidence: none without light", "[illum][incidence]") {
    scene::Scene s = test::FlatBoxScene({6.0, 2.0, 6.0}, 0.1, 1.0, 1.3);
    s.lights.clear();
    s.environment.kind = scene::Environment::Kind::kNone;
    const RenderScene dark(s);
    IlluminationMapOptions o;
    o.spacing = 0.4;
    o.irradiance_samples = 8;
    const IlluminationMap none = BuildIlluminationMap(dark, 0, o);
    for (int c = 0; c < 3; ++c) CHECK_FALSE(TypicalIncidenceDeg(none, c).has_value());
}

}  // namespace sssval::render
