#include "scene/ply_loader.h"

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/bounded_read.h"
#include "core/errors.h"
#include "scene/mesh_file.h"
#include "scene/mesh_reading.h"

namespace sssval::scene {
namespace {

constexpr std::size_t kMaxHeaderBytes = 1 << 16;
constexpr long long kMaxListLength = 65535;

enum class Kind { kSigned, kUnsigned, kReal };

struct NumberType {
    std::string_view name;
    int bytes;
    Kind kind;
};

// The PLY number types under both their names.
constexpr std::array<NumberType, 16> kTypes = {{{"char", 1, Kind::kSigned},
                                                {"int8", 1, Kind::kSigned},
                                                {"uchar", 1, Kind::kUnsigned},
                                                {"uint8", 1, Kind::kUnsigned},
                                                {"short", 2, Kind::kSigned},
                                                {"int16", 2, Kind::kSigned},
                                                {"ushort", 2, Kind::kUnsigned},
                                                {"uint16", 2, Kind::kUnsigned},
                                                {"int", 4, Kind::kSigned},
                                                {"int32", 4, Kind::kSigned},
                                                {"uint", 4, Kind::kUnsigned},
                                                {"uint32", 4, Kind::kUnsigned},
                                                {"float", 4, Kind::kReal},
                                                {"float32", 4, Kind::kReal},
                                                {"double", 8, Kind::kReal},
                                                {"float64", 8, Kind::kReal}}};

struct Property {
    std::string name;
    NumberType type{};
    std::optional<NumberType> count_type;  ///< set for a list property
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
};

enum class Format { kAscii, kLittleEndian, kBigEndian };

/// The header: the body's format and its elements, and where the body starts.
struct Header {
    Format format = Format::kAscii;
    std::vector<Element> elements;
    std::size_t body = 0;
    int body_line = 1;
};

class PlyReader {
  public:
    PlyReader(const std::string& path, const std::string& bytes, const ObjLimits& limits)
        : path_(path), bytes_(bytes), limits_(limits) {}

    TriangleMesh Read() {
        ReadHeader();
        const Element* vertices = nullptr;
        const Element* faces = nullptr;
        for (const Element& e : header_.elements) {
            if (e.name == "vertex") vertices = &e;
            if (e.name == "face") faces = &e;
        }
        if (vertices == nullptr) FailMeshFile(path_, "no element 'vertex'");
        if (faces == nullptr) FailMeshFile(path_, "no element 'face': points are not a surface");
        for (const char* axis : {"x", "y", "z"})
            if (Find(*vertices, axis, false) < 0)
                FailMeshFile(path_,
                             std::string("element 'vertex' has no scalar property '") + axis + "'");
        if (Find(*faces, "vertex_indices", true) < 0 && Find(*faces, "vertex_index", true) < 0)
            FailMeshFile(path_, "element 'face' has no list property 'vertex_indices'");

        cursor_.emplace(bytes_, header_.body, header_.body_line);
        at_ = header_.body;
        for (const Element& e : header_.elements) ReadElement(e);
        if (header_.format == Format::kAscii) {
            if (!cursor_->Next().empty()) Fail(cursor_->Line(), "data after the last element");
        } else if (at_ != bytes_.size()) {
            FailMeshFile(path_,
                         std::to_string(bytes_.size() - at_) + " bytes after the last element");
        }
        return BuildMesh();
    }

  private:
    [[noreturn]] void Fail(int line, const std::string& reason) const {
        FailMeshFile(path_ + ":" + std::to_string(line), reason);
    }

    static std::optional<NumberType> TypeNamed(std::string_view name) {
        for (const NumberType& t : kTypes)
            if (t.name == name) return t;
        return std::nullopt;
    }

    static int Find(const Element& e, std::string_view name, bool list) {
        for (std::size_t i = 0; i < e.properties.size(); ++i)
            if (e.properties[i].name == name && e.properties[i].count_type.has_value() == list)
                return static_cast<int>(i);
        return -1;
    }

