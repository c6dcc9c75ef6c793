// The render cache; see render_cache.h.
#include "compare/image/render_cache.h"

#include <chrono>
#include <filesystem>
#include <system_error>

#include "core/atomic_file.h"
#include "core/bounded_read.h"
#include "core/cache_entry.h"
#include "core/errors.h"
#include "core/results_version.h"
#include "diffusion/profile.h"
#include "render/exr_io.h"
#include "scene/scene_file.h"
#include "sssval/version.h"

namespace sssval {
namespace {

namespace fs = std::filesystem;

constexpr const char* kKeyFile = "cache_key.json";
constexpr const char* kImageFile = "render.exr";
constexpr const char* kMetaFile = "meta.json";
constexpr const char* kCheckpointFile = "checkpoint.bin";

// The entry's image and meta data when its key text is key_text and its files are complete.
std::optional<CachedRender> LookUp(const fs::path& entry, const std::string& key_text) {
    if (ReadEntryKey(entry / kKeyFile) != key_text) return std::nullopt;
    try {
        CachedRender out;
        out.meta = nlohmann::json::parse(
            ReadFileBounded((entry / kMetaFile).string(), 16 * kMiB, "render cache meta data"));
        out.image = render::ReadExr((entry / kImageFile).string()).image;
        out.wall_seconds = out.meta.at("wall_seconds").get<double>();
        out.hit = true;
        out.dir = entry.string();
        return out;
    } catch (const std::exception&) {
        return std::nullopt;  // a damaged entry is a miss: rendered again and replaced
    }
}

void Store(const fs::path& entry, const std::string& key_text, const render::AovImage& image,
           const nlohmann::ordered_json& meta, const render::ExrAttributes& attributes) {
    StoreEntry(
        entry, "render",
        [&](const fs::path& tmp) {
            render::WriteExr((tmp / kImageFile).string(), image, attributes);
            WriteFileAtomically((tmp / kMetaFile).string(), meta.dump(2) + "\n");
            WriteFileAtomically((tmp / kKeyFile).string(), key_text);
        },
        [&](const fs::path& existing) { return LookUp(existing, key_text).has_value(); });
}

fs::path EntryOf(const RenderCacheControl& control, const std::string& key_text) {
    return fs::path(control.cache_dir) / "render" / RenderCacheKey(key_text);
}

void CreateCacheDir(const fs::path& dir) {
    std::error_code error;
    fs::create_directories(dir, error);
    if (error)
        throw std::runtime_error("cannot create the cache directory '" + dir.string() +
                                 "': " + error.message());
}

render::ExrAttributes Attributes(const scene::Scene& scene, const std::string& method,
                                 const nlohmann::ordered_json& settings) {
    return {{"program", "sssval validate-render"},
            {"sssval_version", kVersion},
            {"git", kGitRevision},
            {"scene", scene.name},
            {"scene_hash", scene::SourceHash(scene.source)},
            {"method", method},
            {"settings", settings.dump()}};
}

}  // namespace

nlohmann::ordered_json McRenderSettingsJson(const render::McRenderOptions& options,
                                            const render::McRenderStop& stop) {
    nlohmann::ordered_json j;
    j["seed"] = options.seed;
    j["roulette"] = {{"threshold", options.roulette.threshold},
                     {"survival", options.roulette.survival}};
    j["max_steps"] = options.max_steps;
    j["spp"] = stop.spp;
    j["target_rel_error"] = stop.target_rel_error;
    // The estimator options enter only when not at their defaults, so that the keys of the
    // renders cached before they existed (always at the defaults) stay what they were.
    const render::McRenderOptions defaults;
    if (options.area_lights_from_inside != defaults.area_lights_from_inside)
        j["area_lights_from_inside"] = *options.area_lights_from_inside ? "on" : "off";
    if (options.straight_through_expected != defaults.straight_through_expected)
        j["straight_through_expected"] = options.straight_through_expected;
    if (options.chromatic_long_flights != defaults.chromatic_long_flights)
        j["chromatic_long_flights"] = options.chromatic_long_flights;
    if (options.split_first_refraction != defaults.split_first_refraction)
        j["split_first_refraction"] = options.split_first_refraction;
    return j;
}

nlohmann::ordered_json DiffusionRenderSettingsJson(const std::string& model,
                                                   const render::DiffusionRenderOptions& o) {
    nlohmann::ordered_json j;
    j["configuration"] = "physical";
    j["model"] = model;
    // Models from outside the library (a table, a plugin) by what their values come from:
    // the render's model and any a scene's layer names (issue 20).
    nlohmann::ordered_json user_models = nlohmann::ordered_json::object();
    for (const ModelInfo& info : AllModels())
        if (!info.IsBuiltIn()) user_models[info.name] = info.content_key;
    if (!user_models.empty()) j["user_models"] = user_models;
    j["max_solid_angle"] = o.max_solid_angle;
    j["pixel_samples"] = o.pixel_samples;
    j["sample_spacing_mfp"] = o.subsurface.spacing_mfp;
    j["irradiance_samples"] = o.subsurface.irradiance_samples;
    j["profile_eval"] = render::ToString(o.subsurface.eval);
    j["seed"] = o.subsurface.seed;
    return j;
}

std::string RenderCacheKeyText(const std::string& method, const scene::Scene& scene,
                               const nlohmann::ordered_json& settings) {
    nlohmann::ordered_json key;
    key["method"] = method;
    key["scene"] = nlohmann::ordered_json::parse(scene::CanonicalSceneJson(scene));
    key["settings"] = settings;
    key["mc_results_version"] = kMcResultsVersion;
    key["render_results_version"] = kRenderResultsVersion;
    return key.dump(2) + "\n";
}

std::string RenderCacheKey(const std::string& key_text) {
    return scene::SourceHash(key_text);
}

CachedRender RunOrLoadMcRender(const scene::Scene& scene, const render::RenderScene& prepared,
                               const render::McRenderOptions& options,
                               const render::McRenderStop& stop,
                               const RenderCacheControl& control) {
    if (stop.time_limit > 0.0)
        throw BadInput("a render cut by a time limit depends on timing and cannot be cached");
    const nlohmann::ordered_json settings = McRenderSettingsJson(options, stop);
    const std::string key_text = RenderCacheKeyText("mc", scene, settings);
    const fs::path entry = EntryOf(control, key_text);
    if (control.use_cache)
        if (std::optional<CachedRender> hit = LookUp(entry, key_text)) return std::move(*hit);

    CachedRender out;
    render::McRenderSums start(scene.camera.width, scene.camera.height);
    double start_wall = 0.0;
    render::McRenderControl mc;
    mc.progress = control.progress;
    const fs::path partial = fs::path(entry.string() + ".partial");
    // The walk geometry first (RunMcRender would build it first thing anyway; about a second
    // for a 10^4-triangle mesh): an entry's .partial/ then means samples under way, and a
    // signal once it exists finds a pass to keep, not the build.
    prepared.PrepareWalks(options.threads);
    if (control.use_cache) {
        CreateCacheDir(partial);
        mc.checkpoint_path = (partial / kCheckpointFile).string();
        mc.checkpoint_every = control.checkpoint_every;
        std::error_code error;
        if (fs::exists(mc.checkpoint_path, error)) {
            try {
                render::McRenderCheckpoint c = render::ReadMcRenderCheckpoint(mc.checkpoint_path);
                if (c.header.value("cache_key", std::string()) == key_text &&
                    c.sums.samples <= stop.spp) {
                    start = std::move(c.sums);
                    start_wall = c.wall_seconds;
                    out.resumed = true;
                }
            } catch (const std::exception&) {
                // A damaged checkpoint is ignored: the render starts again and replaces it.
            }
        }
    }
    nlohmann::json header;
    header["scene"] = scene.name;
    header["scene_source"] = scene.source;
    header["seed"] = options.seed;
    header["version"] = kVersion;
    header["git"] = kGitRevision;
    header["cache_key"] = key_text;
    const render::McRenderOutcome outcome =
        render::RunMcRender(prepared, options, stop, std::move(start), start_wall, mc, header);
    if (outcome.signal != 0 || outcome.stop_reason == "interrupted")
        throw RenderInterrupted(
            "Monte Carlo render interrupted at " + std::to_string(outcome.sums.samples) + " spp" +
                (control.use_cache ? "; the same command resumes it from " + mc.checkpoint_path
                                   : std::string()),
            outcome.signal);
    out.image = render::McRenderImage(outcome.sums);
    out.wall_seconds = outcome.wall_seconds;
    nlohmann::ordered_json meta;
    meta["method"] = "mc";
    meta["wall_seconds"] = outcome.wall_seconds;
    meta["spp"] = outcome.sums.samples;
    meta["stop_reason"] = outcome.stop_reason;
    meta["worst_rel_error"] = outcome.worst_rel_error;
    meta["paths"] = outcome.sums.paths;
    meta["lost_paths"] = outcome.sums.lost_paths;
    meta["resumed"] = out.resumed;
    out.meta = meta;
    if (control.use_cache) {
        Store(entry, key_text, out.image, meta, Attributes(scene, "mc", settings));
        std::error_code error;
        fs::remove_all(partial, error);
        out.dir = entry.string();
    }
    return out;
}

std::vector<std::optional<render::SwissMaterial>> PhysicalMaterials(const scene::Scene& scene,
                                                                    const std::string& model) {
    std::vector<std::optional<render::SwissMaterial>> materials;
    for (const scene::Object& object : scene.objects) {
        if (object.translucent)
            materials.emplace_back(render::PhysicalMaterial(*object.translucent, model));
        else
            materials.emplace_back();
    }
    return materials;
}

CachedRender RunOrLoadDiffusionRender(const scene::Scene& scene,
                                      const render::RenderScene& prepared, const std::string& model,
                                      const render::DiffusionRenderOptions& options,
                                      const RenderCacheControl& control) {
    const nlohmann::ordered_json settings = DiffusionRenderSettingsJson(model, options);
    const std::string key_text = RenderCacheKeyText("diffusion", scene, settings);
    const fs::path entry = EntryOf(control, key_text);
    // Nothing identifies a Python function's values: such renders are never cached.
    bool use_cache = control.use_cache;
    for (const ModelInfo& info : AllModels()) use_cache = use_cache && info.cacheable;
    if (use_cache)
        if (std::optional<CachedRender> hit = LookUp(entry, key_text)) return std::move(*hit);
    const auto begin = std::chrono::steady_clock::now();
    render::DiffusionRender r =
        render::RenderDiffusion(prepared, PhysicalMaterials(scene, model), options);
    CachedRender out;
    out.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    out.image = std::move(r.image);
    nlohmann::ordered_json meta;
    meta["method"] = "diffusion";
    meta["model"] = model;
    meta["wall_seconds"] = out.wall_seconds;
    meta["points"] = r.stats.points;
    meta["stages_seconds"] = {{"illumination_map", r.stats.map_seconds},
                              {"tree", r.stats.tree_seconds},
                              {"profile_tables", r.stats.profile_seconds},
                              {"shading", r.stats.shading_seconds}};
    meta["stages_cpu_seconds"] = {{"illumination_map", r.stats.map_cpu_seconds},
                                  {"profile_tables", r.stats.profile_cpu_seconds},
                                  {"shading", r.stats.shading_cpu_seconds}};
    meta["maps_reused"] = r.stats.maps_reused;
    out.meta = meta;
    if (use_cache) {
        CreateCacheDir(entry.parent_path());
        Store(entry, key_text, out.image, meta, Attributes(scene, "diffusion", settings));
        out.dir = entry.string();
    }
    return out;
}

}  // namespace sssval
