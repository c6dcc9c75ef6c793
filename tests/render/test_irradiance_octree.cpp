// The irradiance octree (render/irradiance_octree.h) against the plain double sum: equal at
// epsilon = 0, converging as epsilon falls, front + back = the whole.
#include <catch2/catch.hpp>
#include <cmath>

#include "mc/rng.h"
#include "render/irradiance_octree.h"

namespace sssval::render {
namespace {

// Points on a wavy sheet (a surface-like set), half of them tagged front, E_t varying.
std::vector<IlluminationPoint> SheetPoints(int n) {
    std::vector<IlluminationPoint> points;
    mc::PhotonRng rng(7, 0);
    for (int i = 0; i < n; ++i) {
        IlluminationPoint p;
        const double x = 20.0 * rng.Uniform() - 10.0, z = 20.0 * rng.Uniform() - 10.0;
        p.position = {x, 0.5 * std::sin(x) * std::cos(0.5 * z), z};
        p.normal = {0.0, 1.0, 0.0};
        p.area = 400.0 / n;
        p.front = x + 0.3 * z > 0.0;
        p.irradiance = {1.0 + 0.5 * std::sin(z), 0.5, 1.0 + 0.5 * std::cos(0.7 * x)};
        points.push_back(p);
    }
    return points;
}

double Rd(double r) {
    return std::exp(-r) / (r + 0.05);
}

// Front and back sums by the tree at x.
std::array<double, 6> TreeSum(const IrradianceOctree& tree, const Vec3& x, double epsilon) {
    std::array<double, 6> s{};
    tree.Traverse(x, epsilon, [&](const ClusterSum& c) {
        for (int k = 0; k < 3; ++k) {
            if (c.has_front) s[k] += Rd(c.front_distance) * c.front[k];
            if (c.has_back) s[3 + k] += Rd(c.back_distance) * c.back[k];
        }
    });
    return s;
}

}  // namespace

TEST_CASE("octree: epsilon 0 equals the plain double sum", "[octree]") {
    const auto points = SheetPoints(20000);
    const IrradianceOctree tree(points);
    CHECK(tree.Points() == points.size());
    const Vec3 shading[] = {{0.1, 0.2, -0.3}, {9.0, 0.0, 9.0}, {-5.0, 1.0, 2.0}};
    for (const Vec3& x : shading) {
        std::array<double, 6> plain{};
        for (const IlluminationPoint& p : points)
            for (int k = 0; k < 3; ++k)
                plain[(p.front ? 0 : 3) + k] +=
                    Rd(Length(x - p.position)) * p.area * p.irradiance[k];
        const auto tree_sum = TreeSum(tree, x, 0.0);
        for (int k = 0; k < 6; ++k) {
            INFO("component " << k);
            // Only the order of summation differs: 1e-12 relative (the bound).
            CHECK(std::abs(tree_sum[k] - plain[k]) <= 1e-12 * std::abs(plain[k]));
        }
    }
}

TEST_CASE("octree: the error against brute force falls as epsilon falls", "[octree]") {
    const auto points = SheetPoints(20000);
    const IrradianceOctree tree(points);
    mc::PhotonRng rng(11, 0);
    std::vector<Vec3> shading;
    for (int i = 0; i < 40; ++i) {
        const double x = 16.0 * rng.Uniform() - 8.0, z = 16.0 * rng.Uniform() - 8.0;
        shading.push_back({x, 0.5 * std::sin(x) * std::cos(0.5 * z), z});
    }
    double previous = kInfinity;
    std::uint64_t previous_nodes = 0;
    for (double epsilon : {0.5, 0.2, 0.05, 0.01, 0.002}) {
        double sq = 0.0;
        std::uint64_t nodes = 0;
        for (const Vec3& x : shading) {
            const auto exact = TreeSum(tree, x, 0.0);
            const auto approx = TreeSum(tree, x, epsilon);
            nodes += tree.Traverse(x, epsilon, [](const ClusterSum&) {});
            for (int k = 0; k < 6; ++k)
                if (exact[k] > 0.0) sq += std::pow((approx[k] - exact[k]) / exact[k], 2);
        }
        const double rel_rms = std::sqrt(sq / (6.0 * shading.size()));
        INFO("epsilon " << epsilon << ": rel. RMS " << rel_rms << ", nodes " << nodes);
        CHECK(rel_rms < previous);
        CHECK(nodes > previous_nodes);
        previous = rel_rms;
        previous_nodes = nodes;
    }
    // Measured: 0.40, 0.19, 0.078, 0.012, 0.0017 (relMSE = rel. RMS^2: 3e-6 at 0.002).
    CHECK(previous < 3e-3);
}

TEST_CASE("octree: coincident points and a single point", "[octree]") {
    std::vector<IlluminationPoint> same(50);
    for (auto& p : same) {
        p.position = {1.0, 2.0, 3.0};
        p.area = 0.1;
        p.irradiance = {1.0, 1.0, 1.0};
        p.front = true;
    }
    const IrradianceOctree tree(same);
    const auto s = TreeSum(tree, {0.0, 0.0, 0.0}, 0.0);
    CHECK(s[0] == Approx(50 * 0.1 * Rd(std::sqrt(14.0))).epsilon(1e-13));
    CHECK(s[3] == 0.0);
    const IrradianceOctree empty(std::vector<IlluminationPoint>{});
    CHECK(empty.Traverse({0, 0, 0}, 0.1, [](const ClusterSum&) {}) == 0);
}

}  // namespace sssval::render

