#include "scene/scene_file.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "core/fnv1a.h"
#include "core/json_locate.h"
#include "core/materials.h"
#include "diffusion/artist_inversion.h"
#include "diffusion/profile.h"
#include "scene/material_preset.h"
#include "scene/procedural.h"
#include "scene/swiss_file.h"

#ifndef SSSVAL_DATA_DIR
#error "SSSVAL_DATA_DIR must be defined by the build (scene/CMakeLists.txt)"
#endif

namespace sssval::scene {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

struct BuiltInEntry {
    const char* name;
    const char* description;
};

constexpr BuiltInEntry kBuiltIns[] = {
    {"skin-sphere", "a skin1 sphere (radius 10 mm) in a constant white environment"},
    {"backlit-disc",
     "a thin skin1 disc lit from behind by a quad light, camera in front (front vs back)"},
    {"marble-cube", "a marble cube (10 mm) on a Lambert floor under a quad light"},
    {"furnace", "white furnace: albedo-1 sphere, g 0.9, eta 1.5, constant environment 1"},
    {"furnace-eta1", "white furnace at eta 1: albedo-1 sphere, g 0.9, constant environment 1"},
    {"swiss-sphere",
     "the skin sphere with a three-layer S(wi)SS material (qd top, dipole middle and bottom), "
     "a diffuse layer and two Phong lobes, under a sphere light"},
    {"sky-sphere",
     "a small translucent sphere (g 0.5, eta 1.4) over a Lambert floor under a sky (upper "
     "hemisphere); 32x32, for other renderers' tests"},
    {"slab-angle",
     "a translucent slab seen at 50 degrees by an orthographic camera, a quad light and a sky; "
     "32x32, for other renderers' tests"},
    {"skin-sun45",
     "a skin1 block (24 x 8 x 24 mm) under a directional light 45 degrees from the vertical"},
    {"skin-point", "skin-sun45's skin1 block under a point light 20 mm above its top face"},
    {"skin-spot",
     "skin-sun45's skin1 block under a spot light (cone 20 degrees, falloff from 12) from the "
     "upper left"},
    {"holey-sphere",
     "a scanned-looking skin1 sphere (PLY, three holes) whose holes close_holes fills"},
};

// Shortest round-trip form, integers without a trailing ".0" ("got 1", "got 0.25").
std::string Show(double x) {
    std::string text = json(x).dump();
    if (text.size() > 2 && text.compare(text.size() - 2, 2, ".0") == 0)
        text.resize(text.size() - 2);
    return text;
}

// What a colour channel or vector component must satisfy.
enum class Range {
    kAny,          // finite
    kNonNegative,  // >= 0 (coefficients, radiance)
    kPositive,     // > 0 (lengths, scales)
    kUnit,         // [0, 1] (Lambert albedo)
    kOpenUnit,     // (0, 1) (artist scatter colour)
    kAnisotropy,   // (-1, 1) (HG mean cosine; no silent clamping)
};

// Reads the scene at the root of doc. base_dir is where relative paths resolve; with
// check_files, every referenced file must exist (ReadScene), without (ParseScene) nothing on
// disk is looked at.
class SceneReader {
  public:
    SceneReader(const JsonDocument& doc, fs::path base_dir, bool check_files)
        : doc_(doc), base_dir_(std::move(base_dir)), check_files_(check_files) {}

    Scene Read() const {
        const JsonPointer root;
        doc_.CheckObject(root, {"camera", "environment", "lights", "objects"});
        Scene scene;
        scene.camera = ReadCamera(root / "camera");
        if (doc_.Has(root / "environment"))
            scene.environment = ReadEnvironment(root / "environment");
        if (doc_.Has(root / "lights")) {
            const JsonPointer p = root / "lights";
            const std::size_t count = ArrayOfAtMost(p, kMaxSceneLights, "kMaxSceneLights", true);
            for (std::size_t i = 0; i < count; ++i) scene.lights.push_back(ReadLight(p / i));
        }
        const JsonPointer p = root / "objects";
        const std::size_t count = ArrayOfAtMost(p, kMaxSceneObjects, "kMaxSceneObjects", false);
        std::unordered_map<std::string, std::size_t> names;
        for (std::size_t i = 0; i < count; ++i) {
            Object object = ReadObject(p / i, i);
            const auto [it, fresh] = names.emplace(object.name, i);
            if (!fresh)
                doc_.Fail(p / i / "name", "duplicate object name \"" + object.name +
                                              "\" (also objects[" + std::to_string(it->second) +
                                              "])");
            scene.objects.push_back(std::move(object));
        }
        return scene;
    }

