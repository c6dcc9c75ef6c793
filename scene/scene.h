#pragma once
// What a scene is: a camera, lights and objects (docs/rendering.md sections 1-2). Plain values,
// resolved and validated by the scene reader (scene_file.h): every coefficient is in mm^-1,
// every length in mm, every colour an RGB triple of three independent channels. Both
// renderers (render/) read a Scene; neither parses anything.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/medium.h"
#include "core/vec3.h"
#include "scene/swiss_spec.h"

namespace sssval::scene {

using Rgb = std::array<double, 3>;  ///< per channel R, G, B

struct TriangleMesh;  // scene/triangle_mesh.h

enum class Projection { kPinhole, kOrthographic };

struct Camera {
    Projection projection = Projection::kPinhole;
    Vec3 position{0.0, 0.0, 10.0};
    Vec3 look_at{0.0, 0.0, 0.0};
    Vec3 up{0.0, 1.0, 0.0};
    double fov_deg = 40.0;     ///< pinhole: vertical field of view (degrees), in (0, 180)
    double view_width = 10.0;  ///< orthographic: width of the view (mm), > 0
    int width = 256;           ///< pixels, >= 1
    int height = 256;          ///< pixels, >= 1
};

/// The environment: radiance arriving from infinitely far in every direction.
struct Environment {
    enum class Kind { kNone, kConstant, kLatLong };
    Kind kind = Kind::kNone;
    Rgb radiance{0.0, 0.0, 0.0};  ///< constant: radiance (W sr^-1 mm^-2)
    std::string path;             ///< lat-long: an EXR image (resolved relative to the scene file)
    double scale = 1.0;           ///< lat-long: radiance multiplier
    double rotation_deg = 0.0;    ///< lat-long: rotation about the up axis (+y)
    /// Only the hemisphere dot(direction to the light, up) > 0 emits (a sky over a ground):
    /// the slab-reciprocity test (docs/rendering.md#2-mc-ground-truth, identity 2).
    bool upper_hemisphere_only = false;
    Vec3 up{0.0, 1.0, 0.0};
};

/// Lights other than the environment. Area lights emit radiance uniformly from one side
/// (quad, disc: the side the normal points to) or outward (sphere); delta lights (point, spot,
/// directional) both renderers reach by next-event estimation (the MC through the dielectric
/// boundary, docs/rendering.md#25-delta-lights). A spot is a point light times the cone factor
/// of scene/spot_cone.h (docs/rendering.md#spot-lights).
struct Light {
    enum class Kind { kSphere, kQuad, kDisc, kPoint, kDirectional, kSpot };
    Kind kind = Kind::kSphere;
    Rgb radiance{0.0, 0.0, 0.0};    ///< area lights: emitted radiance
    Rgb intensity{0.0, 0.0, 0.0};   ///< point: W sr^-1; spot: W sr^-1 on the axis
    Rgb irradiance{0.0, 0.0, 0.0};  ///< directional: W mm^-2 on a surface facing the light
    Vec3 position;                ///< sphere and disc centre, point and spot position, quad corner
    double radius = 0.0;          ///< sphere, disc
    Vec3 edge_u, edge_v;          ///< quad: corner + s edge_u + t edge_v, s, t in [0, 1]
    Vec3 normal{0.0, -1.0, 0.0};  ///< disc: emitting side; quad: normalize(edge_u x edge_v)
    /// directional: the direction the light travels; spot: the axis it points along (unit)
    Vec3 direction{0.0, -1.0, 0.0};
    double cone_half_angle_deg = 0.0;  ///< spot: the cone's total width from the axis, (0, 180]
    double falloff_start_deg = 0.0;    ///< spot: where the falloff starts, [0, cone_half_angle_deg]
    bool IsDelta() const {
        return kind == Kind::kPoint || kind == Kind::kDirectional || kind == Kind::kSpot;
    }
    /// A point or a spot light: a position and an intensity.
    bool IsPointLike() const { return kind == Kind::kPoint || kind == Kind::kSpot; }
};

/// A procedural shape or a mesh file, before its transform (procedural.h builds it).
struct Shape {
    enum class Kind { kMeshFile, kSphere, kBox, kCylinder, kTorus, kDisc };
    Kind kind = Kind::kSphere;
    std::string path;          ///< mesh file (OBJ, PLY, STL), resolved relative to the scene file
    bool close_holes = false;  ///< mesh file: fill its boundary loops (hole_filling.h)
    /// Mesh file: its mesh (holes closed when asked), read once by LoadMeshFiles
    /// (procedural.h) so that every later BuildShape uses it; null: BuildShape reads the file.
    std::shared_ptr<const TriangleMesh> mesh;
    double radius = 1.0;         ///< sphere, cylinder, disc; torus: major radius (mm)
    double minor_radius = 0.25;  ///< torus: tube radius (mm)
    double height = 1.0;         ///< cylinder: length along +-y/2; disc: thickness (mm)
    Vec3 size{1.0, 1.0, 1.0};    ///< box: full extents along x, y, z (mm), centred
    /// Tessellation: 0 = not given, the shape's default; otherwise within the shape's
    /// procedural.h ResolutionLimits (a scene file omits the key for the default: 0 there is
    /// refused with the range).
    int resolution = 0;
};

/// Object placement: scale, then rotate about x, then y, then z (degrees), then translate.
struct Transform {
    Vec3 scale{1.0, 1.0, 1.0};
    Vec3 rotate_deg{0.0, 0.0, 0.0};
    Vec3 translate{0.0, 0.0, 0.0};
};

/// A homogeneous translucent medium behind a smooth dielectric boundary: one Medium per channel
/// (core/medium.h), validated once, by the scene reader (scene_file.h). The boundary is shared,
/// so the three channels' index n is the same: the object's absolute index, which is also its
/// eta = n_object / n_outside, the outside being n = 1.
struct TranslucentMaterial {
    static constexpr double kDefaultEta = 1.3;
    ChannelMedia channels{Medium{0.0, 0.0, 0.0, kDefaultEta}, Medium{0.0, 0.0, 0.0, kDefaultEta},
                          Medium{0.0, 0.0, 0.0, kDefaultEta}};
    std::string origin;  ///< how it was given: "coefficients", "preset skin1", "artist ..."

    /// n_object / n_outside (the outside is n = 1): the channels' common n.
    double Eta() const { return channels[0].n; }
    void SetEta(double eta) {
        for (Medium& m : channels) m.n = eta;
    }
};

/// An opaque Lambertian reflector (floors, walls).
struct LambertMaterial {
    Rgb albedo{0.5, 0.5, 0.5};  ///< in [0, 1]
};

struct Object {
    std::string name;
    Shape shape;
    Transform transform;
    std::optional<TranslucentMaterial> translucent;  ///< exactly one of the two is set
    std::optional<LambertMaterial> lambert;
    /// The S(wi)SS material (swiss_spec.h) when the scene gives one; `translucent` then holds
    /// its top layer's medium (what the MC renders).
    std::optional<SwissSpec> swiss;
};

struct Scene {
    std::string name;    ///< built-in name or file path
    std::string source;  ///< the resolved scene as JSON text (provenance, cache keys)
    Camera camera;
    Environment environment;
    std::vector<Light> lights;
    std::vector<Object> objects;

    bool HasDeltaLights() const {
        for (const Light& l : lights)
            if (l.IsDelta()) return true;
        return false;
    }
};

}  // namespace sssval::scene
