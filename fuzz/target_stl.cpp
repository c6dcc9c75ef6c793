// STL meshes (ASCII and binary): as target_ply.cpp, through the same loader and repairs.
#include "fuzz/mesh_file_target.h"

SSSVAL_FUZZ_TARGET(stl) {
    sssval::fuzz::RunMeshFileTarget(data, ".stl");
}