    PlacedShape ReadPlaced(const JsonPointer& at) const {
        PlacedShape placed;
        placed.shape = ReadShape(at / "shape");
        if (doc_.Has(at / "transform")) placed.transform = ReadTransform(at / "transform");
        return placed;
    }

  private:
    // ---- typed values ------------------------------------------------------------------

    std::size_t ArrayOfAtMost(const JsonPointer& p, std::size_t limit, const char* limit_name,
                              bool may_be_empty) const {
        const json& v = doc_.At(p);
        if (!v.is_array()) doc_.ArraySize(p);  // fails with the type
        if (v.empty() && !may_be_empty) doc_.Fail(p, "must not be empty");
        if (v.size() > limit)
            doc_.Fail(p, "has " + std::to_string(v.size()) + " entries, more than " + limit_name +
                             " = " + std::to_string(limit));
        return v.size();
    }

    double Checked(const JsonPointer& p, Range range) const {
        const double x = doc_.Number(p);
        switch (range) {
            case Range::kAny:
                break;
            case Range::kNonNegative:
                if (!(x >= 0)) doc_.Fail(p, "must be >= 0, got " + Show(x));
                break;
            case Range::kPositive:
                if (!(x > 0)) doc_.Fail(p, "must be > 0, got " + Show(x));
                break;
            case Range::kUnit:
                if (!(x >= 0 && x <= 1)) doc_.Fail(p, "must be in [0, 1], got " + Show(x));
                break;
            case Range::kOpenUnit:
                if (!(x > 0 && x < 1)) doc_.Fail(p, "must be in (0, 1), got " + Show(x));
                break;
            case Range::kAnisotropy:
                if (!(std::abs(x) < 1)) doc_.Fail(p, "must be in (-1, 1), got " + Show(x));
                break;
        }
        return x;
    }

    // A number (the same in all three channels) or an array [r, g, b].
    Rgb Color(const JsonPointer& p, Range range) const {
        const json& v = doc_.At(p);
        if (v.is_array()) {
            if (v.size() != 3)
                doc_.Fail(p, "must be a number or an array of 3 numbers, got an array of " +
                                 std::to_string(v.size()));
            return {Checked(p / 0, range), Checked(p / 1, range), Checked(p / 2, range)};
        }
        const double x = Checked(p, range);
        return {x, x, x};
    }

    Vec3 Vector(const JsonPointer& p, Range range = Range::kAny) const {
        const json& v = doc_.At(p);
        if (!v.is_array() || v.size() != 3) doc_.Fail(p, "must be an array of 3 numbers [x, y, z]");
        return {Checked(p / 0, range), Checked(p / 1, range), Checked(p / 2, range)};
    }

    // A vector of any non-zero length, returned normalized.
    Vec3 Direction(const JsonPointer& p) const {
        const Vec3 v = Vector(p);
        const double length = Length(v);
        if (!(length > 0) || !std::isfinite(length))
            doc_.Fail(p, "must be a direction of non-zero, finite length");
        return (1.0 / length) * v;
    }

    // A number or [x, y, z], each > 0 (box size, transform scale).
    Vec3 PositiveTriple(const JsonPointer& p) const {
        const json& v = doc_.At(p);
        if (v.is_array()) return Vector(p, Range::kPositive);
        const double x = Checked(p, Range::kPositive);
        return {x, x, x};
    }

    int Resolution(const JsonPointer& p, int min, int max, const std::string& what = "") const {
        const std::uint64_t n = doc_.Unsigned(p);
        if (n < static_cast<std::uint64_t>(min) || n > static_cast<std::uint64_t>(max))
            doc_.Fail(p, "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]" +
                             what + ", got " + std::to_string(n));
        return static_cast<int>(n);
    }

    std::string Path(const JsonPointer& p) const {
        const std::string value = doc_.String(p);
        if (value.empty()) doc_.Fail(p, "must not be empty");
        fs::path path(value);
        if (path.is_relative() && !base_dir_.empty()) path = base_dir_ / path;
        const std::string resolved = path.lexically_normal().string();
        if (check_files_) {
            std::error_code error;
            // Say what is there when it is not a file (as core/bounded_read.h does).
            const fs::file_status status = fs::status(resolved, error);
            if (!fs::exists(status)) doc_.Fail(p, "no such file: " + resolved);
            if (fs::is_directory(status)) doc_.Fail(p, "is a directory, not a file: " + resolved);
            if (!fs::is_regular_file(status))
                doc_.Fail(p, "not a regular file (a device, FIFO or socket): " + resolved);
        }
        return resolved;
    }

