// Spot lights (scene/spot_cone.h, docs/rendering.md#spot-lights): the cone factor against its
// closed form (smoothstep in cos theta between the total width and the falloff start), its
// solid angle against a quadrature, and the scene reader's "spot" light (values, canonical
// round trip, bad values named by file, line and key).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "core/json_locate.h"
#include "scene/scene_file.h"
#include "scene/spot_cone.h"

using namespace sssval::scene;
using sssval::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The closed form, written out independently of SpotCone (long double ramp).
double Expected(double theta, double width, double start) {
    if (theta <= start) return 1.0;
    if (theta >= width) return 0.0;
    const long double t =
        (std::cos(static_cast<long double>(theta)) - std::cos(static_cast<long double>(width))) /
        (std::cos(static_cast<long double>(start)) - std::cos(static_cast<long double>(width)));
    return static_cast<double>(t * t * (3 - 2 * t));
}

Vec3 At(double theta, double phi) {
    // Directions about the axis +z.
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

const char* const kSpotScene = R"({
  "camera": {"position": [0, 0, 50], "look_at": [0, 0, 0], "fov_deg": 30,
             "width": 8, "height": 8},
  "lights": [
    {"type": "spot",
     "position": [0, 20, 0],
     "direction": [0, -2, 0],
     "intensity": [3, 2, 1],
     "cone_half_angle_deg": 30,
     "falloff_start_deg": 20}
  ],
  "objects": [{"shape": {"type": "sphere", "radius": 5},
               "material": {"type": "translucent", "mua": 0.1, "mus": 1}}]
})";

std::string Edited(const std::string& from, const std::string& to) {
    std::string text = kSpotScene;
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    return text;
}

std::string ErrorOf(const std::string& text) {
    try {
        ParseScene(text, "dir/spot.json");
    } catch (const sssval::JsonInputError& e) {
        return e.what();
    }
    FAIL("the scene was accepted");
    return "";
}

}  // namespace

TEST_CASE("spot cone: the factor is the smoothstep ramp in cos theta, exactly", "[scene][spot]") {
    for (const auto& [width, start] : {std::pair{30.0, 20.0}, std::pair{60.0, 0.0},
                                       std::pair{120.0, 90.0}, std::pair{1.0, 0.5}}) {
        INFO("width " << width << ", start " << start);
        const SpotCone cone = SpotCone::FromDegrees({0.0, 0.0, 1.0}, width, start);
        // Inside the falloff start exactly 1, beyond the width exactly 0, in every azimuth.
        for (double phi : {0.0, 1.0, 4.0}) {
            CHECK(cone.Factor(At(0.0, phi)) == 1.0);
            CHECK(cone.Factor(At(0.999 * start * kDeg, phi)) == 1.0);
            CHECK(cone.Factor(At(1.001 * width * kDeg, phi)) == 0.0);
            CHECK(cone.Factor(At(kPi, phi)) == 0.0);
        }
        // The ramp: t = (cos theta - cos w) / (cos s - cos w), c = t^2 (3 - 2 t), to rounding
        // (a narrow ramp's t carries cos theta's rounding divided by the ramp: 1e-16 / 4e-5).
        double previous = 1.0;
        for (int i = 0; i <= 1000; ++i) {
            const double theta = (start + (width - start) * i / 1000.0) * kDeg;
            const double c = cone.FactorOfCos(std::cos(theta));
            CHECK(std::abs(c - Expected(theta, width * kDeg, start * kDeg)) <= 1e-10);
            CHECK(c <= previous);  // non-increasing away from the axis
            CHECK(c >= 0.0);
            previous = c;
        }
        // Halfway in cos theta the smoothstep is 1/2; at a quarter 5/32.
        const double cw = std::cos(width * kDeg), cs = std::cos(start * kDeg);
        CHECK(std::abs(cone.FactorOfCos(0.5 * (cw + cs)) - 0.5) <= 1e-10);
        CHECK(std::abs(cone.FactorOfCos(cw + 0.25 * (cs - cw)) - 5.0 / 32.0) <= 1e-10);
    }
    // A hard edge (start = width): 1 inside, 0 outside, nothing between.
    const SpotCone hard = SpotCone::FromDegrees({0.0, 1.0, 0.0}, 40.0, 40.0);
    CHECK(hard.Factor({0.0, 1.0, 0.0}) == 1.0);
    CHECK(hard.FactorOfCos(std::cos(39.9 * kDeg)) == 1.0);
    CHECK(hard.FactorOfCos(std::cos(40.1 * kDeg)) == 0.0);
    // The point light's cone: 1 in every direction, exactly (also straight backwards).
    const SpotCone point = SpotCone::Point();
    for (double theta : {0.0, 1.0, 2.0, kPi}) CHECK(point.Factor(At(theta, 0.3)) == 1.0);
    Light p;
    p.kind = Light::Kind::kPoint;
    CHECK(SpotCone::Of(p).Factor({0.0, 0.0, -1.0}) == 1.0);
    // A full sphere (width 180, start 180): a point light again.
    CHECK(SpotCone::FromDegrees({1.0, 0.0, 0.0}, 180.0, 180.0).Factor({-1.0, 0.0, 0.0}) == 1.0);
}

