#pragma once
// Scene files: the JSON form of a Scene (scene.h) and the built-in scenes of data/scenes/.
//
// The schema is documented in data/scenes/README.md. In short (lengths mm, coefficients
// mm^-1, every colour a number or [r, g, b]; keys starting with '_' are comments, any other
// unknown key is an error):
//   {"camera": {"type": "pinhole", "position": [..], "look_at": [..], "up": [0, 1, 0],
//               "fov_deg": 40, "width": 256, "height": 256},      (or "orthographic", "view_width")
//    "environment": {"type": "constant", "radiance": 1} | {"type": "latlong", "path": "sky.exr",
//                    "scale": 1, "rotation_deg": 0}, plus "upper_hemisphere_only", "up",
//    "lights": [{"type": "sphere" | "quad" | "disc" | "point" | "directional", ...}],
//    "objects": [{"name": "..", "shape": {"type": "sphere", "radius": 10}, "transform": {..},
//                 "material": {"type": "translucent", "preset": "skin1"}}]}
//
// Every error is one line naming the file, the line and the key (core/json_locate.h):
//   "scene.json:12: key 'objects[0].material.g': must be in (-1, 1), got 1".
// Relative paths (meshes, environment maps) resolve against the scene file's directory.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/json_locate.h"
#include "scene/scene.h"

namespace sssval::scene {

/// Most objects one scene may hold (a bound on memory, not a physics limit).
inline constexpr std::size_t kMaxSceneObjects = 1000;
/// Most lights one scene may hold (a bound on memory, not a physics limit).
inline constexpr std::size_t kMaxSceneLights = 1000;
/// Largest camera width or height (pixels).
inline constexpr int kMaxCameraResolution = 16384;
// The tessellation limits of the procedural shapes ("resolution") are procedural.h's
// ResolutionLimits, which the reader enforces.
/// The diffusion model whose total reflectance the artist inversion of a "scatter_color"
/// material matches unless the material names another ("model"): the better dipole.
inline constexpr const char* kDefaultArtistModel = "bd";

/// A built-in scene: data/scenes/NAME.json.
struct BuiltInScene {
    std::string name;         ///< e.g. "skin-sphere"
    std::string description;  ///< one line, for `--list-scenes`
};

/// \brief The built-in scenes, in listing order.
std::vector<BuiltInScene> BuiltInScenes();

/// \brief The directory holding the built-in data: $SSSVAL_DATA_DIR when set and non-empty,
///        else PREFIX/share/sssval beside an installed PREFIX/bin/sssval, otherwise the
///        source tree's data/ (fixed at build time).
std::string DataDirectory();

/// \brief Parses a scene from JSON text. A pure function of its arguments (no file is read or
///        checked): name stands for the file in messages, and relative paths in the scene
///        resolve against name's directory (lexically).
/// \throw JsonInputError "NAME:LINE: key 'PATH': PROBLEM" for any malformed, unknown or
///        out-of-range value
Scene ParseScene(std::string text, const std::string& name);

/// \brief Reads a scene file, or the built-in scene of that name (BuiltInScenes()).
///        A path wins over a built-in name when both exist. Files the scene references
///        (meshes, environment maps) must exist.
/// \throw JsonInputError naming the file (and line and key) for an unreadable file, an
///        unknown built-in name, a bad value or a missing referenced file
Scene ReadScene(const std::string& file_or_name);

/// \brief The scene in canonical JSON (every key written, in schema order, materials as
///        coefficients without their origin, paths as resolved, numbers in shortest
///        round-trip form): what Scene::source holds. Independent of formatting, comments and
///        of how a material was given; ParseScene of this text gives the same scene.
std::string CanonicalSceneJson(const Scene& scene);

/// A shape and its transform, as an object of a scene file has them.
struct PlacedShape {
    Shape shape;
    Transform transform;
};

/// \brief The "shape" and (optional) "transform" members of the object at `at` of a JSON
///        document, by the scene-file schema (other members are the caller's to check):
///        geometry given outside a scene (an MC run on a
///        mesh, scene/mesh_run.h). Relative mesh paths resolve against the document's name.
/// \throw JsonInputError "NAME:LINE: key '...': PROBLEM"
PlacedShape ReadPlacedShape(const JsonDocument& doc, const JsonPointer& at);

/// \brief {"shape": ..., "transform": ...} in canonical form (ReadPlacedShape reads it back).
nlohmann::ordered_json PlacedShapeJson(const PlacedShape& placed);

/// \brief 16 lower-case hex digits of the FNV-1a 64-bit hash of text (the scene hash of
///        provenance headers: SourceHash(scene.source); the same hash as the MC cache's keys).
std::string SourceHash(std::string_view text);

}  // namespace sssval::scene