    std::string Type(const JsonPointer& p, std::string_view choices) const {
        const std::string type = doc_.String(p / "type");
        for (std::size_t start = 0; start < choices.size();) {
            std::size_t end = choices.find(',', start);
            if (end == std::string_view::npos) end = choices.size();
            if (choices.substr(start, end - start) == type) return type;
            start = end + 1;
            while (start < choices.size() && choices[start] == ' ') ++start;
        }
        doc_.Fail(p / "type", "unknown type \"" + type + "\" (use " + std::string(choices) + ")");
    }

    // ---- sections ----------------------------------------------------------------------

    Camera ReadCamera(const JsonPointer& p) const {
        doc_.At(p);  // required
        Camera camera;
        const std::string type =
            doc_.Has(p / "type") ? Type(p, "pinhole, orthographic") : "pinhole";
        if (type == "pinhole") {
            doc_.CheckObject(p,
                             {"type", "position", "look_at", "up", "fov_deg", "width", "height"});
            camera.projection = Projection::kPinhole;
            camera.fov_deg = doc_.Number(p / "fov_deg");
            if (!(camera.fov_deg > 0 && camera.fov_deg < 180))
                doc_.Fail(p / "fov_deg", "must be in (0, 180), got " + Show(camera.fov_deg));
        } else {
            doc_.CheckObject(
                p, {"type", "position", "look_at", "up", "view_width", "width", "height"});
            camera.projection = Projection::kOrthographic;
            camera.view_width = Checked(p / "view_width", Range::kPositive);
        }
        camera.position = Vector(p / "position");
        camera.look_at = Vector(p / "look_at");
        const Vec3 view = camera.look_at - camera.position;
        if (!(Length(view) > 0))
            doc_.Fail(p / "look_at", "must differ from camera.position (no view direction)");
        if (!std::isfinite(Length(view)))
            doc_.Fail(p / "look_at", "look_at - position overflows (not a finite direction)");
        if (doc_.Has(p / "up")) camera.up = Direction(p / "up");
        // Parallel when |view x up| is at rounding level of |view| |up| (up is unit length).
        if (!(Length(Cross(view, camera.up)) > 1e-9 * Length(view)))
            doc_.Fail(p / "up", "must not be parallel to the view direction (look_at - position)");
        const JsonPointer w = p / "width", h = p / "height";
        camera.width = Resolution(w, 1, kMaxCameraResolution);
        camera.height = Resolution(h, 1, kMaxCameraResolution);
        return camera;
    }

    Environment ReadEnvironment(const JsonPointer& p) const {
        Environment env;
        const std::string type = Type(p, "none, constant, latlong");
        if (type == "none") {
            doc_.CheckObject(p, {"type"});
            return env;
        }
        if (type == "constant") {
            doc_.CheckObject(p, {"type", "radiance", "upper_hemisphere_only", "up"});
            env.kind = Environment::Kind::kConstant;
            env.radiance = Color(p / "radiance", Range::kNonNegative);
        } else {
            doc_.CheckObject(
                p, {"type", "path", "scale", "rotation_deg", "upper_hemisphere_only", "up"});
            env.kind = Environment::Kind::kLatLong;
            env.path = Path(p / "path");
            if (doc_.Has(p / "scale")) env.scale = Checked(p / "scale", Range::kNonNegative);
            if (doc_.Has(p / "rotation_deg")) env.rotation_deg = doc_.Number(p / "rotation_deg");
        }
        if (doc_.Has(p / "upper_hemisphere_only"))
            env.upper_hemisphere_only = doc_.Bool(p / "upper_hemisphere_only");
        if (doc_.Has(p / "up")) env.up = Direction(p / "up");
        return env;
    }

