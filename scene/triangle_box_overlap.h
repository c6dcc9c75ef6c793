#pragma once
// Whether a triangle and an axis-aligned box overlap, by the separating axis theorem over the
// 13 candidate axes: the box's 3 axes, the triangle's normal, and the 9 cross products of the
// box axes with the triangle's edges [AM2001]. Used to mark the cells a triangle passes through
// (clearance_grid.h); the caller widens the box by a hair so that rounding can only add cells.
//
// References: [AM2001] T. Akenine-Moller, "Fast 3D Triangle-Box Overlap Testing", Journal of
// Graphics Tools 6(1), 2001.

#include <algorithm>
#include <cmath>

#include "core/vec3.h"

namespace sssval::scene {

/// \brief True when triangle (a, b, c) and the box centre +- half overlap (touching counts).
inline bool TriangleOverlapsBox(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& centre,
                                const Vec3& half) {
    const Vec3 v[3] = {a - centre, b - centre, c - centre};
    const double h[3] = {half.x, half.y, half.z};
    auto coord = [](const Vec3& p, int k) { return k == 0 ? p.x : (k == 1 ? p.y : p.z); };
    // The box's axes: the triangle's extent against the box's.
    for (int k = 0; k < 3; ++k) {
        const double lo = std::min({coord(v[0], k), coord(v[1], k), coord(v[2], k)});
        const double hi = std::max({coord(v[0], k), coord(v[1], k), coord(v[2], k)});
        if (lo > h[k] || hi < -h[k]) return false;
    }
    // Axis u: the triangle's projection interval against the box's radius sum |u_k| h_k.
    auto separated = [&](const Vec3& u) {
        const double p0 = Dot(u, v[0]), p1 = Dot(u, v[1]), p2 = Dot(u, v[2]);
        const double r = std::fabs(u.x) * h[0] + std::fabs(u.y) * h[1] + std::fabs(u.z) * h[2];
        return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
    };
    const Vec3 e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
    const Vec3 normal{e[0].y * e[1].z - e[0].z * e[1].y, e[0].z * e[1].x - e[0].x * e[1].z,
                      e[0].x * e[1].y - e[0].y * e[1].x};
    if (separated(normal)) return false;
    for (const Vec3& edge : e) {
        // Box axis x, y, z crossed with the edge.
        if (separated({0.0, -edge.z, edge.y})) return false;
        if (separated({edge.z, 0.0, -edge.x})) return false;
        if (separated({-edge.y, edge.x, 0.0})) return false;
    }
    return true;
}

}  // namespace sssval::scene
