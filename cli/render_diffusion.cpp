// `sssval render --method diffusion`: the thesis's diffusion shading pipeline
// (render/diffusion_renderer.h, docs/rendering.md#3-diffusion-pipeline) on a scene file or a
// built-in scene.
//
// An object with an S(wi)SS material in the scene file (data/scenes/README.md) renders with it;
// every other translucent object gets the physical configuration of its medium
// (render/swiss_material.h PhysicalMaterial: one top layer of weight 1 with the object's
// coefficients, front and back weights 1, single scattering, no diffuse layer, no lobes) with
// the model bd (the better dipole). --model overrides the model of every layer of every object.
//
// Writes DIR/render.exr (every AOV, provenance attributes), DIR/beauty.png, DIR/sss_front.png and
// DIR/sss_back.png (exposure 0: v clamped to [0, 1], sRGB), DIR/summary.json (the stage times,
// points, nodes visited per translucent sample, profile evaluations, and each radiance AOV's image
// mean over the object mask in the MC render's `aovs` block, with "stderr": null and a top-level
// "aovs_stderr" saying why: no standard error is estimated (the pipeline's error is mostly
// numerical; its only sampling, of the irradiance and the pixels, is not analysed), and a 0
// there would read as exact); and "layers" (the model of every layer and why).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/model_auto.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "cli/render.h"
#include "cli/subcommands.h"
#include "cli/swiss_auto.h"
#include "core/cpu_time.h"
#include "diffusion/profile.h"
#include "render/diffusion_renderer.h"
#include "render/exr_io.h"
#include "render/png_io.h"
#include "render/subsurface_exitance.h"
#include "scene/scene_file.h"
#include "sssval/version.h"

