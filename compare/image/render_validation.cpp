// The render validation; see render_validation.h.
#include "compare/image/render_validation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "compare/html_report.h"
#include "compare/oracle_model.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/format.h"
#include "diffusion/profile.h"
#include "render/exr_io.h"
#include "render/memory_estimate.h"
#include "render/render_scene.h"
#include "render/swiss_material.h"
#include "scene/scene_file.h"
#include "sssval/version.h"

namespace sssval {
namespace {

namespace fs = std::filesystem;

constexpr int kRgbChannel = 4;  // index of "rgb" in kImageDiffChannels

void Report(const std::function<void(const std::string&)>& progress, const std::string& line) {
    if (progress) progress(line);
}

std::string Seconds(double s) {
    return FormatSignificant(s, 3) + " s";
}

// Per pixel: 1 inside the mask (any channel of the MC's "mask" layer > 0).
std::vector<char> MaskOf(const render::AovImage& reference) {
    const render::AovLayer& mask = reference.Layer("mask");
    std::vector<char> in(reference.PixelCount(), 0);
    for (std::size_t p = 0; p < in.size(); ++p)
        in[p] = mask.mean[3 * p] > 0.f || mask.mean[3 * p + 1] > 0.f || mask.mean[3 * p + 2] > 0.f;
    return in;
}

// The edge and interior bias in percent from the pair's region-bias test.
std::optional<double> RegionBiasPercent(const PairDiff& d, const std::string& name,
                                        std::size_t& pixels) {
    pixels = 0;
    for (const RegionBias& r : d.region_bias.regions)
        if (r.region == name) {
            pixels = r.pixels;
            if (r.bias) return 100.0 * *r.bias;
        }
    return std::nullopt;
}

PairSummary Summarize(const PairDiff& d) {
    PairSummary s;
    s.pair = d.pair.Label();
    const ChannelDiff& rgb = d.channels.at(kRgbChannel);
    const ErrorMetrics& m = rgb.in_mask ? *rgb.in_mask : rgb.all;
    s.relmse = m.relmse;
    s.bias_percent = m.bias_percent;
    s.p95 = m.p95;
    if (m.z) s.fraction_z_above_3 = m.z->fraction_above_3;
    s.edge_bias_percent = RegionBiasPercent(d, "edge", s.edge_pixels);
    s.interior_bias_percent = RegionBiasPercent(d, "interior", s.interior_pixels);
    return s;
}

double ExpectedRelMse(const render::AovImage& reference, const std::vector<char>& mask,
                      double eps) {
    const render::AovLayer& l = reference.Layer("subsurface");
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < mask.size(); ++p) {
        if (!mask[p]) continue;
        for (int c = 0; c < 3; ++c) {
            const double r = l.mean[3 * p + c], s = l.std_error[3 * p + c];
            sum += s * s / (r * r + eps);
            ++n;
        }
    }
    return n ? sum / n : 0.0;
}

std::string Cell(const std::optional<double>& v, int digits = 3) {
    return v ? FormatSignificant(*v, digits) : "-";
}

nlohmann::ordered_json Optional(const std::optional<double>& v) {
    return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json();
}

const PairSummary* FindPair(const ModelRenderValidation& m, const std::string& label) {
    for (const PairSummary& p : m.pairs)
        if (p.pair == label) return &p;
    return nullptr;
}

// The pixel-wise mean of images of one renderer (the oracle's splits), with the MC's mask.
render::AovImage MeanImage(const std::vector<render::AovImage>& images,
                           const render::AovImage& reference) {
    render::AovImage mean(images.front().Width(), images.front().Height());
    for (const render::AovLayer& layer : images.front().Layers()) {
        render::AovLayer& out = mean.AddLayer(layer.name, false);
        for (const render::AovImage& image : images) {
            const std::vector<float>& v = image.Layer(layer.name).mean;
            for (std::size_t i = 0; i < v.size(); ++i) out.mean[i] += v[i];
        }
        for (float& x : out.mean) x /= static_cast<float>(images.size());
    }
    if (!mean.HasLayer("mask")) mean.AddLayer("mask", false).mean = reference.Layer("mask").mean;
    // The sums the pairs name on the reference side (PhysicalAovPairs), so that the mean can
    // be the reference of a model's render.
    for (const ImageLayerPair& pair : PhysicalAovPairs()) {
        if (mean.HasLayer(pair.reference)) continue;
        std::vector<float> sum(3 * mean.PixelCount(), 0.f);
        for (const std::string& part : pair.test) {
            const std::vector<float>& v = mean.Layer(part).mean;
            for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += v[i];
        }
        mean.AddLayer(pair.reference, false).mean = std::move(sum);
    }
    return mean;
}

// The standard error of the mean of the splits' values (absent when a split lacks one).
std::optional<double> SplitNoise(const std::vector<std::optional<double>>& values) {
    double sum = 0.0, sum2 = 0.0;
    for (const std::optional<double>& v : values) {
        if (!v) return std::nullopt;
        sum += *v;
    }
    const double n = static_cast<double>(values.size()), mean = sum / n;
    for (const std::optional<double>& v : values) sum2 += (*v - mean) * (*v - mean);
    return std::sqrt(sum2 / (n - 1.0) / n);
}

// The standard error (percent) of a region's bias that the MC render's own noise gives (the
// region-bias test's, image_diff.h: the oracle's image has no standard errors).
std::optional<double> McBiasNoise(const PairDiff& d, const std::string& region) {
    for (const RegionBias& r : d.region_bias.regions)
        if (r.region == region && r.bias && r.std_error > 0.0) return 100.0 * r.std_error;
    return std::nullopt;
}

// sqrt(a^2 + b^2) of two independent standard errors (absent when either is).
std::optional<double> Combined(const std::optional<double>& a, const std::optional<double>& b) {
    if (!a || !b) return std::nullopt;
    return std::hypot(*a, *b);
}

std::string Dominant(const ErrorSplit& e) {
    if (!e.profile || !e.method) return "-";
    const double p = std::abs(*e.profile), m = std::abs(*e.method);
    const bool method_noise = e.method_noise && m <= 2.0 * *e.method_noise;
    if (method_noise) return "profile (method within noise)";
    if (p > 2.0 * m) return "profile";
    if (m > 2.0 * p) return "method";
    return "both";
}

std::vector<ErrorSplit> SplitErrors(const ModelRenderValidation& model,
                                    const ModelRenderValidation& oracle) {
    std::vector<ErrorSplit> out;
    for (std::size_t i = 0; i < model.pairs.size() && i < oracle.pairs.size(); ++i) {
        const PairSummary &t = model.pairs[i], &o = oracle.pairs[i];
        const PairSummary& p = model.against_oracle.at(i);
        const struct {
            const char* region;
            std::optional<double> PairSummary::*bias;
            std::optional<double> PairSummary::*noise;
        } regions[] = {
            {"all", &PairSummary::bias_percent, &PairSummary::bias_noise},
            {"edge", &PairSummary::edge_bias_percent, &PairSummary::edge_bias_noise},
            {"interior", &PairSummary::interior_bias_percent, &PairSummary::interior_bias_noise}};
        for (const auto& r : regions) {
            ErrorSplit e;
            e.pair = t.pair;
            e.region = r.region;
            e.total = t.*r.bias;
            e.method = o.*r.bias;
            e.method_noise = o.*r.noise;
            e.profile = p.*r.bias;
            e.dominant = Dominant(e);
            out.push_back(e);
        }
    }
    return out;
}

}  // namespace

