// PLY meshes (scene "mesh" shapes, `sssval mc --mesh`): scene/ply_loader.h, then
// what a scene may ask of the mesh: its holes closed (scene/hole_filling.h, CGAL) and the
// closed-mesh check every medium passes (scene/mesh_validation.h).
#include "fuzz/mesh_file_target.h"

SSSVAL_FUZZ_TARGET(ply) {
    sssval::fuzz::RunMeshFileTarget(data, ".ply");
}