    Light ReadLight(const JsonPointer& p) const {
        Light light;
        const std::string type = Type(p, "sphere, quad, disc, point, spot, directional");
        if (type == "sphere") {
            doc_.CheckObject(p, {"type", "position", "radius", "radiance"});
            light.kind = Light::Kind::kSphere;
            light.position = Vector(p / "position");
            light.radius = Checked(p / "radius", Range::kPositive);
            light.radiance = Color(p / "radiance", Range::kNonNegative);
        } else if (type == "quad") {
            doc_.CheckObject(p, {"type", "corner", "edge_u", "edge_v", "radiance"});
            light.kind = Light::Kind::kQuad;
            light.position = Vector(p / "corner");
            light.edge_u = Vector(p / "edge_u");
            light.edge_v = Vector(p / "edge_v");
            const Vec3 n = Cross(light.edge_u, light.edge_v);
            const double area = Length(n);
            if (!(area > 0) || !std::isfinite(area))
                doc_.Fail(p / "edge_v", "must not be parallel to edge_u (a quad of zero area)");
            light.normal = (1.0 / area) * n;
            light.radiance = Color(p / "radiance", Range::kNonNegative);
        } else if (type == "disc") {
            doc_.CheckObject(p, {"type", "position", "radius", "normal", "radiance"});
            light.kind = Light::Kind::kDisc;
            light.position = Vector(p / "position");
            light.radius = Checked(p / "radius", Range::kPositive);
            light.normal = Direction(p / "normal");
            light.radiance = Color(p / "radiance", Range::kNonNegative);
        } else if (type == "point") {
            doc_.CheckObject(p, {"type", "position", "intensity"});
            light.kind = Light::Kind::kPoint;
            light.position = Vector(p / "position");
            light.intensity = Color(p / "intensity", Range::kNonNegative);
        } else if (type == "spot") {
            // docs/rendering.md#spot-lights: half-angles from the axis, in degrees.
            doc_.CheckObject(p, {"type", "position", "direction", "intensity",
                                 "cone_half_angle_deg", "falloff_start_deg"});
            light.kind = Light::Kind::kSpot;
            light.position = Vector(p / "position");
            light.direction = Direction(p / "direction");
            light.intensity = Color(p / "intensity", Range::kNonNegative);
            const JsonPointer cone = p / "cone_half_angle_deg";
            light.cone_half_angle_deg = doc_.Number(cone);
            if (!(light.cone_half_angle_deg > 0.0 && light.cone_half_angle_deg <= 180.0))
                doc_.Fail(cone,
                          "must be in (0, 180] degrees, got " + Show(light.cone_half_angle_deg));
            light.falloff_start_deg = light.cone_half_angle_deg;  // default: a hard edge
            if (doc_.Has(p / "falloff_start_deg")) {
                const JsonPointer start = p / "falloff_start_deg";
                light.falloff_start_deg = doc_.Number(start);
                if (!(light.falloff_start_deg >= 0.0 &&
                      light.falloff_start_deg <= light.cone_half_angle_deg))
                    doc_.Fail(start, "must be in [0, cone_half_angle_deg = " +
                                         Show(light.cone_half_angle_deg) + "] degrees, got " +
                                         Show(light.falloff_start_deg));
            }
        } else {
            doc_.CheckObject(p, {"type", "direction", "irradiance"});
            light.kind = Light::Kind::kDirectional;
            light.direction = Direction(p / "direction");
            light.irradiance = Color(p / "irradiance", Range::kNonNegative);
        }
        return light;
    }

    Object ReadObject(const JsonPointer& p, std::size_t index) const {
        doc_.CheckObject(p, {"name", "shape", "transform", "material"});
        Object object;
        object.name =
            doc_.Has(p / "name") ? doc_.String(p / "name") : "object" + std::to_string(index);
        if (object.name.empty()) doc_.Fail(p / "name", "must not be empty");
        object.shape = ReadShape(p / "shape");
        if (doc_.Has(p / "transform")) object.transform = ReadTransform(p / "transform");
        ReadMaterial(p / "material", object);
        return object;
    }

