#pragma once
// A conservative distance field of a triangle mesh: for every cell of a grid over the mesh's
// bounding box, a lower bound on the distance from any point of the cell to the surface. The
// mesh geometry (mesh_geometry.h) uses it to skip the ray query of a collision step whose free
// path ends before any face could be reached; the answer is then the one the query would give,
// so the shortcut changes speed only, never a result.
//
// Construction, linear in the mesh and the grid:
//   1. cells of side h_x, h_y, h_z, as cubic as the box allows (about 2^20 cells in all, at
//      most 2048 per axis);
//   2. "surface cells": every cell some triangle passes through (triangle_box_overlap.h,
//      each cell widened by a hair);
//   3. D(c) = the Euclidean distance between the centre of c and the nearest centre of a
//      surface cell, by the separable exact distance transform of Felzenszwalb & Huttenlocher
//      (three 1-D lower-envelope passes) [FH2012];
//   4. clearance(c) = D(c) - |(h_x, h_y, h_z)| (a point of c and a point of a surface cell are
//      each within half a diagonal of their centres), less a rounding margin, floored to a
//      multiple of h_min / 2 and stored in one byte (capped at 127.5 h_min): 1 MiB in all, small
//      enough to stay in cache (measured: 2^18 to 2^23 cells run at about the same speed, the finer
//      grids skipping more queries but missing the cache more).
// Every point of the surface lies in a surface cell, so this is a lower bound on the distance
// from any point of c to the surface.
//
// References: [FH2012] P. F. Felzenszwalb, D. P. Huttenlocher, "Distance Transforms of
// Sampled Functions", Theory of Computing 8 (2012) 415-428.

#include <cstdint>
#include <vector>

#include "scene/triangle_mesh.h"

namespace sssval::scene {

class ClearanceGrid {
  public:
    /// About this many cells in all.
    static constexpr double kTargetCells = 1048576.0;  // 2^20
    static constexpr int kMaxCellsPerAxis = 2048;

    /// \brief The grid of a mesh with at least one triangle, indices in range.
    explicit ClearanceGrid(const TriangleMesh& mesh);

    /// \brief A lower bound on the distance from p to the mesh's surface (mm); 0 outside the
    /// grid.
    double Clearance(const Vec3& p) const {
        const double fx = (p.x - lo_.x) * inv_h_.x;
        const double fy = (p.y - lo_.y) * inv_h_.y;
        const double fz = (p.z - lo_.z) * inv_h_.z;
        if (!(fx >= 0.0 && fy >= 0.0 && fz >= 0.0 && fx < nx_f_ && fy < ny_f_ && fz < nz_f_))
            return 0.0;
        const auto ix = static_cast<std::size_t>(fx), iy = static_cast<std::size_t>(fy),
                   iz = static_cast<std::size_t>(fz);
        return unit_ * q_[(iz * ny_ + iy) * nx_ + ix];
    }

    /// \brief Whether the segment from p to p + length d (d a unit vector) certainly meets no
    /// face: it lies within the clearance of p or of its end, or is covered by the two balls
    /// together (both centres are on the segment).
    bool SegmentIsClear(const Vec3& p, const Vec3& d, double length) const {
        const double from_start = Clearance(p);
        if (length < from_start) return true;
        if (!(from_start > 0.0)) return false;
        return length < from_start + Clearance(p + length * d);
    }

    std::size_t CellsX() const { return nx_; }
    std::size_t CellsY() const { return ny_; }
    std::size_t CellsZ() const { return nz_; }

  private:
    Vec3 lo_, inv_h_;
    double unit_ = 0.0;                            ///< h_min / 2
    double nx_f_ = 1.0, ny_f_ = 1.0, nz_f_ = 1.0;  ///< the cell counts as doubles
    std::size_t nx_ = 1, ny_ = 1, nz_ = 1;
    std::vector<std::uint8_t> q_;  ///< clearance in units of unit_, floored, <= 255
};

}  // namespace sssval::scene
