#pragma once
// A mesh file by its extension: .obj (obj_loader.h, tinyobjloader), .ply and .stl
// (ply_stl_loader.h, assimp); the extension's case does not matter.

#include <string>

#include "scene/triangle_mesh.h"

namespace sssval::scene {

/// \throw BadInput "FILE: unknown mesh format '.EXT': OBJ, PLY or STL" and the loaders' errors
TriangleMesh LoadMeshFile(const std::string& path);

}  // namespace sssval::scene
