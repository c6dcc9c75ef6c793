#pragma once
// PLY and STL meshes (issue 25 part 4) through Debian's Open Asset Import Library (assimp 5):
// ASCII and binary PLY and STL, polygons triangulated by the library, every mesh of the file
// as one indexed triangle mesh. STL stores each triangle's corners apart, so corners at the
// same position are welded into one vertex (exactly equal coordinates only), which makes a
// closed STL surface closed here too. assimp reads in single precision: coordinates keep 24
// bits (a file's doubles are rounded, as STL's own floats are not).

#include <cstdint>
#include <string>

#include "scene/obj_loader.h"
#include "scene/triangle_mesh.h"

namespace sssval::scene {

/// \brief Reads the triangles of a .ply or .stl file; the mesh is named after the file.
/// \throw BadInput "FILE: reason" (one line) when the file is missing, unreadable, larger than
///        the limit, not a mesh assimp reads (its message), holds points or lines, a
///        non-finite vertex, no triangle, or more triangles than the limit
TriangleMesh LoadPlyOrStl(const std::string& path, const ObjLimits& limits = {});

}  // namespace sssval::scene
