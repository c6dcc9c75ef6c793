#pragma once
// PLY meshes (Turk's polygon file format; issue 25 part 4, issue 23): ASCII, binary little- and
// big-endian. Read by our own strict reader, not a library's: Debian 12's assimp 5.2.5 leaks on
// a malformed header (the fuzz campaign's seventh input) and has PLY heap overflows fixed only
// upstream since (assimp#5729, assimp#5738), and CGAL 5.5's PLY reader reads past the end of a
// binary file into uninitialised values and sizes lists from unchecked counts
// (docs/guide/reliability.md#what-sssval-guarantees-under-bad-input-kills-and-concurrency).
//
// What is read: the element "vertex" with scalar properties x, y, z (any PLY number type, in
// double precision) and the element "face" with a list property "vertex_indices" (or
// "vertex_index"); every other element and property is skipped by its declared layout. A face
// of more than three corners is split into a fan from its first corner, which must see every
// other edge turning the same way (a convex face, or one whose first corner sees all of it).
// Corners at equal positions are welded into one vertex (mesh_reading.h).
//
// Bounded before anything is allocated: the file size (ObjLimits), element counts against the
// bytes left (a binary record has a known smallest size; an ASCII one at least two bytes per
// number), the face count against the triangle limit, list lengths below 65536.

#include <string>

#include "scene/obj_loader.h"
#include "scene/triangle_mesh.h"

namespace sssval::scene {

/// \brief Reads the triangles of a .ply file; the mesh is named after the file.
/// \throw BadInput "FILE: reason" or "FILE:LINE: reason" (header lines, ASCII bodies) for a file
///        missing, unreadable or above the size limit, a malformed header, a body that ends early
///        or holds trailing data, a number that is not one, a non-finite vertex, a face of fewer
///        than three corners, an index out of range, a face the fan cannot split, no triangle,
///        or more triangles than the limit
TriangleMesh LoadPly(const std::string& path, const ObjLimits& limits = {});

}  // namespace sssval::scene