    Shape ReadShape(const JsonPointer& p) const {
        doc_.At(p);
        Shape shape;
        const std::string type = Type(p, "sphere, box, cylinder, torus, disc, mesh");
        const JsonPointer resolution = p / "resolution";
        if (type == "sphere") {
            doc_.CheckObject(p, {"type", "radius", "resolution"});
            shape.kind = Shape::Kind::kSphere;
            shape.radius = Checked(p / "radius", Range::kPositive);
        } else if (type == "box") {
            doc_.CheckObject(p, {"type", "size"});
            shape.kind = Shape::Kind::kBox;
            shape.size = PositiveTriple(p / "size");
        } else if (type == "cylinder") {
            doc_.CheckObject(p, {"type", "radius", "height", "resolution"});
            shape.kind = Shape::Kind::kCylinder;
            shape.radius = Checked(p / "radius", Range::kPositive);
            shape.height = Checked(p / "height", Range::kPositive);
        } else if (type == "torus") {
            doc_.CheckObject(p, {"type", "radius", "minor_radius", "resolution"});
            shape.kind = Shape::Kind::kTorus;
            shape.radius = Checked(p / "radius", Range::kPositive);
            shape.minor_radius = Checked(p / "minor_radius", Range::kPositive);
            // A tube as thick as the ring is wide intersects itself: no closed surface.
            if (!(shape.minor_radius < shape.radius))
                doc_.Fail(p / "minor_radius", "must be < radius " + Show(shape.radius) +
                                                  " (a self-intersecting torus), got " +
                                                  Show(shape.minor_radius));
        } else if (type == "disc") {
            doc_.CheckObject(p, {"type", "radius", "thickness", "resolution"});
            shape.kind = Shape::Kind::kDisc;
            shape.radius = Checked(p / "radius", Range::kPositive);
            shape.height = Checked(p / "thickness", Range::kPositive);
        } else {
            doc_.CheckObject(p, {"type", "path", "close_holes"});
            shape.kind = Shape::Kind::kMeshFile;
            shape.path = Path(p / "path");
            if (doc_.Has(p / "close_holes")) shape.close_holes = doc_.Bool(p / "close_holes");
        }
        // The limits are procedural.h's, the builder's own (one statement of them).
        if (doc_.Has(resolution)) {
            const ResolutionLimits* limits = ResolutionLimitsOf(shape.kind);
            shape.resolution = Resolution(resolution, limits->lowest, limits->highest,
                                          " for a " + type + " (omit it for the default " +
                                              std::to_string(limits->fallback) + ")");
        }
        return shape;
    }

    Transform ReadTransform(const JsonPointer& p) const {
        doc_.CheckObject(p, {"scale", "rotate_deg", "translate"});
        Transform t;
        // A zero or negative scale would collapse the object or turn it inside out.
        if (doc_.Has(p / "scale")) t.scale = PositiveTriple(p / "scale");
        if (doc_.Has(p / "rotate_deg")) t.rotate_deg = Vector(p / "rotate_deg");
        if (doc_.Has(p / "translate")) t.translate = Vector(p / "translate");
        return t;
    }

    double Eta(const JsonPointer& p, double fallback) const {
        if (!doc_.Has(p)) return fallback;
        return Checked(p, Range::kPositive);
    }

    void ReadMaterial(const JsonPointer& p, Object& object) const {
        doc_.At(p);
        const std::string type = Type(p, "translucent, lambert, swiss");
        if (type == "swiss") {
            TranslucentMaterial physical;
            object.swiss = ReadSwissMaterial(doc_, p, physical);
            CheckMedia(p, physical);
            object.translucent = physical;
            return;
        }
        if (type == "lambert") {
            doc_.CheckObject(p, {"type", "albedo"});
            object.lambert = LambertMaterial{Color(p / "albedo", Range::kUnit)};
            return;
        }
        TranslucentMaterial m;
        if (doc_.Has(p / "preset")) {
            doc_.CheckObject(p, {"type", "preset", "eta"});
            const MeasuredMaterial& row = PresetAt(doc_, p / "preset");
            // Jensen 2001 tabulates sigma_s' only: g = 0 and sigma_s = sigma_s'.
            for (std::size_t c = 0; c < 3; ++c) {
                m.channels[c].sigma_a = row.sigma_a[c];
                m.channels[c].sigma_s = row.sigma_s_prime[c];
                m.channels[c].g = 0.0;
            }
            m.SetEta(Eta(p / "eta", row.eta));
            m.origin = "preset " + std::string(row.name) + " [Jensen2001]";
        } else if (doc_.Has(p / "scatter_color")) {
            doc_.CheckObject(p, {"type", "scatter_color", "scatter_radius", "eta", "g", "model"});
            ReadArtistMaterial(p, m);
        } else {
            doc_.CheckObject(p, {"type", "mua", "mus", "g", "eta"});
            const Rgb mua = Color(p / "mua", Range::kNonNegative);
            const Rgb mus = Color(p / "mus", Range::kNonNegative);
            const Rgb g = doc_.Has(p / "g") ? Color(p / "g", Range::kAnisotropy) : Rgb{};
            for (std::size_t c = 0; c < 3; ++c) {
                m.channels[c].sigma_a = mua[c];
                m.channels[c].sigma_s = mus[c];
                m.channels[c].g = g[c];
            }
            m.SetEta(Eta(p / "eta", m.Eta()));
            m.origin = "coefficients";
        }
        CheckMedia(p, m);
        object.translucent = m;
    }

