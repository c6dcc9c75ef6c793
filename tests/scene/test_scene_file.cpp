// Scene reader: a valid scene reads as written, every bad scene names the file, the line and
// the key (a table of cases), the canonical JSON round-trips, built-in scenes all parse.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "core/json_locate.h"
#include "core/materials.h"
#include "diffusion/artist_inversion.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"

using Catch::Contains;
using Catch::StartsWith;
using namespace sssval::scene;
using sssval::Medium;
namespace fs = std::filesystem;

namespace {

// Line numbers in the table below refer to this text: one key per line.
const char* const kValid = R"({
  "_comment": "a test scene",
  "camera": {
    "type": "pinhole",
    "position": [0, 0, 50],
    "look_at": [0, 0, 0],
    "up": [0, 2, 0],
    "fov_deg": 30,
    "width": 64,
    "height": 48
  },
  "environment": {
    "type": "constant",
    "radiance": [1, 0.5, 0.25],
    "upper_hemisphere_only": true
  },
  "lights": [
    {"type": "sphere", "position": [0, 100, 0], "radius": 5, "radiance": 10},
    {"type": "quad", "corner": [0, 50, 0], "edge_u": [0, 0, 10], "edge_v": [10, 0, 0],
     "radiance": [1, 2, 3]},
    {"type": "disc", "position": [0, 0, -40], "radius": 3, "normal": [0, 0, 2], "radiance": 4},
    {"type": "point", "position": [1, 2, 3], "intensity": 7},
    {"type": "directional", "direction": [0, -3, 0], "irradiance": 2}
  ],
  "objects": [
    {
      "name": "ball",
      "shape": {"type": "sphere", "radius": 10, "resolution": 64},
      "transform": {"scale": 2, "rotate_deg": [0, 90, 0], "translate": [1, 2, 3]},
      "material": {
        "type": "translucent",
        "mua": [0.01, 0.02, 0.03],
        "mus": 1.5,
        "g": 0.5,
        "eta": 1.4
      }
    },
    {"name": "skin", "shape": {"type": "box", "size": [1, 2, 3]},
     "material": {"type": "translucent", "preset": "skin1"}},
    {"name": "floor", "shape": {"type": "disc", "radius": 100, "thickness": 1},
     "material": {"type": "lambert", "albedo": [0.8, 0.8, 0.8]}},
    {"name": "artist", "shape": {"type": "torus", "radius": 5, "minor_radius": 1},
     "material": {"type": "translucent", "scatter_color": [0.8, 0.5, 0.2],
                  "scatter_radius": 2, "eta": 1.3}},
    {"name": "can", "shape": {"type": "cylinder", "radius": 2, "height": 4},
     "material": {"type": "lambert", "albedo": 0.5}},
    {"name": "mesh", "shape": {"type": "mesh", "path": "meshes/bunny.obj"},
     "material": {"type": "lambert", "albedo": 0.5}}
  ]
})";

// The valid scene with the first occurrence of `from` replaced by `to`.
std::string Edit(const std::string& from, const std::string& to) {
    std::string text = kValid;
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    return text;
}

std::string ErrorOf(const std::string& text) {
    try {
        ParseScene(text, "dir/scene.json");
    } catch (const sssval::JsonInputError& e) {
        return e.what();
    }
    FAIL("the scene was accepted");
    return "";
}

struct BadCase {
    const char* from;
    const char* to;
    const char* message;  // the complete expected message
};

