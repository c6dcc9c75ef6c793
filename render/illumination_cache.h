#pragma once
// Illumination maps and their octrees shared by the diffusion renders of one scene
// (docs/rendering.md#3-diffusion-pipeline, "Illumination map"). A map depends on the scene, the
// object, its spacing (mm), the irradiance samples and the seed, and not on the profile model:
// `sssval validate-render` renders one scene under every model (and the oracle's splits), and
// rebuilt the same map for each of them. An IlluminationCache built for one RenderScene builds
// each distinct map (and its octree) once and hands out the same immutable one afterwards; the
// build is deterministic and independent of the thread count (illumination_map.h), so a shared
// map gives bitwise the same image as a fresh one. Thread-safe: concurrent requests for one key
// build it once. The cache lives as long as its owner (validate-render: one scene); it is not
// process-wide, so maps of scenes no longer rendered are freed with it.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include "render/illumination_map.h"
#include "render/irradiance_octree.h"
#include "render/render_scene.h"

namespace sssval::render {

/// One object's map and octree, with what building them cost.
struct LitSurface {
    IlluminationMap map;
    IrradianceOctree tree;
    double map_seconds = 0.0, tree_seconds = 0.0;  ///< wall time of the build
    LitSurface(IlluminationMap m, double map_s);
};

/// \brief Builds object's map and octree (no cache).
std::shared_ptr<const LitSurface> BuildLitSurface(const RenderScene& scene, int object,
                                                  const IlluminationMapOptions& options);

class IlluminationCache {
  public:
    /// \param scene the one scene whose maps this cache holds (it must outlive the cache)
    explicit IlluminationCache(const RenderScene& scene) : scene_(&scene) {}

    /// \brief The map of object under options (options.threads is not part of the key: the
    ///        map is the same for any). `hit` is set to whether it was built before.
    /// \throw std::logic_error for another scene than the cache's; BadInput as BuildLitSurface
    std::shared_ptr<const LitSurface> Get(const RenderScene& scene, int object,
                                          const IlluminationMapOptions& options, bool* hit);

    /// \brief Maps built so far.
    std::size_t Built() const;

  private:
    struct Entry {
        std::once_flag once;
        std::shared_ptr<const LitSurface> surface;
    };
    // object, spacing's bits, irradiance samples, seed, max_points
    using Key = std::tuple<int, std::uint64_t, int, std::uint64_t, std::uint64_t>;
    const RenderScene* scene_;
    mutable std::mutex mutex_;
    std::map<Key, std::shared_ptr<Entry>> entries_;  // guarded by mutex_
    std::size_t built_ = 0;                          // guarded by mutex_
};

}  // namespace sssval::render