std::vector<ImageLayerPair> PhysicalAovPairs() {
    // Like for like (docs/rendering.md#like-for-like-pairs): the pipeline's sss_front and
    // sss_back are its profiles' multiply scattered light, so they pair with the MC's light of
    // two and more scattering events on each side; its single-scattering term pairs with the
    // MC's single, and the whole subsurface light with both.
    return {{"subsurface", {"sss", "single"}},
            {"multiple_front", {"sss_front"}},
            {"multiple_back", {"sss_back"}},
            {"single", {"single"}}};
}

std::vector<std::string> RenderableModels() {
    std::vector<std::string> names;
    for (const ModelInfo& m : AllModels())
        if (m.part != LightPart::kSingle) names.emplace_back(m.name);
    return names;
}

std::string StripPath(const std::string& model, const ImageLayerPair& pair) {
    return model + "/strip_" + PairFileName(pair) + ".png";
}

void CheckValidationScene(const scene::Scene& scene) {
    if (std::none_of(scene.objects.begin(), scene.objects.end(),
                     [](const scene::Object& o) { return o.translucent.has_value(); }))
        throw BadInput(scene.name + ": the scene has no translucent object");
}

McGroundTruth RunMcGroundTruth(const scene::Scene& scene, const render::RenderScene& prepared,
                               const render::McRenderOptions& options,
                               const render::McRenderStop& stop, const RenderCacheControl& cache,
                               const std::function<void(const std::string&)>& progress) {
    McGroundTruth g;
    g.settings = McRenderSettingsJson(options, stop);
    Report(progress, "mc: ground truth " + std::to_string(scene.camera.width) + "x" +
                         std::to_string(scene.camera.height) + " (cache " +
                         (cache.use_cache ? cache.cache_dir : "off") + ")");
    CachedRender mc = RunOrLoadMcRender(scene, prepared, options, stop, cache);
    g.image = std::move(mc.image);
    g.seconds = mc.wall_seconds;
    g.spp = mc.meta.value("spp", std::uint64_t{0});
    g.cache_hit = mc.hit;
    g.resumed = mc.resumed;
    Report(progress, std::string("mc: ") +
                         (mc.hit       ? "cached"
                          : mc.resumed ? "resumed"
                                       : "rendered") +
                         ", " + std::to_string(g.spp) + " spp, " + Seconds(g.seconds));
    g.mask = MaskOf(g.image);
    // Every metric is over the mask: with no pixel in it, none is defined (and none may pass).
    if (std::none_of(g.mask.begin(), g.mask.end(), [](char in) { return in != 0; }))
        throw BadInput(scene.name +
                       ": no translucent object is in view (the Monte Carlo "
                       "render's object mask has 0 pixels): nothing to compare");
    return g;
}

