#pragma once
// A mesh file by its extension: .obj (obj_loader.h, tinyobjloader), .ply (ply_loader.h) and
// .stl (stl_loader.h); the extension's case does not matter.

#include <string>

#include "scene/triangle_mesh.h"

namespace sssval::scene {

/// \throw BadInput "FILE: unknown mesh format '.EXT': OBJ, PLY or STL" and the loaders' errors
TriangleMesh LoadMeshFile(const std::string& path);

/// \brief The loaders' error: BadInput "FILE: reason".
[[noreturn]] void FailMeshFile(const std::string& path, const std::string& reason);

/// \brief A library's message on one line (the project's errors are one line): trailing line
///        ends dropped, inner ones turned into spaces.
std::string OneLine(std::string text);

}  // namespace sssval::scene