namespace sssval::render {

TEST_CASE("octree: a far cluster carries each side's mean normal and mean light direction",
          "[octree]") {
    // What a directional layer (dirpole) evaluates a cluster with (irradiance_octree.h): per
    // side the luminance-weighted centroid and mean normal, and per channel the
    // A_i E_t,c,i-weighted mean refracted direction, each normalised. Computed here directly.
    std::vector<IlluminationPoint> points = SheetPoints(2000);
    for (std::size_t i = 0; i < points.size(); ++i) {
        IlluminationPoint& p = points[i];
        p.normal = Normalized(Vec3{0.3 * std::sin(p.position.x), 1.0, 0.2 * p.position.z / 10});
        for (int c = 0; c < 3; ++c)
            p.direction[c] =
                Normalized(Vec3{0.1 * c + 0.4 * std::cos(p.position.z), -1.0, 0.2 * (i % 3)});
    }
    const IrradianceOctree tree(points);
    const Vec3 far_away{0.0, 1e4, 0.0};
    int accepted = 0;
    tree.Traverse(far_away, 1.0, [&](const ClusterSum& s) {
        ++accepted;
        for (bool front : {true, false}) {
            const ClusterGeometry& g = front ? *s.front_geometry : *s.back_geometry;
            Vec3 normal{}, position{};
            double weight = 0.0;
            std::array<Vec3, 3> direction{};
            for (const IlluminationPoint& p : points) {
                if (p.front != front) continue;
                const double w = p.area * (0.2126 * p.irradiance[0] + 0.7152 * p.irradiance[1] +
                                           0.0722 * p.irradiance[2]);
                normal = normal + w * p.normal;
                position = position + w * p.position;
                weight += w;
                for (int c = 0; c < 3; ++c)
                    direction[c] = direction[c] + (p.area * p.irradiance[c]) * p.direction[c];
            }
            position = (1.0 / weight) * position;
            CHECK(Length(g.position - position) < 1e-9);
            CHECK(Length(g.normal - Normalized(normal)) < 1e-12);
            for (int c = 0; c < 3; ++c)
                CHECK(Length(g.direction[c] - Normalized(direction[c])) < 1e-12);
        }
    });
    CHECK(accepted == 1);  // the root stands for all points
    // epsilon 0: every point with its own geometry.
    std::size_t seen = 0;
    tree.Traverse(far_away, 0.0, [&](const ClusterSum& s) {
        ++seen;
        CHECK(s.front_geometry == s.back_geometry);
        bool found = false;
        for (const IlluminationPoint& p : points)
            if (p.position.x == s.front_geometry->position.x &&
                p.position.z == s.front_geometry->position.z) {
                found = true;
                CHECK(s.front_geometry->normal.y == p.normal.y);
                CHECK(s.front_geometry->direction[2].x == p.direction[2].x);
            }
        CHECK(found);
    });
    CHECK(seen == points.size());
}

}  // namespace sssval::render
