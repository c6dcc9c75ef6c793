// ClearanceGrid (scene/clearance_grid.h): a lower bound on the distance to the surface, and a
// useful one. Reference: inside a convex polyhedron the distance to the surface is exactly
// min over faces of (d_f - n_f . p).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "scene/clearance_grid.h"
#include "scene/procedural.h"

using namespace sssval::scene;
using sssval::Vec3;

TEST_CASE("clearance is a lower bound within a few cells of the exact distance", "[scene]") {
    Shape s;
    s.kind = Shape::Kind::kSphere;
    s.radius = 20.0;
    Transform t;
    t.translate = {0.0, 0.0, 20.0};
    const TriangleMesh mesh = BuildShape(s, t);
    const ClearanceGrid grid(mesh);
    const double h = 40.0 * (1.0 + 1e-6) / static_cast<double>(grid.CellsX());
    CHECK(grid.CellsX() == grid.CellsY());
    CHECK(grid.CellsX() > 90u);  // about 2^20 cells: 102 per axis
    // What the bound may lose: the point's and the surface point's offsets from their cell
    // centres (half a diagonal each), the diagonal subtracted, and the flooring (h / 2).
    const double slack = 2.0 * std::sqrt(3.0) * h + 0.5 * h;
    auto exact = [&](const Vec3& p) {
        double d = 1e300;
        for (const auto& f : mesh.triangles) {
            const Vec3& a = mesh.vertices[f[0]];
            Vec3 n = Cross(mesh.vertices[f[1]] - a, mesh.vertices[f[2]] - a);
            n = (1.0 / Length(n)) * n;
            d = std::min(d, Dot(a - p, n));
        }
        return d;
    };
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-20.0, 20.0);
    int checked = 0, violations = 0, loose = 0;
    while (checked < 3000) {
        const Vec3 p{u(rng), u(rng), 20.0 + u(rng)};
        const double d = exact(p);
        if (d <= 0.0) continue;  // outside
        ++checked;
        const double c = grid.Clearance(p);
        if (c > d) ++violations;
        if (c < d - slack) ++loose;
    }
    CHECK(violations == 0);
    CHECK(loose == 0);
    CHECK(grid.Clearance({0.0, 0.0, 20.0}) > 20.0 - slack);
    CHECK(slack < 1.6);
    CHECK(grid.Clearance({0.0, 0.0, -5.0}) == 0.0);  // outside the grid
    // A segment is clear when the two balls cover it.
    const Vec3 centre{0.0, 0.0, 20.0};
    const Vec3 x{1.0, 0.0, 0.0};
    CHECK(grid.SegmentIsClear(centre, x, 18.0));
    CHECK(grid.SegmentIsClear(centre + Vec3{-10.0, 0.0, 0.0}, x, 16.0));  // 8.x + 8.x
    CHECK_FALSE(grid.SegmentIsClear(centre, x, 21.0));                    // crosses the surface
}