// One bad value per row, with its complete one-line message.
const BadCase kBadCases[] = {
    // Types and unknown keys.
    {"\"fov_deg\": 30", "\"fov\": 30",
     "dir/scene.json:8: key 'camera.fov': unknown key (allowed here: type, position, look_at, up, "
     "fov_deg, width, height)"},
    {"\"mus\": 1.5", "\"mus\": \"1.5\"",
     "dir/scene.json:33: key 'objects[0].material.mus': must be a number, got a string"},
    {"\"mus\": 1.5", "\"mus\": [1, 2]",
     "dir/scene.json:33: key 'objects[0].material.mus': must be a number or an array of 3 "
     "numbers, got an array of 2"},
    {"\"position\": [0, 0, 50]", "\"position\": [0, 0]",
     "dir/scene.json:5: key 'camera.position': must be an array of 3 numbers [x, y, z]"},
    {"\"type\": \"pinhole\"", "\"type\": \"fisheye\"",
     "dir/scene.json:4: key 'camera.type': unknown type \"fisheye\" (use pinhole, orthographic)"},
    {"\"type\": \"sphere\", \"radius\": 10", "\"type\": \"cone\", \"radius\": 10",
     "dir/scene.json:28: key 'objects[0].shape.type': unknown type \"cone\" (use sphere, box, "
     "cylinder, torus, disc, mesh)"},
    {"\"upper_hemisphere_only\": true", "\"upper_hemisphere_only\": 1",
     "dir/scene.json:15: key 'environment.upper_hemisphere_only': must be true or false, got a "
     "number"},
    {"\"type\": \"translucent\",\n        \"mua\"", "\"type\": \"glass\",\n        \"mua\"",
     "dir/scene.json:31: key 'objects[0].material.type': unknown type \"glass\" (use "
     "translucent, lambert, swiss)"},
    // Coefficients out of range.
    {"\"mua\": [0.01, 0.02, 0.03]", "\"mua\": [0.01, -0.02, 0.03]",
     "dir/scene.json:32: key 'objects[0].material.mua[1]': must be >= 0, got -0.02"},
    {"\"mus\": 1.5", "\"mus\": 1e999",
     "dir/scene.json:33: malformed JSON: number overflow parsing '1e999' (not a finite double)"},
    {"\"g\": 0.5", "\"g\": 1",
     "dir/scene.json:34: key 'objects[0].material.g': must be in (-1, 1), got 1"},
    // The medium as a whole (Medium's checks, docs/design.md#one-medium), at the material.
    {"\"mus\": 1.5", "\"mus\": [1.5, 1e6, 1.5]",
     "dir/scene.json:30: key 'objects[0].material': channel G: sigma_a + sigma_s = 1000000.02: "
     "must be <= 1e+06 mm^-1 (a mean free path of 1 nm; the documented range)"},
    {"\"eta\": 1.4", "\"eta\": 1001",
     "dir/scene.json:30: key 'objects[0].material': eta = 1001: must lie in [1e-3, 1e3] (the "
     "documented range)"},
    {"\"g\": 0.5", "\"g\": [0, -1, 0]",
     "dir/scene.json:34: key 'objects[0].material.g[1]': must be in (-1, 1), got -1"},
    {"\"eta\": 1.4", "\"eta\": 0",
     "dir/scene.json:35: key 'objects[0].material.eta': must be > 0, got 0"},
    {"\"eta\": 1.4", "\"eta\": [1.4, 1.4, 1.4]",
     "dir/scene.json:35: key 'objects[0].material.eta': must be a number, got an array"},
    {"\"albedo\": [0.8, 0.8, 0.8]", "\"albedo\": [0.8, 1.2, 0.8]",
     "dir/scene.json:41: key 'objects[2].material.albedo[1]': must be in [0, 1], got 1.2"},
    {"\"preset\": \"skin1\"", "\"preset\": \"skin9\"",
     "dir/scene.json:39: key 'objects[1].material.preset': "},
    {"\"preset\": \"skin1\"", "\"preset\": \"skin1\", \"mua\": 1",
     "dir/scene.json:39: key 'objects[1].material.mua': unknown key (allowed here: type, preset, "
     "eta)"},
    {"\"scatter_color\": [0.8, 0.5, 0.2]", "\"scatter_color\": [0.8, 1, 0.2]",
     "dir/scene.json:43: key 'objects[3].material.scatter_color[1]': must be in (0, 1), got 1"},
    {"\"scatter_radius\": 2", "\"scatter_radius\": 0",
     "dir/scene.json:44: key 'objects[3].material.scatter_radius': must be > 0, got 0"},
    // Camera.
    {"\"width\": 64", "\"width\": 0",
     "dir/scene.json:9: key 'camera.width': must be in [1, 16384], got 0"},
    {"\"height\": 48", "\"height\": 20000",
     "dir/scene.json:10: key 'camera.height': must be in [1, 16384], got 20000"},
    {"\"height\": 48", "\"height\": -1",
     "dir/scene.json:10: key 'camera.height': must be >= 0, got -1"},
    {"\"look_at\": [0, 0, 0]", "\"look_at\": [0, 0, 50]",
     "dir/scene.json:6: key 'camera.look_at': must differ from camera.position (no view "
     "direction)"},
    {"\"up\": [0, 2, 0]", "\"up\": [0, 0, -3]",
     "dir/scene.json:7: key 'camera.up': must not be parallel to the view direction (look_at - "
     "position)"},
    {"\"up\": [0, 2, 0]", "\"up\": [0, 0, 0]",
     "dir/scene.json:7: key 'camera.up': must be a direction of non-zero, finite length"},
    {"\"fov_deg\": 30", "\"fov_deg\": 180",
     "dir/scene.json:8: key 'camera.fov_deg': must be in (0, 180), got 180"},
    {"\"width\": 64", "\"width\": 64.5",
     "dir/scene.json:9: key 'camera.width': must be a non-negative integer, got 64.5"},
    // Lights.
    {"\"normal\": [0, 0, 2]", "\"normal\": [0, 0, 0]",
     "dir/scene.json:21: key 'lights[2].normal': must be a direction of non-zero, finite "
     "length"},
    {"\"direction\": [0, -3, 0]", "\"direction\": [0, 0, 0]",
     "dir/scene.json:23: key 'lights[4].direction': must be a direction of non-zero, finite "
     "length"},
    {"\"edge_v\": [10, 0, 0]", "\"edge_v\": [0, 0, 5]",
     "dir/scene.json:19: key 'lights[1].edge_v': must not be parallel to edge_u (a quad of zero "
     "area)"},
    {"\"radius\": 5, \"radiance\": 10", "\"radius\": 5, \"radiance\": -10",
     "dir/scene.json:18: key 'lights[0].radiance': must be >= 0, got -10"},
    {"\"radius\": 5, \"radiance\": 10", "\"radius\": 0, \"radiance\": 10",
     "dir/scene.json:18: key 'lights[0].radius': must be > 0, got 0"},
    {"\"intensity\": 7", "\"intensity\": 7, \"radius\": 1",
     "dir/scene.json:22: key 'lights[3].radius': unknown key (allowed here: type, position, "
     "intensity)"},
    // Shapes and transforms.
    {"\"minor_radius\": 1", "\"minor_radius\": 5",
     "dir/scene.json:42: key 'objects[3].shape.minor_radius': must be < radius 5 (a "
     "self-intersecting torus), got 5"},
    {"\"size\": [1, 2, 3]", "\"size\": [1, 0, 3]",
     "dir/scene.json:38: key 'objects[1].shape.size[1]': must be > 0, got 0"},
    {"\"scale\": 2", "\"scale\": -2",
     "dir/scene.json:29: key 'objects[0].transform.scale': must be > 0, got -2"},
    {"\"resolution\": 64", "\"resolution\": 513",
     "dir/scene.json:28: key 'objects[0].shape.resolution': must be in [1, 512] for a sphere "
     "(omit it for the default 22), got 513"},
    {"\"translate\": [1, 2, 3]", "\"translate\": [1, 2, \"x\"]",
     "dir/scene.json:29: key 'objects[0].transform.translate[2]': must be a number, got a string"},
    {"\"name\": \"skin\"", "\"name\": \"ball\"",
     "dir/scene.json:38: key 'objects[1].name': duplicate object name \"ball\" (also objects[0])"},
    {"\"shape\": {\"type\": \"sphere\", \"radius\": 10, \"resolution\": 64},", "",
     "dir/scene.json:26: key 'objects[0].shape': missing required key"},
    {"\"path\": \"meshes/bunny.obj\"", "\"path\": \"\"",
     "dir/scene.json:47: key 'objects[5].shape.path': must not be empty"},
    // Top level.
    {"\"objects\": [", "\"object\": 1, \"objects\": [",
     "dir/scene.json:25: key 'object': unknown key (allowed here: camera, environment, lights, "
     "objects)"},
};

}  // namespace

