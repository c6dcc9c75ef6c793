// The illumination map (render/illumination_map.h): area-uniform points with the exact
// Fresnel-transmitted irradiance of delta lights, the front/back tag, thread independence, and
// a point light against a small sphere light of the same power far away.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/fresnel.h"
#include "diffusion_scenes.h"
#include "render/illumination_map.h"

namespace sssval::render {

TEST_CASE("illumination map: points, areas and exact directional E_t on a box", "[illum]") {
    const scene::Scene s = test::FlatBoxScene({10.0, 2.0, 10.0}, 0.1, 1.0, 1.4);
    const RenderScene scene(s);
    IlluminationMapOptions o;
    o.spacing = 0.5;
    o.threads = 2;
    const IlluminationMap map = BuildIlluminationMap(scene, 0, o);
    const double area = 2 * 100.0 + 4 * 20.0;
    CHECK(map.total_area == Approx(area).epsilon(1e-12));
    CHECK(map.points.size() == static_cast<std::size_t>(std::ceil(area / 0.25)));
    double sum_area = 0.0;
    const double et = 1.0 - FresnelReflectance(1.0, 1.0 / 1.4);
    int top = 0;
    for (const IlluminationPoint& p : map.points) {
        sum_area += p.area;
        REQUIRE(std::abs(Length(p.normal) - 1.0) < 1e-12);
        if (p.normal.y > 0.5) {
            ++top;
            CHECK(p.position.y == Approx(1.0).margin(1e-12));
            CHECK(p.front);
            CHECK(p.irradiance[1] == Approx(et).epsilon(1e-14));
        } else {
            CHECK(p.irradiance[0] == 0.0);  // bottom shadowed, sides grazing
            if (p.normal.y < -0.5) CHECK_FALSE(p.front);
        }
    }
    CHECK(sum_area == Approx(area).epsilon(1e-12));
    // Area-uniform: the top face holds its share of the points within one per triangle.
    CHECK(std::abs(top - 100.0 / area * map.points.size()) <= 2.0);
}

TEST_CASE("illumination map: the same for any thread count", "[illum]") {
    scene::Scene s = test::FlatBoxScene({6.0, 2.0, 6.0}, 0.1, 1.0, 1.3);
    s.environment.kind = scene::Environment::Kind::kConstant;
    s.environment.radiance = {0.5, 0.25, 1.0};
    s.lights.clear();
    const RenderScene scene(s);
    IlluminationMapOptions o;
    o.spacing = 0.4;
    o.irradiance_samples = 8;
    o.threads = 1;
    const IlluminationMap one = BuildIlluminationMap(scene, 0, o);
    o.threads = 3;
    const IlluminationMap three = BuildIlluminationMap(scene, 0, o);
    REQUIRE(one.points.size() == three.points.size());
    for (std::size_t i = 0; i < one.points.size(); ++i)
        REQUIRE(one.points[i].irradiance == three.points[i].irradiance);
    // The typical incidence's sums (render/illumination_map.h) too.
    CHECK(one.transmitted_power == three.transmitted_power);
    CHECK(one.incident_cos_power == three.incident_cos_power);
    // The environment of a constant radiance L gives E_t = 2 pi L int (1 - F) mu dmu =
    // pi L (1 - F_dr,ext) on an unoccluded face; the cosine samples estimate it.
    double mean = 0.0;
    int n = 0;
    for (const IlluminationPoint& p : one.points)
        if (p.normal.y > 0.5) {
            mean += p.irradiance[2];
            ++n;
        }
    mean /= n;
    const double expected = std::numbers::pi * 1.0 * (1.0 - 2.0 * FresnelMoment1(1.0 / 1.3));
    // 8 samples x ~90 points: the relative standard error of the mean is below 1 %;
    // 5 % is over 5 sigma (false-failure rate < 1e-6).
    CHECK(mean == Approx(expected).epsilon(0.05));
}

TEST_CASE("illumination map: a point light and a small far sphere light of the same power",
          "[illum]") {
    scene::Scene s = test::FlatBoxScene({6.0, 2.0, 6.0}, 0.1, 1.0, 1.3);
    s.lights.clear();
    scene::Light point;
    point.kind = scene::Light::Kind::kPoint;
    point.position = {3.0, 200.0, -2.0};
    point.intensity = {10.0, 10.0, 10.0};
    s.lights = {point};
    const RenderScene with_point(s);
    // A sphere of radius R and radiance L has intensity L pi R^2 in every direction.
    scene::Light sphere;
    sphere.kind = scene::Light::Kind::kSphere;
    sphere.position = point.position;
    sphere.radius = 0.5;
    const double l = 10.0 / (std::numbers::pi * 0.25);
    sphere.radiance = {l, l, l};
    s.lights = {sphere};
    const RenderScene with_sphere(s);
    IlluminationMapOptions o;
    o.spacing = 0.5;
    o.irradiance_samples = 4;
    const IlluminationMap a = BuildIlluminationMap(with_point, 0, o);
    const IlluminationMap b = BuildIlluminationMap(with_sphere, 0, o);
    REQUIRE(a.points.size() == b.points.size());
    for (std::size_t i = 0; i < a.points.size(); ++i) {
        if (!(a.points[i].irradiance[0] > 0.0)) continue;
        // The sphere subtends 0.0025 rad: cosine and distance vary across it by ~1e-5
        // (deterministic, no noise worth the name: every sample hits the sphere).
        CHECK(b.points[i].irradiance[0] == Approx(a.points[i].irradiance[0]).epsilon(1e-4));
    }
}

TEST_CASE("illumination map: a bad spacing names the option", "[illum]") {
    const RenderScene scene(test::FlatBoxScene({6.0, 2.0, 6.0}, 0.1, 1.0, 1.3));
    IlluminationMapOptions o;
    o.spacing = 0.0;
    CHECK_THROWS_WITH(BuildIlluminationMap(scene, 0, o), Catch::StartsWith("sample-spacing"));
    o.spacing = 1e-5;
    CHECK_THROWS_WITH(BuildIlluminationMap(scene, 0, o), Catch::StartsWith("sample-spacing"));
}

}  // namespace sssval::render
