// OBJ meshes (scene "mesh" shapes, `sssval mc --mesh`): scene/obj_loader.h, then the closed-mesh
// check every mesh passes before it is used as a medium (scene/mesh_validation.h).
#include "fuzz/fuzz_target.h"
#include "scene/mesh_validation.h"
#include "scene/obj_loader.h"

SSSVAL_FUZZ_TARGET(obj) {
    // Small limits keep each fuzz input fast; the limits themselves are tested in tests/scene.
    sssval::scene::ObjLimits limits;
    limits.max_file_bytes = 1 << 20;
    limits.max_triangles = 100'000;
    const sssval::scene::TriangleMesh mesh =
        sssval::scene::LoadObj(sssval::fuzz::FuzzInputFile(data, ".obj"), limits);
    sssval::scene::ValidateClosedMesh(mesh);
}