TEST_CASE("A valid scene reads as written", "[scene]") {
    const Scene scene = ParseScene(kValid, "dir/scene.json");
    CHECK(scene.name == "dir/scene.json");
    CHECK(scene.camera.projection == Projection::kPinhole);
    CHECK(scene.camera.fov_deg == 30);
    CHECK(scene.camera.width == 64);
    CHECK(scene.camera.height == 48);
    CHECK(scene.camera.up.y == 1.0);  // normalized
    CHECK(scene.environment.kind == Environment::Kind::kConstant);
    CHECK(scene.environment.radiance == Rgb{1, 0.5, 0.25});
    CHECK(scene.environment.upper_hemisphere_only);

    REQUIRE(scene.lights.size() == 5);
    CHECK(scene.lights[0].kind == Light::Kind::kSphere);
    CHECK(scene.lights[0].radiance == Rgb{10, 10, 10});
    CHECK(scene.lights[1].kind == Light::Kind::kQuad);
    // edge_u x edge_v = z x x = +y, normalized.
    CHECK(scene.lights[1].normal.x == 0.0);
    CHECK(scene.lights[1].normal.y == 1.0);
    CHECK(scene.lights[1].normal.z == 0.0);
    CHECK(scene.lights[2].normal.z == 1.0);
    CHECK(scene.lights[3].IsDelta());
    CHECK(scene.lights[4].direction.y == -1.0);
    CHECK(scene.HasDeltaLights());

    REQUIRE(scene.objects.size() == 6);
    const Object& ball = scene.objects[0];
    CHECK(ball.name == "ball");
    CHECK(ball.shape.kind == Shape::Kind::kSphere);
    CHECK(ball.shape.radius == 10);
    CHECK(ball.shape.resolution == 64);
    CHECK(ball.transform.scale.x == 2);
    CHECK(ball.transform.scale.z == 2);
    CHECK(ball.transform.rotate_deg.y == 90);
    CHECK(ball.transform.translate.z == 3);
    REQUIRE(ball.translucent);
    CHECK_FALSE(ball.lambert);
    CHECK(PerChannel(ball.translucent->channels, &Medium::sigma_a) == Rgb{0.01, 0.02, 0.03});
    CHECK(PerChannel(ball.translucent->channels, &Medium::sigma_s) == Rgb{1.5, 1.5, 1.5});
    CHECK(PerChannel(ball.translucent->channels, &Medium::g) == Rgb{0.5, 0.5, 0.5});
    CHECK(ball.translucent->Eta() == 1.4);

    // The preset is the Jensen 2001 row with g = 0 and sigma_s = sigma_s'.
    const sssval::MeasuredMaterial& skin1 = sssval::FindMaterial("Skin1");
    const Object& skin = scene.objects[1];
    CHECK(skin.shape.kind == Shape::Kind::kBox);
    CHECK(skin.shape.size.y == 2);
    REQUIRE(skin.translucent);
    CHECK(PerChannel(skin.translucent->channels, &Medium::sigma_a) == skin1.sigma_a);
    CHECK(PerChannel(skin.translucent->channels, &Medium::sigma_s) == skin1.sigma_s_prime);
    CHECK(PerChannel(skin.translucent->channels, &Medium::g) == Rgb{0, 0, 0});
    CHECK(skin.translucent->Eta() == skin1.eta);
    CHECK_THAT(skin.translucent->origin, Contains("Skin1"));

    REQUIRE(scene.objects[2].lambert);
    CHECK(scene.objects[2].lambert->albedo == Rgb{0.8, 0.8, 0.8});
    CHECK(scene.objects[2].shape.kind == Shape::Kind::kDisc);
    CHECK(scene.objects[2].shape.height == 1);  // "thickness"
    CHECK(scene.objects[3].shape.kind == Shape::Kind::kTorus);
    CHECK(scene.objects[3].shape.minor_radius == 1);
    CHECK(scene.objects[4].shape.kind == Shape::Kind::kCylinder);
    CHECK(scene.objects[4].shape.height == 4);
    CHECK(scene.objects[4].lambert->albedo == Rgb{0.5, 0.5, 0.5});

    // Relative paths resolve against the scene file's directory (lexically in ParseScene).
    CHECK(scene.objects[5].shape.kind == Shape::Kind::kMeshFile);
    CHECK(scene.objects[5].shape.path == "dir/meshes/bunny.obj");
}

