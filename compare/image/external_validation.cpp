// Another renderer against the MC ground truth; see external_validation.h.
#include "compare/image/external_validation.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "compare/html_report.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/format.h"
#include "render/exr_io.h"
#include "render/render_scene.h"
#include "scene/scene_file.h"
#include "sssval/version.h"

namespace sssval {
namespace {

namespace fs = std::filesystem;

constexpr int kRgbChannel = 4;  // index of "rgb" in kImageDiffChannels
constexpr std::size_t kWorstRows = 5;

std::string Size(int w, int h) {
    return std::to_string(w) + "x" + std::to_string(h);
}

std::string Percent(double fraction, int digits = 3) {
    return FormatSignificant(100.0 * fraction, digits) + " %";
}

// The layer of their file: "beauty", else the plain RGB channels ("rgb").
std::string TheirLayer(const render::AovImage& image, const std::string& path) {
    for (const char* name : {"beauty", "rgb"})
        if (image.HasLayer(name)) return name;
    std::string names;
    for (const render::AovLayer& l : image.Layers()) names += (names.empty() ? "" : ", ") + l.name;
    throw BadInput(path + ": no layer 'beauty' and no plain R, G, B channels (layers: " + names +
                   ")");
}

const ErrorMetrics& PooledInMask(const PairDiff& p) {
    const ChannelDiff& rgb = p.channels.at(kRgbChannel);
    return rgb.in_mask ? *rgb.in_mask : rgb.all;
}

// The rows to show: every rejected row, then the largest |bias| / se, at most kWorstRows more.
std::vector<const RegionBias*> RowsToShow(const RegionBiasTest& t) {
    std::vector<const RegionBias*> rows;
    for (const RegionBias& r : t.regions)
        if (r.region.rfind("row_", 0) == 0 && r.tested) rows.push_back(&r);
    std::stable_sort(rows.begin(), rows.end(), [](const RegionBias* a, const RegionBias* b) {
        if (a->rejected != b->rejected) return a->rejected;
        return std::abs(*a->bias) / a->std_error > std::abs(*b->bias) / b->std_error;
    });
    std::size_t keep = 0;
    while (keep < rows.size() && rows[keep]->rejected) ++keep;
    rows.resize(std::min(rows.size(), keep + kWorstRows));
    return rows;
}

nlohmann::ordered_json RegionJson(const RegionBias& r) {
    return {{"region", r.region},
            {"pixels", r.pixels},
            {"bias", r.bias ? nlohmann::ordered_json(*r.bias) : nlohmann::ordered_json()},
            {"std_error", r.std_error},
            {"dof", std::isfinite(r.dof) ? nlohmann::ordered_json(r.dof) : "inf"},
            {"tested", r.tested},
            {"threshold_k", r.tested ? nlohmann::ordered_json(r.threshold) : nullptr},
            {"rejected", r.rejected},
            {"detectable_bias_90", r.tested ? nlohmann::ordered_json(r.detectable_bias) : nullptr}};
}

}  // namespace

ExternalRenders ReadExternalRenders(const std::vector<std::string>& paths,
                                    std::optional<double> render_dof) {
    if (paths.empty()) throw BadParameter("render", "give their EXR file(s)");
    if (render_dof && !(*render_dof > 0)) throw BadParameter("render-dof", "must be > 0");
    if (render_dof && paths.size() > 1)
        throw BadParameter("render-dof", "only for one render (with N renders the dof is N - 1)");
    std::vector<render::ExrFile> files;
    for (const std::string& path : paths) files.push_back(render::ReadExr(path));
    ExternalRenders out;
    out.paths = paths;
    out.layer = TheirLayer(files[0].image, paths[0]);
    out.width = files[0].image.Width();
    out.height = files[0].image.Height();
    // One layer "beauty" per file, so that the mean of renders and the diff see the same name.
    std::vector<render::AovImage> beauty;
    for (std::size_t k = 0; k < files.size(); ++k) {
        const render::AovImage& image = files[k].image;
        if (image.Width() != out.width || image.Height() != out.height)
            throw BadInput(paths[k] + ": " + Size(image.Width(), image.Height()) +
                           ", not the size of " + paths[0] + " (" + Size(out.width, out.height) +
                           ")");
        const std::string layer = TheirLayer(image, paths[k]);
        CheckLayerFinite(image, layer, paths[k]);
        const render::AovLayer& source = image.Layer(layer);
        render::AovImage b(out.width, out.height);
        render::AovLayer& l = b.AddLayer("beauty", source.HasStdError());
        l.mean = source.mean;
        l.std_error = source.std_error;
        beauty.push_back(std::move(b));
    }
    if (beauty.size() >= 2) {
        std::vector<const render::AovImage*> images;
        for (const render::AovImage& b : beauty) images.push_back(&b);
        out.image = MeanOfRenders(images, paths);
        out.dof = static_cast<double>(beauty.size() - 1);
        out.variance = "the spread of " + std::to_string(beauty.size()) +
                       " renders (standard error of their mean, " +
                       std::to_string(beauty.size() - 1) + " dof)";
        return out;
    }
    if (!beauty[0].Layer("beauty").HasStdError())
        throw BadInput(
            paths[0] + ": layer '" + out.layer + "' has no standard error (" + out.layer +
            "_stderr): give two or more renders with different seeds, or a render with its "
            "own standard-error layer");
    out.image = std::move(beauty[0]);
    out.dof = render_dof ? render_dof : McStandardErrorDof(files[0].attributes);
    out.variance = "its own " + out.layer + "_stderr layer (" +
                   (out.dof ? FormatSignificant(*out.dof, 6) + " dof" : "taken as exact") + ")";
    return out;
}

ExternalValidation RunExternalValidation(const scene::Scene& scene, ExternalRenders theirs,
                                         const ExternalValidationOptions& options,
                                         const std::function<void(const std::string&)>& progress) {
    if (!(options.alpha > 0 && options.alpha < 1)) throw BadParameter("alpha", "must be in (0, 1)");
    if (scene.camera.width != theirs.width || scene.camera.height != theirs.height)
        throw BadInput(theirs.paths.at(0) + ": " + Size(theirs.width, theirs.height) +
                       ", not the size of the ground truth asked for (" +
                       Size(scene.camera.width, scene.camera.height) + ")");
    CheckValidationScene(scene);
    const render::RenderScene prepared(scene);
    ExternalValidation v;
    v.scene_name = scene.name;
    v.scene_hash = scene::SourceHash(scene.source);
    v.width = theirs.width;
    v.height = theirs.height;
    v.alpha = options.alpha;
    v.mc = RunMcGroundTruth(scene, prepared, options.mc, options.mc_stop, options.cache, progress);
    v.theirs = std::move(theirs);
    ImageDiffOptions diff;
    diff.pairs = {{"beauty", {"beauty"}}};
    diff.mask = "mask";
    diff.alpha = 0.5 * options.alpha;  // each test at alpha / 2: family-wise <= alpha
    diff.region_alpha = 0.5 * options.alpha;
    if (v.mc.spp >= 2) diff.reference_dof = static_cast<double>(v.mc.spp - 1);
    diff.test_dof = v.theirs.dof;
    v.diff = DiffImages(v.mc.image, v.theirs.image, diff);
    v.failures = NoiseAgreementFailures(v.diff);
    if (progress) progress(ImageDiffSummaryLine(v.diff));
    return v;
}

std::string FormatExternalValidationMarkdown(const ExternalValidation& v,
                                             const std::string& command_line) {
    const PairDiff& p = v.diff.pairs.at(0);
    const ErrorMetrics& m = PooledInMask(p);
    const ZTestResult& z = *m.z;
    const RegionBiasTest& t = p.region_bias;
    std::ostringstream md;
    md << "# External render validation: " << v.scene_name << "\n\n";
    md << "**Verdict: " << (v.Agree() ? "AGREE" : "DISAGREE")
       << "** — their image and the Monte Carlo ground truth "
       << (v.Agree() ? "agree within their noise" : "differ by more than their noise")
       << " (family-wise false-failure rate <= " << FormatSignificant(v.alpha, 3)
       << " when both variance estimates are right).\n\n";
    for (const std::string& f : v.failures) md << "- " << f << "\n";
    if (!v.failures.empty()) md << "\n";
    md << "- Produced by: `" << command_line << "` (sssval " << kVersion << ", git " << kGitRevision
       << ", scene hash " << v.scene_hash << ")\n";
    md << "- Ground truth: sssval MC, `" << Size(v.width, v.height) << "`, " << v.mc.spp
       << " spp (standard errors with " << (v.mc.spp >= 2 ? v.mc.spp - 1 : 0) << " dof), "
       << FormatSignificant(v.mc.seconds, 3) << " s"
       << (v.mc.cache_hit ? ", from the render cache" : "") << (v.mc.resumed ? ", resumed" : "")
       << "; layer `beauty`.\n";
    md << "- Theirs: layer `" << v.theirs.layer << "` of";
    for (const std::string& path : v.theirs.paths) md << " `" << path << "`";
    md << "; variance from " << v.theirs.variance << ".\n";
    md << "- Compared over the MC's object mask (" << v.diff.mask_pixels
       << " pixels), R, G, B pooled.\n\n";

    md << "## Per value: Welch's t-test, Sidak-corrected\n\n";
    md << "t = (theirs - ours) / sqrt(s_theirs^2 + s_ours^2) per value, its two-sided Student-t "
          "p-value at min(dof ours, dof theirs) (conservative for any variance ratio) against "
          "alpha_p = 1 - (1 - alpha/2)^(1/N); pass when at least "
       << FormatSignificant(100.0 * v.diff.options.min_accepted_fraction, 4)
       << " % of the values accept. With 1 dof (two renders) only gross per-value errors "
          "show here; the region bias below sees small ones.\n\n";
    md << "| values | alpha/2 | alpha_p | accepted | frac t>3 | max abs t | min dof | result "
          "|\n|---|---|---|---|---|---|---|---|\n";
    md << "| " << z.values << " | " << FormatSignificant(z.alpha, 3) << " | "
       << FormatSignificant(z.alpha_per_value, 3) << " | " << Percent(z.accepted_fraction, 5)
       << " | " << FormatSignificant(z.fraction_above_3, 3) << " | "
       << FormatSignificant(z.max_abs_z, 3) << " | "
       << (z.welch_min_dof ? FormatSignificant(*z.welch_min_dof, 3) : std::string("inf")) << " | "
       << (z.passed ? "pass" : "FAIL") << " |\n\n";
    md << "(Mean bias over the mask: "
       << (m.bias_percent ? FormatSignificant(*m.bias_percent, 3) : "-") << " %; relMSE "
       << FormatSignificant(m.relmse, 3) << " (eps " << FormatSignificant(v.diff.options.eps, 3)
       << ").)\n\n";

    md << "## Bias of the mean over regions\n\n";
    md << "bias = sum theirs / sum ours - 1 over a region, se from the per-pixel standard errors "
          "(pixels independent, channels of a pixel fully correlated); Sidak over the "
       << t.tested << " tested regions at alpha/2 = " << FormatSignificant(t.alpha, 3)
       << " (alpha per region " << FormatSignificant(t.alpha_per_region, 3)
       << "); a region rejects when |bias| > k se, k the Student-t quantile at the region's "
          "Welch-Satterthwaite dof; regions under "
       << kMinRegionPixels
       << " pixels are not tested. *Detectable* is the bias the test finds with 90 % "
          "probability at these sample counts: (k + 1.28) se.\n\n";
    md << "| region | pixels | bias | se | k | detectable | result "
          "|\n|---|---|---|---|---|---|---|\n";
    auto row = [&](const RegionBias& r) {
        md << "| " << r.region << " | " << r.pixels << " | "
           << (r.bias ? Percent(*r.bias) : std::string("-")) << " | "
           << (r.tested ? Percent(r.std_error, 2) : std::string("-")) << " | "
           << (r.tested ? FormatSignificant(r.threshold, 3) : std::string("-")) << " | "
           << (r.tested ? Percent(r.detectable_bias, 2) : std::string("-")) << " | "
           << (!r.tested    ? "not tested"
               : r.rejected ? "REJECT"
                            : "ok")
           << " |\n";
    };
    for (const RegionBias& r : t.regions)
        if (r.region.rfind("row_", 0) != 0) row(r);
    const std::vector<const RegionBias*> rows = RowsToShow(t);
    for (const RegionBias* r : rows) row(*r);
    md << "\n(Rows: every rejected row, then the " << kWorstRows
       << " with the largest |bias| / se; all rows are in report.json and metrics.csv.)\n\n";
    if (!t.regions.empty() && t.regions[0].tested)
        md << "**Smallest detectable bias over the object: "
           << Percent(t.regions[0].detectable_bias, 2) << "** (at " << v.mc.spp
           << " MC spp and their variance). More samples on either side lower it as "
              "1/sqrt(samples).\n\n";

    md << "## Strip\n\n";
    md << "MC | theirs (one shared exposure) | signed relative error (theirs - ours) / (|ours| + "
          "eps) over -50 %..+50 % (blue: theirs too dark, red: too bright) | |t| over 0..5.\n\n";
    md << "![beauty](strip_beauty.png)\n";
    return md.str();
}

nlohmann::ordered_json ExternalValidationJson(const ExternalValidation& v,
                                              const std::string& command_line) {
    const PairDiff& p = v.diff.pairs.at(0);
    const ErrorMetrics& m = PooledInMask(p);
    const ZTestResult& z = *m.z;
    nlohmann::ordered_json j =
        ValidationJsonHeader(command_line, v.scene_name, v.scene_hash, v.width, v.height);
    j["agree"] = v.Agree();
    j["failures"] = v.failures;
    j["alpha"] = v.alpha;
    j["rule"] =
        "agree when the Sidak per-value Welch t-test passes (>= min_accepted_fraction of the "
        "values accept at alpha/2) and no region's bias rejects (Sidak over the tested regions at "
        "alpha/2); family-wise false-failure rate <= alpha when both variance estimates are right";
    j["mc"] = {{"settings", v.mc.settings},
               {"spp", v.mc.spp},
               {"dof", v.mc.spp >= 2 ? nlohmann::ordered_json(v.mc.spp - 1) : nullptr},
               {"wall_seconds", v.mc.seconds},
               {"cache_hit", v.mc.cache_hit},
               {"resumed", v.mc.resumed}};
    j["theirs"] = {{"files", v.theirs.paths},
                   {"layer", v.theirs.layer},
                   {"variance", v.theirs.variance},
                   {"dof", v.theirs.dof ? nlohmann::ordered_json(*v.theirs.dof) : "inf"}};
    j["mask_pixels"] = v.diff.mask_pixels;
    j["per_value"] = {
        {"values", z.values},
        {"alpha", z.alpha},
        {"alpha_per_value", z.alpha_per_value},
        {"min_accepted_fraction", v.diff.options.min_accepted_fraction},
        {"accepted", z.accepted},
        {"accepted_fraction", z.accepted_fraction},
        {"fraction_above_3", z.fraction_above_3},
        {"max_abs_t", z.max_abs_z},
        {"welch_min_dof", z.welch_min_dof ? nlohmann::ordered_json(*z.welch_min_dof) : "inf"},
        {"passed", z.passed},
        {"bias_percent", m.bias_percent ? nlohmann::ordered_json(*m.bias_percent) : nullptr},
        {"relmse", m.relmse}};
    nlohmann::ordered_json regions = nlohmann::ordered_json::array();
    for (const RegionBias& r : p.region_bias.regions) regions.push_back(RegionJson(r));
    const RegionBiasTest& t = p.region_bias;
    j["region_bias"] = {{"alpha", t.alpha},
                        {"alpha_per_region", t.alpha_per_region},
                        {"tested", t.tested},
                        {"rejected", t.rejected},
                        {"passed", t.passed},
                        {"smallest_detectable_bias_object",
                         !t.regions.empty() && t.regions[0].tested
                             ? nlohmann::ordered_json(t.regions[0].detectable_bias)
                             : nullptr},
                        {"regions", regions}};
    j["strip"] = "strip_beauty.png";
    return j;
}

void WriteExternalValidation(const std::string& dir, const ExternalValidation& v,
                             const std::string& command_line) {
    const render::ExrAttributes attributes = WriteValidationReference(
        dir, "sssval validate-external", v.scene_name, v.scene_hash, v.mc.image, v.mc.spp);
    const std::string reference_path = (fs::path(dir) / "reference.exr").string();
    const std::string theirs_path = (fs::path(dir) / "theirs.exr").string();
    render::WriteExr(theirs_path, v.theirs.image, attributes);
    WriteImageDiffOutputs(dir, v.diff, ImageStripOptions{}, {reference_path, theirs_path});
    WriteFileAtomically((fs::path(dir) / "report.json").string(),
                        ExternalValidationJson(v, command_line).dump(2) + "\n");
    const std::string markdown = FormatExternalValidationMarkdown(v, command_line);
    WriteFileAtomically((fs::path(dir) / "report.md").string(), markdown);
    WriteHtmlReport(dir, markdown, "sssval validate-external: " + v.scene_name);
}

}  // namespace sssval