    // The one validation of a scene's medium (docs/design.md#one-medium): Medium's checks of
    // each channel, at the material's place in the file. The keys above were checked one by
    // one; this adds what only the whole medium shows (the documented range of sigma_a +
    // sigma_s, and of the index, which the file calls eta: n = eta, the outside being n = 1).
    void CheckMedia(const JsonPointer& p, const TranslucentMaterial& m) const {
        static constexpr const char* kChannel[] = {"R", "G", "B"};
        try {
            ValidateIndex("eta", m.Eta());
        } catch (const BadInput& e) {
            doc_.Fail(p, e.what());
        }
        for (std::size_t c = 0; c < 3; ++c) {
            try {
                m.channels[c].ValidateCoefficients();
            } catch (const BadInput& e) {
                doc_.Fail(p, std::string("channel ") + kChannel[c] + ": " + e.what());
            }
        }
    }

    // Scatter colour A (the total diffuse reflectance) and scatter radius l = 1 / sigma_t' (mm)
    // per channel, inverted through diffusion/artist_inversion.h for a semi-infinite medium.
    void ReadArtistMaterial(const JsonPointer& p, TranslucentMaterial& m) const {
        const Rgb color = Color(p / "scatter_color", Range::kOpenUnit);
        const Rgb radius = Color(p / "scatter_radius", Range::kPositive);
        const Rgb g = doc_.Has(p / "g") ? Color(p / "g", Range::kAnisotropy) : Rgb{};
        for (std::size_t c = 0; c < 3; ++c) m.channels[c].g = g[c];
        m.SetEta(Eta(p / "eta", m.Eta()));
        std::string model = kDefaultArtistModel;
        if (doc_.Has(p / "model")) {
            model = doc_.String(p / "model");
            if (FindModel(model) == nullptr)
                doc_.Fail(p / "model", "unknown diffusion model \"" + model + "\"");
        }
        static constexpr const char* kChannel[] = {"R", "G", "B"};
        for (std::size_t c = 0; c < 3; ++c) {
            ArtistSurface surface;
            surface.eta = m.Eta();
            surface.g = m.channels[c].g;
            const ArtistSolution solution =
                InvertArtistTarget(model, ArtistTarget{color[c], radius[c]}, surface);
            if (!solution.params)
                doc_.Fail(p / "scatter_color", std::string("no medium of model ") + model +
                                                   " has this colour in channel " + kChannel[c] +
                                                   ": " + solution.reason);
            m.channels[c].sigma_a = solution.params->sigma_a;
            m.channels[c].sigma_s = solution.params->sigma_s;
        }
        m.origin = "artist inversion (model " + model + ") of scatter_color " + json(color).dump() +
                   ", scatter_radius " + json(radius).dump();
    }

