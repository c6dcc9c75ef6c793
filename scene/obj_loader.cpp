#include "scene/obj_loader.h"

#include <tiny_obj_loader.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/bounded_read.h"
#include "core/errors.h"
#include "scene/mesh_file.h"

namespace sssval::scene {

namespace {

bool IsBlank(char c) {
    return c == ' ' || c == '\t';
}

// The blank-separated tokens of a line, up to a '#' comment.
std::vector<std::string_view> Tokens(std::string_view line) {
    std::vector<std::string_view> tokens;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && IsBlank(line[i])) ++i;
        if (i == line.size() || line[i] == '#') break;
        const std::size_t start = i;
        while (i < line.size() && !IsBlank(line[i])) ++i;
        tokens.push_back(line.substr(start, i - start));
    }
    return tokens;
}

// A finite decimal number, the whole token (an optional leading '+' as OBJ writers emit).
bool IsFiniteNumber(std::string_view token) {
    if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
    double value = 0.0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    return ec == std::errc() && end == token.data() + token.size() && std::isfinite(value);
}

// A nonzero OBJ index (negative = relative), the whole text.
bool IsIndex(std::string_view text) {
    long long value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return ec == std::errc() && end == text.data() + text.size() && value != 0 &&
           std::llabs(value) <= std::numeric_limits<int>::max();
}

// A face corner: v, v/t, v//n or v/t/n, each a nonzero integer.
bool IsFaceCorner(std::string_view token) {
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t slash = token.find('/', start);
        parts.push_back(
            token.substr(start, slash == std::string_view::npos ? slash : slash - start));
        if (slash == std::string_view::npos) break;
        start = slash + 1;
    }
    if (parts.size() > 3 || !IsIndex(parts[0])) return false;
    if (parts.size() == 2) return IsIndex(parts[1]);
    if (parts.size() == 3) return (parts[1].empty() || IsIndex(parts[1])) && IsIndex(parts[2]);
    return true;
}

// tinyobjloader reads what it cannot parse as 0 (a coordinate "nan", "five" or "1e999", a
// missing z, a face corner "x"): a different mesh, silently. Every token of the lines it reads
// into the mesh's attributes and faces (v, vn, vt, f) is checked here first, naming FILE:LINE.
void CheckObjText(const std::string& path, std::string_view text) {
    std::size_t line_number = 0;
    std::size_t start = 0;
    while (start < text.size()) {
        // Lines end in "\n", "\r\n" or a lone "\r", as tinyobjloader reads them.
        std::size_t end = text.find_first_of("\r\n", start);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view line = text.substr(start, end - start);
        start = end + (end + 1 < text.size() && text[end] == '\r' && text[end + 1] == '\n' ? 2 : 1);
        ++line_number;
        const std::vector<std::string_view> tokens = Tokens(line);
        if (tokens.empty()) continue;
        const std::string_view kind = tokens[0];
        const std::size_t n = tokens.size() - 1;
        const std::string where = path + ":" + std::to_string(line_number) + ": ";
        auto fail = [&](const std::string& reason) {
            throw BadInput(where + "'" + std::string(kind) + "' line: " + reason);
        };
        if (kind == "v" || kind == "vn" || kind == "vt") {
            const std::size_t lo = kind == "vt" ? 1 : 3, hi = kind == "v" ? 7 : 3;
            if (n < lo || n > hi)
                fail(std::to_string(n) + " numbers, expected " +
                     (lo == hi ? std::to_string(lo)
                               : std::to_string(lo) + " to " + std::to_string(hi)));
            for (std::size_t i = 1; i < tokens.size(); ++i)
                if (!IsFiniteNumber(tokens[i]))
                    // append(): GCC 12 warns falsely on "literal" + std::string&& (bug 105329)
                    fail(std::string("'").append(tokens[i]).append("' is not a finite number"));
        } else if (kind == "f") {
            if (n < 3) fail(std::to_string(n) + " corners, expected at least 3");
            for (std::size_t i = 1; i < tokens.size(); ++i)
                if (!IsFaceCorner(tokens[i]))
                    fail("corner '" + std::string(tokens[i]) +
                         "' is not v, v/t, v//n or v/t/n with nonzero integer indices");
        }
    }
}

}  // namespace

TriangleMesh LoadObj(const std::string& path, const ObjLimits& limits) {
    // The project's reader of input files (core/bounded_read.h): a directory, a device such as
    // /dev/zero, a FIFO or a socket is refused by name, and a file past the limit unread.
    const std::string text = ReadFileBounded(path, limits.max_file_bytes, "OBJ mesh");
    CheckObjText(path, text);

    // The checked text is the one parsed (the file is read once).
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;  // materials are not used: a missing .mtl is only a warning
    if (!reader.ParseFromString(text, "", config)) {
        const std::string error = OneLine(reader.Error());
        FailMeshFile(path, error.empty() ? "malformed OBJ" : "malformed OBJ: " + error);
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
            FailMeshFile(path, "vertex " + std::to_string(i + 1) + " is not finite");
        mesh.vertices.push_back(v);
    }

    std::uint64_t triangles = 0;
    for (const tinyobj::shape_t& shape : reader.GetShapes())
        triangles += shape.mesh.num_face_vertices.size();
    if (triangles > limits.max_triangles)
        FailMeshFile(path, std::to_string(triangles) + " triangles, above the limit of " +
                               std::to_string(limits.max_triangles) + " triangles");
    mesh.triangles.reserve(triangles);
    for (const tinyobj::shape_t& shape : reader.GetShapes()) {
        std::size_t next = 0;
        for (const unsigned char corners : shape.mesh.num_face_vertices) {
            if (corners != 3)  // triangulation leaves only triangles, unless a face is broken
                FailMeshFile(
                    path, "face with " + std::to_string(corners) + " vertices after triangulation");
            std::array<std::uint32_t, 3> t{};
            for (int k = 0; k < 3; ++k) {
                const int index = shape.mesh.indices[next++].vertex_index;
                // Negative (relative) indices are resolved by tinyobjloader; what remains out of
                // range refers to a vertex that does not exist.
                if (index < 0 || static_cast<std::size_t>(index) >= vertex_count)
                    FailMeshFile(path, "triangle " + std::to_string(mesh.triangles.size() + 1) +
                                           " refers to vertex " + std::to_string(index + 1) +
                                           " of " + std::to_string(vertex_count));
                t[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(index);
            }
            mesh.triangles.push_back(t);
        }
    }
    if (mesh.triangles.empty()) FailMeshFile(path, "no triangles");
    return mesh;
}

}  // namespace sssval::scene
