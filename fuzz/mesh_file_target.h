#pragma once
// The body the PLY and STL targets share: one file through its loader, hole filling and
// the closed-mesh check, the order a scene with "close_holes": true runs them in.

#include <string>
#include <string_view>

#include "fuzz/fuzz_target.h"
#include "scene/hole_filling.h"
#include "scene/mesh_validation.h"
#include "scene/ply_loader.h"
#include "scene/stl_loader.h"

namespace sssval::fuzz {

inline void RunMeshFileTarget(std::string_view data, std::string_view suffix) {
    const bool ply = suffix == ".ply";
    // Small limits keep each input fast; the limits themselves are tested in tests/scene.
    scene::ObjLimits limits;
    limits.max_file_bytes = 1 << 20;
    limits.max_triangles = 100'000;
    const std::string file = FuzzInputFile(data, suffix);
    scene::TriangleMesh mesh = ply ? scene::LoadPly(file, limits) : scene::LoadStl(file, limits);
    // Hole filling is refined and faired (a sparse solve): kept to small meshes, where a
    // fuzzed input still reaches every branch of its manifold checks.
    if (mesh.triangles.size() <= 2'000) (void)scene::CloseHoles(mesh);
    scene::ValidateClosedMesh(mesh);
}

}  // namespace sssval::fuzz
