#pragma once
// Hierarchical integration of the illumination map [Jensen & Buhler 2002, "A rapid
// hierarchical rendering technique for translucent materials", SIGGRAPH;
// docs/rendering.md#3-diffusion-pipeline]: an octree over the points whose node n holds, separately
// for the front- and the back-tagged points, the summed area A and the summed A_i E_t,i per
// channel, and a centroid (the points weighted by luminance(E_t,i) A_i; by A_i when they are dark):
// p_n of all its points, p_f of its front and p_b of its back points; and the bounding box. At a
// shading point x_o a node stands for all its points when x_o lies outside its box and
// A_n / |x_o - p_n|^2 < epsilon (A_n the node's total area); otherwise its children are
// visited, and a leaf (<= 8 points) sums its points one by one. epsilon = 0 is the brute-force
// double sum. One traversal gives the front and the back sums together:
//   M_f(x_o) = sum over accepted clusters of Rd(|x_o - p_f|) (sum over its front points of
//   A_i E_t,i), likewise M_b with p_b
// (the side's own centroid: a node straddling the front/back divide would otherwise place its
// back light at the front's centroid; a point: its own distance for its own side).
//
// A directional layer (dirpole, docs/rendering.md#directional-layers-dirpole) also needs where
// each side's light entered and in which direction: every side of a node carries its centroid,
// its mean normal weighted as the centroid (luminance(E_t,i) A_i; by A_i when dark) and per
// channel the irradiance-weighted mean refracted direction sum A_i E_t,c,i w_c,i / |...| (a
// point: its own; ClusterGeometry), so that a far cluster is evaluated as one entry point of the
// mean geometry and light. The radial layers never read it.
//
// Splitting: a node's box is cut at its centre into eight octants; a node of <= 8 points, or
// whose points all coincide, or at depth 64, is a leaf. Deterministic: the tree depends only on
// the points and their order.

#include <array>
#include <cstdint>
#include <vector>

#include "render/illumination_map.h"

namespace sssval::render {

/// Where one side of a cluster (or one point) takes its light in, for the directional layers.
struct ClusterGeometry {
    Vec3 position;  ///< the side's centroid p_f or p_b (a point: its position)
    Vec3 normal;  ///< the side's mean outward normal, weighted as p_f, p_b; unit (a point: its own)
    /// Per channel the side's E_t-weighted mean refracted direction, unit (a point: its own)
    std::array<Vec3, 3> direction;
};

/// What a traversal hands the caller for each node or point it accepts.
struct ClusterSum {
    double front_distance, back_distance;  ///< |x_o - p_f|, |x_o - p_b| (mm)
    std::array<double, 3> front, back;     ///< sums of A_i E_t,i (W) per channel
    bool has_front, has_back;              ///< whether the cluster holds front / back points
    double area;                           ///< sum of A_i (mm^2), both sides
    /// Each side's geometry (a point: both its own); valid during the visit
    const ClusterGeometry *front_geometry, *back_geometry;
};

class IrradianceOctree {
  public:
    explicit IrradianceOctree(const std::vector<IlluminationPoint>& points);

    /// \brief Calls visit(const ClusterSum&) for every cluster that stands for points at x_o.
    /// \return nodes visited (inner and leaf nodes opened or accepted)
    template <class Visit>
    std::uint64_t Traverse(const Vec3& x_o, double epsilon, Visit&& visit) const;

    std::size_t Nodes() const { return nodes_.size(); }
    std::size_t Points() const { return points_.size(); }

  private:
    struct Node {
        Vec3 lo, hi;    ///< bounding box of its points
        Vec3 centroid;  ///< of all its points (see the file comment)
        ClusterGeometry front_geometry{}, back_geometry{};  ///< positions: p_f, p_b
        bool has_front = false, has_back = false;
        double area = 0.0;
        std::array<double, 3> front{}, back{};
        std::uint32_t first_child = 0;     ///< inner: index of the first of its children
        std::uint32_t children = 0;        ///< inner: number of children (consecutive); leaf: 0
        std::uint32_t begin = 0, end = 0;  ///< leaf: its points [begin, end) in points_
    };
    struct Point {
        ClusterGeometry geometry;               ///< its position, normal and directions
        std::array<double, 3> front{}, back{};  ///< A_i E_t,i on the side of its tag, 0 else
        bool front_tag = false;
        double area = 0.0;
    };

    /// Builds the node of points order[begin, end) into nodes_[slot] (already allocated).
    void Build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end, int depth,
               std::uint32_t slot, const std::vector<IlluminationPoint>& source);

    std::vector<Node> nodes_;
    std::vector<Point> points_;  ///< in leaf order
};

template <class Visit>
std::uint64_t IrradianceOctree::Traverse(const Vec3& x_o, double epsilon, Visit&& visit) const {
    if (nodes_.empty()) return 0;
    std::uint64_t visited = 0;
    std::uint32_t stack[64 * 8 + 8];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& n = nodes_[stack[--top]];
        ++visited;
        const bool outside = x_o.x < n.lo.x || x_o.x > n.hi.x || x_o.y < n.lo.y || x_o.y > n.hi.y ||
                             x_o.z < n.lo.z || x_o.z > n.hi.z;
        if (outside && epsilon > 0.0) {
            const Vec3 v = x_o - n.centroid;
            const double d2 = Dot(v, v);
            if (n.area < epsilon * d2) {
                visit(ClusterSum{Length(x_o - n.front_geometry.position),
                                 Length(x_o - n.back_geometry.position), n.front, n.back,
                                 n.has_front, n.has_back, n.area, &n.front_geometry,
                                 &n.back_geometry});
                continue;
            }
        }
        if (n.children == 0) {
            for (std::uint32_t i = n.begin; i < n.end; ++i) {
                const Point& p = points_[i];
                const double d = Length(x_o - p.geometry.position);
                visit(ClusterSum{d, d, p.front, p.back, p.front_tag, !p.front_tag, p.area,
                                 &p.geometry, &p.geometry});
            }
            continue;
        }
        for (std::uint32_t c = 0; c < n.children; ++c) stack[top++] = n.first_child + c;
    }
    return visited;
}

}  // namespace sssval::render
