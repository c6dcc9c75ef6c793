// LoadObj (scene/obj_loader.h): triangulated faces of every group, and one-line errors naming
// the file for every bad input (missing, too large, too many triangles, bad indices, no faces).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/mesh_validation.h"
#include "scene/obj_loader.h"

using namespace sssval::scene;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// A file in a per-process temporary directory, removed with it at exit of the test.
struct TempObj {
    explicit TempObj(const std::string& name, const std::string& text) {
        const auto dir = std::filesystem::temp_directory_path() /
                         ("sssval_obj_test_" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir);
        path = (dir / name).string();
        std::ofstream(path) << text;
    }
    ~TempObj() { std::filesystem::remove(path); }
    std::string path;
};

// A unit cube with quad faces, in two groups, counter-clockwise from outside.
const char* kCube =
    "# cube\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "g bottom_and_sides\n"
    "f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\n"
    "g rest\n"
    "f 4 1 5 8\nf 5 6 7 8\n";

}  // namespace

TEST_CASE("an OBJ cube with quads in two groups becomes 12 triangles, closed", "[scene]") {
    const TempObj file("cube.obj", kCube);
    const TriangleMesh m = LoadObj(file.path);
    CHECK(m.name == file.path);
    CHECK(m.vertices.size() == 8u);
    CHECK(m.triangles.size() == 12u);
    CHECK_NOTHROW(ValidateClosedMesh(m));
    CHECK(SignedVolume(m) == Approx(1.0).epsilon(1e-15));
}

TEST_CASE("negative (relative) OBJ indices are resolved", "[scene]") {
    const TempObj file("rel.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n");
    const TriangleMesh m = LoadObj(file.path);
    REQUIRE(m.triangles.size() == 1u);
    CHECK(m.triangles[0] == std::array<std::uint32_t, 3>{0, 1, 2});
}

TEST_CASE("bad OBJ input is one line naming the file", "[scene]") {
    CHECK_THROWS_WITH(LoadObj("/nonexistent/dir/m.obj"), StartsWith("/nonexistent/dir/m.obj: ") &&
                                                             Contains("No such file or directory"));
    // Not "no such file" for what exists but is not a file: say what it is.
    CHECK_THROWS_WITH(LoadObj("/dev/zero"),
                      StartsWith("/dev/zero: not a regular file (a device, FIFO or socket)"));
    const std::string dir = std::filesystem::temp_directory_path().string();
    CHECK_THROWS_WITH(LoadObj(dir), StartsWith(dir + ": is a directory, not a"));
    {
        const TempObj file("big.obj", kCube);
        ObjLimits limits;
        limits.max_file_bytes = 10;
        CHECK_THROWS_WITH(
            LoadObj(file.path, limits),
            StartsWith(file.path + ": ") && Contains("exceeds the size limit of 10 bytes"));
        limits = {};
        limits.max_triangles = 11;
        CHECK_THROWS_WITH(LoadObj(file.path, limits),
                          file.path + ": 12 triangles, above the limit of 11 triangles");
    }
    {
        const TempObj file("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
        CHECK_THROWS_WITH(LoadObj(file.path), file.path + ": triangle 1 refers to vertex 7 of 3");
    }
    {
        const TempObj file("none.obj", "hello world\nthis is not an OBJ file\n");
        CHECK_THROWS_WITH(LoadObj(file.path), file.path + ": no triangles");
    }
}

TEST_CASE("every token of a v, vn, vt or f line is checked, naming FILE:LINE", "[scene]") {
    // tinyobjloader would read each bad token as 0: a different mesh, silently.
    const std::string head = "# header\nv 0 0 0\nv 1 0 0\n";
    struct Bad {
        std::string line, says;
    };
    const std::vector<Bad> bad = {
        {"v nan 5 5", "'nan' is not a finite number"},
        {"v inf 5 5", "'inf' is not a finite number"},
        {"v -inf 5 5", "'-inf' is not a finite number"},
        {"v five 5 5", "'five' is not a finite number"},
        {"v 1e999 5 5", "'1e999' is not a finite number"},
        {"v 1.5x 5 5", "'1.5x' is not a finite number"},
        {"v 0 1", "2 numbers, expected 3 to 7"},
        {"vn 0 0 nan", "'nan' is not a finite number"},
        {"vn 0 1", "2 numbers, expected 3"},
        {"vt 0.5 five", "'five' is not a finite number"},
        {"f 1 2 x", "corner 'x'"},
        {"f 1 2 0", "corner '0'"},
        {"f 1 2 3/", "corner '3/'"},
        {"f 1 2", "2 corners, expected at least 3"},
    };
    for (const Bad& b : bad) {
        INFO(b.line);
        // The bad line is line 5, after a CRLF line end (counted as one, as tinyobjloader does).
        const TempObj file("bad.obj", head + "v 0 1 0\r\n" + b.line + "\nf 1 2 3\n");
        CHECK_THROWS_WITH(LoadObj(file.path), StartsWith(file.path + ":5: ") && Contains(b.says));
    }
    // What OBJ writers emit is accepted: signs, exponents, w and colours, a comment after the
    // numbers, texture and normal indices, relative indices, tabs.
    const TempObj good("good.obj",
                       "v +0 0 0 1\nv 1e0 -0.0 .0\nv\t0 1 0 0.5 0.5 0.5 # corner\nvt 0.5\n"
                       "vn 0 0 1\nf 1/1/1 2//1 -1/1\n");
    const TriangleMesh m = LoadObj(good.path);
    CHECK(m.triangles.size() == 1u);
    CHECK(m.vertices.at(2).y == 1.0);
}
