// The illumination maps shared by the renders of one scene (render/illumination_cache.h): a
// render through the cache is bitwise the render without it, for a second model too (which
// reuses the first model's map); a different spacing, sample count or seed gets a map of its
// own; another scene than the cache's is refused.
#include <catch2/catch.hpp>
#include <stdexcept>

#include "render/diffusion_renderer.h"
#include "render/illumination_cache.h"
#include "scene/scene_file.h"

namespace sssval::render {
namespace {

scene::Scene Small(const char* name) {
    scene::Scene s = scene::ReadScene(name);
    s.camera.width = 12;
    s.camera.height = 12;
    return s;
}

std::vector<std::optional<SwissMaterial>> Physical(const scene::Scene& s, const char* model) {
    std::vector<std::optional<SwissMaterial>> materials;
    for (const scene::Object& o : s.objects)
        materials.push_back(o.translucent ? std::optional(PhysicalMaterial(*o.translucent, model))
                                          : std::nullopt);
    return materials;
}

DiffusionRenderOptions Coarse() {
    DiffusionRenderOptions o;
    o.subsurface.spacing_mfp = 1.0;
    o.subsurface.irradiance_samples = 8;
    o.subsurface.threads = 2;
    o.pixel_samples = 2;
    return o;
}

void RequireBitwise(const DiffusionRender& a, const DiffusionRender& b) {
    for (const AovLayer& layer : a.image.Layers()) {
        INFO(layer.name);
        REQUIRE(layer.mean == b.image.Layer(layer.name).mean);
    }
}

}  // namespace

TEST_CASE("illumination cache: shared maps give bitwise the same images", "[diffrender]") {
    const scene::Scene s = Small("backlit-disc");
    const RenderScene scene(s);
    DiffusionRenderOptions plain = Coarse();
    DiffusionRenderOptions shared = plain;
    shared.maps = std::make_shared<IlluminationCache>(scene);

    const DiffusionRender bd = RenderDiffusion(scene, Physical(s, "bd"), plain);
    const DiffusionRender bd_cached = RenderDiffusion(scene, Physical(s, "bd"), shared);
    CHECK(bd_cached.stats.maps_reused == 0);  // the first render builds the map
    CHECK(shared.maps->Built() == 1);
    RequireBitwise(bd, bd_cached);

    // Another model, another thread count: the first model's map, the same image as its own.
    const DiffusionRender dipole = RenderDiffusion(scene, Physical(s, "dipole"), plain);
    shared.subsurface.threads = 1;
    const DiffusionRender dipole_cached = RenderDiffusion(scene, Physical(s, "dipole"), shared);
    CHECK(dipole_cached.stats.maps_reused == 1);
    CHECK(dipole_cached.stats.map_seconds == 0.0);
    CHECK(shared.maps->Built() == 1);
    RequireBitwise(dipole, dipole_cached);
    CHECK(dipole_cached.stats.points == dipole.stats.points);

    // What the map depends on: each change is a map of its own.
    const std::size_t before = shared.maps->Built();
    DiffusionRenderOptions other = shared;
    other.subsurface.spacing_mfp = 1.5;
    (void)RenderDiffusion(scene, Physical(s, "dipole"), other);
    CHECK(shared.maps->Built() == before + 1);
    other = shared;
    other.subsurface.irradiance_samples = 4;
    const DiffusionRender fewer = RenderDiffusion(scene, Physical(s, "dipole"), other);
    CHECK(shared.maps->Built() == before + 2);
    CHECK(fewer.image.Layer("sss").mean != dipole.image.Layer("sss").mean);
    other = shared;
    other.subsurface.seed = 7;
    (void)RenderDiffusion(scene, Physical(s, "dipole"), other);
    CHECK(shared.maps->Built() == before + 3);
}

TEST_CASE("illumination cache: refuses another scene", "[diffrender]") {
    const scene::Scene s = Small("skin-sphere");
    const RenderScene scene(s), other(s);
    IlluminationCache cache(scene);
    IlluminationMapOptions o;
    o.spacing = 2.0;
    o.irradiance_samples = 2;
    bool hit = true;
    const auto first = cache.Get(scene, 0, o, &hit);
    CHECK_FALSE(hit);
    CHECK(cache.Get(scene, 0, o, &hit) == first);
    CHECK(hit);
    CHECK_THROWS_AS(cache.Get(other, 0, o, &hit), std::logic_error);
}

}  // namespace sssval::render
