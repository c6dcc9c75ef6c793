// The files of an image comparison (compare/image/image_diff.h): metrics.json, metrics.csv,
// errors.exr and one PNG strip per pair, each written atomically.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "compare/image/image_diff.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "render/exr_io.h"
#include "render/image_strip.h"
#include "render/png_io.h"
#include "sssval/version.h"

namespace sssval {

namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

constexpr const char* kLuminanceDefinition =
    "Rec.709 luminance Y = 0.2126 R + 0.7152 G + 0.0722 B of linear values";
constexpr const char* kZRule =
    "Sidak: alpha_per_value = 1 - (1 - alpha)^(1/N) over the N values with a z; a value accepts "
    "when |z| <= Phi^-1(1 - alpha_per_value / 2); pass when >= min_accepted_fraction accept "
    "(Mitsuba 3's rule); values with s_t = s_r = 0 have no z and are counted apart; with degrees "
    "of freedom on a side (reference_dof, test_dof) Welch's t-test: a value accepts when its "
    "Student-t p-value at min(reference_dof, test_dof) (the conservative Behrens-Fisher dof) "
    "is >= alpha_per_value";

std::string Format(double v, const char* format = "%.4g") {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, v);
    return buffer;
}

// Every metric as (name, value), in a fixed order; bias_percent only when defined.
std::vector<std::pair<std::string, double>> MetricList(const ErrorMetrics& m) {
    std::vector<std::pair<std::string, double>> out = {{"values", static_cast<double>(m.values)},
                                                       {"mean_reference", m.mean_reference},
                                                       {"mean_test", m.mean_test}};
    if (m.bias_percent) out.emplace_back("bias_percent", *m.bias_percent);
    for (auto [name, v] : {std::pair<const char*, double>{"mae", m.mae},
                           {"rmse", m.rmse},
                           {"relmse", m.relmse},
                           {"mrse", m.mrse},
                           {"smape", m.smape},
                           {"mape", m.mape},
                           {"p50_abs_rel_error", m.p50},
                           {"p95_abs_rel_error", m.p95},
                           {"p99_abs_rel_error", m.p99},
                           {"max_abs_rel_error", m.max}})
        out.emplace_back(name, v);
    if (m.z) {
        const ZTestResult& z = *m.z;
        for (auto [name, v] : {std::pair<const char*, double>{"z_values", double(z.values)},
                               {"z_undefined_equal", double(z.undefined_equal)},
                               {"z_undefined_differ", double(z.undefined_differ)},
                               {"z_fraction_above_3", z.fraction_above_3},
                               {"z_max_abs", z.max_abs_z},
                               {"z_alpha", z.alpha},
                               {"z_alpha_per_value", z.alpha_per_value},
                               {"z_threshold", z.z_threshold},
                               {"z_accepted", double(z.accepted)},
                               {"z_accepted_fraction", z.accepted_fraction},
                               {"z_passed", z.passed ? 1.0 : 0.0},
                               {"z_none_beyond_threshold", z.none_beyond_threshold ? 1.0 : 0.0}})
            out.emplace_back(name, v);
        if (z.welch_min_dof) out.emplace_back("z_welch_min_dof", *z.welch_min_dof);
        if (z.welch_max_threshold)
            out.emplace_back("z_welch_max_threshold", *z.welch_max_threshold);
    }
    return out;
}

// Whether a metric of MetricList is defined: the counts always are; every other metric needs
// at least one value (the z metrics, one value with a z).
bool Defined(const ErrorMetrics& m, const std::string& name) {
    if (name == "values" || name == "z_values" || name == "z_undefined_equal" ||
        name == "z_undefined_differ" || name == "z_accepted" || name == "z_alpha")
        return true;
    if (name.rfind("z_", 0) == 0) return m.z && m.z->values > 0;
    return m.values > 0;
}

