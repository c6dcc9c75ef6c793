#pragma once
// The local thickness of a closed object at a surface point, for a swiss layer's
// "thickness": "auto" (docs/rendering.md#auto-thickness): how far the object extends behind the
// point along its inward normal -n.
//
// One ray along -n is what a slab's thickness is, and it is the answer whenever it meets the
// far side cleanly. But a single ray is fragile: it can leave through a crack between two
// triangles and miss (Embree traces in single precision), or meet its exit face at a grazing
// angle (|cos| < 0.1 with the face's normal), where a tiny move of the start point moves the
// hit far along the face. Then kThicknessRays - 1 further rays on a cone of half-angle
// kThicknessConeDeg about -n decide: the median of their usable (hit, not grazing) lengths, each
// projected on -n (L cos theta: a slab's thickness again); with none usable, the central hit
// if any, else infinite (taken as semi-infinite). All rays start at the point inside the object
// and count only faces they leave through (scene/embree_scene.h). A slab gives t, a sphere of
// radius R gives 2R exactly (the central chord), a box gives its height right up to its edges
// (the central ray ignores the sides the cone would see).

#include <cstdint>

#include "core/vec3.h"
#include "scene/embree_scene.h"

namespace sssval::scene {

inline constexpr int kThicknessRays = 7;
inline constexpr double kThicknessConeDeg = 10.0;

/// \brief The local thickness (mm) behind surface point x of outward unit normal n (see the
///        file comment); kInfinity when no ray meets a surface.
/// \param rays if given, incremented by the rays traced (1, or kThicknessRays)
double LocalThickness(const EmbreeScene& surfaces, const Vec3& x, const Vec3& n,
                      std::uint64_t* rays = nullptr);

}  // namespace sssval::scene
