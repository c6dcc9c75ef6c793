#include "render/irradiance_octree.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/errors.h"

namespace sssval::render {
namespace {

constexpr std::uint32_t kLeafPoints = 8;
constexpr int kMaxDepth = 64;

// Rec. 709 luminance of a linear RGB triple (the weight of the centroid).
double Luminance(const std::array<double, 3>& e) {
    return 0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2];
}

}  // namespace

IrradianceOctree::IrradianceOctree(const std::vector<IlluminationPoint>& points) {
    if (points.size() >= std::numeric_limits<std::uint32_t>::max() / 2)
        throw BadInput("irradiance octree: too many points");
    if (points.empty()) return;
    std::vector<std::uint32_t> order(points.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    nodes_.reserve(2 * points.size() / kLeafPoints + 1);
    points_.reserve(points.size());
    nodes_.emplace_back();
    Build(order, 0, static_cast<std::uint32_t>(order.size()), 0, 0, points);
}

void IrradianceOctree::Build(std::vector<std::uint32_t>& order, std::uint32_t begin,
                             std::uint32_t end, int depth, std::uint32_t slot,
                             const std::vector<IlluminationPoint>& source) {
    Node node;
    const double inf = std::numeric_limits<double>::infinity();
    node.lo = {inf, inf, inf};
    node.hi = {-inf, -inf, -inf};
    // Centroid sums per side (0 front, 1 back): luminance-weighted and area-weighted.
    Vec3 weighted[2] = {}, by_area[2] = {};
    double weight[2] = {0.0, 0.0}, area[2] = {0.0, 0.0};
    // For the directional layers, per side: the normals weighted as the centroid (and by area),
    // and per channel the refracted directions weighted by A_i E_t,c,i.
    Vec3 normals[2] = {}, normals_by_area[2] = {}, directions[2][3] = {};
    for (std::uint32_t k = begin; k < end; ++k) {
        const IlluminationPoint& p = source[order[k]];
        node.lo = {std::min(node.lo.x, p.position.x), std::min(node.lo.y, p.position.y),
                   std::min(node.lo.z, p.position.z)};
        node.hi = {std::max(node.hi.x, p.position.x), std::max(node.hi.y, p.position.y),
                   std::max(node.hi.z, p.position.z)};
        node.area += p.area;
        auto& side = p.front ? node.front : node.back;
        for (int c = 0; c < 3; ++c) side[c] += p.area * p.irradiance[c];
        const double w = std::max(0.0, Luminance(p.irradiance)) * p.area;
        const int s = p.front ? 0 : 1;
        weighted[s] = weighted[s] + w * p.position;
        by_area[s] = by_area[s] + p.area * p.position;
        weight[s] += w;
        area[s] += p.area;
        normals[s] = normals[s] + w * p.normal;
        normals_by_area[s] = normals_by_area[s] + p.area * p.normal;
        for (int c = 0; c < 3; ++c)
            directions[s][c] = directions[s][c] + (p.area * p.irradiance[c]) * p.direction[c];
    }
    auto centroid = [](const Vec3& wp, double w, const Vec3& ap, double a) {
        return w > 0.0 ? (1.0 / w) * wp : (1.0 / a) * ap;
    };
    node.has_front = area[0] > 0.0;
    node.has_back = area[1] > 0.0;
    // A side's mean normal where its light entered (weighted as its centroid: by area where it
    // is dark), and its mean directions (the refracted normal where a channel is dark); a side
    // whose normals cancel (both faces of a thin part in one node) takes its first point's.
    auto geometry = [&](int s, const Vec3& position, const IlluminationPoint& first) {
        ClusterGeometry g{};
        g.position = position;
        const bool lit = weight[s] > 0.0;
        const Vec3& sum = lit ? normals[s] : normals_by_area[s];
        const double length = Length(sum);
        g.normal =
            length > 1e-9 * (lit ? weight[s] : area[s]) ? (1.0 / length) * sum : first.normal;
        for (int c = 0; c < 3; ++c) {
            const double l = Length(directions[s][c]);
            g.direction[c] = l > 0.0 ? (1.0 / l) * directions[s][c] : -g.normal;
        }
        return g;
    };
    const IlluminationPoint* first[2] = {nullptr, nullptr};
    for (std::uint32_t k = begin; k < end; ++k) {
        const IlluminationPoint& p = source[order[k]];
        const int s = p.front ? 0 : 1;
        if (!first[s]) first[s] = &p;
    }
    if (node.has_front)
        node.front_geometry =
            geometry(0, centroid(weighted[0], weight[0], by_area[0], area[0]), *first[0]);
    if (node.has_back)
        node.back_geometry =
            geometry(1, centroid(weighted[1], weight[1], by_area[1], area[1]), *first[1]);
    node.centroid = centroid(weighted[0] + weighted[1], weight[0] + weight[1],
                             by_area[0] + by_area[1], area[0] + area[1]);

    const bool coincide =
        node.lo.x == node.hi.x && node.lo.y == node.hi.y && node.lo.z == node.hi.z;
    if (end - begin <= kLeafPoints || coincide || depth >= kMaxDepth) {
        node.begin = static_cast<std::uint32_t>(points_.size());
        for (std::uint32_t k = begin; k < end; ++k) {
            const IlluminationPoint& p = source[order[k]];
            Point q;
            q.geometry = {p.position, p.normal, p.direction};
            q.front_tag = p.front;
            q.area = p.area;
            auto& side = p.front ? q.front : q.back;
            for (int c = 0; c < 3; ++c) side[c] = p.area * p.irradiance[c];
            points_.push_back(q);
        }
        node.end = static_cast<std::uint32_t>(points_.size());
        nodes_[slot] = node;
        return;
    }
    // Partition into octants about the box centre (stable: keeps the input order).
    const Vec3 mid = 0.5 * (node.lo + node.hi);
    auto octant = [&](std::uint32_t i) {
        const Vec3& p = source[i].position;
        return (p.x > mid.x ? 1 : 0) | (p.y > mid.y ? 2 : 0) | (p.z > mid.z ? 4 : 0);
    };
    std::array<std::uint32_t, 9> bounds{};
    std::vector<std::uint32_t> sorted;
    sorted.reserve(end - begin);
    for (int o = 0; o < 8; ++o) {
        bounds[o] = begin + static_cast<std::uint32_t>(sorted.size());
        for (std::uint32_t k = begin; k < end; ++k)
            if (octant(order[k]) == o) sorted.push_back(order[k]);
    }
    bounds[8] = end;
    std::copy(sorted.begin(), sorted.end(), order.begin() + begin);
    // The children's slots are reserved together (consecutive), then each is built depth first.
    std::array<std::uint32_t, 8> ranges_begin{}, ranges_end{};
    std::uint32_t count = 0;
    for (int o = 0; o < 8; ++o)
        if (bounds[o + 1] > bounds[o]) {
            ranges_begin[count] = bounds[o];
            ranges_end[count] = bounds[o + 1];
            ++count;
        }
    node.first_child = static_cast<std::uint32_t>(nodes_.size());
    node.children = count;
    nodes_.resize(nodes_.size() + count);
    nodes_[slot] = node;
    for (std::uint32_t c = 0; c < count; ++c)
        Build(order, ranges_begin[c], ranges_end[c], depth + 1, node.first_child + c, source);
}

}  // namespace sssval::render
