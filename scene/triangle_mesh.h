#pragma once
// An indexed triangle mesh in scene units (mm): the one mesh type of scene/, whether read from
// an OBJ file or generated (procedural.h). A translucent object's mesh must be closed and
// outward oriented (mesh_validation.h, docs/rendering.md#1-scene-conventions): every edge shared by
// exactly two triangles in opposite order, positive signed volume, no degenerate triangle.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.h"

namespace sssval::scene {

struct TriangleMesh {
    std::vector<Vec3> vertices;                           ///< positions (mm)
    std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise seen from outside
    std::string name;                                     ///< file or shape name, for messages
    /// What was changed to make the file's mesh usable, in words ("closed 2 holes: ..."); empty
    /// when nothing was (hole_filling.h).
    std::string repair;
};

}  // namespace sssval::scene
