#include "scene/blender_export.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "core/bounded_read.h"
#include "scene/blender_export_script.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"

namespace sssval::scene {
namespace {

using nlohmann::ordered_json;
constexpr double kPi = std::numbers::pi;
// Largest environment map copied next to the script (a bound on memory: a validation scene's
// map is far smaller).
constexpr std::uint64_t kMaxCopiedMapBytes = 1024 * kMiB;

ordered_json Array(const Vec3& v) {
    return ordered_json::array({v.x, v.y, v.z});
}
ordered_json Array(const Rgb& c) {
    return ordered_json::array({c[0], c[1], c[2]});
}

// Colour x strength for a per-channel value (radiance): strength the largest channel, so
// every colour channel is in [0, 1] (docs/rendering.md#5-export-to-blender-cycles).
struct ColourStrength {
    Rgb colour{0.0, 0.0, 0.0};
    double strength = 0.0;
};
ColourStrength Split(const Rgb& value) {
    ColourStrength c;
    c.strength = std::max({value[0], value[1], value[2]});
    if (c.strength > 0)
        for (int k = 0; k < 3; ++k) c.colour[k] = value[k] / c.strength;
    return c;
}

// "v x y z" and "f a b c" lines, every coordinate in shortest round-trip form.
std::string Obj(const TriangleMesh& mesh, const std::string& comment) {
    std::string text = "# " + comment +
                       "\n# written by sssval export --to blender; scene "
                       "coordinates (mm, +y up)\n";
    for (const Vec3& v : mesh.vertices)
        text += "v " + ordered_json(v.x).dump() + " " + ordered_json(v.y).dump() + " " +
                ordered_json(v.z).dump() + "\n";
    for (const auto& t : mesh.triangles)
        text += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
                std::to_string(t[2] + 1) + "\n";
    return text;
}

// A quad light as two triangles wound so that their normal is edge_u x edge_v (the emitting side).
TriangleMesh QuadMesh(const Light& l) {
    TriangleMesh m;
    m.vertices = {l.position, l.position + l.edge_u, l.position + l.edge_u + l.edge_v,
                  l.position + l.edge_v};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

// A disc light as a fan of kBlenderDiscSegments triangles, wound towards its normal, with the
// polygon's circumradius R chosen so that its area (N/2) R^2 sin(2 pi / N) is pi r^2 exactly:
// the emitted power is the disc's, and the rim lies within r (pi/N)^2 / 3 of the circle
// (vertices outside by that much, chord midpoints inside by half of it).
TriangleMesh DiscMesh(const Light& l) {
    const int n = kBlenderDiscSegments;
    const Vec3 normal = Normalized(l.normal);
    // A basis (s, t) of the disc's plane with s x t = normal.
    const Vec3 helper = std::abs(normal.x) < 0.9 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0};
    const Vec3 s = Normalized(Cross(helper, normal));
    const Vec3 t = Cross(normal, s);
    const double R = l.radius * std::sqrt(2.0 * kPi / (n * std::sin(2.0 * kPi / n)));
    TriangleMesh m;
    m.vertices.push_back(l.position);
    for (int i = 0; i < n; ++i) {
        const double phi = 2.0 * kPi * i / n;
        m.vertices.push_back(l.position + (R * std::cos(phi)) * s + (R * std::sin(phi)) * t);
    }
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(n); ++i)
        m.triangles.push_back({0, 1 + i, 1 + (i + 1) % static_cast<std::uint32_t>(n)});
    return m;
}

std::string LightName(std::size_t k, const Light& l) {
    static const char* const kNames[] = {"sphere", "quad", "disc", "point", "directional", "spot"};
    return "lights[" + std::to_string(k) + "] (" + kNames[static_cast<int>(l.kind)] + ")";
}

ordered_json EnvironmentJson(const Environment& env, std::vector<ExportFile>& files) {
    ordered_json j;
    const char* kinds[] = {"none", "constant", "latlong"};
    j["kind"] = kinds[static_cast<int>(env.kind)];
    j["radiance"] = Array(env.radiance);
    ColourStrength c;
    if (env.kind == Environment::Kind::kConstant) c = Split(env.radiance);
    if (env.kind == Environment::Kind::kLatLong) {
        c.colour = {1.0, 1.0, 1.0};
        c.strength = env.scale;
        const std::string name = "environment.exr";
        files.push_back({name, ReadFileBounded(env.path, kMaxCopiedMapBytes, "environment map")});
        j["path"] = name;
        j["scale"] = env.scale;
        j["rotation_deg"] = env.rotation_deg;
        // sssval looks the map up at R_y(-rotation) d (render/environment_map.h); Blender's
        // equirectangular lookup of a direction, in its frame, is a quarter turn ahead about
        // the up axis: the Mapping node turns d by pi/2 - rotation about +z.
        j["rotation_z"] = 0.5 * kPi - env.rotation_deg * (kPi / 180.0);
    }
    j["color"] = Array(c.colour);
    j["strength"] = c.strength;
    j["upper_hemisphere_only"] = env.upper_hemisphere_only ? 1 : 0;
    j["up"] = Array(env.up);
    return j;
}

ordered_json MaterialJson(const Object& o, std::size_t i) {
    const std::string who = "objects[" + std::to_string(i) + "] '" + o.name + "'";
    ordered_json j;
    if (o.swiss)
        throw BlenderExportRefusal(
            who +
            ": the S(wi)SS material (diffusion layers, Phong lobes) has no Cycles "
            "equivalent; give the object its medium as a translucent material to export it");
    if (o.lambert) {
        j["type"] = "lambert";
        j["albedo"] = Array(o.lambert->albedo);
        return j;
    }
    const TranslucentMaterial& material = *o.translucent;
    const Rgb mua = PerChannel(material.channels, &Medium::sigma_a);
    const Rgb mus = PerChannel(material.channels, &Medium::sigma_s);
    const Rgb g = PerChannel(material.channels, &Medium::g);
    if (!(g[0] == g[1] && g[1] == g[2]))
        throw BlenderExportRefusal(who + ": the anisotropy g differs between channels (" +
                                   ordered_json(g[0]).dump() + ", " + ordered_json(g[1]).dump() +
                                   ", " + ordered_json(g[2]).dump() +
                                   "); Cycles' Volume Scatter has one g");
    if (!(std::abs(g[0]) <= kCyclesMaxAnisotropy))
        throw BlenderExportRefusal(who + ": |g| = " + ordered_json(std::abs(g[0])).dump() +
                                   " > 0.999, where Cycles clamps the anisotropy");
    j["type"] = "translucent";
    j["eta"] = material.Eta();
    j["mua"] = Array(mua);
    j["mus"] = Array(mus);
    j["g"] = g[0];
    // sigma_s = colour * density (Volume Scatter), sigma_a = (1 - colour) * density (Volume
    // Absorption); density the largest channel keeps each colour in [0, 1].
    const ColourStrength s = Split(mus);
    j["scatter_color"] = Array(s.colour);
    j["scatter_density"] = s.strength;
    const ColourStrength a = Split(mua);
    Rgb absorption_colour{1.0, 1.0, 1.0};
    if (a.strength > 0)
        for (int k = 0; k < 3; ++k) absorption_colour[k] = 1.0 - a.colour[k];
    j["absorption_color"] = Array(absorption_colour);
    j["absorption_density"] = a.strength;
    return j;
}

// A length that sets the camera's clipping range: the largest coordinate of the scene.
double SceneScale(const Scene& scene, const std::vector<TriangleMesh>& meshes) {
    double scale = std::max({std::abs(scene.camera.position.x), std::abs(scene.camera.position.y),
                             std::abs(scene.camera.position.z), 1.0});
    for (const TriangleMesh& m : meshes)
        for (const Vec3& v : m.vertices)
            scale = std::max({scale, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    return scale;
}

}  // namespace

std::vector<ExportFile> ExportBlender(const Scene& scene, const std::string& program_version) {
    std::vector<ExportFile> files;  // meshes and the map; the script and scene.json go first
    std::vector<TriangleMesh> meshes;
    ordered_json data;
    data["format"] = "sssval-blender-export 1";
    data["scene"] = scene.name;
    data["scene_hash"] =
        SourceHash(scene.source.empty() ? CanonicalSceneJson(scene) : scene.source);
    data["sssval_version"] = program_version;

    const Camera& c = scene.camera;
    ordered_json camera;
    camera["projection"] = c.projection == Projection::kPinhole ? "pinhole" : "orthographic";
    camera["position"] = Array(c.position);
    camera["look_at"] = Array(c.look_at);
    camera["up"] = Array(c.up);
    camera["fov_deg"] = c.fov_deg;
    camera["view_width"] = c.view_width;
    camera["width"] = c.width;
    camera["height"] = c.height;
    data["camera"] = camera;
    data["environment"] = EnvironmentJson(scene.environment, files);

    ordered_json emitters = ordered_json::array();
    for (std::size_t k = 0; k < scene.lights.size(); ++k) {
        const Light& l = scene.lights[k];
        if (l.IsDelta())
            throw BlenderExportRefusal(
                LightName(k, l) +
                ": a delta light cannot be seen through a smooth dielectric by a camera path "
                "(Cycles' paths find no point, spot or sun lamp through a sharp Glass BSDF; "
                "sssval's MC reaches it by next-event estimation through the boundary)");
        if (l.kind == Light::Kind::kSphere)
            throw BlenderExportRefusal(
                LightName(k, l) +
                ": Cycles 3.4 has no exact sphere light (its point lamp of a "
                "radius is a disc facing the shading point; a tessellated mesh "
                "is not the sphere); use a quad or disc light");
        const TriangleMesh mesh = l.kind == Light::Kind::kQuad ? QuadMesh(l) : DiscMesh(l);
        const std::string file = "light_" + std::to_string(k) + ".obj";
        const ColourStrength e = Split(l.radiance);
        ordered_json j;
        j["name"] = "light_" + std::to_string(k);
        j["kind"] = l.kind == Light::Kind::kQuad ? "quad" : "disc";
        j["mesh"] = file;
        j["radiance"] = Array(l.radiance);
        j["color"] = Array(e.colour);
        j["strength"] = e.strength;
        emitters.push_back(j);
        files.push_back({file, Obj(mesh, LightName(k, l) + ", emitting towards its normal")});
        meshes.push_back(mesh);
    }
    data["emitters"] = emitters;

    ordered_json objects = ordered_json::array();
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& o = scene.objects[i];
        ordered_json j;
        j["name"] = o.name;
        j["material"] = MaterialJson(o, i);
        const std::string file = "object_" + std::to_string(i) + ".obj";
        j["mesh"] = file;
        TriangleMesh mesh = BuildShape(o.shape, o.transform);
        files.push_back({file, Obj(mesh, "objects[" + std::to_string(i) + "] '" + o.name + "'")});
        meshes.push_back(std::move(mesh));
        objects.push_back(j);
    }
    data["objects"] = objects;
    data["scale"] = SceneScale(scene, meshes);

    const std::string json = data.dump(2);
    std::string script =
        "# Builds and renders the sssval scene '" + scene.name +
        "' in Blender's Cycles (written by sssval " + program_version +
        ", `sssval export --to blender`):\n"
        "#   blender -b -noaudio --factory-startup [-t THREADS] -P scene.py -- OUT.exr SPP [SEED]\n"
        "# writes OUT.exr atomically: 32-bit float, scene-linear, channels R, G, B (the beauty "
        "image).\n"
        "#\n"
        "# Conventions (sssval's docs/rendering.md section 5), each checked against Blender "
        "3.4.1:\n"
        "# - 1 Blender unit = 1 mm, sssval's length unit; coefficients are per mm.\n"
        "# - Axes: sssval is +y up, Blender +z up; a scene point (x, y, z) is (x, -z, y) in\n"
        "#   Blender (a rotation by +90 degrees about x). SCENE holds sssval's own values.\n"
        "# - Radiance: a background of strength L and an Emission shader of strength L on a mesh\n"
        "#   both give radiance L (no lamp power units); area lights are emitting meshes, black\n"
        "#   from behind; per channel colour x strength, strength the largest channel.\n"
        "# - Media: a sharp Glass BSDF of the object's IOR (exact Fresnel, total internal\n"
        "#   reflection) enclosing Volume Scatter (sigma_s = colour x density, one g) + Volume\n"
        "#   Absorption (sigma_a = (1 - colour) x density), homogeneous, distance sampling.\n"
        "# - Unbiased: no clamping, no denoising, no adaptive sampling, caustics on, no glossy\n"
        "#   blur, light threshold 0, bounce limits 1024, box pixel filter 1 px wide.\n"
        "# - Colour: three independent linear channels; no view transform reaches the EXR.\n"
        "import json\n"
        "import math\n"
        "import os\n"
        "import sys\n"
        "\n"
        "HERE = os.path.dirname(os.path.abspath(__file__))\n"
        "# The scene's values (also in scene.json), numbers in shortest round-trip form.\n"
        "SCENE = json.loads(r\"\"\"\n" +
        json + "\n\"\"\")\n" + kBlenderScriptBody;

    std::vector<ExportFile> out;
    out.push_back({"scene.py", std::move(script)});
    out.push_back({"scene.json", json + "\n"});
    for (ExportFile& f : files) out.push_back(std::move(f));
    return out;
}

}  // namespace sssval::scene