    void ReadHeader() {
        const std::size_t end = bytes_.find("end_header", 0);
        if (bytes_.compare(0, 3, "ply") != 0 ||
            (bytes_.size() > 3 && bytes_[3] != '\n' && bytes_[3] != '\r'))
            FailMeshFile(path_, "not a PLY file: it does not start with the line 'ply'");
        if (end == std::string::npos || end > kMaxHeaderBytes)
            FailMeshFile(path_, "no 'end_header' line in the first " +
                                    std::to_string(kMaxHeaderBytes) + " bytes");
        std::size_t at = 0;
        int line = 0;
        bool format_seen = false;
        for (;;) {
            const std::size_t eol = bytes_.find('\n', at);
            if (eol == std::string::npos) FailMeshFile(path_, "the header does not end");
            std::string_view text(bytes_.data() + at, eol - at);
            if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
            at = eol + 1;
            ++line;
            TokenCursor words(text);
            const std::string_view keyword = words.Next();
            if (line == 1) continue;  // "ply", checked above
            if (keyword == "end_header") {
                if (!words.Next().empty()) Fail(line, "text after 'end_header'");
                break;
            }
            if (keyword == "comment" || keyword == "obj_info" || keyword.empty()) continue;
            if (keyword == "format") {
                const std::string_view name = words.Next(), version = words.Next();
                if (format_seen) Fail(line, "a second 'format' line");
                format_seen = true;
                if (name == "ascii")
                    header_.format = Format::kAscii;
                else if (name == "binary_little_endian")
                    header_.format = Format::kLittleEndian;
                else if (name == "binary_big_endian")
                    header_.format = Format::kBigEndian;
                else
                    Fail(line, "unknown format '" + std::string(name) + "'");
                if (version != "1.0" || !words.Next().empty())
                    Fail(line, "the format line must end in version 1.0");
            } else if (keyword == "element") {
                const std::string_view name = words.Next();
                const auto count = ParseIntegerToken(words.Next());
                if (name.empty() || !count || *count < 0 || !words.Next().empty())
                    Fail(line, "expected 'element NAME COUNT' with COUNT >= 0");
                header_.elements.push_back(
                    {std::string(name), static_cast<std::uint64_t>(*count), {}});
            } else if (keyword == "property") {
                if (header_.elements.empty()) Fail(line, "a property before any element");
                Property p;
                std::string_view type = words.Next();
                if (type == "list") {
                    p.count_type = TypeNamed(words.Next());
                    if (!p.count_type || p.count_type->kind == Kind::kReal)
                        Fail(line, "a list's count type must be an integer type");
                    type = words.Next();
                }
                const auto t = TypeNamed(type);
                if (!t) Fail(line, "unknown property type '" + std::string(type) + "'");
                p.type = *t;
                p.name = std::string(words.Next());
                if (p.name.empty() || !words.Next().empty())
                    Fail(line, "expected 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
                if (p.count_type && p.type.kind == Kind::kReal &&
                    (p.name == "vertex_indices" || p.name == "vertex_index"))
                    Fail(line, "vertex indices must be of an integer type");
                header_.elements.back().properties.push_back(p);
            } else {
                Fail(line, "unknown header line '" + std::string(keyword) + "'");
            }
        }
        if (!format_seen) FailMeshFile(path_, "no 'format' line in the header");
        header_.body = at;
        header_.body_line = line + 1;
        // Element counts against the bytes left, before anything is allocated.
        const std::uint64_t left = bytes_.size() - at;
        for (const Element& e : header_.elements) {
            std::uint64_t smallest = 0;
            for (const Property& p : e.properties)
                smallest += header_.format == Format::kAscii
                                ? 2
                                : static_cast<std::uint64_t>(p.count_type ? p.count_type->bytes
                                                                          : p.type.bytes);
            if (smallest == 0 && e.count > 0)
                FailMeshFile(path_, "element '" + e.name + "' has records but no properties");
            if (smallest > 0 && e.count > left / smallest)
                FailMeshFile(path_, "element '" + e.name + "' claims " + std::to_string(e.count) +
                                        " records; the file's " + std::to_string(left) +
                                        " bytes of data hold at most " +
                                        std::to_string(left / smallest));
        }
    }

    /// One number of the body as a double (integers are exact: at most 32 bits).
    double ReadNumber(const NumberType& type, const std::string& what) {
        if (header_.format == Format::kAscii) {
            const std::string_view token = cursor_->Next();
            if (token.empty()) FailMeshFile(path_, "the file ends inside " + what);
            if (type.kind == Kind::kReal) {
                const auto v = ParseDoubleToken(token);
                if (!v)
                    Fail(cursor_->Line(), what + ": '" + std::string(token) + "' is not a number");
                return *v;
            }
            const auto v = ParseIntegerToken(token);
            const int bits = 8 * type.bytes;
            const long long lo = type.kind == Kind::kSigned ? -(1LL << (bits - 1)) : 0;
            const long long hi =
                type.kind == Kind::kSigned ? (1LL << (bits - 1)) - 1 : (1LL << bits) - 1;
            if (!v || *v < lo || *v > hi)
                Fail(cursor_->Line(),
                     what + ": '" + std::string(token) + "' is not a " + std::string(type.name));
            return static_cast<double>(*v);
        }
        if (bytes_.size() - at_ < static_cast<std::size_t>(type.bytes))
            FailMeshFile(path_, "the file ends inside " + what);
        unsigned char raw[8];
        std::memcpy(raw, bytes_.data() + at_, type.bytes);
        at_ += type.bytes;
        const bool swap =
            (header_.format == Format::kBigEndian) == (std::endian::native == std::endian::little);
        if (swap)
            for (int i = 0; i < type.bytes / 2; ++i) std::swap(raw[i], raw[type.bytes - 1 - i]);
        switch (type.bytes) {
            case 1:
                return type.kind == Kind::kSigned
                           ? static_cast<double>(static_cast<std::int8_t>(raw[0]))
                           : static_cast<double>(raw[0]);
            case 2: {
                std::uint16_t u;
                std::memcpy(&u, raw, 2);
                return type.kind == Kind::kSigned
                           ? static_cast<double>(static_cast<std::int16_t>(u))
                           : static_cast<double>(u);
            }
            case 4: {
                std::uint32_t u;
                std::memcpy(&u, raw, 4);
                if (type.kind == Kind::kReal) return static_cast<double>(std::bit_cast<float>(u));
                return type.kind == Kind::kSigned
                           ? static_cast<double>(static_cast<std::int32_t>(u))
                           : static_cast<double>(u);
            }
            default: {
                std::uint64_t u;
                std::memcpy(&u, raw, 8);
                return std::bit_cast<double>(u);
            }
        }
    }

    void ReadElement(const Element& e) {
        const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
        const int x = is_vertex ? Find(e, "x", false) : -1,
                  y = is_vertex ? Find(e, "y", false) : -1,
                  z = is_vertex ? Find(e, "z", false) : -1;
        int corners = is_face ? Find(e, "vertex_indices", true) : -1;
        if (is_face && corners < 0) corners = Find(e, "vertex_index", true);
        for (std::uint64_t r = 0; r < e.count; ++r) {
            const std::string what = e.name + " " + std::to_string(r);
            std::array<double, 3> p{};
            for (std::size_t k = 0; k < e.properties.size(); ++k) {
                const Property& prop = e.properties[k];
                if (!prop.count_type) {
                    const double v = ReadNumber(prop.type, what);
                    if (static_cast<int>(k) == x) p[0] = v;
                    if (static_cast<int>(k) == y) p[1] = v;
                    if (static_cast<int>(k) == z) p[2] = v;
                    continue;
                }
                const double length = ReadNumber(*prop.count_type, what);
                if (length < 0 || length > kMaxListLength)
                    FailMeshFile(path_, what + ": a list of " + FormatLength(length) +
                                            " items (at most " + std::to_string(kMaxListLength) +
                                            ")");
                const bool keep = static_cast<int>(k) == corners;
                if (keep && length < 3)
                    FailMeshFile(path_, what + " has " + FormatLength(length) +
                                            " corners: points and lines are not a surface");
                if (keep) face_starts_.push_back(face_corners_.size());
                for (long long i = 0; i < static_cast<long long>(length); ++i) {
                    const double index = ReadNumber(prop.type, what);
                    if (keep) face_corners_.push_back(index);
                }
            }
            if (is_vertex) points_.push_back(p);
        }
    }

    static std::string FormatLength(double length) {
        return std::to_string(static_cast<long long>(length));
    }

    TriangleMesh BuildMesh() {
        MeshWelder welder(path_, limits_);
        std::vector<std::uint32_t> welded(points_.size());
        for (std::size_t v = 0; v < points_.size(); ++v)
            welded[v] = welder.Vertex(points_[v], "vertex " + std::to_string(v));
        face_starts_.push_back(face_corners_.size());
        for (std::size_t f = 0; f + 1 < face_starts_.size(); ++f) {
            const std::size_t begin = face_starts_[f], n = face_starts_[f + 1] - begin;
            std::vector<std::uint32_t> corner(n);
            for (std::size_t i = 0; i < n; ++i) {
                const double index = face_corners_[begin + i];
                if (index < 0 || index >= static_cast<double>(points_.size()))
                    FailMeshFile(path_, "face " + std::to_string(f) + ": vertex index " +
                                            FormatLength(index) + " out of range (" +
                                            std::to_string(points_.size()) + " vertices)");
                corner[i] = static_cast<std::uint32_t>(index);
            }
            if (n > 3) CheckFan(f, corner);
            for (std::size_t i = 1; i + 1 < n; ++i)
                welder.Triangle(welded[corner[0]], welded[corner[i]], welded[corner[i + 1]]);
        }
        return welder.Finish();
    }

    /// A polygon's fan from its first corner is its triangulation when every fan triangle turns
    /// the way the polygon does (Newell's normal).
    void CheckFan(std::size_t f, const std::vector<std::uint32_t>& corner) const {
        auto at = [&](std::size_t i) { return points_[corner[i % corner.size()]]; };
        std::array<double, 3> normal{};
        for (std::size_t i = 0; i < corner.size(); ++i) {
            const auto a = at(i), b = at(i + 1);
            normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
            normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
            normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
        }
        const auto p0 = at(0);
        for (std::size_t i = 1; i + 1 < corner.size(); ++i) {
            const auto p = at(i), q = at(i + 1);
            const std::array<double, 3> u = {p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
            const std::array<double, 3> w = {q[0] - p0[0], q[1] - p0[1], q[2] - p0[2]};
            const double turn = (u[1] * w[2] - u[2] * w[1]) * normal[0] +
                                (u[2] * w[0] - u[0] * w[2]) * normal[1] +
                                (u[0] * w[1] - u[1] * w[0]) * normal[2];
            if (!(turn > 0.0))
                FailMeshFile(path_, "face " + std::to_string(f) + " (" +
                                        std::to_string(corner.size()) +
                                        " corners) is not convex from its first corner: "
                                        "triangulate it before");
        }
    }

    std::string path_;
    const std::string& bytes_;
    ObjLimits limits_;
    Header header_;
    std::optional<TokenCursor> cursor_;
    std::size_t at_ = 0;
    std::vector<std::array<double, 3>> points_;
    std::vector<std::size_t> face_starts_;
    std::vector<double> face_corners_;
};

}  // namespace

TriangleMesh LoadPly(const std::string& path, const ObjLimits& limits) {
    const std::string bytes = ReadFileBounded(path, limits.max_file_bytes, "mesh file");
    return PlyReader(path, bytes, limits).Read();
}

}  // namespace sssval::scene