ordered_json MetricsJson(const ErrorMetrics& m) {
    ordered_json j;
    for (const auto& [name, v] : MetricList(m)) {
        if (!Defined(m, name))
            j[name] = nullptr;  // over no value: undefined, never a number that could pass
        else if (name == "z_passed" || name == "z_none_beyond_threshold")
            j[name] = v != 0;
        else if (name == "values" || name == "z_values" || name == "z_undefined_equal" ||
                 name == "z_undefined_differ" || name == "z_accepted")
            j[name] = static_cast<std::uint64_t>(v);  // counts: exact below 2^53
        else
            j[name] = v;
    }
    if (!m.bias_percent) j["bias_percent"] = nullptr;
    return j;
}

// The regions of a channel present in the result, with their names in the files.
std::vector<std::pair<std::string, const ErrorMetrics*>> Regions(const ChannelDiff& c) {
    std::vector<std::pair<std::string, const ErrorMetrics*>> out = {{"all", &c.all}};
    if (c.in_mask) out.emplace_back("mask", &*c.in_mask);
    if (c.noise_floor_all) out.emplace_back("noise_floor_all", &*c.noise_floor_all);
    if (c.noise_floor_in_mask) out.emplace_back("noise_floor_mask", &*c.noise_floor_in_mask);
    return out;
}

// FLIP's statistics over a region: null members when the region has no pixel.
ordered_json FlipStatsJson(const FlipStats& f) {
    auto v = [&](double x) { return f.values > 0 ? ordered_json(x) : ordered_json(); };
    return {{"values", f.values},
            {"mean", v(f.mean)},
            {"p50", v(f.p50)},
            {"p95", v(f.p95)},
            {"max", v(f.max)}};
}

ordered_json FlipJson(const PairDiff& p, double ppd) {
    if (!p.flip) return nullptr;
    const PairFlip& f = *p.flip;
    ordered_json j;
    j["variant"] = "HDR-FLIP";
    j["ppd"] = ppd;
    j["tone_mapper"] = "ACES (Narkowicz's fit, 0.6 pre-exposure)";
    j["start_exposure"] = f.exposures.start;
    j["stop_exposure"] = f.exposures.stop;
    j["exposures"] = f.exposures.count;
    j["stop_exposure_from"] = f.exposures.stop_source;
    j["all"] = FlipStatsJson(f.all);
    if (f.in_mask) j["mask"] = FlipStatsJson(*f.in_mask);
    return j;
}

ordered_json RegionBiasJson(const RegionBiasTest& t) {
    ordered_json regions = ordered_json::array();
    for (const RegionBias& r : t.regions) {
        ordered_json j;
        j["region"] = r.region;
        j["pixels"] = r.pixels;
        j["mean_reference"] = r.mean_reference;
        j["mean_test"] = r.mean_test;
        j["bias"] = r.bias ? ordered_json(*r.bias) : ordered_json();
        j["std_error"] = r.std_error;
        j["dof"] = std::isfinite(r.dof) ? ordered_json(r.dof) : ordered_json("inf");
        j["tested"] = r.tested;
        j["threshold_k"] = r.tested ? ordered_json(r.threshold) : ordered_json();
        j["rejected"] = r.rejected;
        j["detectable_bias_90"] = r.tested ? ordered_json(r.detectable_bias) : ordered_json();
        regions.push_back(j);
    }
    return {{"alpha", t.alpha},   {"alpha_per_region", t.alpha_per_region},
            {"tested", t.tested}, {"rejected", t.rejected},
            {"passed", t.passed}, {"regions", regions}};
}