TEST_CASE("An artist material inverts through the better dipole to its colour", "[scene]") {
    const Scene scene = ParseScene(kValid, "scene.json");
    const TranslucentMaterial& m = *scene.objects[3].translucent;
    CHECK_THAT(m.origin, Contains("model bd"));
    const Rgb color{0.8, 0.5, 0.2};
    for (std::size_t c = 0; c < 3; ++c) {
        // An independent path: the inversion's own medium builder at the solved alpha'
        // must reproduce the coefficients, and sigma_t' = 1 / scatter_radius.
        CHECK(m.channels[c].sigma_a + m.channels[c].sigma_s == Approx(1.0 / 2.0).epsilon(1e-12));
        const sssval::ArtistSolution s = sssval::InvertArtistTarget(
            "bd", sssval::ArtistTarget{color[c], 2.0}, sssval::ArtistSurface{});
        REQUIRE(s.params);
        CHECK(s.total == Approx(color[c]).epsilon(1e-10));
        CHECK(m.channels[c].sigma_s == s.params->sigma_s);
    }
}

TEST_CASE("Every bad scene names the file, the line and the key", "[scene]") {
    for (const BadCase& c : kBadCases) {
        INFO("edit: " << c.from << " -> " << c.to);
        const std::string message = ErrorOf(Edit(c.from, c.to));
        const std::string expected = c.message;
        if (expected.back() == ' ') {
            CHECK_THAT(message, StartsWith(expected));  // the rest is another module's text
        } else {
            CHECK(message == expected);
        }
    }
}