namespace sssval::cli {

struct RenderDiffusionSettings {
    std::string model, max_solid_angle, sample_spacing, profile_eval, irradiance_samples,
        pixel_samples, error_table;
};

namespace {

namespace fs = std::filesystem;

/// Defaults, chosen by measurement (docs/guide/rendering.md, "Speed against error").
constexpr double kDefaultMaxSolidAngle = 0.05;
constexpr double kDefaultSpacingMfp = 0.25;

nlohmann::ordered_json Triple(const std::array<double, 3>& v) {
    return nlohmann::ordered_json::array({v[0], v[1], v[2]});
}

render::DiffusionRenderOptions ParseOptions(const RenderCommon& common,
                                            const RenderDiffusionSettings& s, std::string& model) {
    render::DiffusionRenderOptions o;
    o.max_solid_angle = kDefaultMaxSolidAngle;
    o.subsurface.spacing_mfp = kDefaultSpacingMfp;
    model = s.model.empty() ? "bd" : s.model;  // "bd" for the physical configurations
    const ModelInfo* info = FindModel(model);
    if (!info || info->part == LightPart::kSingle) {
        std::string names;
        for (const ModelInfo& m : AllModels())
            if (m.part != LightPart::kSingle)
                names += (names.empty() ? "" : ", ") + std::string(m.name);
        throw UsageError(DescribeBadValue("--model", model, "must be one of " + names));
    }
    if (!s.max_solid_angle.empty()) {
        o.max_solid_angle = ParseNumber("--max-solid-angle", s.max_solid_angle);
        if (!(o.max_solid_angle >= 0.0))
            throw UsageError(
                DescribeBadValue("--max-solid-angle", s.max_solid_angle, "must be >= 0"));
    }
    if (!s.sample_spacing.empty()) {
        o.subsurface.spacing_mfp = ParseNumber("--sample-spacing", s.sample_spacing);
        if (!(o.subsurface.spacing_mfp > 0.0))
            throw UsageError(DescribeBadValue("--sample-spacing", s.sample_spacing, "must be > 0"));
    }
    if (!s.profile_eval.empty()) {
        if (s.profile_eval == "direct")
            o.subsurface.eval = render::ProfileEval::kDirect;
        else if (s.profile_eval != "table")
            throw UsageError(
                DescribeBadValue("--profile-eval", s.profile_eval, "must be direct or table"));
    }
    if (!s.irradiance_samples.empty())
        o.subsurface.irradiance_samples = static_cast<int>(
            ParseInteger("--irradiance-samples", s.irradiance_samples, 1, 1 << 20));
    if (!s.pixel_samples.empty())
        o.pixel_samples =
            static_cast<int>(ParseInteger("--pixel-samples", s.pixel_samples, 1, 1 << 16));
    if (!common.seed.empty())
        o.subsurface.seed =
            static_cast<std::uint64_t>(ParseInteger("--seed", common.seed, 0, 1ll << 62));
    if (!common.threads.empty())
        o.subsurface.threads = static_cast<int>(ParseInteger("--threads", common.threads, 0, 4096));
    return o;
}

// The model of every layer rendered, and why (summary.json "layers").
// An auto layer adds its object's typical incidence per channel (degrees, rounded; null for an
// unlit channel) and the angles the table was read at (0 where it fell back to normal).
nlohmann::ordered_json LayerJson(const std::string& object, const cli::LayerModelChoice& c) {
    nlohmann::ordered_json j = {{"object", object},
                                {"layer", render::LayerName(c.layer)},
                                {"model", c.model},
                                {"chosen_by", c.reason}};
    if (c.typical_incidence_deg) {
        nlohmann::ordered_json typical = nlohmann::ordered_json::array();
        for (const std::optional<double>& d : *c.typical_incidence_deg)
            typical.push_back(d ? nlohmann::ordered_json(*d) : nlohmann::ordered_json(nullptr));
        j["typical_incidence_deg"] = typical;
        j["incidence_deg"] = Triple(c.incidence_deg);
    }
    return j;
}

// The illumination maps built before the render for auto layers (in the render's cache, so the
// render reuses them and counts them as reused): their build time and rays are added back to the
// render's stages, so that summary.json counts each map once, as a render without auto does.
class PrebuiltMaps {
  public:
    ChannelIncidence Incidence(const render::RenderScene& scene, int object,
                               const render::SwissMaterial& unresolved,
                               render::DiffusionRenderOptions& options) {
        if (!options.maps) options.maps = std::make_shared<render::IlluminationCache>(scene);
        const double cpu = ProcessCpuSeconds();
        bool hit = false;
        const std::shared_ptr<const render::LitSurface> lit = options.maps->Get(
            scene, object, render::MaterialMapOptions(unresolved, options.subsurface), &hit);
        cpu_seconds_ += ProcessCpuSeconds() - cpu;
        if (!hit) built_.push_back(lit);
        ChannelIncidence out;
        for (int c = 0; c < 3; ++c)
            out[static_cast<std::size_t>(c)] = render::TypicalIncidenceDeg(lit->map, c);
        return out;
    }
    void AddTo(render::DiffusionRenderStats& st) const {
        for (const auto& lit : built_) {
            st.map_seconds += lit->map_seconds;
            st.tree_seconds += lit->tree_seconds;
            st.rays += lit->map.rays;
            if (st.maps_reused > 0) --st.maps_reused;
        }
        st.map_cpu_seconds += cpu_seconds_;
    }