namespace {

// The oracle's row: each split rendered (through the render cache) with its own MC
// references, their mean against the MC render, and the spread of the splits' biases.
ModelRenderValidation RenderOracle(const scene::Scene& scene, const render::RenderScene& prepared,
                                   const OracleOptions& oracle,
                                   const render::DiffusionRenderOptions& diffusion,
                                   const RenderCacheControl& cache, const RenderValidation& v,
                                   const ImageDiffOptions& diff_options,
                                   const std::function<void(const std::string&)>& progress,
                                   bool auto_thickness = false) {
    if (oracle.splits < 2) throw BadInput("the oracle needs at least 2 independent splits");
    // With auto_thickness, the oracle's layer measures the thickness too (the MC's own slab
    // R and T where thin): the reference of the auto-thickness variants.
    const std::string variant = auto_thickness ? render::kAutoThicknessSuffix : "";
    ModelRenderValidation o;
    o.model = std::string(kOracleRow) + variant;
    o.cache_hit = true;
    std::vector<render::AovImage> images;
    std::vector<std::vector<PairSummary>> split_pairs;
    for (int k = 0; k < oracle.splits; ++k) {
        McReferenceSettings mc = oracle.mc;
        mc.seed = oracle.mc.seed + static_cast<std::uint64_t>(k);
        const std::string name = std::string(kOracleRow) + ".s" + std::to_string(mc.seed);
        Report(progress, name + ": the Monte Carlo's own profile of each medium (" +
                             std::to_string(mc.photons) + " photons, seed " +
                             std::to_string(mc.seed) + ")");
        RegisterModel(OracleModelInfo(name, oracle.provider, mc));
        try {
            CachedRender r =
                RunOrLoadDiffusionRender(scene, prepared, name + variant, diffusion, cache);
            o.render_seconds += r.wall_seconds;
            o.cache_hit = o.cache_hit && r.hit;
            images.push_back(std::move(r.image));
        } catch (...) {
            UnregisterModel(name);
            throw;
        }
        UnregisterModel(name);
        const ImageDiffResult d = DiffImages(v.reference, images.back(), diff_options);
        split_pairs.emplace_back();
        for (const PairDiff& pair : d.pairs) split_pairs.back().push_back(Summarize(pair));
    }
    o.image = MeanImage(images, v.reference);
    o.diff = DiffImages(v.reference, *o.image, diff_options);
    for (const PairDiff& d : o.diff->pairs) o.pairs.push_back(Summarize(d));
    for (std::size_t i = 0; i < o.pairs.size(); ++i) {
        std::vector<std::optional<double>> all, edges, interiors;
        for (const auto& split : split_pairs) {
            all.push_back(split[i].bias_percent);
            edges.push_back(split[i].edge_bias_percent);
            interiors.push_back(split[i].interior_bias_percent);
        }
        // The noise of the oracle's bias against the MC: its splits' and the MC render's.
        const PairDiff& d = o.diff->pairs[i];
        o.pairs[i].bias_noise = Combined(SplitNoise(all), McBiasNoise(d, "mask"));
        o.pairs[i].edge_bias_noise = Combined(SplitNoise(edges), McBiasNoise(d, "edge"));
        o.pairs[i].interior_bias_noise =
            Combined(SplitNoise(interiors), McBiasNoise(d, "interior"));
    }
    Report(progress, o.model + ": " + (o.cache_hit ? "cached" : "rendered") + ", " +
                         Seconds(o.render_seconds) + "; " + ImageDiffSummaryLine(*o.diff));
    return o;
}

}  // namespace

