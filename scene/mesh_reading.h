#pragma once
// What the PLY and STL readers (ply_loader.h, stl_loader.h) share: a cursor over whitespace-
// separated tokens that knows its line, strict number parsing, and the welding of corners at
// equal positions into one vertex with the limits every mesh reader enforces.

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "scene/mesh_file.h"
#include "scene/obj_loader.h"
#include "scene/triangle_mesh.h"

namespace sssval::scene {

/// Whitespace-separated tokens of a text, with the 1-based line of the last one returned.
class TokenCursor {
  public:
    explicit TokenCursor(std::string_view text, std::size_t start = 0, int first_line = 1)
        : text_(text), at_(start), line_(first_line) {}

    /// \brief The next token, or an empty view at the end of the text.
    std::string_view Next() {
        while (at_ < text_.size() && IsSpace(text_[at_])) {
            if (text_[at_] == '\n') ++line_;
            ++at_;
        }
        const std::size_t begin = at_;
        while (at_ < text_.size() && !IsSpace(text_[at_])) ++at_;
        token_line_ = line_;
        return text_.substr(begin, at_ - begin);
    }

    /// \brief The next token if it ends its line (nothing but blanks follow it on the line).
    bool AtLineEnd() const {
        for (std::size_t i = at_; i < text_.size() && text_[i] != '\n'; ++i)
            if (!IsSpace(text_[i])) return false;
        return true;
    }

    /// The line of the token Next() returned last.
    int Line() const { return token_line_; }

  private:
    static bool IsSpace(char c) {
        return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
    }

    std::string_view text_;
    std::size_t at_ = 0;
    int line_ = 1, token_line_ = 1;
};

/// \brief token as a double when the whole token is one (finite or not), else nullopt.
inline std::optional<double> ParseDoubleToken(std::string_view token) {
    double value = 0.0;
    const char* end = token.data() + token.size();
    const auto [ptr, error] = std::from_chars(token.data(), end, value);
    if (token.empty() || error != std::errc() || ptr != end) return std::nullopt;
    return value;
}

/// \brief token as an integer when the whole token is one in range, else nullopt.
inline std::optional<long long> ParseIntegerToken(std::string_view token) {
    long long value = 0;
    const char* end = token.data() + token.size();
    const auto [ptr, error] = std::from_chars(token.data(), end, value);
    if (token.empty() || error != std::errc() || ptr != end) return std::nullopt;
    return value;
}

/// A TriangleMesh built corner by corner: corners at exactly equal positions become one vertex
/// (an STL file stores each triangle's corners apart; a PLY file may split a vertex for its
/// normals), so a closed surface in the file is closed here too.
class MeshWelder {
  public:
    MeshWelder(const std::string& path, const ObjLimits& limits) : path_(path), limits_(limits) {
        mesh_.name = path;
    }

    /// \brief The welded index of a corner at p.
    /// \param where names the corner in messages ("vertex 12", "line 40")
    std::uint32_t Vertex(const std::array<double, 3>& p, const std::string& where) {
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            FailMeshFile(path_, where + ": a coordinate is not finite");
        const auto [at, inserted] =
            welded_.emplace(p, static_cast<std::uint32_t>(mesh_.vertices.size()));
        if (inserted) mesh_.vertices.push_back({p[0], p[1], p[2]});
        return at->second;
    }

    void Triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        if (mesh_.triangles.size() >= limits_.max_triangles)
            FailMeshFile(path_,
                         "more than " + std::to_string(limits_.max_triangles) + " triangles");
        mesh_.triangles.push_back({a, b, c});
    }

    /// \throw BadInput "FILE: no triangle" for a mesh without one
    TriangleMesh Finish() {
        if (mesh_.triangles.empty()) FailMeshFile(path_, "no triangle");
        return std::move(mesh_);
    }

  private:
    std::string path_;
    ObjLimits limits_;
    TriangleMesh mesh_;
    std::map<std::array<double, 3>, std::uint32_t> welded_;
};

}  // namespace sssval::scene
