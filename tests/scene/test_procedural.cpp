// Procedural shapes (scene/procedural.h): closed and outward, the documented sizes, volumes
// against closed forms, the transform order, and one-line errors for bad parameters.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "scene/mesh_validation.h"
#include "scene/procedural.h"

using namespace sssval::scene;
using Catch::Matchers::Contains;
using sssval::Vec3;

namespace {

Shape MakeShape(Shape::Kind kind) {
    Shape s;
    s.kind = kind;
    return s;
}

}  // namespace

TEST_CASE("every procedural shape is closed, outward and of the documented size", "[scene]") {
    const double pi = std::numbers::pi;
    SECTION("sphere: 20 n^2 triangles on the sphere, volume just below 4/3 pi r^3") {
        Shape s = MakeShape(Shape::Kind::kSphere);
        s.radius = 2.0;
        const TriangleMesh m = BuildShape(s, {});
        REQUIRE_NOTHROW(ValidateClosedMesh(m));
        CHECK(m.triangles.size() == 20u * 22u * 22u);
        CHECK(m.vertices.size() == 10u * 22u * 22u + 2u);  // Euler: V = T / 2 + 2
        for (const Vec3& v : m.vertices) CHECK(Length(v) == Approx(2.0).epsilon(1e-14));
        const double exact = 4.0 / 3.0 * pi * 8.0;
        const double v = SignedVolume(m);
        CHECK(v < exact);  // inscribed polyhedron
        CHECK(v > exact * (1.0 - 2e-3));
    }
    SECTION("box: 12 triangles, exact volume") {
        Shape s = MakeShape(Shape::Kind::kBox);
        s.size = {1.0, 2.0, 3.0};
        const TriangleMesh m = BuildShape(s, {});
        REQUIRE_NOTHROW(ValidateClosedMesh(m));
        CHECK(m.triangles.size() == 12u);
        CHECK(SignedVolume(m) == Approx(6.0).epsilon(1e-14));
    }
    SECTION("cylinder and disc: the volume of the inscribed n-gon prism") {
        for (const Shape::Kind kind : {Shape::Kind::kCylinder, Shape::Kind::kDisc}) {
            Shape s = MakeShape(kind);
            s.radius = 1.5;
            s.height = kind == Shape::Kind::kDisc ? 0.1 : 4.0;
            const TriangleMesh m = BuildShape(s, {});
            REQUIRE_NOTHROW(ValidateClosedMesh(m));
            const int n = kDefaultCylinderResolution;
            CHECK(m.triangles.size() == 4u * static_cast<unsigned>(n));
            const double prism = 0.5 * n * s.radius * s.radius * std::sin(2 * pi / n) * s.height;
            CHECK(SignedVolume(m) == Approx(prism).epsilon(1e-12));
        }
    }
    SECTION("torus: 2 pi^2 R r^2 to the tessellation's accuracy") {
        Shape s = MakeShape(Shape::Kind::kTorus);
        s.radius = 2.0;
        s.minor_radius = 0.5;
        const TriangleMesh m = BuildShape(s, {});
        REQUIRE_NOTHROW(ValidateClosedMesh(m));
        CHECK(m.triangles.size() == 96u * 48u * 2u);
        CHECK(SignedVolume(m) == Approx(2 * pi * pi * 2.0 * 0.25).epsilon(5e-3));
    }
    SECTION("coarse and fine resolutions stay closed") {
        for (const int r : {1, 2, 7}) {
            Shape s = MakeShape(Shape::Kind::kSphere);
            s.resolution = r;
            CHECK_NOTHROW(ValidateClosedMesh(BuildShape(s, {})));
        }
        for (const int r : {3, 5}) {
            Shape s = MakeShape(Shape::Kind::kCylinder);
            s.resolution = r;
            CHECK_NOTHROW(ValidateClosedMesh(BuildShape(s, {})));
        }
        for (const int r : {6, 7, 13}) {
            Shape s = MakeShape(Shape::Kind::kTorus);
            s.resolution = r;
            CHECK_NOTHROW(ValidateClosedMesh(BuildShape(s, {})));
        }
    }
}

