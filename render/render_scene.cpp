#include "render/render_scene.h"

#include <stdexcept>
#include <string>

#include "scene/procedural.h"

namespace sssval::render {

RenderScene::RenderScene(const scene::Scene& scene)
    : scene_(scene),
      camera_(scene.camera),
      lights_(scene.lights),
      environment_(EnvironmentMap::FromScene(scene.environment)) {
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const scene::Object& object = scene.objects[i];
        const std::string label = "objects[" + std::to_string(i) + "] '" + object.name + "': ";
        try {
            const scene::TriangleMesh mesh = scene::BuildShape(object.shape, object.transform);
            surfaces_.AddMesh(mesh);
            if (!object.translucent) {
                translucent_.push_back(nullptr);
                continue;
            }
            const scene::TranslucentMaterial& m = *object.translucent;
            auto medium = [&](int c) { return mc::MakeMedium(m.mua[c], m.mus[c], m.g[c], m.eta); };
            // "up" only names the exit port of the MC tallies; a renderer counts every exit.
            auto geometry =
                std::make_unique<scene::MeshGeometry>(mesh, medium(0), Vec3{0.0, 0.0, 1.0}, 1.0);
            const scene::MeshGeometry& g = *geometry;
            translucent_.push_back(std::make_unique<TranslucentObject>(
                TranslucentObject{std::move(geometry),
                                  {ChannelGeometry(g, medium(0)), ChannelGeometry(g, medium(1)),
                                   ChannelGeometry(g, medium(2))}}));
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(label + e.what());
        }
    }
    surfaces_.Commit();
}

}  // namespace sssval::render