  private:
    std::vector<std::shared_ptr<const render::LitSurface>> built_;
    double cpu_seconds_ = 0.0;
};

// The error table for auto layers: --error-table, else the default one (model_auto.h).
ErrorTable LoadAutoTable(const RenderDiffusionSettings& s, const std::string& where) {
    const std::string path = s.error_table.empty() ? FindDefaultTable() : s.error_table;
    if (s.error_table.empty() && !fs::exists(path))
        throw UsageError(where + ": auto: --error-table not given, and the default " +
                         kDefaultTable +
                         " is neither in the working directory nor above the executable");
    return LoadErrorTable(path);
}

void WriteOutputs(const std::string& out, const scene::Scene& scene, const std::string& model,
                  bool swiss, const render::DiffusionRenderOptions& o,
                  const render::DiffusionRender& r, double wall,
                  const nlohmann::ordered_json& layers) {
    const std::string hash = scene::SourceHash(scene.source);
    const render::ExrAttributes attributes = {{"program", "sssval render"},
                                              {"sssval_version", kVersion},
                                              {"git", kGitRevision},
                                              {"scene", scene.name},
                                              {"scene_hash", hash},
                                              {"method", "diffusion"},
                                              {"model", model},
                                              {"seed", std::to_string(o.subsurface.seed)},
                                              {"spp", std::to_string(o.pixel_samples)}};
    render::WriteExr((fs::path(out) / "render.exr").string(), r.image, attributes);
    for (const char* layer : {"beauty", "sss_front", "sss_back"})
        render::WritePng((fs::path(out) / (std::string(layer) + ".png")).string(),
                         r.image.Layer(layer).mean, r.image.Width(), r.image.Height(), 0.0);
    const render::DiffusionRenderStats& st = r.stats;
    nlohmann::ordered_json summary;
    summary["method"] = "diffusion";
    summary["scene"] = scene.name;
    summary["scene_hash"] = hash;
    summary["width"] = r.image.Width();
    summary["height"] = r.image.Height();
    summary["spp"] = o.pixel_samples;
    summary["seed"] = o.subsurface.seed;
    summary["wall_seconds"] = wall;
    summary["configuration"] = {{"model", model},
                                {"material", swiss ? "S(wi)SS from the scene file"
                                                   : "physical (one layer of weight 1, single "
                                                     "scattering)"},
                                {"max_solid_angle", o.max_solid_angle},
                                {"sample_spacing_mfp", o.subsurface.spacing_mfp},
                                {"profile_eval", render::ToString(o.subsurface.eval)},
                                {"irradiance_samples", o.subsurface.irradiance_samples},
                                {"table_nodes_per_decade", render::kNodesPerDecade}};
    summary["layers"] = layers;
    summary["stages_seconds"] = {{"illumination_map", st.map_seconds},
                                 {"tree", st.tree_seconds},
                                 {"profile_tables", st.profile_seconds},
                                 {"shading", st.shading_seconds}};
    // CPU time (every thread; the map's includes its octree): what a loaded machine leaves be.
    summary["stages_cpu_seconds"] = {{"illumination_map", st.map_cpu_seconds},
                                     {"profile_tables", st.profile_cpu_seconds},
                                     {"shading", st.shading_cpu_seconds}};
    const double per = st.translucent_samples > 0 ? 1.0 / st.translucent_samples : 0.0;
    summary["points"] = st.points;
    summary["tree_nodes"] = st.tree_nodes;
    summary["translucent_samples"] = st.translucent_samples;
    summary["nodes_visited"] = st.nodes_visited;
    summary["nodes_visited_per_sample"] = st.nodes_visited * per;
    summary["nodes_visited_per_pixel"] =
        static_cast<double>(st.nodes_visited) / (r.image.Width() * r.image.Height());
    summary["profile_evaluations"] = st.profile_evaluations;
    if (st.directional_evaluations > 0) {  // a dirpole layer
        summary["directional_evaluations"] = st.directional_evaluations;
        summary["directional_clamped"] = st.directional_clamped;
    }
    summary["rays"] = st.rays;
    summary["aovs_over"] = "pixels with mask > 0 (all pixels when none)";
    summary["aovs_stderr"] =
        "not estimated (null): deterministic for a seed; the error is numerical (spacing, "
        "epsilon, tables) apart from the unanalysed irradiance and pixel sampling";
    nlohmann::ordered_json aovs;
    for (int a = 0; a < render::kDiffusionAovs; ++a)
        aovs[render::DiffusionAovName(a)] = {{"mean", Triple(r.masked_mean[a])},
                                             {"stderr", nullptr}};
    summary["aovs"] = aovs;
    summary["version"] = kVersion;
    summary["git"] = kGitRevision;
    summary["scene_source"] = nlohmann::ordered_json::parse(scene.source);
    WriteFileAtomically("--out", (fs::path(out) / "summary.json").string(), summary.dump(2) + "\n");
}

}  // namespace

std::shared_ptr<RenderDiffusionSettings> AddRenderDiffusionOptions(CLI::App& render) {
    auto s = std::make_shared<RenderDiffusionSettings>();
    render.add_option("--model", s->model,
                      "diffusion: the profile model of every layer (dipole, bd, qd, multipole, "
                      "pbd, burley, ext) [default bd]");
    render.add_option("--max-solid-angle", s->max_solid_angle,
                      "diffusion: octree criterion epsilon (A / d^2), 0 = brute force "
                      "[default 0.05]");
    render.add_option("--sample-spacing", s->sample_spacing,
                      "diffusion: illumination-map spacing in mean free paths of the top layer "
                      "[default 0.25]");
    render.add_option("--profile-eval", s->profile_eval,
                      "diffusion: direct or table (one radial table per layer) [default table]");
    render.add_option("--irradiance-samples", s->irradiance_samples,
                      "diffusion: area-light and environment samples per irradiance estimate "
                      "[default 64]");
    render.add_option("--pixel-samples", s->pixel_samples,
                      "diffusion: jittered camera samples per pixel [default 4]");
    render.add_option("--error-table", s->error_table,
                      "diffusion: the sweep error table for layers of model auto [default "
                      "data/model_errors.json in the working directory, else above the "
                      "executable]");
    return s;
}

int RunRenderDiffusion(const RenderCommon& common, const RenderDiffusionSettings& s) {
    std::string model;
    render::DiffusionRenderOptions options = ParseOptions(common, s, model);
    const scene::Scene scene = LoadRenderScene(common);
    CheckRenderMemory(scene, false, true);
    const render::RenderScene prepared(scene);  // validates meshes before any output
    std::vector<std::optional<render::SwissMaterial>> materials;
    bool any_swiss = false;
    nlohmann::ordered_json layers = nlohmann::ordered_json::array();
    std::optional<ErrorTable> table;  // loaded for the first auto layer
    PrebuiltMaps prebuilt;            // the maps auto layers were chosen on
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const scene::Object& object = scene.objects[i];
        if (!object.translucent) {
            materials.emplace_back();
            continue;
        }
        std::vector<LayerModelChoice> choices;
        std::optional<scene::SwissSpec> spec = object.swiss;
        if (spec && s.model.empty() && HasAutoLayer(*spec)) {
            if (!table) {
                std::string where;
                for (const scene::SwissLayerSpec& l : spec->layers)
                    if (where.empty() && l.model == "auto") where = l.where;
                table = LoadAutoTable(s, where);
            }
            // The object's illumination map first, for its typical incidence; the render takes
            // the same map from the cache (cli/swiss_auto.h).
            const ChannelIncidence incidence =
                prebuilt.Incidence(prepared, static_cast<int>(i),
                                   render::FromSpec(*spec, object.translucent->Eta()), options);
            choices = ResolveAutoLayers(*spec, object.translucent->Eta(), *table, incidence);
            if (!common.quiet)
                for (const LayerModelChoice& c : choices)
                    if (c.reason.rfind("auto", 0) == 0)
                        std::fprintf(stderr, "sssval: %s layer %s: %s\n", object.name.c_str(),
                                     render::LayerName(c.layer), c.reason.c_str());
        }
        render::SwissMaterial m = spec ? render::FromSpec(*spec, object.translucent->Eta())
                                       : render::PhysicalMaterial(*object.translucent, model);
        if (!s.model.empty())
            for (render::SssLayer& layer : m.layers) layer.model = model;
        if (choices.empty())
            for (int l = 0; l < render::kSssLayers; ++l)
                if (m.layers[l].weight != 0.0)
                    choices.push_back(
                        {l,
                         m.layers[l].model,
                         !s.model.empty()
                             ? "--model"
                             : (spec ? "scene file" : "physical configuration (default bd)"),
                         std::nullopt,
                         {}});
        for (const LayerModelChoice& c : choices) layers.push_back(LayerJson(object.name, c));
        any_swiss = any_swiss || object.swiss.has_value();
        materials.push_back(m);
    }
    PrepareRenderOut(common.out);
    const bool progress = !common.quiet && isatty(2);
    const int height = prepared.Camera().Height();
    if (progress)
        options.progress = [height](int rows) {
            std::fprintf(stderr, "\rrender: diffusion, row %d/%d   ", rows, height);
            std::fflush(stderr);
        };
    const auto begin = std::chrono::steady_clock::now();
    render::DiffusionRender r = render::RenderDiffusion(prepared, materials, options);
    prebuilt.AddTo(r.stats);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    if (progress) std::fprintf(stderr, "\n");
    WriteOutputs(common.out, scene, s.model.empty() && any_swiss ? "per layer" : model, any_swiss,
                 options, r, wall, layers);
    if (!common.quiet) {
        const auto& m = r.masked_mean[render::kDiffBeauty];
        std::printf("beauty (mask mean) %.6g %.6g %.6g; %llu points, %.3g s\n", m[0], m[1], m[2],
                    static_cast<unsigned long long>(r.stats.points), wall);
    }
    return 0;
}

}  // namespace sssval::cli
