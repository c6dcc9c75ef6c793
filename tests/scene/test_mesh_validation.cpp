// ValidateClosedMesh (scene/mesh_validation.h): each way of not being a closed, outward mesh
// fails with its own message naming the first bad triangle or edge.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <utility>

#include "scene/mesh_validation.h"
#include "scene/obj_loader.h"
#include "scene/procedural.h"

using namespace sssval::scene;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

TriangleMesh UnitBox() {
    Shape s;
    s.kind = Shape::Kind::kBox;
    TriangleMesh m = BuildShape(s, {});
    m.name = "box";
    return m;
}

TriangleMesh CoarseSphere() {
    Shape s;
    s.kind = Shape::Kind::kSphere;
    s.resolution = 3;
    TriangleMesh m = BuildShape(s, {});
    m.name = "sphere";
    return m;
}

}  // namespace

TEST_CASE("closed outward meshes pass", "[scene]") {
    CHECK_NOTHROW(ValidateClosedMesh(UnitBox()));
    CHECK_NOTHROW(ValidateClosedMesh(CoarseSphere()));
}

TEST_CASE("a box with a face removed is open", "[scene]") {
    TriangleMesh m = UnitBox();
    m.triangles.erase(m.triangles.begin() + 10, m.triangles.end());  // the +z face
    CHECK_THROWS_WITH(ValidateClosedMesh(m),
                      StartsWith("box: open mesh: edge (") && Contains("has no opposite triangle"));
}

TEST_CASE("one flipped triangle is an inconsistent orientation", "[scene]") {
    TriangleMesh m = CoarseSphere();
    std::swap(m.triangles[5][1], m.triangles[5][2]);
    // Triangle 5's reversed edges collide with its neighbours' (the first of those is found
    // at whichever of the two triangles comes later).
    CHECK_THROWS_WITH(ValidateClosedMesh(m),
                      StartsWith("sphere: inconsistent orientation or non-manifold edge: edge (") &&
                          Contains("in the same direction"));
}

TEST_CASE("an inside-out sphere has negative volume", "[scene]") {
    TriangleMesh m = CoarseSphere();
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
    CHECK_THROWS_WITH(ValidateClosedMesh(m), StartsWith("sphere: inside out: signed volume -"));
}

TEST_CASE("a duplicated triangle is named", "[scene]") {
    TriangleMesh m = UnitBox();
    m.triangles.push_back(m.triangles[3]);
    CHECK_THROWS_WITH(ValidateClosedMesh(m),
                      "box: duplicated triangle: triangle 12 repeats triangle 3");
}

TEST_CASE("degenerate triangles are named", "[scene]") {
    TriangleMesh m = UnitBox();
    m.vertices.push_back(0.5 * (m.vertices[0] + m.vertices[1]));  // on the edge (0, 1)
    m.triangles.push_back({0, 1, static_cast<std::uint32_t>(m.vertices.size() - 1)});
    CHECK_THROWS_WITH(ValidateClosedMesh(m), "box: degenerate triangle 12 (0, 1, 8): zero area");
    TriangleMesh r = UnitBox();
    r.triangles[4] = {2, 2, 5};
    CHECK_THROWS_WITH(ValidateClosedMesh(r),
                      "box: degenerate triangle 4 (2, 2, 5): a repeated vertex");
}

TEST_CASE("bad vertices and indices are named", "[scene]") {
    TriangleMesh m = UnitBox();
    m.vertices[6].y = std::nan("");
    CHECK_THROWS_WITH(ValidateClosedMesh(m), "box: vertex 6 is not finite");
    TriangleMesh i = UnitBox();
    i.triangles[2][1] = 8;
    CHECK_THROWS_WITH(ValidateClosedMesh(i), "box: triangle 2 refers to vertex 8 of 8");
    TriangleMesh e;
    e.name = "empty";
    CHECK_THROWS_WITH(ValidateClosedMesh(e), "empty: no triangles");
}

TEST_CASE("the Stanford bunny (open at its base) is rejected", "[scene]") {
    // shared/ lies beside the clone (CI), or two levels up from a worktree under wt/.
    std::string path;
    for (const char* candidate : {SSSVAL_SOURCE_DIR "/../shared/data/meshes/stanford-bunny.obj",
                                  SSSVAL_SOURCE_DIR "/../../shared/data/meshes/stanford-bunny.obj"})
        if (std::filesystem::exists(candidate)) path = candidate;
    if (path.empty()) {
        WARN("skipped: shared/data/meshes/stanford-bunny.obj is absent");
        return;
    }
    const TriangleMesh bunny = LoadObj(path);
    CHECK(bunny.triangles.size() > 1000u);
    CHECK_THROWS_WITH(ValidateClosedMesh(bunny), StartsWith(path + ": open mesh: edge (") &&
                                                     Contains("has no opposite triangle"));
}

// Issue 23, item 4: the inside test behind the refusal of a light inside a translucent object.
TEST_CASE("the winding number of a closed mesh is 1 inside and 0 outside", "[scene]") {
    const TriangleMesh box = UnitBox();  // [-0.5, 0.5]^3
    CHECK(WindingNumber(box, {0.0, 0.0, 0.0}) == Approx(1.0).margin(1e-12));
    CHECK(WindingNumber(box, {0.49, -0.49, 0.3}) == Approx(1.0).margin(1e-9));
    CHECK(WindingNumber(box, {0.51, 0.0, 0.0}) == Approx(0.0).margin(1e-9));
    CHECK(WindingNumber(box, {0.0, 0.0, 100.0}) == Approx(0.0).margin(1e-12));
    // In line with an edge and a vertex, where a ray-parity test must break ties.
    CHECK(WindingNumber(box, {0.5 + 1e-3, 0.5 + 1e-3, 0.0}) == Approx(0.0).margin(1e-9));
    CHECK(WindingNumber(box, {2.0, 2.0, 2.0}) == Approx(0.0).margin(1e-12));
    CHECK(InsideClosedMesh(box, {0.0, 0.25, -0.25}));
    CHECK_FALSE(InsideClosedMesh(box, {0.0, 0.75, 0.0}));
    const TriangleMesh sphere = CoarseSphere();
    CHECK(InsideClosedMesh(sphere, {0.0, 0.0, 0.0}));
    CHECK_FALSE(InsideClosedMesh(sphere, {0.0, 0.0, 1.5}));
}
