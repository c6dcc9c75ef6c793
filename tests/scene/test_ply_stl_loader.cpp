// PLY and STL meshes (scene/ply_stl_loader.h, scene/mesh_file.h): ASCII and binary, STL's
// separate corners welded into shared vertices, and one-line errors naming the file.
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

TEST_CASE("a PLY and an ASCII and a binary STL tetrahedron are the same closed mesh",
          "[scene]") {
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

TEST_CASE("bad PLY and STL files and unknown formats are refused naming the file", "[scene]") {
    const TempFile garbage("garbage.ply", "this is not a ply file\n");
    CHECK_THROWS_WITH(LoadMeshFile(garbage.path), StartsWith(garbage.path + ": not a readable mesh"));
    std::string nan_ply = kTetraPly;
    nan_ply.replace(nan_ply.find("1 0 0\n"), 6, "nan 0 0\n");
    const TempFile with_nan("nan.ply", nan_ply);
    CHECK_THROWS_WITH(LoadMeshFile(with_nan.path), StartsWith(with_nan.path + ":"));
    const TempFile empty("empty.stl", "");
    CHECK_THROWS_AS(LoadMeshFile(empty.path), sssval::BadInput);
    const TempFile other("mesh.off", "OFF\n");
    CHECK_THROWS_WITH(LoadMeshFile(other.path),
                      Contains("unknown mesh format '.off': OBJ, PLY or STL"));
    CHECK_THROWS_WITH(LoadMeshFile("/nonexistent/x.ply"), StartsWith("/nonexistent/x.ply:"));
}