std::string MetricsCsvText(const ImageDiffResult& result) {
    std::ostringstream out;
    out << "layer,channel,region,metric,value,eps\n";
    const std::string eps = Format(result.options.eps, "%.17g");
    for (const PairDiff& p : result.pairs)
        for (const ChannelDiff& c : p.channels)
            for (const auto& [region, m] : Regions(c))
                for (const auto& [name, v] : MetricList(*m))
                    if (Defined(*m, name))
                        out << PairFileName(p.pair) << ',' << c.channel << ',' << region << ','
                            << name << ',' << Format(v, "%.17g") << ',' << eps << '\n';
    for (const PairDiff& p : result.pairs)
        for (const RegionBias& r : p.region_bias.regions) {
            if (!r.bias) continue;
            std::vector<std::pair<const char*, double>> rows = {
                {"region_bias", *r.bias}, {"region_bias_std_error", r.std_error}};
            if (r.tested) {
                rows.emplace_back("region_bias_threshold_k", r.threshold);
                rows.emplace_back("region_bias_rejected", r.rejected ? 1.0 : 0.0);
                rows.emplace_back("region_detectable_bias_90", r.detectable_bias);
            }
            for (const auto& [name, v] : rows)
                out << PairFileName(p.pair) << ",rgb," << r.region << ',' << name << ','
                    << Format(v, "%.17g") << ',' << eps << '\n';
        }
    for (const PairDiff& p : result.pairs) {
        if (!p.flip) continue;
        std::vector<std::pair<const char*, const FlipStats*>> regions = {{"all", &p.flip->all}};
        if (p.flip->in_mask) regions.emplace_back("mask", &*p.flip->in_mask);
        for (const auto& [region, f] : regions) {
            if (f->values == 0) continue;
            for (const auto& [name, v] : {std::pair<const char*, double>{"flip_mean", f->mean},
                                          {"flip_p50", f->p50},
                                          {"flip_p95", f->p95},
                                          {"flip_max", f->max}})
                out << PairFileName(p.pair) << ",flip," << region << ',' << name << ','
                    << Format(v, "%.17g") << ',' << eps << '\n';
        }
    }
    return out.str();
}

render::AovImage ErrorImage(const ImageDiffResult& result) {
    render::AovImage image(result.width, result.height);
    for (const PairDiff& p : result.pairs) {
        const std::string name = PairFileName(p.pair);
        image.AddLayer(name + "_abs", false).mean = p.abs_error;
        image.AddLayer(name + "_rel", false).mean = p.rel_error;
        image.AddLayer(name + "_signed_rel", false).mean = p.signed_rel_error;
        if (p.has_z) {
            image.AddLayer(name + "_z", false).mean = p.z;
            image.AddLayer(name + "_z_defined", false).mean = p.z_defined;
        }
        if (p.flip) {  // one value per pixel, repeated in R, G and B
            std::vector<float>& flip = image.AddLayer(name + "_flip", false).mean;
            std::vector<float>& exposure = image.AddLayer(name + "_flip_exposure", false).mean;
            for (std::size_t i = 0; i < p.flip->map.size(); ++i)
                for (int c = 0; c < 3; ++c) {
                    flip[3 * i + c] = p.flip->map[i];
                    exposure[3 * i + c] = p.flip->exposure_map[i];
                }
        }
    }
    return image;
}

