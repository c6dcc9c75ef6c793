// Illumination maps shared by the renders of one scene; see illumination_cache.h.
#include "render/illumination_cache.h"

#include <bit>
#include <chrono>
#include <stdexcept>
#include <utility>

namespace sssval::render {

LitSurface::LitSurface(IlluminationMap m, double map_s)
    : map(std::move(m)), tree(map.points), map_seconds(map_s) {}

std::shared_ptr<const LitSurface> BuildLitSurface(const RenderScene& scene, int object,
                                                  const IlluminationMapOptions& options) {
    using Clock = std::chrono::steady_clock;
    const auto begin = Clock::now();
    IlluminationMap map = BuildIlluminationMap(scene, object, options);
    const auto mapped = Clock::now();
    auto lit = std::make_shared<LitSurface>(std::move(map),
                                            std::chrono::duration<double>(mapped - begin).count());
    lit->tree_seconds = std::chrono::duration<double>(Clock::now() - mapped).count();
    return lit;
}

std::shared_ptr<const LitSurface> IlluminationCache::Get(const RenderScene& scene, int object,
                                                         const IlluminationMapOptions& options,
                                                         bool* hit) {
    if (&scene != scene_)
        throw std::logic_error("illumination cache: asked for another scene than its own");
    const Key key{object, std::bit_cast<std::uint64_t>(options.spacing), options.irradiance_samples,
                  options.seed, options.max_points};
    std::shared_ptr<Entry> entry;
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        std::shared_ptr<Entry>& slot = entries_[key];
        if (!slot) slot = std::make_shared<Entry>();
        entry = slot;
    }
    bool built_here = false;
    // A build that throws leaves the flag unset: the next request builds again.
    std::call_once(entry->once, [&] {
        entry->surface = BuildLitSurface(scene, object, options);
        built_here = true;
        const std::lock_guard<std::mutex> lock(mutex_);
        ++built_;
    });
    if (hit) *hit = !built_here;
    return entry->surface;
}

std::size_t IlluminationCache::Built() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return built_;
}

}  // namespace sssval::render