// Issue 23, item 9: the reader said [3, 4096] for every shape while the builder refused a
// sphere above 512 (and a torus below 6 or above 2048) with no FILE:LINE. One statement of
// the limits (procedural.h), enforced by the reader at both ends; what it accepts builds.
TEST_CASE("Shape resolutions: the reader's limits are the builder's, at both ends", "[scene]") {
    struct Kind {
        const char* json;
        Shape::Kind kind;
        const char* name;
    };
    const std::vector<Kind> kinds = {
        {R"("type": "sphere", "radius": 10)", Shape::Kind::kSphere, "sphere"},
        {R"("type": "cylinder", "radius": 2, "height": 4)", Shape::Kind::kCylinder, "cylinder"},
        {R"("type": "disc", "radius": 2, "thickness": 1)", Shape::Kind::kDisc, "disc"},
        {R"("type": "torus", "radius": 5, "minor_radius": 1)", Shape::Kind::kTorus, "torus"},
    };
    auto with = [](const Kind& k, long long n) {
        return Edit(R"("type": "sphere", "radius": 10, "resolution": 64)",
                    std::string(k.json) + ", \"resolution\": " + std::to_string(n));
    };
    for (const Kind& k : kinds) {
        INFO(k.name);
        const ResolutionLimits* limits = ResolutionLimitsOf(k.kind);
        REQUIRE(limits != nullptr);
        CHECK(limits->lowest <= limits->fallback);
        CHECK(limits->fallback <= limits->highest);
        for (const int n : {limits->lowest, limits->highest})
            CHECK(ParseScene(with(k, n), "dir/scene.json").objects[0].shape.resolution == n);
        const std::string range = "must be in [" + std::to_string(limits->lowest) + ", " +
                                  std::to_string(limits->highest) + "] for a " + k.name +
                                  " (omit it for the default " + std::to_string(limits->fallback) +
                                  "), got ";
        for (const long long n : {static_cast<long long>(limits->lowest) - 1,
                                  static_cast<long long>(limits->highest) + 1, 0ll}) {
            if (n < 0) continue;
            CHECK(ErrorOf(with(k, n)) == "dir/scene.json:28: key 'objects[0].shape.resolution': " +
                                             range + std::to_string(n));
        }
        // The builder takes what the reader takes, and refuses one past it.
        Shape shape;
        shape.kind = k.kind;
        shape.radius = 5.0;
        shape.minor_radius = 1.0;
        shape.resolution = limits->lowest;
        CHECK_NOTHROW(BuildShape(shape, {}));
        shape.resolution = limits->highest + 1;
        CHECK_THROWS_WITH(BuildShape(shape, {}),
                          Contains("shape.resolution = " + std::to_string(limits->highest + 1)));
    }
    CHECK(ResolutionLimitsOf(Shape::Kind::kBox) == nullptr);
}