TEST_CASE("transform: scale, rotate x then y then z, translate", "[scene]") {
    Transform t;
    t.scale = {2.0, 1.0, 1.0};
    t.rotate_deg = {90.0, 90.0, 0.0};
    t.translate = {10.0, 0.0, 0.0};
    // (1, 0, 0) -> scale (2, 0, 0) -> about x (2, 0, 0) -> about y (0, 0, -2) -> + T.
    const Vec3 p = ApplyTransform(t, {1.0, 0.0, 0.0});
    CHECK(p.x == Approx(10.0).margin(1e-15));
    CHECK(p.y == Approx(0.0).margin(1e-15));
    CHECK(p.z == Approx(-2.0).margin(1e-15));
    // (0, 1, 0) -> about x (0, 0, 1) -> about y (1, 0, 0) -> + T: the order matters (y then x
    // would give (0, 0, 1) + T).
    const Vec3 q = ApplyTransform(t, {0.0, 1.0, 0.0});
    CHECK(q.x == Approx(11.0).margin(1e-15));
    CHECK(q.y == Approx(0.0).margin(1e-15));
    CHECK(q.z == Approx(0.0).margin(1e-15));
    Transform z;
    z.rotate_deg = {0.0, 0.0, 90.0};
    const Vec3 r = ApplyTransform(z, {1.0, 0.0, 0.0});  // right-handed about z: x -> y
    CHECK(r.x == Approx(0.0).margin(1e-15));
    CHECK(r.y == Approx(1.0).margin(1e-15));

    Shape box = MakeShape(Shape::Kind::kBox);
    const TriangleMesh m = BuildShape(box, t);
    CHECK_NOTHROW(ValidateClosedMesh(m));
    CHECK(SignedVolume(m) == Approx(2.0).epsilon(1e-13));
    SECTION("a mirroring scale keeps the mesh outward") {
        Transform mirror;
        mirror.scale = {-1.0, 2.0, 1.0};
        Shape torus = MakeShape(Shape::Kind::kTorus);
        const TriangleMesh mt = BuildShape(torus, mirror);
        CHECK_NOTHROW(ValidateClosedMesh(mt));
        CHECK(SignedVolume(mt) > 0.0);
    }
}

TEST_CASE("bad shape parameters and transforms name the field", "[scene]") {
    Shape s = MakeShape(Shape::Kind::kSphere);
    s.radius = -1.0;
    CHECK_THROWS_WITH(BuildShape(s, {}), Contains("shape.radius = -1: must be finite and > 0"));
    s.radius = 1.0;
    s.resolution = 100000;
    CHECK_THROWS_WITH(BuildShape(s, {}), Contains("shape.resolution = 100000"));
    Shape t = MakeShape(Shape::Kind::kTorus);
    t.radius = 1.0;
    t.minor_radius = 1.0;
    CHECK_THROWS_WITH(BuildShape(t, {}),
                      Contains("shape.minor_radius = 1: must be < shape.radius"));
    Shape b = MakeShape(Shape::Kind::kBox);
    b.size = {1.0, std::nan(""), 1.0};
    CHECK_THROWS_WITH(BuildShape(b, {}), Contains("shape.size.y = nan"));
    Transform zero;
    zero.scale = {1.0, 0.0, 1.0};
    CHECK_THROWS_WITH(BuildShape(MakeShape(Shape::Kind::kBox), zero),
                      Contains("transform.scale.y = 0: must be nonzero"));
    Transform inf;
    inf.translate.z = INFINITY;
    CHECK_THROWS_WITH(BuildShape(MakeShape(Shape::Kind::kBox), inf),
                      Contains("transform.translate.z = inf: must be finite"));
    Shape file = MakeShape(Shape::Kind::kMeshFile);
    file.path = "/nonexistent/x.obj";
    CHECK_THROWS_WITH(BuildShape(file, {}),
                      "/nonexistent/x.obj: cannot read the file (No such file or directory)");
}
