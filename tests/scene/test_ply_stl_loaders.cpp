// PLY and STL meshes (scene/ply_loader.h, scene/stl_loader.h, scene/mesh_file.h): ASCII and
// binary (both byte orders for PLY), PLY's own precision and skipped elements, polygons split as
// fans, STL's separate corners welded into shared vertices, and one-line errors naming the file
// (and the line, in text).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/errors.h"
#include "scene/mesh_file.h"
#include "scene/mesh_validation.h"

using namespace sssval::scene;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

struct TempFile {
    TempFile(const std::string& name, const std::string& bytes) {
        const auto dir = std::filesystem::temp_directory_path() /
                         ("sssval_ply_test_" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir);
        path = (dir / name).string();
        std::ofstream(path, std::ios::binary) << bytes;
    }
    ~TempFile() { std::filesystem::remove(path); }
    std::string path;
};

// A tetrahedron with corners at the origin and the unit axes, outward (counter-clockwise
// seen from outside): volume 1/6.
const char* kTetraPly =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

const float kTetra[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const int kTetraFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

std::string AsciiStl() {
    std::string s = "solid tetra\n";
    for (const auto& f : kTetraFaces) {
        s += " facet normal 0 0 0\n  outer loop\n";
        for (int k = 0; k < 3; ++k) {
            const float* v = kTetra[f[k]];
            s += "   vertex " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " +
                 std::to_string(v[2]) + "\n";
        }
        s += "  endloop\n endfacet\n";
    }
    return s + "endsolid tetra\n";
}

std::string BinaryStl() {
    std::string s(80, ' ');
    const std::uint32_t count = 4;
    s.append(reinterpret_cast<const char*>(&count), 4);
    for (const auto& f : kTetraFaces) {
        const float normal[3] = {0, 0, 0};
        s.append(reinterpret_cast<const char*>(normal), 12);
        for (int k = 0; k < 3; ++k) s.append(reinterpret_cast<const char*>(kTetra[f[k]]), 12);
        s.append(2, '\0');
    }
    return s;
}

void CheckTetrahedron(const TriangleMesh& m) {
    CHECK(m.vertices.size() == 4u);  // STL's 12 corners welded into 4 vertices
    CHECK(m.triangles.size() == 4u);
    CHECK_NOTHROW(ValidateClosedMesh(m));
    CHECK(SignedVolume(m) == Approx(1.0 / 6.0).epsilon(1e-12));
}

}  // namespace

TEST_CASE("a PLY and an ASCII and a binary STL tetrahedron are the same closed mesh", "[scene]") {
    const TempFile ply("tetra.ply", kTetraPly);
    const TempFile ascii("tetra.stl", AsciiStl());
    const TempFile binary("tetra_binary.STL", BinaryStl());  // the extension's case is free
    for (const std::string& path : {ply.path, ascii.path, binary.path}) {
        INFO(path);
        const TriangleMesh m = LoadMeshFile(path);
        CHECK(m.name == path);
        CheckTetrahedron(m);
    }
}

namespace {

// A binary PLY of the unit cube as six quads (outward), with a double coordinate that a float
// cannot hold, an extra vertex property and an extra element the reader must skip.
std::string CubePly(bool big_endian, double x_max = 0.1) {
    std::string s = std::string("ply\nformat ") +
                    (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment made by the test\nelement vertex 8\nproperty double x\n"
                    "property double y\nproperty double z\nproperty uchar red\n"
                    "element face 6\nproperty list uchar int vertex_indices\n"
                    "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    auto put = [&](const void* data, int bytes) {
        const char* c = static_cast<const char*>(data);
        for (int i = 0; i < bytes; ++i) s += c[big_endian ? bytes - 1 - i : i];
    };
    for (int v = 0; v < 8; ++v) {
        const double p[3] = {(v & 4) ? x_max : 0.0, (v & 2) ? 1.0 : 0.0, (v & 1) ? 1.0 : 0.0};
        for (double c : p) put(&c, 8);
        s += '\x7f';
    }
    const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                             {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& q : quads) {
        s += '\x04';
        for (int i : q) put(&i, 4);
    }
    for (int i : {0, 1}) put(&i, 4);
    return s;
}

}  // namespace

TEST_CASE("PLY: both byte orders, the file's double precision, quads as fans, skipped data",
          "[scene]") {
    for (const bool big : {false, true}) {
        INFO((big ? "big" : "little") << " endian");
        const TempFile cube("cube.ply", CubePly(big));
        const TriangleMesh m = LoadMeshFile(cube.path);
        CHECK(m.vertices.size() == 8u);
        CHECK(m.triangles.size() == 12u);
        CHECK_NOTHROW(ValidateClosedMesh(m));
        CHECK(SignedVolume(m) == Approx(0.1).epsilon(1e-14));
        bool exact = false;  // 0.1 read as a double, not rounded to the nearest float
        for (const auto& v : m.vertices) exact = exact || v.x == 0.1;
        CHECK(exact);
    }
}