render::Canvas Strip(const PairDiff& p, const ImageDiffResult& result,
                     const ImageStripOptions& strip, double exposure) {
    using render::StripPanel;
    const int w = result.width, h = result.height;
    const std::string top = Format(std::exp2(-exposure), "%.3g");
    std::vector<StripPanel> panels;
    panels.push_back({"reference", w, h, render::ToneMapPixels(p.reference, exposure),
                      render::ToneMapBar(exposure), "0", "", top});
    panels.push_back({"test", w, h, render::ToneMapPixels(p.test, exposure),
                      render::ToneMapBar(exposure), "0", "", top});
    const std::size_t n = p.luminance_signed_rel.size();
    StripPanel rel{"signed rel err of y", w, h, std::vector<render::Rgb8>(n), {}, "", "0", ""};
    const std::string range = Format(100.0 * strip.rel_range, "%.3g");
    rel.bar_low = "-" + range + "%";
    rel.bar_high = "+" + range + "%";
    for (std::size_t i = 0; i < n; ++i)
        rel.pixels[i] = render::SignedErrorColour(p.luminance_signed_rel[i], strip.rel_range);
    for (int i = 0; i < 64; ++i) rel.bar.push_back(render::DivergingColour(i / 63.0));
    panels.push_back(std::move(rel));
    StripPanel z{"|z| of y (grey: none)",
                 w,
                 h,
                 std::vector<render::Rgb8>(n, {128, 128, 128}),
                 {},
                 "0",
                 "",
                 Format(strip.z_range, "%.3g")};
    if (!p.has_z) z.title = "|z|: no stderr";
    for (std::size_t i = 0; i < n && p.has_z; ++i)
        if (p.luminance_z_defined[i] != 0)
            z.pixels[i] = render::MagnitudeColour(std::abs(p.luminance_z[i]), strip.z_range);
    for (int i = 0; i < 64; ++i) z.bar.push_back(render::ViridisColour(i / 63.0));
    panels.push_back(std::move(z));
    if (p.flip) {
        StripPanel f{"HDR-FLIP (" + Format(result.options.flip_ppd, "%.4g") + " ppd)",
                     w,
                     h,
                     std::vector<render::Rgb8>(n),
                     {},
                     "0",
                     "0.5",
                     "1"};
        for (std::size_t i = 0; i < n; ++i) f.pixels[i] = render::MagmaColour(p.flip->map[i]);
        for (int i = 0; i < 64; ++i) f.bar.push_back(render::MagmaColour(i / 63.0));
        panels.push_back(std::move(f));
    }
    const std::string caption = p.pair.Label() + "   exposure " + Format(exposure, "%.3g") +
                                " stops (shared)   eps " + Format(result.options.eps, "%.3g") +
                                "   rel err = (t - r) / (|r| + eps)";
    return render::ComposeStrip(panels, caption);
}

}  // namespace

std::string ImageDiffMetricsJson(const ImageDiffResult& result, const ImageStripOptions& strip,
                                 const ImageDiffSources& sources) {
    const PixelRect crop = *result.options.crop;
    ordered_json j;
    j["program"] = "sssval imgdiff";
    j["version"] = kVersion;
    j["git"] = kGitRevision;
    j["reference"] = sources.reference_path;
    j["test"] = sources.test_path;
    j["crop"] = {crop.x0, crop.y0, crop.x1, crop.y1};
    j["width"] = result.width;
    j["height"] = result.height;
    j["mask"] = result.options.mask ? ordered_json(*result.options.mask) : ordered_json(nullptr);
    j["mask_pixels"] = result.mask_pixels;
    j["eps"] = result.options.eps;
    j["definitions"] = {
        {"luminance", kLuminanceDefinition},
        {"relmse", "mean (t - r)^2 / (r^2 + eps)"},
        {"mrse", "mean (t - r)^2 / (r + 0.01)^2 (pbrt)"},
        {"smape", "mean |t - r| / (|t| + |r| + 0.01)"},
        {"mape", "mean |t - r| / (|r| + eps)"},
        {"rel_error", "(t - r) / (|r| + eps); percentiles of its absolute value, nearest rank"},
        {"bias_percent", "100 (mean t - mean r) / mean r"},
        {"z",
         "(t - r) / sqrt(s_t^2 + s_r^2); s_Y = sum w_c s_c; sums of test layers: s in "
         "quadrature"},
        {"noise_floor", "the same metrics of <aov>_half1 against <aov>_half0 of the reference"},
        {"region_bias",
         "R, G, B pooled over a region: bias = sum t / sum r - 1, se by the delta method from "
         "per-pixel variances (sum_c s_c)^2, pixels independent; Welch-Satterthwaite dof; Sidak "
         "over the tested regions at region_alpha; rejects when |bias| > k se; "
         "detectable_bias_90 = (k + 1.2816) se"},
        {"flip",
         "HDR-FLIP (Andersson et al. 2020, 2021) of the pair's RGB over the crop: per pixel the "
         "maximum over exposures start..stop (from the reference's luminance) of LDR-FLIP of "
         "the ACES-tone-mapped images; negative values taken as 0; mean, nearest-rank p50/p95 "
         "and max over the region"}};
    auto dof = [](const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(); };
    j["z_test"] = {{"alpha", result.options.alpha},
                   {"min_accepted_fraction", result.options.min_accepted_fraction},
                   {"reference_dof", dof(result.options.reference_dof)},
                   {"test_dof", dof(result.options.test_dof)},
                   {"rule", kZRule}};
    j["strip"] = {{"exposure", StripExposure(result, strip)},
                  {"exposure_source", strip.exposure ? "--exposure"
                                                     : "automatic: -log2 of the reference's 99th "
                                                       "percentile value"},
                  {"rel_range", strip.rel_range},
                  {"z_range", strip.z_range}};
    ordered_json pairs = ordered_json::array();
    for (const PairDiff& p : result.pairs) {
        ordered_json pj;
        pj["pair"] = p.pair.Label();
        pj["reference_layer"] = p.pair.reference;
        pj["test_layers"] = p.pair.test;
        pj["strip"] = "strip_" + PairFileName(p.pair) + ".png";
        pj["has_z"] = p.has_z;
        pj["has_noise_floor"] = p.has_noise_floor;
        ordered_json channels;
        for (const ChannelDiff& c : p.channels) {
            ordered_json cj;
            for (const auto& [region, m] : Regions(c)) cj[region] = MetricsJson(*m);
            channels[c.channel] = cj;
        }
        pj["channels"] = channels;
        pj["region_bias"] = RegionBiasJson(p.region_bias);
        pj["flip"] = FlipJson(p, result.options.flip_ppd);
        pairs.push_back(pj);
    }
    j["pairs"] = pairs;
    return j.dump(2) + "\n";
}