TEST_CASE("Scene counts and required sections are bounded and checked", "[scene]") {
    CHECK(ErrorOf("{\"camera\": {\"position\": [0,0,1], \"look_at\": [0,0,0], \"fov_deg\": 30, "
                  "\"width\": 4, \"height\": 4}}") ==
          "dir/scene.json:1: key 'objects': missing required key");
    CHECK(ErrorOf("{\"objects\": []}") == "dir/scene.json:1: key 'camera': missing required key");
    std::string many = R"({"camera": {"position": [0,0,1], "look_at": [0,0,0], "fov_deg": 30,
        "width": 4, "height": 4}, "objects": [)";
    for (std::size_t i = 0; i <= kMaxSceneObjects; ++i)
        many +=
            std::string(i ? "," : "") +
            R"({"shape": {"type": "sphere", "radius": 1}, "material": {"type": "lambert", "albedo": 0.5}})";
    many += "]}";
    CHECK(ErrorOf(many) ==
          "dir/scene.json:2: key 'objects': has 1001 entries, more than kMaxSceneObjects = 1000");
    CHECK_THAT(ErrorOf("{\"camera\": 1,}"), StartsWith("dir/scene.json:1: malformed JSON: "));
}

TEST_CASE("An orthographic camera and the other environments read as written", "[scene]") {
    std::string text = Edit(R"("type": "pinhole",)", R"("type": "orthographic",)");
    text.replace(text.find("\"fov_deg\": 30"), 13, "\"view_width\": 12");
    text.replace(text.find(R"("type": "constant",)"), 19,
                 R"("type": "latlong", "path": "/abs/sky.exr", "scale": 2, "rotation_deg": 30,)");
    text.replace(text.find(R"("radiance": [1, 0.5, 0.25],)"), 27, "");
    const Scene scene = ParseScene(text, "scene.json");
    CHECK(scene.camera.projection == Projection::kOrthographic);
    CHECK(scene.camera.view_width == 12);
    CHECK(scene.environment.kind == Environment::Kind::kLatLong);
    CHECK(scene.environment.path == "/abs/sky.exr");
    CHECK(scene.environment.scale == 2);
    CHECK(scene.environment.rotation_deg == 30);
    // A key of the other projection is unknown here.
    std::string both = text;
    both.replace(both.find("\"view_width\": 12"), 16, "\"view_width\": 12, \"fov_deg\": 3");
    CHECK_THAT(ErrorOf(both), StartsWith("dir/scene.json:8: key 'camera.fov_deg': unknown key"));
}

