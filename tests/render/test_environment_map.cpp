// Environment lookups: constant and none, the upper-hemisphere restriction, and a synthetic
// lat-long EXR written by the test, looked up at texel centres, between texels, across the
// u seam, at the poles, rotated and scaled.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "render/environment_map.h"
#include "render/exr_io.h"

using Catch::Contains;
using namespace sssval;
using namespace sssval::render;
using scene::Environment;
using scene::Rgb;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kW = 8, kH = 4;

// Texel (i, j) holds (i, j, 100 + i + 10 j): every texel distinct, every channel linear in
// a texel index, so bilinear results are known exactly.
Rgb Texel(int i, int j) {
    return {double(i), double(j), 100.0 + i + 10.0 * j};
}

std::string WriteMap(const std::string& name, const char* layer = "beauty", float bad = 0.0f) {
    const fs::path dir = fs::path(SSSVAL_BINARY_DIR) / "test_render" / "envmap";
    fs::create_directories(dir);
    AovImage image(kW, kH);
    image.AddLayer(layer, false);
    for (int j = 0; j < kH; ++j)
        for (int i = 0; i < kW; ++i) {
            const Rgb t = Texel(i, j);
            image.SetMean(layer, i, j, {float(t[0]), float(t[1]), float(t[2])});
        }
    if (bad != 0.0f) image.SetMean(layer, 5, 2, {1.0f, bad, 1.0f});
    const std::string path = (dir / name).string();
    WriteExr(path, image, {});
    return path;
}

// The direction whose lat-long coordinates are (u, v) (the inverse of the documented map:
// u = atan2(d.x, -d.z) / 2 pi, v = acos(d.y) / pi).
Vec3 Direction(double u, double v) {
    const double theta = kPi * v, phi = 2.0 * kPi * u;
    return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

Vec3 TexelCentre(double i, double j) {
    return Direction((i + 0.5) / kW, (j + 0.5) / kH);
}

Environment LatLong(const std::string& path) {
    Environment env;
    env.kind = Environment::Kind::kLatLong;
    env.path = path;
    return env;
}

void CheckRgb(const Rgb& got, const Rgb& expected) {
    for (int c = 0; c < 3; ++c) CHECK(got[c] == Approx(expected[c]).margin(1e-9));
}

Rgb Mix(const Rgb& a, const Rgb& b, double t) {
    return {(1 - t) * a[0] + t * b[0], (1 - t) * a[1] + t * b[1], (1 - t) * a[2] + t * b[2]};
}

}  // namespace

TEST_CASE("Constant and empty environments", "[envmap]") {
    Environment none;
    const EnvironmentMap black = EnvironmentMap::FromScene(none);
    CHECK(black.IsBlack());
    CHECK(black.Radiance({0, 1, 0}) == Rgb{0, 0, 0});

    Environment constant;
    constant.kind = Environment::Kind::kConstant;
    constant.radiance = {1.0, 2.0, 3.0};
    const EnvironmentMap everywhere = EnvironmentMap::FromScene(constant);
    CHECK_FALSE(everywhere.IsBlack());
    for (const Vec3& d : {Vec3{0, 1, 0}, Vec3{0, -1, 0}, Vec3{0.6, 0, 0.8}})
        CHECK(everywhere.Radiance(d) == Rgb{1.0, 2.0, 3.0});

    constant.upper_hemisphere_only = true;
    constant.up = {0, 0, 2};  // normalized on construction
    const EnvironmentMap sky = EnvironmentMap::FromScene(constant);
    CHECK(sky.Radiance({0, 0, 1}) == Rgb{1.0, 2.0, 3.0});
    CHECK(sky.Radiance({0.6, 0, 0.8}) == Rgb{1.0, 2.0, 3.0});
    CHECK(sky.Radiance({1, 0, 0}) == Rgb{0, 0, 0});  // the horizon itself is ground
    CHECK(sky.Radiance({0.6, 0, -0.8}) == Rgb{0, 0, 0});
}

