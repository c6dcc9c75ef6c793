// Scene files (`sssval render SCENE`, `sssval mc --mesh`): scene/scene_file.h. ParseScene reads
// no file, so referenced meshes need not exist here.
#include "fuzz/fuzz_target.h"
#include "scene/scene_file.h"

SSSVAL_FUZZ_TARGET(scene) {
    const sssval::scene::Scene scene =
        sssval::scene::ParseScene(std::string(data), "fuzz/scene.json");
    // What the cache key and the renderers' provenance do next with an accepted scene.
    (void)sssval::scene::CanonicalSceneJson(scene);
}
