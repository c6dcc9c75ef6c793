#pragma once
// Closing the holes of a scanned mesh (issue 25 part 4): `"close_holes": true` on a mesh shape,
// `sssval mc --mesh FILE --close-holes`. Each boundary loop of the surface is filled by CGAL's
// triangulate_refine_and_fair_hole (Liepa 2003, "Filling holes in meshes": a minimum-area
// triangulation of the loop, refined to the density of the surrounding triangles and faired,
// so that the patch continues the surface smoothly instead of capping it flat). The result
// must then pass the closed-mesh validation like any mesh (mesh_validation.h).
//
// Deterministic: CGAL's hole filling draws no random numbers, so the same file gives the same
// patch, bitwise. The patch is a guess at the missing surface, not a measurement of it: the
// report says how much surface was guessed (area added), so a user can judge whether the light
// transport through it matters for the result.

#include <cstddef>

#include "scene/triangle_mesh.h"

namespace sssval::scene {

struct HoleFilling {
    std::size_t holes = 0;            ///< boundary loops closed
    std::size_t triangles_added = 0;  ///< triangles of the patches
    double area_added = 0.0;          ///< total patch area (mm^2)
    double area_before = 0.0;         ///< the open surface's area (mm^2), for scale
};

/// \brief Closes every hole of mesh in place and says what it added; a closed mesh is left
///        unchanged (holes 0).
/// \throw BadInput "NAME: cannot close its holes: REASON" when the triangles are not an
///        oriented 2-manifold with boundary (an edge of three triangles, two triangles that
///        disagree on orientation), or CGAL cannot triangulate a hole
HoleFilling CloseHoles(TriangleMesh& mesh);

}  // namespace sssval::scene