double StripExposure(const ImageDiffResult& result, const ImageStripOptions& strip) {
    if (strip.exposure) return *strip.exposure;
    std::vector<float> values;
    for (const PairDiff& p : result.pairs)
        values.insert(values.end(), p.reference.begin(), p.reference.end());
    if (values.empty()) return 0.0;
    const std::size_t rank = std::max<std::size_t>(1, (99 * values.size() + 99) / 100);
    std::nth_element(values.begin(), values.begin() + static_cast<long>(rank - 1), values.end());
    const double p99 = values[rank - 1];
    return p99 > 0 ? 0.0 - std::log2(p99) : 0.0;  // 0.0 - x: never "-0" in a caption
}

void WriteImageDiffOutputs(const std::string& dir, const ImageDiffResult& result,
                           const ImageStripOptions& strip, const ImageDiffSources& sources) {
    if (!(strip.rel_range > 0 && std::isfinite(strip.rel_range)))
        throw BadParameter("rel-range", "must be a finite number > 0");
    if (!(strip.z_range > 0 && std::isfinite(strip.z_range)))
        throw BadInput("z range: must be a finite number > 0");
    const double exposure = StripExposure(result, strip);
    // Compose everything in memory first so that a failure leaves no partial set of files.
    const std::string json = ImageDiffMetricsJson(result, strip, sources);
    const std::string csv = MetricsCsvText(result);
    const render::AovImage errors = ErrorImage(result);
    std::vector<std::pair<std::string, render::Canvas>> strips;
    for (const PairDiff& p : result.pairs)
        strips.emplace_back("strip_" + PairFileName(p.pair) + ".png",
                            Strip(p, result, strip, exposure));
    const fs::path out(dir);
    render::WriteExr((out / "errors.exr").string(), errors,
                     {{"program", "sssval imgdiff"},
                      {"sssval_version", kVersion},
                      {"git", kGitRevision},
                      {"reference_file", sources.reference_path},
                      {"test_file", sources.test_path},
                      {"eps", Format(result.options.eps, "%.17g")}});
    for (const auto& [name, canvas] : strips)
        render::WritePngRgba8((out / name).string(), canvas.rgba, canvas.width, canvas.height);
    WriteFileAtomically((out / "metrics.csv").string(), csv);
    WriteFileAtomically((out / "metrics.json").string(), json);  // last: marks a complete set
}

}  // namespace sssval