TEST_CASE("Lat-long lookups at known directions (bilinear between texel centres)", "[envmap]") {
    const EnvironmentMap map = EnvironmentMap::FromScene(LatLong(WriteMap("map.exr")));
    CHECK(map.Width() == kW);
    CHECK(map.Height() == kH);
    CHECK_FALSE(map.IsBlack());
    // Texel centres return the texel.
    for (int j = 0; j < kH; ++j)
        for (int i = 0; i < kW; ++i) {
            INFO("texel " << i << ", " << j);
            CheckRgb(map.Radiance(TexelCentre(i, j)), Texel(i, j));
        }
    // +z is the centre of the image (u = 1/2 on the equator v = 1/2): x = 3.5, y = 1.5, the
    // mean of texels (3, 1), (4, 1), (3, 2), (4, 2).
    CheckRgb(map.Radiance({0, 0, 1}), {3.5, 1.5, 100 + 3.5 + 15});
    // -z is the seam u = 0: halfway between the last column and the first (wrapping in u).
    CheckRgb(map.Radiance({0, 0, -1}),
             Mix(Mix(Texel(7, 1), Texel(0, 1), 0.5), Mix(Texel(7, 2), Texel(0, 2), 0.5), 0.5));
    // +x is u = 1/4 (column coordinate 1.5).
    CheckRgb(map.Radiance({1, 0, 0}), {1.5, 1.5, 100 + 1.5 + 15});
    // A quarter of the way from texel (2, 1) to (3, 1), on row 1's centre line.
    CheckRgb(map.Radiance(TexelCentre(2.25, 1)), Mix(Texel(2, 1), Texel(3, 1), 0.25));
    // Vertically, rows clamp at the poles: the zenith reads row 0 only.
    const Rgb zenith = map.Radiance({0, 1, 0});
    CHECK(zenith[1] == Approx(0.0).margin(1e-12));
    const Rgb nadir = map.Radiance({0, -1, 0});
    CHECK(nadir[1] == Approx(3.0).margin(1e-12));
}

TEST_CASE("Lat-long rotation about +y, scale and upper hemisphere", "[envmap]") {
    const std::string path = WriteMap("map.exr");
    const EnvironmentMap plain = EnvironmentMap::FromScene(LatLong(path));
    Environment env = LatLong(path);
    env.rotation_deg = 90.0;
    env.scale = 2.0;
    const EnvironmentMap turned = EnvironmentMap::FromScene(env);
    // A feature of the map along local direction L appears along R_y(90) L, where
    // R_y(a) (x, y, z) = (x cos a + z sin a, y, -x sin a + z cos a): +z goes to +x.
    for (const Vec3& local : {TexelCentre(3, 1), TexelCentre(6.3, 2.2), Vec3{0, 0, 1}}) {
        const Vec3 world{local.z, local.y, -local.x};
        const Rgb expected = plain.Radiance(local);
        CheckRgb(turned.Radiance(world), {2 * expected[0], 2 * expected[1], 2 * expected[2]});
    }
    CheckRgb(turned.Radiance({1, 0, 0}), {7.0, 3.0, 2 * (100 + 3.5 + 15)});

    env.upper_hemisphere_only = true;
    const EnvironmentMap sky = EnvironmentMap::FromScene(env);
    CHECK(sky.Radiance(TexelCentre(2, 3)) == Rgb{0, 0, 0});  // row 3 is below the horizon
    CHECK(sky.Radiance(TexelCentre(2, 0))[2] > 0);

    env.scale = 0.0;
    CHECK(EnvironmentMap::FromScene(env).IsBlack());
}

TEST_CASE("Lat-long maps: layer choice and bad texels", "[envmap]") {
    // A single layer of any name is the map.
    const EnvironmentMap other = EnvironmentMap::FromScene(LatLong(WriteMap("sky.exr", "sky")));
    CheckRgb(other.Radiance(TexelCentre(1, 1)), Texel(1, 1));

    const std::string negative = WriteMap("negative.exr", "beauty", -1.0f);
    CHECK_THROWS_WITH(EnvironmentMap::FromScene(LatLong(negative)),
                      negative +
                          ": texel (5, 2) of layer 'beauty' is -1.000000 (radiance must "
                          "be finite and >= 0)");
    const std::string infinite = WriteMap("inf.exr", "beauty", INFINITY);
    CHECK_THROWS_WITH(EnvironmentMap::FromScene(LatLong(infinite)), Contains("texel (5, 2)"));

    const fs::path dir = fs::path(SSSVAL_BINARY_DIR) / "test_render" / "envmap";
    AovImage two(2, 2);
    two.AddLayer("a");
    two.AddLayer("b");
    WriteExr((dir / "two.exr").string(), two, {});
    CHECK_THROWS_WITH(EnvironmentMap::FromScene(LatLong((dir / "two.exr").string())),
                      Contains("layers here: a, b"));
    CHECK_THROWS_WITH(EnvironmentMap::FromScene(LatLong((dir / "none.exr").string())),
                      Contains("none.exr: cannot read: no such file"));
}