RenderValidation RunRenderValidation(const scene::Scene& scene,
                                     const RenderValidationOptions& options,
                                     const std::function<void(const std::string&)>& progress) {
    const std::vector<std::string> all = RenderableModels();
    const std::vector<std::string> models = options.models.empty() ? all : options.models;
    for (const std::string& m : models) {
        // A model, or a slab model's auto-thickness variant ("qd@auto-thickness").
        const render::ModelVariant variant = render::ParseModelVariant(m);
        if (std::find(all.begin(), all.end(), variant.model) == all.end()) {
            std::string names;
            for (const std::string& n : all) names += (names.empty() ? "" : ", ") + n;
            throw BadParameter("models", "'" + m + "': must be one of " + names +
                                             " (a slab model may carry " +
                                             render::kAutoThicknessSuffix + ")");
        }
        if (variant.auto_thickness && !FindModel(variant.model)->handles_slab)
            throw BadParameter("models", "'" + m + "': " + variant.model + " is semi-infinite; " +
                                             render::kAutoThicknessSuffix +
                                             " needs a slab model (qd, multipole, ext)");
    }
    CheckValidationScene(scene);
    // The MC image and a diffusion image are held at once (render/memory_estimate.h; the
    // illumination maps are checked by the diffusion renderer once sized).
    render::CheckRenderFitsInMemory(
        scene.name + ": a " + std::to_string(scene.camera.width) + "x" +
            std::to_string(scene.camera.height) + " mc and diffusion render",
        static_cast<std::uint64_t>(scene.camera.width) * scene.camera.height *
            (render::McRenderBytesPerPixel() + render::DiffusionRenderBytesPerPixel()));
    const render::RenderScene prepared(scene);

    RenderValidation v;
    v.scene_name = scene.name;
    v.scene_hash = scene::SourceHash(scene.source);
    v.width = scene.camera.width;
    v.height = scene.camera.height;
    v.eps = options.eps;
    McGroundTruth mc =
        RunMcGroundTruth(scene, prepared, options.mc, options.mc_stop, options.cache, progress);
    v.mc_settings = std::move(mc.settings);
    v.reference = std::move(mc.image);
    v.mc_seconds = mc.seconds;
    v.mc_spp = mc.spp;
    v.mc_cache_hit = mc.cache_hit;
    v.mc_resumed = mc.resumed;
    v.mc_expected_relmse = ExpectedRelMse(v.reference, mc.mask, options.eps);

    render::DiffusionRenderOptions diffusion = options.diffusion;
    diffusion.progress = nullptr;
    // Every model's render (and the oracle's splits) lights the same points of this scene: the
    // maps are built once (render/illumination_cache.h; the images are bitwise the same).
    diffusion.maps = std::make_shared<render::IlluminationCache>(prepared);
    v.diffusion_settings = DiffusionRenderSettingsJson("MODEL", diffusion);
    ImageDiffOptions diff_options;
    diff_options.pairs = PhysicalAovPairs();
    diff_options.mask = "mask";
    diff_options.eps = options.eps;
    std::optional<ModelRenderValidation> oracle, auto_oracle;
    if (options.oracle) {
        oracle = RenderOracle(scene, prepared, *options.oracle, diffusion, options.cache, v,
                              diff_options, progress);
        v.models.push_back(*oracle);
        // The auto-thickness variants split against the oracle of the same method.
        if (std::any_of(models.begin(), models.end(), [](const std::string& m) {
                return render::ParseModelVariant(m).auto_thickness;
            })) {
            auto_oracle = RenderOracle(scene, prepared, *options.oracle, diffusion, options.cache,
                                       v, diff_options, progress, true);
            v.models.push_back(*auto_oracle);
        }
    }
    for (const std::string& model : models) {
        ModelRenderValidation m;
        m.model = model;
        try {
            CachedRender r =
                RunOrLoadDiffusionRender(scene, prepared, model, diffusion, options.cache);
            m.render_seconds = r.wall_seconds;
            m.cache_hit = r.hit;
            m.image = std::move(r.image);
        } catch (const BadInput& e) {
            m.error = e.what();  // e.g. a model that rejects the medium
            Report(progress, model + ": not rendered: " + m.error);
            v.models.push_back(std::move(m));
            continue;
        }
        m.diff = DiffImages(v.reference, *m.image, diff_options);
        for (const PairDiff& d : m.diff->pairs) m.pairs.push_back(Summarize(d));
        const std::optional<ModelRenderValidation>& own =
            render::ParseModelVariant(model).auto_thickness ? auto_oracle : oracle;
        if (own && own->image) {
            const ImageDiffResult profile = DiffImages(*own->image, *m.image, diff_options);
            for (const PairDiff& d : profile.pairs) m.against_oracle.push_back(Summarize(d));
            m.splits = SplitErrors(m, *own);
        }
        Report(progress, model + ": " + (m.cache_hit ? "cached" : "rendered") + ", " +
                             Seconds(m.render_seconds) + "; " + ImageDiffSummaryLine(*m.diff));
        v.models.push_back(std::move(m));
    }
    return v;
}

