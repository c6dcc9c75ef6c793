#include "scene/obj_loader.h"

#include <tiny_obj_loader.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace sssval::scene {

namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& reason) {
    throw std::invalid_argument(path + ": " + reason);
}

// tinyobjloader's messages may span lines; the project's errors are one line.
std::string OneLine(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    return text;
}

}  // namespace

TriangleMesh LoadObj(const std::string& path, const ObjLimits& limits) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) Fail(path, "no such file");
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (ec) Fail(path, "cannot read: " + ec.message());
    if (bytes > limits.max_file_bytes)
        Fail(path, std::to_string(bytes) + " bytes, above the limit of " +
                       std::to_string(limits.max_file_bytes) + " bytes");
    if (!std::ifstream(path)) Fail(path, "cannot open for reading");

    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    config.mtl_search_path = "";  // materials are not used; a missing .mtl is only a warning
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config)) {
        const std::string error = OneLine(reader.Error());
        Fail(path, error.empty() ? "malformed OBJ" : "malformed OBJ: " + error);
    }

    const std::vector<tinyobj::real_t>& xyz = reader.GetAttrib().vertices;
    TriangleMesh mesh;
    mesh.name = path;
    const std::size_t vertex_count = xyz.size() / 3;
    mesh.vertices.reserve(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) {
        const Vec3 v{static_cast<double>(xyz[3 * i]), static_cast<double>(xyz[3 * i + 1]),
                     static_cast<double>(xyz[3 * i + 2])};
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
            Fail(path, "vertex " + std::to_string(i + 1) + " is not finite");
        mesh.vertices.push_back(v);
    }

    std::uint64_t triangles = 0;
    for (const tinyobj::shape_t& shape : reader.GetShapes())
        triangles += shape.mesh.num_face_vertices.size();
    if (triangles > limits.max_triangles)
        Fail(path, std::to_string(triangles) + " triangles, above the limit of " +
                       std::to_string(limits.max_triangles) + " triangles");
    mesh.triangles.reserve(triangles);
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        std::size_t next = 0;
        for (const unsigned char corners : shape.mesh.num_face_vertices) {
            if (corners != 3)  // triangulation leaves only triangles, unless a face is broken
                Fail(path,
                     "face with " + std::to_string(corners) + " vertices after triangulation");
            std::array<std::uint32_t, 3> t{};
            for (int k = 0; k < 3; ++k) {
                const int index = shape.mesh.indices[next++].vertex_index;
                // Negative (relative) indices are resolved by tinyobjloader; what remains out of
                // range refers to a vertex that does not exist.
                if (index < 0 || static_cast<std::size_t>(index) >= vertex_count)
                    Fail(path, "triangle " + std::to_string(mesh.triangles.size() + 1) +
                                   " refers to vertex " + std::to_string(index + 1) + " of " +
                                   std::to_string(vertex_count));
                t[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(index);
            }
            mesh.triangles.push_back(t);
        }
    }
    if (mesh.triangles.empty()) Fail(path, "no triangles");
    return mesh;
}

}  // namespace sssval::scene
