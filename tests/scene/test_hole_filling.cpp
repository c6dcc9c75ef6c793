// Closing a scanned mesh's holes (scene/hole_filling.h): a sphere with caps cut out becomes a
// closed, outward mesh again, the patches' area is the area that was cut (a faired patch
// continues the sphere), a closed mesh is left alone, and what is not a manifold is refused.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "core/errors.h"
#include "scene/hole_filling.h"
#include "scene/mesh_validation.h"
#include "scene/procedural.h"

using namespace sssval::scene;
using Catch::Matchers::Contains;
using sssval::Cross;
using sssval::Dot;
using sssval::Length;
using sssval::Normalized;
using sssval::Vec3;

namespace {

double Area(const TriangleMesh& m) {
    double area = 0.0;
    for (const auto& t : m.triangles) {
        const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
        area += 0.5 * Length(Cross(b - a, c - a));
    }
    return area;
}

TriangleMesh Sphere(double radius) {
    Shape shape;
    shape.kind = Shape::Kind::kSphere;
    shape.radius = radius;
    TriangleMesh m = BuildShape(shape, Transform{});
    m.name = "sphere";
    return m;
}

// Removes the triangles whose centroid lies within `degrees` of `direction`; returns their area.
double CutCap(TriangleMesh& m, Vec3 direction, double degrees) {
    direction = Normalized(direction);
    const double cos_limit = std::cos(degrees * 3.14159265358979323846 / 180.0);
    double cut = 0.0;
    std::vector<std::array<std::uint32_t, 3>> kept;
    for (const auto& t : m.triangles) {
        const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
        if (Dot(Normalized(a + b + c), direction) > cos_limit)
            cut += 0.5 * Length(Cross(b - a, c - a));
        else
            kept.push_back(t);
    }
    m.triangles = kept;
    return cut;
}

}  // namespace

TEST_CASE("CloseHoles: a sphere with three caps cut out is closed again", "[scene]") {
    TriangleMesh m = Sphere(10.0);
    const double full = Area(m);
    const double cut = CutCap(m, {1, 0.3, 0.2}, 20) + CutCap(m, {-0.4, 1, -0.3}, 15) +
                       CutCap(m, {0.1, -0.5, -1}, 12);
    REQUIRE_THROWS_WITH(ValidateClosedMesh(m), Contains("open mesh"));
    const HoleFilling filled = CloseHoles(m);
    CHECK(filled.holes == 3u);
    CHECK(filled.triangles_added > 0u);
    CHECK(filled.area_before == Approx(full - cut).epsilon(1e-12));
    CHECK_NOTHROW(ValidateClosedMesh(m));
    CHECK(SignedVolume(m) > 0.0);
    // A faired patch continues the sphere; a flat one would not. A flat cap over the 20 degree
    // hole lies up to R (1 - cos 20 deg) = 0.60 mm inside the sphere and has 3 % less area
    // than the cap it replaces (pi sin^2 20 against 2 pi (1 - cos 20)); measured here: the
    // patches' area 0.9991 of the cut area, every vertex within 0.018 mm of the sphere.
    CHECK(filled.area_added == Approx(cut).epsilon(0.01));
    for (const Vec3& v : m.vertices) CHECK(std::abs(Length(v) - 10.0) < 0.1);
    CHECK(Area(m) == Approx(full).epsilon(0.005));
    // Deterministic: the same input gives the same patch, bitwise.
    TriangleMesh again = Sphere(10.0);
    CutCap(again, {1, 0.3, 0.2}, 20);
    CutCap(again, {-0.4, 1, -0.3}, 15);
    CutCap(again, {0.1, -0.5, -1}, 12);
    CloseHoles(again);
    REQUIRE(again.vertices.size() == m.vertices.size());
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
        CHECK(again.vertices[i].x == m.vertices[i].x);
        CHECK(again.vertices[i].y == m.vertices[i].y);
        CHECK(again.vertices[i].z == m.vertices[i].z);
    }
    CHECK(again.triangles == m.triangles);
}

TEST_CASE("CloseHoles leaves a closed mesh alone and refuses a non-manifold one", "[scene]") {
    TriangleMesh closed = Sphere(5.0);
    const TriangleMesh before = closed;
    const HoleFilling none = CloseHoles(closed);
    CHECK(none.holes == 0u);
    CHECK(none.area_added == 0.0);
    CHECK(closed.vertices.size() == before.vertices.size());
    CHECK(closed.triangles == before.triangles);
    // A third triangle on one edge: no surface has that.
    TriangleMesh fin = Sphere(5.0);
    const auto t = fin.triangles[0];
    fin.vertices.push_back({0.0, 0.0, 20.0});
    fin.triangles.push_back({t[0], t[1], static_cast<std::uint32_t>(fin.vertices.size() - 1)});
    CHECK_THROWS_WITH(CloseHoles(fin), Contains("sphere: cannot close its holes"));
}
