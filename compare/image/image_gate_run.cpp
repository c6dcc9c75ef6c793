// Evaluating and calibrating an image gate; see image_gate_run.h.
#include "compare/image/image_gate_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "compare/check_table.h"
#include "core/errors.h"
#include "core/format.h"
#include "scene/scene_file.h"

namespace sssval {
namespace {

double Now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

std::vector<std::string> ModelsOfCase(const ImageGateSpec& spec, std::size_t index) {
    std::vector<std::string> models;
    for (const ImageGateCheck& c : spec.checks)
        if (c.case_index == index &&
            std::find(models.begin(), models.end(), c.model) == models.end())
            models.push_back(c.model);
    return models;
}

// The JSON text with the cases and checks one per line (as the profile specs are laid out).
std::string Layout(const nlohmann::ordered_json& spec) {
    std::ostringstream out;
    out << "{\n";
    std::size_t i = 0;
    for (auto it = spec.begin(); it != spec.end(); ++it, ++i) {
        out << "  " << nlohmann::ordered_json(it.key()).dump() << ": ";
        const nlohmann::ordered_json& v = it.value();
        if (v.is_array() && !v.empty() && v.front().is_object()) {
            out << "[\n";
            for (std::size_t k = 0; k < v.size(); ++k)
                out << "    " << v[k].dump() << (k + 1 < v.size() ? ",\n" : "\n");
            out << "  ]";
        } else {
            out << v.dump();
        }
        out << (i + 1 < spec.size() ? ",\n" : "\n");
    }
    out << "}\n";
    return out.str();
}

}  // namespace

std::optional<double> MeasureImageCheck(const ImageGateCheck& check, const RenderValidation& v,
                                        std::string& error) {
    const auto m =
        std::find_if(v.models.begin(), v.models.end(),
                     [&](const ModelRenderValidation& r) { return r.model == check.model; });
    if (m == v.models.end()) {
        error = "model " + check.model + " was not rendered";
        return std::nullopt;
    }
    if (!m->error.empty()) {
        error = m->error;
        return std::nullopt;
    }
    const auto p = std::find_if(m->pairs.begin(), m->pairs.end(),
                                [&](const PairSummary& s) { return s.pair == check.pair.Label(); });
    if (p == m->pairs.end()) {
        error = "no pair " + check.pair.Label();
        return std::nullopt;
    }
    std::optional<double> value;
    switch (check.metric) {
        case ImageGateMetric::kRelMse:
            value = p->relmse;
            break;
        case ImageGateMetric::kBiasPercent:
            value = p->bias_percent;
            break;
        case ImageGateMetric::kP95:
            value = p->p95;
            break;
        case ImageGateMetric::kFractionZAbove3:
            value = p->fraction_z_above_3;
            break;
        case ImageGateMetric::kEdgeBiasPercent:
            value = p->edge_bias_percent;
            break;
        case ImageGateMetric::kInteriorBiasPercent:
            value = p->interior_bias_percent;
            break;
    }
    if (!value || !std::isfinite(*value)) {
        error = std::string(ToString(check.metric)) +
                " is undefined (empty region or zero reference mean)";
        return std::nullopt;
    }
    return std::fabs(*value);
}

ImageGateResult RunImageGate(const ImageGateSpec& spec, const RenderCacheControl& cache,
                             int threads, const std::function<void(const std::string&)>& progress,
                             std::optional<std::uint64_t> seed_override) {
    const double begin = Now();
    ImageGateResult result;
    result.checks.resize(spec.checks.size());
    for (std::size_t i = 0; i < spec.cases.size(); ++i) {
        const ImageGateCase& c = spec.cases[i];
        RenderValidationOptions o;
        o.models = ModelsOfCase(spec, i);
        if (o.models.empty()) continue;
        const std::uint64_t seed = seed_override.value_or(c.seed);
        o.mc.seed = seed;
        o.mc.threads = threads;
        o.mc_stop = c.mc_stop;
        o.diffusion.subsurface.seed = seed;
        o.diffusion.subsurface.threads = threads;
        o.diffusion.pixel_samples = c.pixel_samples;
        o.diffusion.subsurface.spacing_mfp = c.sample_spacing_mfp;
        o.diffusion.subsurface.irradiance_samples = c.irradiance_samples;
        o.cache = cache;
        if (progress)
            progress("image case " + c.id + " (" + std::to_string(c.scene.camera.width) + "x" +
                     std::to_string(c.scene.camera.height) + ", seed " + std::to_string(seed) +
                     ")");
        const RenderValidation v = RunRenderValidation(c.scene, o);
        for (std::size_t k = 0; k < spec.checks.size(); ++k) {
            const ImageGateCheck& check = spec.checks[k];
            if (check.case_index != i) continue;
            ImageGateCheckResult& r = result.checks[k];
            r.check = check;
            r.case_id = c.id;
            r.measured = MeasureImageCheck(check, v, r.error);
            r.passed = r.measured && *r.measured <= check.bound;
            std::string model_time;
            for (const ModelRenderValidation& m : v.models)
                if (m.model == check.model)
                    model_time = FormatSignificant(m.render_seconds, 3) + " s" +
                                 (m.cache_hit ? " (cached)" : "");
            r.evidence = c.scene.name + " " + std::to_string(v.width) + "x" +
                         std::to_string(v.height) + ", MC " + std::to_string(v.mc_spp) +
                         " spp seed " + std::to_string(seed) + (v.mc_cache_hit ? " (cached)" : "") +
                         ", " + check.model + " " + model_time + ", eps " +
                         FormatSignificant(v.eps, 3) + ", over the MC object mask, R G B pooled";
        }
    }
    for (const ImageGateCheckResult& r : result.checks) {
        if (!r.measured)
            ++result.errors;
        else if (!r.passed)
            ++result.failed;
    }
    result.seconds = Now() - begin;
    return result;
}

std::string FormatImageGateTable(const ImageGateSpec& spec, const ImageGateResult& result) {
    std::vector<CheckTableRow> rows;
    for (const ImageGateCheckResult& r : result.checks)
        rows.push_back(
            {r.case_id, r.check.Title(), r.measured, r.check.bound, r.passed, r.error, ""});
    return FormatCheckTable(spec.name, rows, result.seconds);
}

JUnitSuite ImageGateJUnitSuite(const ImageGateSpec& spec, const ImageGateResult& result) {
    JUnitSuite suite = GateSuite(spec.name, spec.source, result.seconds);
    for (const ImageGateCase& c : spec.cases)
        suite.properties.emplace_back(
            "image_case." + c.id, c.scene.name + " " + std::to_string(c.scene.camera.width) + "x" +
                                      std::to_string(c.scene.camera.height) + ", scene hash " +
                                      scene::SourceHash(c.scene.source));
    for (const ImageGateCheckResult& r : result.checks) {
        suite.cases.push_back(GateCheckCase(
            "sssval.image_gate." + r.case_id, r.check.Title(), r.check.bound,
            r.measured.has_value(), r.passed, r.Message(),
            r.Message() + "\n" + r.evidence + "\nspec line " + std::to_string(r.check.line)));
    }
    return suite;
}

GateCalibration CalibrateImageGate(const ImageGateSpec& spec, const RenderCacheControl& cache,
                                   int threads, const std::vector<std::uint64_t>& seeds,
                                   double margin, double spread,
                                   const std::function<void(const std::string&)>& progress) {
    if (seeds.empty()) throw BadParameter("seeds", "at least one seed is needed");
    if (!(margin >= 1.0 && std::isfinite(margin))) throw BadParameter("margin", "must be >= 1");
    if (!(spread >= 0.0 && std::isfinite(spread))) throw BadParameter("spread", "must be >= 0");
    const double begin = Now();
    GateCalibration cal;
    cal.seeds = seeds;
    cal.margin = margin;
    cal.spread = spread;
    cal.checks.resize(spec.checks.size());
    for (const std::uint64_t seed : seeds)
        RecordCalibrationSeed(cal, seed, RunImageGate(spec, cache, threads, progress, seed).checks);
    DeriveCalibratedBounds(cal);
    cal.seconds = Now() - begin;
    return cal;
}

std::string CalibratedImageSpecText(const std::string& original_text,
                                    const GateCalibration& calibration) {
    nlohmann::ordered_json spec = nlohmann::ordered_json::parse(original_text);
    WriteCalibration(spec, "image_checks", calibration, "render");
    return Layout(spec);
}

}  // namespace sssval
