#pragma once
// The thesis's diffusion shading pipeline (`sssval render --method diffusion`,
// docs/rendering.md#3-diffusion-pipeline, thesis ch. 5). Per translucent object, once: the
// illumination map, its irradiance octree and the profile tables (subsurface_exitance.h). Then per
// camera sample (the camera
// model and jittered pixel sampling of the MC renderer):
//   - the first surface hit is translucent: the exitance of its S(wi)SS layers from one octree
//     traversal, turned into radiance by the exit lobe, blended with the diffuse layer and
//     layered under the two Phong lobes (swiss_material.h);
//   - an opaque Lambert surface: direct light only, albedo E / pi (no interreflection);
//   - an area light or the environment: its radiance.
// Light reaching a translucent object only after a bounce off another surface is not in its
// illumination map (direct light only), nor is the Fresnel mirror reflection of the smooth
// boundary (the MC's `surface` AOV): a Phong lobe stands for the specular part.
//
// AOVs (no standard errors): beauty, sss, sss_front, sss_back, sss_top, sss_middle, sss_bottom,
// single, diffuse, spec1, spec2 (radiance), irradiance (the surface irradiance E at the shading
// point, W mm^-2, without Fresnel), mask, normal, depth (as the MC's). sss = sss_front +
// sss_back = sss_top + sss_middle + sss_bottom.
//
// Determinism: sample s of pixel p draws from the Philox stream (seed, p 2^32 + s, block 2^63)
// (jitter, then irradiance and lobe samples), map point i from (seed, i); each pixel is summed
// in order by one thread: the image is bitwise the same for any thread count.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/errors.h"
#include "render/illumination_cache.h"
#include "render/image.h"
#include "render/render_scene.h"
#include "render/subsurface_exitance.h"

namespace sssval::render {

enum DiffusionAov : int {
    kDiffBeauty,
    kDiffSss,
    kDiffSssFront,
    kDiffSssBack,
    kDiffSssTop,
    kDiffSssMiddle,
    kDiffSssBottom,
    kDiffSingle,
    kDiffDiffuse,
    kDiffSpec1,
    kDiffSpec2,
    kDiffIrradiance,
    kDiffusionAovs
};

/// \brief "beauty", "sss", ... (the EXR layer names).
const char* DiffusionAovName(int aov);

struct DiffusionRenderOptions {
    SubsurfaceOptions subsurface;
    double max_solid_angle = 0.05;                ///< the octree's epsilon; 0 = brute force
    int pixel_samples = 4;                        ///< jittered camera samples per pixel
    std::function<void(int rows_done)> progress;  ///< from the calling thread, about every 0.1 s
    /// The illumination maps shared by several renders of one scene (illumination_cache.h;
    /// null: each render builds its own). Not part of what determines the image.
    std::shared_ptr<IlluminationCache> maps;
};

struct DiffusionRenderStats {
    double map_seconds = 0.0, tree_seconds = 0.0, profile_seconds = 0.0, shading_seconds = 0.0;
    /// Process CPU seconds (every thread): the map and octree, the profile tables, the shading.
    double map_cpu_seconds = 0.0, profile_cpu_seconds = 0.0, shading_cpu_seconds = 0.0;
    std::uint64_t points = 0, tree_nodes = 0;
    std::uint64_t maps_reused = 0;          ///< objects whose map came from options.maps
    std::uint64_t translucent_samples = 0;  ///< camera samples that hit a translucent object
    std::uint64_t nodes_visited = 0, profile_evaluations = 0, rays = 0;
    /// Directional layers (dirpole): values evaluated per channel, and how many of them the
    /// model's clamp at 0 set (docs/rendering.md#directional-layers-dirpole)
    std::uint64_t directional_evaluations = 0, directional_clamped = 0;
};

struct DiffusionRender {
    AovImage image{1, 1};
    DiffusionRenderStats stats;
    /// Per radiance AOV, the image mean over the pixels of mask > 0 (all pixels when none), in
    /// double from the per-pixel values.
    std::array<std::array<double, 3>, kDiffusionAovs> masked_mean{};
};

/// \brief Renders the scene.
/// \param materials per scene object: the S(wi)SS material of each translucent object (ignored
///        for opaque ones; size = number of objects)
/// \throw BadInput naming the object, layer or option at fault
DiffusionRender RenderDiffusion(const RenderScene& scene,
                                const std::vector<std::optional<SwissMaterial>>& materials,
                                const DiffusionRenderOptions& options);

}  // namespace sssval::render
