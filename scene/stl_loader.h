#pragma once
// STL meshes (issue 25 part 4, issue 23): binary (an 80-byte header, a 32-bit triangle count,
// 50 bytes per triangle) and ASCII ("solid NAME", facets of "facet normal", "outer loop",
// three "vertex X Y Z", "endloop", "endfacet", then "endsolid"; several solids in one file are
// one mesh). Our own strict reader for the reasons in ply_loader.h. A file is binary exactly when
// its size is 84 + 50 N bytes for the count N it states (binary files may begin with "solid"
// too); otherwise it must be ASCII. STL stores each triangle's corners apart, so corners at
// equal positions are welded into one vertex (mesh_reading.h), which makes a closed STL surface
// closed here too. The facet normals are not used: the corners' order gives the orientation.

#include <string>

#include "scene/obj_loader.h"
#include "scene/triangle_mesh.h"

namespace sssval::scene {

/// \brief Reads the triangles of a .stl file; the mesh is named after the file.
/// \throw BadInput "FILE: reason" or "FILE:LINE: reason" (ASCII) for a file missing, unreadable
///        or above the size limit, neither binary of the stated size nor ASCII, a malformed or
///        truncated ASCII facet, a non-finite vertex, no triangle, or more triangles than the
///        limit
TriangleMesh LoadStl(const std::string& path, const ObjLimits& limits = {});

}  // namespace sssval::scene
