#pragma once
// A cache of rendered images (`sssval validate-render`, issue 10 section 2), designed like the
// Monte Carlo result cache (mc/run/cache.h), so that re-running a render validation, a demo or
// an image gate does not render the Monte Carlo ground truth again.
//
// Key: one canonical JSON text of the method ("mc" or "diffusion"), the canonical scene JSON
// (scene::CanonicalSceneJson, with the size actually rendered), the resolved render settings
// (stop rule and seed; for the diffusion pipeline the model and every pipeline option), the
// Monte Carlo and render results versions (core/results_version.h; a release or an edit that
// changes no image keeps the cache). The thread count is not in the key: images are bitwise the
// same for any. The entry is CACHE_DIR/render/<16 hex digits of the FNV-1a 64-bit hash of the key>/
// holding render.exr (every AOV, with standard errors for the MC), meta.json (wall time, samples,
// stop rule) and cache_key.json, the full key text: a hit requires it to equal the key exactly.
// Entries are written into a temporary sibling directory and renamed into place, so an
// interrupted run leaves no entry that could be mistaken for a result; when two processes fill
// one entry the first rename wins.
//
// An MC render that is interrupted (a signal) leaves its checkpoint (render/mc_render_run.h) in
// CACHE_DIR/render/<key>.partial/checkpoint.bin, whose header carries the key text; the next
// request with the same key resumes from it (bitwise the uninterrupted image) and removes it
// once the entry is published. A time limit is refused: its image depends on timing.

#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.h"
#include "render/diffusion_renderer.h"
#include "render/image.h"
#include "render/mc_render_run.h"
#include "render/render_scene.h"
#include "scene/scene.h"

namespace sssval {

/// Default cache directory (the MC cache's; renders live in its render/ subdirectory).
inline constexpr const char* kDefaultRenderCacheDir = "results/cache";

/// \brief The resolved settings of an MC render that determine its image.
nlohmann::ordered_json McRenderSettingsJson(const render::McRenderOptions& options,
                                            const render::McRenderStop& stop);

/// \brief The same for the diffusion pipeline in the physical configuration of `model`.
nlohmann::ordered_json DiffusionRenderSettingsJson(const std::string& model,
                                                   const render::DiffusionRenderOptions& options);

/// \brief The canonical key text (JSON: method, scene, settings, version, git, sources).
std::string RenderCacheKeyText(const std::string& method, const scene::Scene& scene,
                               const nlohmann::ordered_json& settings);

/// \brief 16 lower-case hex digits: the FNV-1a 64-bit hash of the key text.
std::string RenderCacheKey(const std::string& key_text);

/// A render obtained through the cache.
struct CachedRender {
    render::AovImage image{1, 1};
    nlohmann::json meta;        ///< meta.json: "wall_seconds", "spp", ...
    double wall_seconds = 0.0;  ///< of the render that made the image (not of the lookup)
    bool hit = false;           ///< read from an existing entry: nothing was rendered
    bool resumed = false;       ///< an MC render continued from an interrupted one's checkpoint
    std::string dir;            ///< the entry directory (empty without a cache)
};

/// Thrown when an MC render is interrupted by a signal; its checkpoint is kept for a resume.
struct RenderInterrupted : std::runtime_error {
    int signal = 0;
    RenderInterrupted(const std::string& what, int sig) : std::runtime_error(what), signal(sig) {}
};

struct RenderCacheControl {
    std::string cache_dir = kDefaultRenderCacheDir;
    bool use_cache = true;           ///< false: always render, neither read nor write entries
    bool progress = false;           ///< the MC's progress line on stderr (when a terminal)
    double checkpoint_every = 30.0;  ///< seconds between MC checkpoints (with a cache)
};

/// \brief The MC ground truth of the scene through the cache.
/// \throw BadInput for a time limit or an invalid scene;
///        RenderInterrupted after a signal (checkpoint kept); std::runtime_error when the entry
///        cannot be written
CachedRender RunOrLoadMcRender(const scene::Scene& scene, const render::RenderScene& prepared,
                               const render::McRenderOptions& options,
                               const render::McRenderStop& stop, const RenderCacheControl& control);

/// \brief The physical-configuration materials of the scene's objects for `model` (one top
///        layer of weight 1 with each object's own coefficients;
///        docs/rendering.md#3-diffusion-pipeline).
std::vector<std::optional<render::SwissMaterial>> PhysicalMaterials(const scene::Scene& scene,
                                                                    const std::string& model);

/// \brief The diffusion pipeline's render of the scene in the physical configuration of
///        `model`, through the cache.
CachedRender RunOrLoadDiffusionRender(const scene::Scene& scene,
                                      const render::RenderScene& prepared, const std::string& model,
                                      const render::DiffusionRenderOptions& options,
                                      const RenderCacheControl& control);

}  // namespace sssval