    const JsonDocument& doc_;
    fs::path base_dir_;
    bool check_files_;
};

ordered_json VectorJson(const Vec3& v) {
    return ordered_json::array({v.x, v.y, v.z});
}

ordered_json CameraJson(const Camera& c) {
    ordered_json j;
    const bool pinhole = c.projection == Projection::kPinhole;
    j["type"] = pinhole ? "pinhole" : "orthographic";
    j["position"] = VectorJson(c.position);
    j["look_at"] = VectorJson(c.look_at);
    j["up"] = VectorJson(c.up);
    if (pinhole) {
        j["fov_deg"] = c.fov_deg;
    } else {
        j["view_width"] = c.view_width;
    }
    j["width"] = c.width;
    j["height"] = c.height;
    return j;
}

ordered_json EnvironmentJson(const Environment& e) {
    ordered_json j;
    switch (e.kind) {
        case Environment::Kind::kNone:
            j["type"] = "none";
            return j;
        case Environment::Kind::kConstant:
            j["type"] = "constant";
            j["radiance"] = e.radiance;
            break;
        case Environment::Kind::kLatLong:
            j["type"] = "latlong";
            j["path"] = e.path;
            j["scale"] = e.scale;
            j["rotation_deg"] = e.rotation_deg;
            break;
    }
    j["upper_hemisphere_only"] = e.upper_hemisphere_only;
    j["up"] = VectorJson(e.up);
    return j;
}

ordered_json LightJson(const Light& l) {
    ordered_json j;
    switch (l.kind) {
        case Light::Kind::kSphere:
            j["type"] = "sphere";
            j["position"] = VectorJson(l.position);
            j["radius"] = l.radius;
            j["radiance"] = l.radiance;
            break;
        case Light::Kind::kQuad:
            j["type"] = "quad";
            j["corner"] = VectorJson(l.position);
            j["edge_u"] = VectorJson(l.edge_u);
            j["edge_v"] = VectorJson(l.edge_v);
            j["radiance"] = l.radiance;
            break;
        case Light::Kind::kDisc:
            j["type"] = "disc";
            j["position"] = VectorJson(l.position);
            j["radius"] = l.radius;
            j["normal"] = VectorJson(l.normal);
            j["radiance"] = l.radiance;
            break;
        case Light::Kind::kPoint:
            j["type"] = "point";
            j["position"] = VectorJson(l.position);
            j["intensity"] = l.intensity;
            break;
        case Light::Kind::kSpot:
            j["type"] = "spot";
            j["position"] = VectorJson(l.position);
            j["direction"] = VectorJson(l.direction);
            j["intensity"] = l.intensity;
            j["cone_half_angle_deg"] = l.cone_half_angle_deg;
            j["falloff_start_deg"] = l.falloff_start_deg;
            break;
        case Light::Kind::kDirectional:
            j["type"] = "directional";
            j["direction"] = VectorJson(l.direction);
            j["irradiance"] = l.irradiance;
            break;
    }
    return j;
}

ordered_json ShapeJson(const Shape& s) {
    ordered_json j;
    switch (s.kind) {
        case Shape::Kind::kSphere:
            j["type"] = "sphere";
            j["radius"] = s.radius;
            break;
        case Shape::Kind::kBox:
            j["type"] = "box";
            j["size"] = VectorJson(s.size);
            break;
        case Shape::Kind::kCylinder:
            j["type"] = "cylinder";
            j["radius"] = s.radius;
            j["height"] = s.height;
            break;
        case Shape::Kind::kTorus:
            j["type"] = "torus";
            j["radius"] = s.radius;
            j["minor_radius"] = s.minor_radius;
            break;
        case Shape::Kind::kDisc:
            j["type"] = "disc";
            j["radius"] = s.radius;
            j["thickness"] = s.height;
            break;
        case Shape::Kind::kMeshFile:
            j["type"] = "mesh";
            j["path"] = s.path;
            if (s.close_holes) j["close_holes"] = true;
            break;
    }
    const bool tessellated = s.kind != Shape::Kind::kBox && s.kind != Shape::Kind::kMeshFile;
    if (tessellated && s.resolution != 0) j["resolution"] = s.resolution;
    return j;
}

ordered_json TransformJson(const Transform& t) {
    return {{"scale", VectorJson(t.scale)},
            {"rotate_deg", VectorJson(t.rotate_deg)},
            {"translate", VectorJson(t.translate)}};
}

ordered_json SwissJson(const SwissSpec& s, double eta) {
    ordered_json m;
    m["type"] = "swiss";
    m["ior"] = eta;
    static constexpr const char* kLayers[] = {"top", "middle", "bottom"};
    for (std::size_t l = 0; l < 3; ++l) {
        const SwissLayerSpec& layer = s.layers[l];
        ordered_json& j = m[kLayers[l]];
        j["model"] = layer.model;
        if (layer.max_error) j["max_error"] = *layer.max_error;
        if (std::isfinite(layer.thickness)) j["thickness"] = layer.thickness;
        j["weight"] = layer.weight;
        j["front_weight"] = layer.front_weight;
        j["back_weight"] = layer.back_weight;
        j["mua"] = PerChannel(layer.media, &Medium::sigma_a);
        j["mus"] = PerChannel(layer.media, &Medium::sigma_s);
        j["g"] = PerChannel(layer.media, &Medium::g);
    }
    m["single_scattering"] = s.single_scattering;
    m["diffuse"] = {{"color", s.diffuse_color}, {"weight", s.diffuse_weight}};
    m["blend"] = s.blend_add ? "add" : "screen";
    m["specular"] = ordered_json::array();
    for (const PhongSpec& lobe : s.lobes) {
        m["specular"].push_back({{"color", lobe.color},
                                 {"weight", lobe.weight},
                                 {"exponent", lobe.exponent},
                                 {"ior", lobe.ior}});
        // Only when on: the canonical source (and cache key) of an untraced lobe is unchanged.
        if (lobe.traced) m["specular"].back()["traced"] = true;
    }
    m["layering"] = s.additive ? "additive" : "layered";
    return m;
}

ordered_json ObjectJson(const Object& o) {
    ordered_json j;
    j["name"] = o.name;
    j["shape"] = ShapeJson(o.shape);
    j["transform"] = TransformJson(o.transform);
    ordered_json m;
    if (o.swiss) {
        m = SwissJson(*o.swiss, o.translucent->Eta());
    } else if (o.translucent) {
        const TranslucentMaterial& t = *o.translucent;
        m["type"] = "translucent";
        m["mua"] = PerChannel(t.channels, &Medium::sigma_a);
        m["mus"] = PerChannel(t.channels, &Medium::sigma_s);
        m["g"] = PerChannel(t.channels, &Medium::g);
        m["eta"] = t.Eta();
        // Not the origin: a preset and its coefficients written out are the same medium and
        // render the same, so they share the source (and a cache key).
    } else if (o.lambert) {
        m["type"] = "lambert";
        m["albedo"] = o.lambert->albedo;
    }
    j["material"] = m;
    return j;
}

Scene ReadDocument(const JsonDocument& doc, const fs::path& base_dir, bool check_files,
                   const std::string& name) {
    Scene scene = SceneReader(doc, base_dir, check_files).Read();
    scene.name = name;
    scene.source = CanonicalSceneJson(scene);
    return scene;
}

}  // namespace