std::string FormatRenderValidationMarkdown(const RenderValidation& v,
                                           const std::string& command_line) {
    const std::vector<ImageLayerPair> pairs = PhysicalAovPairs();
    std::ostringstream md;
    md << "# Render validation: " << v.scene_name << "\n\n";
    md << "Monte Carlo ground truth (`" << v.width << "x" << v.height << "`, " << v.mc_spp
       << " spp, " << Seconds(v.mc_seconds) << (v.mc_cache_hit ? ", from the render cache" : "")
       << (v.mc_resumed ? ", resumed" : "")
       << ") against the diffusion pipeline in the physical configuration (one layer of weight 1 "
          "with the true coefficients, single scattering, no diffuse layer, no Phong lobes), one "
          "render per model.\n\n";
    md << "- Produced by: `" << command_line << "` (sssval " << kVersion << ", git " << kGitRevision
       << ", scene hash " << v.scene_hash << ")\n";
    md << "- Pairs (MC = diffusion), like for like: `subsurface = sss + single` (all light that "
          "scattered inside), `multiple_front = sss_front` (scattered twice or more, entered on "
          "the camera's side), `multiple_back = sss_back` (scattered twice or more, entered on the "
          "far side: back-lit), `single` (scattered once; the pipeline's first-order "
          "term of a flat half-space; off for a model of the total light, such as burley).\n";
    md << "- Metrics over the MC's object mask, R, G, B pooled: relMSE = mean (t - r)^2 / (r^2 + "
          "eps), eps = "
       << FormatSignificant(v.eps, 3)
       << "; bias % = 100 (mean t - mean r) / mean r; p95 = 95th percentile of |t - r| / (|r| + "
          "eps); |z|>3 = fraction of values with |t - r| / s_r > 3 (s_r the MC's standard error; "
          "about 0.0027 for an unbiased test).\n";
    md << "- Edge / interior bias: the same bias over the mask pixels within " << kEdgeBandPixels
       << " pixels of the silhouette, and over the rest.\n";
    md << "- The MC's own expected relMSE of `subsurface` (mean s_r^2 / (r^2 + eps)): "
       << FormatSignificant(v.mc_expected_relmse, 3)
       << ". A model's relMSE far above it is model error, not MC noise.\n\n";

    md << "## Per model: `subsurface = sss + single`\n\n";
    md << "| model | relMSE | bias % | p95 rel err | frac z>3 | edge bias % | interior bias % "
          "| render time |\n|---|---|---|---|---|---|---|---|\n";
    for (const ModelRenderValidation& m : v.models) {
        if (!m.error.empty()) {
            md << "| " << m.model << " | not rendered: " << m.error << " | | | | | | |\n";
            continue;
        }
        const PairSummary& p = m.pairs.at(0);
        md << "| " << m.model << " | " << FormatSignificant(p.relmse, 3) << " | "
           << Cell(p.bias_percent) << " | " << FormatSignificant(p.p95, 3) << " | "
           << Cell(p.fraction_z_above_3) << " | " << Cell(p.edge_bias_percent) << " | "
           << Cell(p.interior_bias_percent) << " | " << Seconds(m.render_seconds)
           << (m.cache_hit ? " (cached)" : "") << " |\n";
    }
    const bool has_oracle = std::any_of(
        v.models.begin(), v.models.end(),
        [](const ModelRenderValidation& m) { return m.model == kOracleRow && m.error.empty(); });
    if (has_oracle) {
        md << "\n## Where the error comes from: the profile or the method\n\n";
        md << "The oracle renders the MC's own R(r) of each layer's flat medium (" << kOracleRow
           << " row above): its bias against the MC is the **method** error (curvature, thin "
              "parts, edges, the illumination map, the octree: what no flat-medium profile can "
              "fix), ± its standard error (the oracle's own MC noise, from the spread of its "
              "independent splits, and the MC render's, from its standard errors). A model's bias "
              "against the oracle render is its **profile** "
              "error (what a better profile could fix); the total is the bias against the MC. "
              "Bias %; a part dominates when it is more than twice the other, and a method "
              "error within twice its noise is not claimed.\n\n";
        md << "| model | pair | region | total | profile | method | dominant |\n"
              "|---|---|---|---|---|---|---|\n";
        for (const ModelRenderValidation& m : v.models)
            for (const ErrorSplit& e : m.splits)
                md << "| " << m.model << " | " << e.pair << " | " << e.region << " | "
                   << Cell(e.total) << " | " << Cell(e.profile) << " | " << Cell(e.method)
                   << (e.method_noise ? " ± " + FormatSignificant(*e.method_noise, 2) : "") << " | "
                   << e.dominant << " |\n";
        md << "\n";
        for (const ModelRenderValidation& m : v.models) {
            if (m.splits.empty()) continue;
            md << "- **" << m.model << "**:";
            for (const ErrorSplit& e : m.splits)
                if (e.region == "all" || e.dominant == "method")
                    md << " " << e.pair.substr(0, e.pair.find('=')) << " (" << e.region
                       << "): " << e.dominant << ";";
            md << "\n";
        }
    }

    md << "\n## Front-lit and back-lit parts\n\n";
    md << "Multiply scattered light (the part the profiles model), by where it entered.\n\n";
    md << "| model | front relMSE | front bias % | front p95 | back relMSE | back bias % | back "
          "p95 |\n|---|---|---|---|---|---|---|\n";
    for (const ModelRenderValidation& m : v.models) {
        if (!m.error.empty()) continue;
        md << "| " << m.model;
        for (const char* label : {"multiple_front=sss_front", "multiple_back=sss_back"}) {
            const PairSummary* p = FindPair(m, label);
            if (!p) {
                md << " | - | - | -";
                continue;
            }
            md << " | " << FormatSignificant(p->relmse, 3) << " | " << Cell(p->bias_percent)
               << " | " << FormatSignificant(p->p95, 3);
        }
        md << " |\n";
    }
    md << "\n(A part that is small in a scene, such as the back part of a front-lit sphere, has "
          "large relative errors on values near zero.)\n";

    md << "\n## Speed against error\n\n";
    md << "Render wall time against relMSE of `subsurface`; a method is on the Pareto front "
          "when no other is both faster and more accurate. The MC's relMSE is its expected one "
          "(its own noise).\n\n";
    md << "| method | render time | relMSE | Pareto |\n|---|---|---|---|\n";
    struct Point {
        std::string name;
        double seconds, relmse;
    };
    std::vector<Point> points{{"mc (ground truth)", v.mc_seconds, v.mc_expected_relmse}};
    for (const ModelRenderValidation& m : v.models)
        if (m.error.empty()) points.push_back({m.model, m.render_seconds, m.pairs.at(0).relmse});
    std::sort(points.begin(), points.end(),
              [](const Point& a, const Point& b) { return a.seconds < b.seconds; });
    for (const Point& p : points) {
        const bool dominated = std::any_of(points.begin(), points.end(), [&](const Point& q) {
            return q.seconds <= p.seconds && q.relmse <= p.relmse &&
                   (q.seconds < p.seconds || q.relmse < p.relmse);
        });
        md << "| " << p.name << " | " << Seconds(p.seconds) << " | "
           << FormatSignificant(p.relmse, 3) << " | " << (dominated ? "" : "yes") << " |\n";
    }

    md << "\n## Strips\n\n";
    md << "Each strip: MC reference | diffusion test | signed relative error (t - r) / (|r| + eps) "
          "on a diverging map over -50 %..+50 % (blue: the model too dark, red: too bright) | |z| "
          "over 0..5. Reference and test share one exposure.\n\n";
    for (const ModelRenderValidation& m : v.models) {
        if (!m.error.empty()) continue;
        md << "- " << m.model << ":";
        for (const ImageLayerPair& pair : pairs)
            md << " [" << pair.Label() << "](" << StripPath(m.model, pair) << ")";
        md << "\n";
    }
    for (const ModelRenderValidation& m : v.models)
        if (m.error.empty()) {
            md << "\n![" << m.model << ": subsurface](" << StripPath(m.model, pairs[0]) << ")\n";
            break;
        }
    return md.str();
}

