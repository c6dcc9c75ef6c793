#include "scene/stl_loader.h"

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "core/bounded_read.h"
#include "core/errors.h"
#include "scene/mesh_file.h"
#include "scene/mesh_reading.h"

namespace sssval::scene {
namespace {

constexpr std::size_t kBinaryHeader = 84, kBinaryTriangle = 50;

std::uint32_t LittleEndian32(const char* at) {
    unsigned char b[4];
    std::memcpy(b, at, 4);
    return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 |
           std::uint32_t{b[3]} << 24;
}

TriangleMesh ReadBinary(const std::string& path, const std::string& bytes, std::uint32_t count,
                        const ObjLimits& limits) {
    MeshWelder welder(path, limits);
    if (count > limits.max_triangles)
        FailMeshFile(path, std::to_string(count) + " triangles, above the limit of " +
                               std::to_string(limits.max_triangles));
    for (std::uint32_t t = 0; t < count; ++t) {
        // Each triangle: a normal, three corners (12 little-endian floats), 2 attribute bytes.
        const char* record = bytes.data() + kBinaryHeader + kBinaryTriangle * t + 12;
        std::array<std::uint32_t, 3> corner{};
        for (int k = 0; k < 3; ++k) {
            std::array<double, 3> p{};
            for (int a = 0; a < 3; ++a)
                p[a] = std::bit_cast<float>(LittleEndian32(record + 12 * k + 4 * a));
            corner[k] = welder.Vertex(p, "triangle " + std::to_string(t));
        }
        welder.Triangle(corner[0], corner[1], corner[2]);
    }
    return welder.Finish();
}

TriangleMesh ReadAscii(const std::string& path, const std::string& bytes, const ObjLimits& limits) {
    MeshWelder welder(path, limits);
    TokenCursor words(bytes);
    auto fail = [&](const std::string& reason) -> void {
        FailMeshFile(path + ":" + std::to_string(words.Line()), reason);
    };
    auto expect = [&](std::string_view word) {
        const std::string_view got = words.Next();
        // Appended: "literal" + std::string&& trips GCC 12's false -Wrestrict (GCC bug 105329).
        if (got != word)
            fail("expected '" + std::string(word) + "', found " +
                 (got.empty() ? std::string("the end of the file")
                              : std::string("'").append(got).append("'")));
    };
    // The rest of a "solid NAME" or "endsolid NAME" line is its name.
    auto skip_name = [&] {
        while (!words.AtLineEnd()) words.Next();
    };
    std::string_view word = words.Next();
    if (word != "solid")
        FailMeshFile(path,
                     "not an STL file: neither binary (84 + 50 N bytes) nor ASCII "
                     "(starting 'solid')");
    while (word == "solid") {
        skip_name();
        for (word = words.Next(); word == "facet"; word = words.Next()) {
            expect("normal");
            for (int a = 0; a < 3; ++a)
                if (!ParseDoubleToken(words.Next())) fail("a facet normal needs three numbers");
            expect("outer");
            expect("loop");
            std::array<std::uint32_t, 3> corner{};
            for (int k = 0; k < 3; ++k) {
                expect("vertex");
                std::array<double, 3> p{};
                for (int a = 0; a < 3; ++a) {
                    const std::string_view token = words.Next();
                    const auto v = ParseDoubleToken(token);
                    if (!v) fail("vertex coordinate '" + std::string(token) + "' is not a number");
                    p[a] = *v;
                }
                corner[k] = welder.Vertex(p, "line " + std::to_string(words.Line()));
            }
            const std::string_view end = words.Next();
            if (end == "vertex") fail("a facet of more than three corners: triangulate it before");
            if (end != "endloop") fail("expected 'endloop', found '" + std::string(end) + "'");
            expect("endfacet");
            welder.Triangle(corner[0], corner[1], corner[2]);
        }
        if (word != "endsolid")
            fail(word.empty()
                     ? "the file ends without 'endsolid'"
                     : "expected 'facet' or 'endsolid', found '" + std::string(word) + "'");
        skip_name();
        word = words.Next();
    }
    if (!word.empty()) fail("data after 'endsolid': '" + std::string(word) + "'");
    return welder.Finish();
}

}  // namespace

TriangleMesh LoadStl(const std::string& path, const ObjLimits& limits) {
    const std::string bytes = ReadFileBounded(path, limits.max_file_bytes, "mesh file");
    if (bytes.size() >= kBinaryHeader) {
        const std::uint32_t count = LittleEndian32(bytes.data() + 80);
        if (bytes.size() == kBinaryHeader + kBinaryTriangle * std::uint64_t{count})
            return ReadBinary(path, bytes, count, limits);
    }
    return ReadAscii(path, bytes, limits);
}

}  // namespace sssval::scene
