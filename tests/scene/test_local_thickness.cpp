// The local thickness along the inward normal (scene/local_thickness.h) on analytic geometry: a
// box of known thickness (exact, also near its edges, where some cone rays leave through a
// side), a tessellated sphere (the chord along the normal is 2R up to the tessellation: between
// twice the nearest face plane's distance from the centre and 2R), a central ray that misses
// (the cone's median), and no surface (infinite).
#include <catch2/catch.hpp>
#include <cmath>
#include <utility>

#include "scene/embree_scene.h"
#include "scene/local_thickness.h"
#include "scene/procedural.h"

using namespace sssval::scene;
using sssval::kInfinity;
using sssval::Vec3;

TEST_CASE("local thickness of a box is its height, at the centre and next to its edges",
          "[scene][thickness]") {
    Shape box;
    box.kind = Shape::Kind::kBox;
    box.size = {20.0, 2.0, 12.0};
    EmbreeScene surfaces;
    surfaces.AddMesh(BuildShape(box, {}));
    surfaces.Commit();
    // Top face (normal +y, thickness 2), the bottom face (-y), a side face (normal +x: 20).
    for (double x : {0.0, 3.7, 9.9, 9.999}) {
        INFO("x = " << x);
        CHECK(LocalThickness(surfaces, {x, 1.0, 0.3}, {0, 1, 0}) == Approx(2.0).epsilon(1e-9));
        CHECK(LocalThickness(surfaces, {x, -1.0, -5.9}, {0, -1, 0}) == Approx(2.0).epsilon(1e-9));
    }
    CHECK(LocalThickness(surfaces, {10.0, 0.2, 1.0}, {1, 0, 0}) == Approx(20.0).epsilon(1e-9));
}

TEST_CASE("local thickness of a sphere is its diameter", "[scene][thickness]") {
    const double radius = 3.0;
    Shape sphere;
    sphere.kind = Shape::Kind::kSphere;
    sphere.radius = radius;
    sphere.resolution = 64;
    const TriangleMesh mesh = BuildShape(sphere, {});
    EmbreeScene surfaces;
    surfaces.AddMesh(mesh);
    surfaces.Commit();
    // The chord through a face centre along its normal ends on another face: no shorter than
    // twice the nearest face plane's distance from the centre, no longer than 2R.
    double nearest = kInfinity;
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
        nearest =
            std::min(nearest, Dot(mesh.vertices[mesh.triangles[t][0]], surfaces.Normal(0, t)));
    REQUIRE(nearest > 0.99 * radius);
    for (std::uint32_t t = 0; t < mesh.triangles.size(); t += 97) {
        const auto& tri = mesh.triangles[t];
        const Vec3 centre =
            (1.0 / 3.0) * (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]);
        const double d = LocalThickness(surfaces, centre, surfaces.Normal(0, t));
        INFO("triangle " << t << ": " << d);
        CHECK(d >= 2.0 * nearest * (1.0 - 1e-9));
        CHECK(d <= 2.0 * radius * (1.0 + 1e-9));
    }
}

TEST_CASE("local thickness without a surface behind the point is infinite", "[scene][thickness]") {
    Shape box;
    box.kind = Shape::Kind::kBox;
    EmbreeScene surfaces;
    surfaces.AddMesh(BuildShape(box, {}));
    surfaces.Commit();
    // Far from the box, every ray of the cone misses.
    CHECK(LocalThickness(surfaces, {0.0, 50.0, 0.0}, {0, -1, 0}) == kInfinity);
}

TEST_CASE("local thickness: a central ray that misses gives way to the cone's median",
          "[scene][thickness]") {
    // A square plate at y = -1 facing -y (a ray going down leaves through it) with a square hole
    // of half-width 0.1 about the axis: the central ray from the origin along -y misses, the
    // cone's rays (10 degrees: 0.18 off the axis at y = -1) all hit at projected length 1.
    TriangleMesh plate;
    const double a = 0.1, b = 5.0;
    plate.vertices = {{-b, -1, -b}, {b, -1, -b}, {b, -1, b}, {-b, -1, b},
                      {-a, -1, -a}, {a, -1, -a}, {a, -1, a}, {-a, -1, a}};
    for (int k = 0; k < 4; ++k) {
        const std::uint32_t o0 = k, o1 = (k + 1) % 4, i0 = 4 + k, i1 = 4 + (k + 1) % 4;
        plate.triangles.push_back({o0, o1, i1});
        plate.triangles.push_back({o0, i1, i0});
    }
    for (auto& t : plate.triangles) {  // wind every triangle to face -y
        const Vec3 n = Cross(plate.vertices[t[1]] - plate.vertices[t[0]],
                             plate.vertices[t[2]] - plate.vertices[t[0]]);
        if (n.y > 0) std::swap(t[1], t[2]);
    }
    EmbreeScene surfaces;
    surfaces.AddMesh(plate);
    surfaces.Commit();
    REQUIRE_FALSE(surfaces.Intersect({0, 0, 0}, {0, -1, 0}, kInfinity, Facing::kLeaving).Found());
    CHECK(LocalThickness(surfaces, {0, 0, 0}, {0, 1, 0}) == Approx(1.0).epsilon(1e-9));
}