std::vector<BuiltInScene> BuiltInScenes() {
    std::vector<BuiltInScene> list;
    for (const BuiltInEntry& b : kBuiltIns) list.push_back({b.name, b.description});
    return list;
}

std::string DataDirectory() {
    const char* env = std::getenv("SSSVAL_DATA_DIR");
    if (env != nullptr && env[0] != '\0') return env;
    // An installed binary (cmake --install): PREFIX/bin/sssval reads PREFIX/share/sssval; a
    // binary in a build tree has no such folder beside it and reads the source tree's data/.
    std::error_code error;
    const fs::path exe = fs::read_symlink("/proc/self/exe", error);
    if (!error) {
        const fs::path installed = exe.parent_path().parent_path() / "share" / "sssval";
        if (fs::is_directory(installed / "scenes", error)) return installed.string();
    }
    return SSSVAL_DATA_DIR;
}

PlacedShape ReadPlacedShape(const JsonDocument& doc, const JsonPointer& at) {
    return SceneReader(doc, fs::path(doc.Name()).parent_path(), false).ReadPlaced(at);
}

nlohmann::ordered_json PlacedShapeJson(const PlacedShape& placed) {
    return {{"shape", ShapeJson(placed.shape)}, {"transform", TransformJson(placed.transform)}};
}

Scene ParseScene(std::string text, const std::string& name) {
    const JsonDocument doc = JsonDocument::Parse(std::move(text), name);
    return ReadDocument(doc, fs::path(name).parent_path(), false, name);
}

Scene ReadScene(const std::string& file_or_name) {
    std::error_code error;
    std::string path = file_or_name;
    if (!fs::exists(file_or_name, error)) {
        bool built_in = false;
        std::string names;
        for (const BuiltInEntry& b : kBuiltIns) {
            built_in = built_in || b.name == file_or_name;
            names += (names.empty() ? "" : ", ") + std::string(b.name);
        }
        if (!built_in)
            throw JsonInputError(
                file_or_name +
                ": no such scene file, and not a built-in scene (built-ins: " + names + ")");
        path = (fs::path(DataDirectory()) / "scenes" / (file_or_name + ".json")).string();
    }
    if (fs::is_directory(path, error))
        throw JsonInputError(path + ": is a directory, not a scene file");
    const JsonDocument doc = JsonDocument::Load(path);
    const fs::path base_dir = fs::absolute(fs::path(path), error).parent_path();
    return ReadDocument(doc, base_dir, true, file_or_name);
}

std::string CanonicalSceneJson(const Scene& scene) {
    ordered_json j;
    j["camera"] = CameraJson(scene.camera);
    j["environment"] = EnvironmentJson(scene.environment);
    j["lights"] = ordered_json::array();
    for (const Light& l : scene.lights) j["lights"].push_back(LightJson(l));
    j["objects"] = ordered_json::array();
    for (const Object& o : scene.objects) j["objects"].push_back(ObjectJson(o));
    return j.dump();
}

std::string SourceHash(std::string_view text) {
    return Fnv1a64Hex(text);
}

}  // namespace sssval::scene