TEST_CASE("The canonical JSON is the scene: it parses back to the same values", "[scene]") {
    const Scene scene = ParseScene(kValid, "dir/scene.json");
    const Scene again = ParseScene(scene.source, "dir/scene.json");
    // Canonical text is a fixed point (paths already resolved are not resolved again only
    // when absolute, so compare with the name at the root).
    const Scene root = ParseScene(kValid, "scene.json");
    CHECK(ParseScene(root.source, "scene.json").source == root.source);
    CHECK(PerChannel(again.objects[3].translucent->channels, &Medium::sigma_a) ==
          PerChannel(scene.objects[3].translucent->channels, &Medium::sigma_a));
    CHECK(PerChannel(again.objects[3].translucent->channels, &Medium::sigma_s) ==
          PerChannel(scene.objects[3].translucent->channels, &Medium::sigma_s));
    CHECK(again.lights[1].normal.y == scene.lights[1].normal.y);
    // Formatting and comments do not change the source; a value does.
    std::string reformatted = kValid;
    reformatted.replace(reformatted.find("\"_comment\": \"a test scene\","), 28,
                        "\"_note\": \"other\",\n\n");
    CHECK(ParseScene(reformatted, "x/../dir/scene.json").source == scene.source);
    CHECK(ParseScene(Edit("\"mus\": 1.5", "\"mus\": 1.5000001"), "dir/scene.json").source !=
          scene.source);
}

TEST_CASE("A preset and its coefficients written out have the same source", "[scene]") {
    const std::string preset = Edit(R"("preset": "skin1")", R"("preset": "SKIN1")");
    const std::string written =
        Edit(R"("preset": "skin1")", R"("mua": [0.032, 0.17, 0.48], "mus": [0.74, 0.88, 1.01])");
    const Scene a = ParseScene(preset, "scene.json");
    const Scene b = ParseScene(written, "scene.json");
    CHECK(a.source == b.source);
    CHECK(SourceHash(a.source) == SourceHash(b.source));
    CHECK(a.objects[1].translucent->origin != b.objects[1].translucent->origin);
}

TEST_CASE("SourceHash is FNV-1a 64", "[scene]") {
    // Published FNV-1a 64-bit test vectors (Fowler, Noll, Vo).
    CHECK(SourceHash("") == "cbf29ce484222325");
    CHECK(SourceHash("a") == "af63dc4c8601ec8c");
    CHECK(SourceHash("foobar") == "85944171f73967e8");
}

TEST_CASE("Every built-in scene parses, and every data/scenes file is listed", "[scene]") {
    const std::vector<BuiltInScene> builtins = BuiltInScenes();
    REQUIRE(builtins.size() >= 5);
    std::set<std::string> listed;
    for (const BuiltInScene& b : builtins) {
        INFO(b.name);
        CHECK_FALSE(b.description.empty());
        listed.insert(b.name);
        const Scene scene = ReadScene(b.name);
        CHECK(scene.name == b.name);
        CHECK_FALSE(scene.objects.empty());
        // The MC renderer renders every light; skin-sun45, skin-point and skin-spot are the
        // ones lit by a delta light.
        CHECK(scene.HasDeltaLights() ==
              (b.name == "skin-sun45" || b.name == "skin-point" || b.name == "skin-spot"));
        CHECK_FALSE(scene.source.empty());
    }
    for (const char* name : {"skin-sphere", "backlit-disc", "marble-cube", "furnace",
                             "furnace-eta1", "skin-sun45", "skin-point", "skin-spot"})
        CHECK(listed.count(name) == 1);
    for (const auto& entry : fs::directory_iterator(fs::path(SSSVAL_SOURCE_DIR) / "data/scenes"))
        if (entry.path().extension() == ".json") CHECK(listed.count(entry.path().stem()) == 1);
}