TEST_CASE("spot cone: its solid angle is the closed form, and the integral of the factor",
          "[scene][spot]") {
    // Phi / I = 2 pi [(1 - cos s) + (cos s - cos w) / 2]; the factor integrated over the sphere
    // by a midpoint rule in cos theta (2e5 nodes; the integrand is C1 with jumps of the second
    // derivative at the ends: error below 1e-9 relative).
    for (const auto& [width, start] :
         {std::pair{30.0, 20.0}, std::pair{60.0, 0.0}, std::pair{120.0, 90.0}, std::pair{1.0, 0.5},
          std::pair{45.0, 45.0}}) {
        INFO("width " << width << ", start " << start);
        const SpotCone cone = SpotCone::FromDegrees({0.0, 0.0, 1.0}, width, start);
        const double closed = 2.0 * kPi *
                              ((1.0 - std::cos(start * kDeg)) +
                               0.5 * (std::cos(start * kDeg) - std::cos(width * kDeg)));
        CHECK(cone.SolidAngle() == Approx(closed).epsilon(1e-12));
        // Quadrature over the range of cos theta that matters (the rest is 1 or 0).
        const double lo = std::cos(width * kDeg), hi = std::cos(start * kDeg);
        const int n = 200000;
        double ramp = 0.0;
        for (int i = 0; i < n; ++i) ramp += cone.FactorOfCos(lo + (hi - lo) * (i + 0.5) / n);
        ramp *= (hi - lo) / n;
        const double quadrature = 2.0 * kPi * ((1.0 - hi) + ramp);
        CHECK(quadrature == Approx(cone.SolidAngle()).epsilon(1e-9));
    }
    CHECK(SpotCone::Point().SolidAngle() == Approx(4.0 * kPi).epsilon(1e-15));
    // A narrow cone keeps its digits: cos s - cos w from the product of sines.
    const SpotCone narrow = SpotCone::FromDegrees({0.0, 0.0, 1.0}, 0.01, 0.005);
    const long double w = 0.01L * std::numbers::pi_v<long double> / 180,
                      s = 0.005L * std::numbers::pi_v<long double> / 180;
    const long double exact = 2 * std::numbers::pi_v<long double> *
                              ((1 - std::cos(s)) + 0.5L * (std::cos(s) - std::cos(w)));
    CHECK(narrow.SolidAngle() == Approx(static_cast<double>(exact)).epsilon(1e-12));
}

TEST_CASE("scene reader: a spot light reads as written and round-trips", "[scene][spot]") {
    const Scene scene = ParseScene(kSpotScene, "dir/spot.json");
    REQUIRE(scene.lights.size() == 1);
    const Light& l = scene.lights[0];
    CHECK(l.kind == Light::Kind::kSpot);
    CHECK(l.IsDelta());
    CHECK(l.IsPointLike());
    CHECK(scene.HasDeltaLights());
    CHECK(l.position.y == 20.0);
    CHECK(l.direction.y == -1.0);  // normalized
    CHECK(l.intensity == Rgb{3, 2, 1});
    CHECK(l.cone_half_angle_deg == 30.0);
    CHECK(l.falloff_start_deg == 20.0);
    const Scene again = ParseScene(scene.source, "dir/spot.json");
    CHECK(again.source == scene.source);
    CHECK(again.lights[0].kind == Light::Kind::kSpot);
    CHECK(again.lights[0].cone_half_angle_deg == 30.0);
    CHECK(again.lights[0].falloff_start_deg == 20.0);
    // Without a falloff start: a hard edge at the cone's width.
    const Scene hard = ParseScene(Edited(",\n     \"falloff_start_deg\": 20", ""), "x.json");
    CHECK(hard.lights[0].falloff_start_deg == 30.0);
    CHECK(ParseScene(hard.source, "x.json").source == hard.source);
}

TEST_CASE("scene reader: bad spot lights name the file, the line and the key", "[scene][spot]") {
    struct Case {
        const char* from;
        const char* to;
        const char* message;
    };
    const Case cases[] = {
        {"\"cone_half_angle_deg\": 30", "\"cone_half_angle_deg\": 0",
         "dir/spot.json:9: key 'lights[0].cone_half_angle_deg': must be in (0, 180] degrees, "
         "got 0"},
        {"\"cone_half_angle_deg\": 30", "\"cone_half_angle_deg\": 180.5",
         "dir/spot.json:9: key 'lights[0].cone_half_angle_deg': must be in (0, 180] degrees, "
         "got 180.5"},
        {"\"falloff_start_deg\": 20", "\"falloff_start_deg\": 31",
         "dir/spot.json:10: key 'lights[0].falloff_start_deg': must be in [0, "
         "cone_half_angle_deg = 30] degrees, got 31"},
        {"\"falloff_start_deg\": 20", "\"falloff_start_deg\": -1",
         "dir/spot.json:10: key 'lights[0].falloff_start_deg': must be in [0, "
         "cone_half_angle_deg = 30] degrees, got -1"},
        {"\"direction\": [0, -2, 0]", "\"direction\": [0, 0, 0]",
         "dir/spot.json:7: key 'lights[0].direction': must be a direction of non-zero, finite "
         "length"},
        {"\"intensity\": [3, 2, 1]", "\"intensity\": [3, -2, 1]",
         "dir/spot.json:8: key 'lights[0].intensity[1]': must be >= 0, got -2"},
        {"\"cone_half_angle_deg\": 30", "\"cone_angle\": 30",
         "dir/spot.json:9: key 'lights[0].cone_angle': unknown key (allowed here: type, "
         "position, direction, intensity, cone_half_angle_deg, falloff_start_deg)"},
        {"\"type\": \"spot\"", "\"type\": \"torch\"",
         "dir/spot.json:5: key 'lights[0].type': unknown type \"torch\" (use sphere, quad, "
         "disc, point, spot, directional)"},
    };
    for (const Case& c : cases) {
        INFO("edit: " << c.from << " -> " << c.to);
        CHECK(ErrorOf(Edited(c.from, c.to)) == c.message);
    }
    // The cone's width is required.
    CHECK_THAT(ErrorOf(Edited(",\n     \"cone_half_angle_deg\": 30", "")),
               Catch::Contains("cone_half_angle_deg"));
}
