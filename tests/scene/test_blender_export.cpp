// The Blender exporter (scene/blender_export.h) without Blender: every scene value comes back
// bitwise from the JSON the script embeds (and scene.json, the same text), the meshes' OBJ
// vertices round-trip bitwise to the shape's own mesh, the Cycles node values reproduce the
// coefficients (sigma_s = colour x density, sigma_a = (1 - colour) x density, to rounding), a
// disc light's polygon has the disc's area, and what Cycles cannot render exactly is refused by
// name. Blender itself renders the exports in tests/blender/test_cycles.py.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>

#include "scene/blender_export.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"

using namespace sssval::scene;
using sssval::Vec3;

namespace {

const ExportFile& File(const std::vector<ExportFile>& files, const std::string& name) {
    for (const ExportFile& f : files)
        if (f.name == name) return f;
    FAIL("no file " << name);
    return files.front();
}

// The JSON between `SCENE = json.loads(r"""` and `""")` of the script.
nlohmann::json EmbeddedScene(const std::string& script) {
    const std::string open = "SCENE = json.loads(r\"\"\"\n";
    const std::size_t begin = script.find(open);
    REQUIRE(begin != std::string::npos);
    const std::size_t end = script.find("\n\"\"\")", begin);
    REQUIRE(end != std::string::npos);
    return nlohmann::json::parse(script.substr(begin + open.size(), end - begin - open.size()));
}

void CheckVector(const nlohmann::json& j, const Vec3& v) {
    CHECK(j[0].get<double>() == v.x);
    CHECK(j[1].get<double>() == v.y);
    CHECK(j[2].get<double>() == v.z);
}

void CheckRgb(const nlohmann::json& j, const Rgb& c) {
    for (int k = 0; k < 3; ++k) CHECK(j[k].get<double>() == c[k]);
}

std::vector<Vec3> ObjVertices(const std::string& text) {
    std::vector<Vec3> v;
    std::istringstream in(text);
    std::string word;
    for (std::string line; std::getline(in, line);) {
        std::istringstream l(line);
        if (!(l >> word) || word != "v") continue;
        std::string x, y, z;
        l >> x >> y >> z;
        v.push_back({std::stod(x), std::stod(y), std::stod(z)});
    }
    return v;
}

std::string RefusalOf(const Scene& scene) {
    try {
        ExportBlender(scene, "test");
    } catch (const BlenderExportRefusal& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("Blender export: every scene value round-trips bitwise", "[scene][blender]") {
    for (const char* name : {"sky-sphere", "slab-angle"}) {
        INFO(name);
        const Scene scene = ReadScene(name);
        const std::vector<ExportFile> files = ExportBlender(scene, "test");
        REQUIRE(files.front().name == "scene.py");
        const nlohmann::json j = EmbeddedScene(files.front().bytes);
        CHECK(nlohmann::json::parse(File(files, "scene.json").bytes) == j);

        const Camera& c = scene.camera;
        CHECK(j["camera"]["projection"] ==
              (c.projection == Projection::kPinhole ? "pinhole" : "orthographic"));
        CheckVector(j["camera"]["position"], c.position);
        CheckVector(j["camera"]["look_at"], c.look_at);
        CheckVector(j["camera"]["up"], c.up);
        CHECK(j["camera"]["fov_deg"].get<double>() == c.fov_deg);
        CHECK(j["camera"]["view_width"].get<double>() == c.view_width);
        CHECK(j["camera"]["width"] == c.width);
        CHECK(j["camera"]["height"] == c.height);

        const Environment& e = scene.environment;
        CHECK(j["environment"]["kind"] == "constant");
        CheckRgb(j["environment"]["radiance"], e.radiance);
        CHECK(j["environment"]["upper_hemisphere_only"] == 1);
        CheckVector(j["environment"]["up"], e.up);
        for (int k = 0; k < 3; ++k)  // colour x strength = radiance, strength the largest
            CHECK(j["environment"]["color"][k].get<double>() *
                      j["environment"]["strength"].get<double>() ==
                  Approx(e.radiance[k]).epsilon(2e-16));

        REQUIRE(j["emitters"].size() == scene.lights.size());
        for (std::size_t k = 0; k < scene.lights.size(); ++k) {
            const nlohmann::json& l = j["emitters"][k];
            CheckRgb(l["radiance"], scene.lights[k].radiance);
            double largest = 0;
            for (int ch = 0; ch < 3; ++ch) {
                CHECK(l["color"][ch].get<double>() * l["strength"].get<double>() ==
                      Approx(scene.lights[k].radiance[ch]).epsilon(2e-16));
                largest = std::max(largest, l["color"][ch].get<double>());
            }
            CHECK(largest == 1.0);
        }

        REQUIRE(j["objects"].size() == scene.objects.size());
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
            const Object& o = scene.objects[i];
            const nlohmann::json& jo = j["objects"][i];
            CHECK(jo["name"] == o.name);
            const std::vector<Vec3> v = ObjVertices(File(files, jo["mesh"]).bytes);
            const TriangleMesh mesh = BuildShape(o.shape, o.transform);
            REQUIRE(v.size() == mesh.vertices.size());
            for (std::size_t n = 0; n < v.size(); ++n) {
                CHECK(v[n].x == mesh.vertices[n].x);
                CHECK(v[n].y == mesh.vertices[n].y);
                CHECK(v[n].z == mesh.vertices[n].z);
            }
            const nlohmann::json& m = jo["material"];
            if (o.lambert) {
                CHECK(m["type"] == "lambert");
                CheckRgb(m["albedo"], o.lambert->albedo);
                continue;
            }
            const TranslucentMaterial& t = *o.translucent;
            CHECK(m["type"] == "translucent");
            CHECK(m["eta"].get<double>() == t.Eta());
            CheckRgb(m["mua"], PerChannel(t.channels, &sssval::Medium::sigma_a));
            CheckRgb(m["mus"], PerChannel(t.channels, &sssval::Medium::sigma_s));
            CHECK(m["g"].get<double>() == t.channels[0].g);
            const double ds = m["scatter_density"], da = m["absorption_density"];
            for (int k = 0; k < 3; ++k) {
                const double cs = m["scatter_color"][k], ca = m["absorption_color"][k];
                CHECK(cs >= 0.0);
                CHECK(cs <= 1.0);
                CHECK(ca >= 0.0);
                CHECK(ca <= 1.0);
                // One rounding in the ratio and one in the product: 2 ulp.
                CHECK(cs * ds == Approx(t.channels[k].sigma_s).epsilon(4.5e-16));
                // 1 - (1 - a / d) loses up to d / a ulp of a to the subtraction.
                const double eps = std::numeric_limits<double>::epsilon();
                CHECK(std::abs((1.0 - ca) * da - t.channels[k].sigma_a) <= 4 * eps * da);
            }
        }
    }
}

TEST_CASE("Blender export: a disc light's polygon has the disc's area", "[scene][blender]") {
    Scene scene = ReadScene("slab-angle");
    Light disc;
    disc.kind = Light::Kind::kDisc;
    disc.position = {1.0, 30.0, -2.0};
    disc.radius = 3.0;
    disc.normal = {0.0, -1.0, 0.2};
    disc.radiance = {1.0, 2.0, 3.0};
    scene.lights.push_back(disc);
    const std::vector<ExportFile> files = ExportBlender(scene, "test");
    const std::vector<Vec3> v = ObjVertices(File(files, "light_1.obj").bytes);
    REQUIRE(v.size() == static_cast<std::size_t>(kBlenderDiscSegments) + 1);
    // Fan triangles (centre, i, i + 1) wound towards the normal: the summed cross products are
    // 2 x area x normal.
    Vec3 sum{0.0, 0.0, 0.0};
    for (int i = 0; i < kBlenderDiscSegments; ++i)
        sum = sum + Cross(v[1 + i] - v[0], v[1 + (i + 1) % kBlenderDiscSegments] - v[0]);
    const double area = 0.5 * Length(sum);
    CHECK(area == Approx(std::numbers::pi * 9.0).epsilon(1e-12));
    CHECK(Dot(Normalized(sum), Normalized(disc.normal)) == Approx(1.0).epsilon(1e-12));
    // Every rim vertex within the stated 3e-7 radius of the circle, in the disc's plane.
    for (int i = 1; i <= kBlenderDiscSegments; ++i) {
        CHECK(std::abs(Length(v[i] - v[0]) - 3.0) < 3e-7 * 3.0);
        CHECK(std::abs(Dot(v[i] - v[0], Normalized(disc.normal))) < 1e-12);
    }
}

TEST_CASE("Blender export: a lat-long map is copied and turned by pi/2 - rotation",
          "[scene][blender]") {
    const std::filesystem::path map =
        std::filesystem::temp_directory_path() / ("sssval_blender_map_" + std::to_string(getpid()));
    const std::string bytes("not parsed, only copied\0\x01\xff", 27);
    {
        std::ofstream out(map, std::ios::binary);
        out << bytes;
    }
    Scene s = ReadScene("sky-sphere");
    s.environment.kind = Environment::Kind::kLatLong;
    s.environment.path = map.string();
    s.environment.scale = 1.25;
    s.environment.rotation_deg = 30.0;
    const std::vector<ExportFile> files = ExportBlender(s, "test");
    std::filesystem::remove(map);
    CHECK(File(files, "environment.exr").bytes == bytes);
    const nlohmann::json e = EmbeddedScene(files.front().bytes)["environment"];
    CHECK(e["kind"] == "latlong");
    CHECK(e["path"] == "environment.exr");
    CHECK(e["strength"].get<double>() == 1.25);
    CHECK(e["rotation_deg"].get<double>() == 30.0);
    CHECK(e["rotation_z"].get<double>() == Approx(std::numbers::pi / 3).epsilon(1e-15));
}

TEST_CASE("Blender export: what Cycles cannot render exactly is refused by name",
          "[scene][blender]") {
    const Scene base = ReadScene("sky-sphere");
    {
        Scene s = base;
        Light l;
        l.kind = Light::Kind::kPoint;
        l.intensity = {1.0, 1.0, 1.0};
        s.lights.push_back(l);
        CHECK_THAT(RefusalOf(s), Catch::StartsWith("lights[0] (point): a delta light"));
        // A spot too (not mapped to Cycles' spot_size / spot_blend: docs/rendering.md section 5).
        s.lights[0].kind = Light::Kind::kSpot;
        s.lights[0].cone_half_angle_deg = s.lights[0].falloff_start_deg = 30.0;
        CHECK_THAT(RefusalOf(s), Catch::StartsWith("lights[0] (spot): a delta light"));
    }
    {
        Scene s = base;
        Light l;
        l.kind = Light::Kind::kSphere;
        l.position = {0.0, 30.0, 0.0};
        l.radius = 2.0;
        l.radiance = {1.0, 1.0, 1.0};
        s.lights.push_back(l);
        CHECK_THAT(RefusalOf(s), Catch::StartsWith("lights[0] (sphere): Cycles 3.4 has no exact"));
    }
    {
        Scene s = base;
        s.objects[0].translucent->channels[2].g = 0.4;  // 0.5 in R and G
        CHECK_THAT(RefusalOf(s),
                   Catch::StartsWith("objects[0] 'sphere': the anisotropy g differs"));
    }
    {
        Scene s = base;
        for (sssval::Medium& m : s.objects[0].translucent->channels) m.g = -0.9995;
        CHECK_THAT(RefusalOf(s), Catch::StartsWith("objects[0] 'sphere': |g| = 0.9995 > 0.999"));
    }
    // The S(wi)SS material (its sphere light is named first: lights come before objects).
    CHECK_THAT(RefusalOf(ReadScene("swiss-sphere")), Catch::StartsWith("lights[0] (sphere)"));
    Scene swiss = ReadScene("swiss-sphere");
    swiss.lights.clear();
    CHECK_THAT(RefusalOf(swiss), Catch::StartsWith("objects[0] 'sphere': the S(wi)SS material"));
    // The built-in scenes that Cycles can render are exported.
    for (const char* name : {"skin-sphere", "backlit-disc", "marble-cube", "furnace"})
        CHECK(RefusalOf(ReadScene(name)).empty());
}
