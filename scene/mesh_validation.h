#pragma once
// The closed-mesh contract of a translucent object (docs/rendering.md#1-scene-conventions): a mesh
// that is not closed has no inside, and one wound inconsistently has no outward normal. Checked in
// time linear in the mesh size (one hash of the directed edges).

#include "core/errors.h"
#include "scene/triangle_mesh.h"

namespace sssval::scene {

/// Twice the area below which a triangle counts as degenerate, relative to the square of its
/// longest edge (i.e. the sine of its largest angle times its shorter edge ratio): a sliver this
/// thin has no reliable normal in double precision.
inline constexpr double kDegenerateRelativeArea = 1e-12;

/// \brief Checks, in this order: at least one triangle; every vertex finite; every index in
///        range; no degenerate triangle (a repeated index, or twice its area <=
///        kDegenerateRelativeArea x its longest edge squared); every directed edge (a, b) used by
///        exactly one triangle (a second use is a duplicated triangle, a non-manifold edge or a
///        flipped neighbour) and its reverse (b, a) by exactly one other (closed, 2-manifold,
///        consistently oriented); signed volume > 0 (outward, counter-clockwise seen from
///        outside). Vertices and triangles are numbered from 0 in the messages.
/// \throw BadInput "<mesh name>: <what>: <where>", one line, naming the first bad
///        triangle or edge, e.g. "bunny.obj: open mesh: edge (12, 40) of triangle 7 has no
///        opposite triangle"
void ValidateClosedMesh(const TriangleMesh& mesh);

/// \brief The signed volume of a closed mesh (mm^3), positive when outward oriented: the sum of
/// the tetrahedra (o, a, b, c) / 6 over the triangles, o the first vertex [divergence theorem].
double SignedVolume(const TriangleMesh& mesh);

/// \brief The generalized winding number of a closed mesh about point p: the sum over the
/// triangles of their signed solid angles seen from p (Van Oosterom & Strackee) / 4 pi. For a
/// validated (closed, outward) mesh it is 1 inside and 0 outside, up to rounding, with no
/// special case for rays through edges or vertices (there are no rays); points on the surface
/// give about 1/2. Time linear in the mesh size.
double WindingNumber(const TriangleMesh& mesh, const Vec3& p);

/// \brief Whether p lies inside a validated closed mesh: WindingNumber(mesh, p) > 1/2.
inline bool InsideClosedMesh(const TriangleMesh& mesh, const Vec3& p) {
    return WindingNumber(mesh, p) > 0.5;
}

}  // namespace sssval::scene