TEST_CASE("bad PLY and STL files and unknown formats are refused naming the file", "[scene]") {
    const TempFile garbage("garbage.ply", "this is not a ply file\n");
    CHECK_THROWS_WITH(LoadMeshFile(garbage.path), StartsWith(garbage.path + ": not a PLY file"));
    std::string nan_ply = kTetraPly;
    nan_ply.replace(nan_ply.find("1 0 0\n"), 6, "nan 0 0\n");
    const TempFile with_nan("nan.ply", nan_ply);
    CHECK_THROWS_WITH(LoadMeshFile(with_nan.path),
                      StartsWith(with_nan.path + ": vertex 1: a coordinate is not finite"));
    std::string word_ply = kTetraPly;
    word_ply.replace(word_ply.find("1 0 0\n"), 6, "one 0 0\n");
    const TempFile with_word("word.ply", word_ply);
    CHECK_THROWS_WITH(LoadMeshFile(with_word.path),
                      StartsWith(with_word.path + ":11: vertex 1: 'one' is not a number"));
    std::string line_ply = kTetraPly;
    line_ply.replace(line_ply.find("3 1 2 3\n"), 8, "2 1 2\n");
    const TempFile with_line("line.ply", line_ply);
    CHECK_THROWS_WITH(LoadMeshFile(with_line.path),
                      Contains("face 3 has 2 corners: points and lines are not a surface"));
    std::string far_ply = kTetraPly;
    far_ply.replace(far_ply.find("3 1 2 3\n"), 8, "3 1 2 4\n");
    const TempFile with_far("far.ply", far_ply);
    CHECK_THROWS_WITH(LoadMeshFile(with_far.path), Contains("vertex index 4 out of range"));
    // Counts are checked against the file's size before anything is allocated.
    std::string huge = CubePly(false);
    huge.replace(huge.find("element face 6"), 14, "element face 4000000000");
    const TempFile with_huge("huge.ply", huge);
    CHECK_THROWS_WITH(LoadMeshFile(with_huge.path),
                      Contains("element 'face' claims 4000000000 records"));
    std::string cut = CubePly(false);
    cut.resize(cut.size() - 10);
    const TempFile truncated("cut.ply", cut);
    CHECK_THROWS_WITH(LoadMeshFile(truncated.path), Contains("the file ends inside"));
    const TempFile trailing("trailing.ply", CubePly(false) + "x");
    CHECK_THROWS_WITH(LoadMeshFile(trailing.path), Contains("1 bytes after the last element"));
    // A quad whose first corner does not see the whole of it: the fan would fold over.
    const TempFile dart("dart.ply",
                        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                        "property float y\nproperty float z\nelement face 1\n"
                        "property list uchar int vertex_indices\nend_header\n"
                        "0 0 0\n2 1 0\n0 3 0\n4 1 0\n4 0 1 2 3\n");
    CHECK_THROWS_WITH(LoadMeshFile(dart.path), Contains("is not convex from its first corner"));

    // STL: text is read word by word with its lines named; binary is binary by its size.
    std::string open_stl = AsciiStl();
    open_stl.resize(open_stl.rfind("endsolid"));
    const TempFile no_end("noend.stl", open_stl);
    CHECK_THROWS_WITH(LoadMeshFile(no_end.path),
                      StartsWith(no_end.path + ":30: the file ends without 'endsolid'"));
    std::string quad_stl = AsciiStl();
    quad_stl.insert(quad_stl.find("  endloop"), "   vertex 1 1 1\n");
    const TempFile quad("quad.stl", quad_stl);
    CHECK_THROWS_WITH(LoadMeshFile(quad.path),
                      StartsWith(quad.path + ":7: a facet of more than three corners"));
    std::string binary_named_solid = BinaryStl();
    binary_named_solid.replace(0, 5, "solid");
    const TempFile solid_binary("solid_binary.stl", binary_named_solid);
    CheckTetrahedron(LoadMeshFile(solid_binary.path));
    std::string short_binary = BinaryStl();
    short_binary.pop_back();
    const TempFile cut_binary("cut_binary.stl", short_binary);
    CHECK_THROWS_WITH(LoadMeshFile(cut_binary.path), Contains("not an STL file"));
    const TempFile empty("empty.stl", "");
    CHECK_THROWS_AS(LoadMeshFile(empty.path), sssval::BadInput);
    const TempFile other("mesh.off", "OFF\n");
    CHECK_THROWS_WITH(LoadMeshFile(other.path),
                      Contains("unknown mesh format '.off': OBJ, PLY or STL"));
    CHECK_THROWS_WITH(LoadMeshFile("/nonexistent/x.ply"), StartsWith("/nonexistent/x.ply:"));
}
