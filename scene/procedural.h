#pragma once
// Shapes as closed triangle meshes (docs/rendering.md#1-scene-conventions): every procedural mesh
// is watertight (vertices shared between neighbouring triangles, never duplicated along a seam),
// consistently wound counter-clockwise seen from outside, with positive signed volume, so that it
// passes ValidateClosedMesh (mesh_validation.h). Mesh files go through the OBJ loader
// (obj_loader.h) and are validated by whoever needs a closed mesh, not here.
//
// Shapes, before their transform (all centred on the origin; scene.h's Shape):
//   sphere    radius; an icosahedron whose faces are cut into n x n triangles (n = resolution,
//             default 22: 20 n^2 = 9,680 triangles, the vertices projected onto the sphere; the
//             largest distance of a flat triangle from the sphere is then about 2e-4 radius)
//   box       size (full extents along x, y, z); 12 triangles (resolution unused: flat faces
//             are exact with two triangles each)
//   cylinder  radius, height along y in [-height/2, height/2], both ends capped; n = resolution
//             segments around (default 128: 4 n = 512 triangles)
//   disc      a thin capped cylinder of thickness `height` along y (same tessellation)
//   torus     major radius `radius` in the x-z plane, tube radius `minor_radius` (< radius);
//             n = resolution segments around y (default 96) and n / 2 around the tube
//             (96 x 48 x 2 = 9,216 triangles)
//
// The transform (scene.h's Transform) is applied to the vertices as
//   p' = T + Rz Ry Rx (S p),  i.e. scale, then rotate about x, then y, then z (degrees,
// right-handed), then translate. A mirroring scale (an odd number of negative factors) flips
// the winding of every triangle so that the mesh stays outward oriented.

#include "core/errors.h"
#include "scene/scene.h"
#include "scene/triangle_mesh.h"

namespace sssval::scene {

/// The tessellation limits of a shape, stated once: the scene reader (scene_file.cpp) refuses a
/// "resolution" outside [lowest, highest] naming FILE:LINE and the key, BuildShape a
/// Shape::resolution outside them naming the field. Shape::resolution = 0 means "not given"
/// and selects `fallback`; a scene file omits the key for that (0 is not a tessellation).
struct ResolutionLimits {
    int fallback;  ///< the default tessellation
    int lowest;    ///< the coarsest closed mesh of the shape
    int highest;   ///< the finest the renderers are meant to hold (triangles, see below)
};
/// Sphere: 20 n^2 triangles, from the icosahedron (n = 1) to 5,242,880 (n = 512).
inline constexpr ResolutionLimits kSphereResolution = {22, 1, 512};
/// Cylinder and disc: 4 n triangles, 12 to 16,384.
inline constexpr ResolutionLimits kCylinderResolution = {128, 3, 4096};
/// Torus: 2 n (n / 2) triangles (n / 2 rounded down around the tube), 36 to 4,194,304.
inline constexpr ResolutionLimits kTorusResolution = {96, 6, 2048};
inline constexpr int kDefaultSphereResolution = kSphereResolution.fallback;
inline constexpr int kDefaultCylinderResolution = kCylinderResolution.fallback;
inline constexpr int kDefaultTorusResolution = kTorusResolution.fallback;

/// \brief The limits of a tessellated shape kind (sphere, cylinder, disc, torus); nullptr for a
///        box or a mesh file, which take no resolution.
const ResolutionLimits* ResolutionLimitsOf(Shape::Kind kind);

/// \brief The shape's mesh, transformed into scene coordinates.
/// \throw BadInput naming the field ("shape.radius = -1: must be finite and > 0",
///        "transform.scale.x = 0: ...") or the mesh file (obj_loader.h's messages)
TriangleMesh BuildShape(const Shape& shape, const Transform& transform);

/// \brief Reads every mesh file of the scene once, closing its holes where the shape asks, into
///        its shape (Shape::mesh), so that the renderers, the export and the report all use
///        that one mesh instead of reading and repairing the file again.
/// \return a line per shape with close_holes: "objects[I] 'NAME': closed ..." or "...: the
///         mesh has no hole"
/// \throw BadInput "objects[I] 'NAME': " and the loader's message
std::vector<std::string> LoadMeshFiles(Scene& scene);

/// \brief The point p moved by `transform` (scale, rotate x, y, z, translate).
Vec3 ApplyTransform(const Transform& transform, const Vec3& p);

}  // namespace sssval::scene