nlohmann::ordered_json RenderValidationJson(const RenderValidation& v,
                                            const std::string& command_line) {
    nlohmann::ordered_json j =
        ValidationJsonHeader(command_line, v.scene_name, v.scene_hash, v.width, v.height);
    j["eps"] = v.eps;
    j["edge_band_pixels"] = kEdgeBandPixels;
    j["metrics_over"] = "MC object mask, R, G, B pooled";
    j["mc"] = {
        {"settings", v.mc_settings},    {"spp", v.mc_spp},
        {"wall_seconds", v.mc_seconds}, {"cache_hit", v.mc_cache_hit},
        {"resumed", v.mc_resumed},      {"expected_relmse_subsurface", v.mc_expected_relmse}};
    j["diffusion_settings"] = v.diffusion_settings;
    nlohmann::ordered_json models = nlohmann::ordered_json::array();
    for (const ModelRenderValidation& m : v.models) {
        nlohmann::ordered_json row;
        row["model"] = m.model;
        if (!m.error.empty()) {
            row["error"] = m.error;
            models.push_back(row);
            continue;
        }
        row["render_seconds"] = m.render_seconds;
        row["cache_hit"] = m.cache_hit;
        nlohmann::ordered_json ps = nlohmann::ordered_json::array();
        for (std::size_t i = 0; i < m.pairs.size(); ++i) {
            const PairSummary& p = m.pairs[i];
            ps.push_back({{"pair", p.pair},
                          {"relmse", p.relmse},
                          {"bias_percent", Optional(p.bias_percent)},
                          {"p95_rel_error", p.p95},
                          {"fraction_z_above_3", Optional(p.fraction_z_above_3)},
                          {"edge_bias_percent", Optional(p.edge_bias_percent)},
                          {"interior_bias_percent", Optional(p.interior_bias_percent)},
                          {"edge_pixels", p.edge_pixels},
                          {"interior_pixels", p.interior_pixels},
                          {"strip", StripPath(m.model, m.diff->pairs[i].pair)}});
            if (p.bias_noise)
                ps.back()["oracle_noise"] = {
                    {"bias_percent", Optional(p.bias_noise)},
                    {"edge_bias_percent", Optional(p.edge_bias_noise)},
                    {"interior_bias_percent", Optional(p.interior_bias_noise)}};
        }
        row["pairs"] = ps;
        if (!m.splits.empty()) {
            nlohmann::ordered_json splits = nlohmann::ordered_json::array();
            for (const ErrorSplit& e : m.splits)
                splits.push_back({{"pair", e.pair},
                                  {"region", e.region},
                                  {"total_bias_percent", Optional(e.total)},
                                  {"profile_bias_percent", Optional(e.profile)},
                                  {"method_bias_percent", Optional(e.method)},
                                  {"method_noise_percent", Optional(e.method_noise)},
                                  {"dominant", e.dominant}});
            row["error_split"] = splits;
        }
        models.push_back(row);
    }
    j["models"] = models;
    return j;
}