TEST_CASE("The furnace scenes are albedo 1 in a constant environment of radiance 1", "[scene]") {
    for (const char* name : {"furnace", "furnace-eta1"}) {
        const Scene scene = ReadScene(name);
        CHECK(scene.environment.kind == Environment::Kind::kConstant);
        CHECK(scene.environment.radiance == Rgb{1, 1, 1});
        CHECK_FALSE(scene.environment.upper_hemisphere_only);
        CHECK(scene.lights.empty());
        REQUIRE(scene.objects.size() == 1);
        const TranslucentMaterial& m = *scene.objects[0].translucent;
        CHECK(PerChannel(m.channels, &Medium::sigma_a) == Rgb{0, 0, 0});
        CHECK(PerChannel(m.channels, &Medium::g) == Rgb{0.9, 0.9, 0.9});
        CHECK(m.Eta() == (std::string(name) == "furnace" ? 1.5 : 1.0));
    }
}

TEST_CASE("ReadScene: files, relative paths and unknown names", "[scene]") {
    const fs::path dir = fs::path(SSSVAL_BINARY_DIR) / "test_scene_file";
    fs::create_directories(dir / "meshes");
    std::ofstream(dir / "meshes" / "bunny.obj") << "v 0 0 0\n";
    {
        std::ofstream out(dir / "scene.json");
        out << kValid;
    }
    const Scene scene = ReadScene((dir / "scene.json").string());
    CHECK(fs::path(scene.objects[5].shape.path) == fs::absolute(dir / "meshes" / "bunny.obj"));

    fs::remove(dir / "meshes" / "bunny.obj");
    try {
        ReadScene((dir / "scene.json").string());
        FAIL("a missing mesh file was accepted");
    } catch (const sssval::JsonInputError& e) {
        CHECK_THAT(e.what(), StartsWith((dir / "scene.json").string() +
                                        ":47: key 'objects[5].shape.path': no such file: "));
    }
    // What is there but is not a file is named for what it is, not "no such file".
    fs::create_directories(dir / "meshes" / "bunny.obj");
    try {
        ReadScene((dir / "scene.json").string());
        FAIL("a directory as a mesh file was accepted");
    } catch (const sssval::JsonInputError& e) {
        CHECK_THAT(e.what(), Contains("'objects[5].shape.path': is a directory, not a file: "));
    }
    fs::remove(dir / "meshes" / "bunny.obj");
    CHECK_THROWS_WITH(ReadScene("no-such-scene"),
                      StartsWith("no-such-scene: no such scene file, and not a built-in scene "
                                 "(built-ins: skin-sphere, "));
    CHECK_THROWS_WITH(ReadScene(dir.string()), Contains("is a directory"));
}

TEST_CASE("SSSVAL_DATA_DIR overrides the data directory", "[scene]") {
    const std::string before = DataDirectory();
    CHECK(fs::exists(fs::path(before) / "scenes" / "furnace.json"));
    ::setenv("SSSVAL_DATA_DIR", "/nonexistent-sssval-data", 1);
    CHECK(DataDirectory() == "/nonexistent-sssval-data");
    CHECK_THROWS_WITH(ReadScene("furnace"),
                      StartsWith("/nonexistent-sssval-data/scenes/furnace.json: cannot read"));
    ::unsetenv("SSSVAL_DATA_DIR");
    CHECK(DataDirectory() == before);
}

TEST_CASE("Damaged scenes fail with a located message, never otherwise", "[scene]") {
    // Every single-character deletion and a digit written over every character: each either
    // parses or throws JsonInputError naming the file (a deterministic stand-in for fuzzing).
    const std::string valid = kValid;
    int accepted = 0, rejected = 0;
    for (std::size_t i = 0; i < valid.size(); ++i) {
        for (int variant = 0; variant < 2; ++variant) {
            std::string text = valid;
            if (variant == 0) {
                text.erase(i, 1);
            } else {
                text[i] = '7';
            }
            try {
                ParseScene(text, "damaged.json");
                ++accepted;
            } catch (const sssval::JsonInputError& e) {
                ++rejected;
                const std::string message = e.what();
                if (message.rfind("damaged.json:", 0) != 0 ||
                    message.find('\n') != std::string::npos)
                    FAIL_CHECK("position " << i << ": " << message);
            }
        }
    }
    CHECK(accepted > 0);  // e.g. a digit changed inside a number
    CHECK(rejected > accepted);
}