nlohmann::ordered_json ValidationJsonHeader(const std::string& command_line,
                                            const std::string& scene_name,
                                            const std::string& scene_hash, int width, int height) {
    return {{"command_line", command_line},
            {"version", kVersion},
            {"git", kGitRevision},
            {"scene", scene_name},
            {"scene_hash", scene_hash},
            {"width", width},
            {"height", height}};
}

render::ExrAttributes WriteValidationReference(const std::string& dir, const std::string& program,
                                               const std::string& scene_name,
                                               const std::string& scene_hash,
                                               const render::AovImage& reference,
                                               std::uint64_t spp) {
    std::error_code error;
    fs::create_directories(dir, error);
    if (error) throw std::runtime_error("cannot write " + dir + ": " + error.message());
    const render::ExrAttributes attributes = {{"program", program},
                                              {"sssval_version", kVersion},
                                              {"git", kGitRevision},
                                              {"scene", scene_name},
                                              {"scene_hash", scene_hash}};
    render::ExrAttributes with_method = attributes;
    with_method["method"] = "mc";
    with_method["spp"] = std::to_string(spp);
    render::WriteExr((fs::path(dir) / "reference.exr").string(), reference, with_method);
    return attributes;
}

void WriteRenderValidation(const std::string& dir, const RenderValidation& v,
                           const std::string& command_line) {
    const render::ExrAttributes attributes = WriteValidationReference(
        dir, "sssval validate-render", v.scene_name, v.scene_hash, v.reference, v.mc_spp);
    std::error_code error;
    for (const ModelRenderValidation& m : v.models) {
        if (!m.error.empty()) continue;
        const fs::path sub = fs::path(dir) / m.model;
        fs::create_directories(sub, error);
        if (error)
            throw std::runtime_error("cannot write " + sub.string() + ": " + error.message());
        render::ExrAttributes a = attributes;
        a["method"] = "diffusion";
        a["model"] = m.model;
        render::WriteExr((sub / "render.exr").string(), *m.image, a);
        WriteImageDiffOutputs(
            sub.string(), *m.diff, ImageStripOptions{},
            {(fs::path(dir) / "reference.exr").string(), (sub / "render.exr").string()});
    }
    WriteFileAtomically((fs::path(dir) / "report.json").string(),
                        RenderValidationJson(v, command_line).dump(2) + "\n");
    const std::string markdown = FormatRenderValidationMarkdown(v, command_line);
    WriteFileAtomically((fs::path(dir) / "report.md").string(), markdown);
    WriteHtmlReport(dir, markdown, "sssval validate-render: " + v.scene_name);
}

}  // namespace sssval
