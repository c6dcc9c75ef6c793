// Text outputs of `sssval compare`; see report.h.
#include "compare/report.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "sssval/version.h"

namespace sssval {
namespace {

using nlohmann::json;

// Shortest text that reads back as the same double; "" for a non-finite value, which no
// output may contain.
std::string Exact(double v) {
    if (!std::isfinite(v)) return "";
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    return std::string(buffer, result.ptr);
}

std::string Exact(const std::optional<double>& v) {
    return v ? Exact(*v) : "";
}

json Json(double v) {
    return std::isfinite(v) ? json(v) : json(nullptr);
}
json Json(const std::optional<double>& v) {
    return v ? Json(*v) : json(nullptr);
}

std::string Printf(const char* format, double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, v);
    return buffer;
}

// Errors in percent with three significant digits ("+5.23%", "0.0412%"); "-" when absent
// (ASCII, so that the console table's columns line up).
std::string Percent(const std::optional<double>& v, bool sign = true) {
    if (!v || !std::isfinite(*v)) return "-";
    return Printf(sign ? "%+.3g%%" : "%.3g%%", 100.0 * *v);
}

std::string Number(double v) {
    return std::isfinite(v) ? Printf("%.4g", v) : "-";
}

const char* Band(double r_mfp) {
    if (r_mfp < kNearBandEndMfp) return "near";
    if (r_mfp < kFarBandStartMfp) return "mid";
    return "far";
}

std::string JoinModels(const Pairing& p) {
    return JoinModelNames(p.models);
}

std::string DescribeMedium(const MediumComparison& m) {
    const OpticalParams& p = m.params;
    std::ostringstream out;
    out << "sigma_a = " << Number(p.sigma_a) << " /mm, sigma_s = " << Number(p.sigma_s)
        << " /mm, g = " << Number(p.g) << ", eta = " << Number(p.eta);
    if (p.IsSemiInfinite())
        out << ", semi-infinite";
    else
        out << ", slab d = " << Number(p.thickness) << " mm, eta_below = " << Number(p.EtaBelow());
    out << "; sigma_s' = " << Number(p.SigmaSReduced())
        << " /mm, alpha' = " << Printf("%.5g", p.AlbedoReduced())
        << ", 1 mfp = 1/sigma_t' = " << Number(m.MeanFreePath()) << " mm";
    return out.str();
}

std::string DescribeMc(const McTallies& mc) {
    std::ostringstream out;
    out << mc.photons << " photons, seed " << mc.seed << ", " << Printf("%.3g", mc.wall_seconds)
        << " s" << (mc.from_cache ? " (reused from the cache: " : " (") << mc.source
        << "), entry transmittance " << Printf("%.6g", mc.entry_transmittance);
    return out.str();
}

std::string Estimate(const McTotal& t) {
    return Printf("%.6g", t.mean) + " ± " + Printf("%.2g", t.std_error);
}

// ---- CSV --------------------------------------------------------------------------------

void AppendCsvBins(std::ostringstream& out, const MediumComparison& m, const RowComparison& row,
                   const char* quantity, const QuantityComparison& q) {
    const double mfp = m.MeanFreePath();
    const RadialRange range{m.options.range_mfp.min * mfp, m.options.range_mfp.max * mfp};
    for (const BinComparison& b : q.bins) {
        const double mid = b.mc.Mid();
        const bool resolved =
            b.mc.mean != 0 && b.mc.std_error <= m.options.max_mc_rel_stderr * std::abs(b.mc.mean);
        out << m.name << ',' << row.pairing.id << ',' << JoinModels(row.pairing) << ','
            << ToString(row.pairing.tally) << ',' << quantity << ',' << Exact(b.mc.r_lo) << ','
            << Exact(b.mc.r_hi) << ',' << Exact(mid) << ',' << Exact(mid / mfp) << ','
            << Band(mid / mfp) << ',' << (range.Contains(mid) ? 1 : 0) << ',' << Exact(b.model)
            << ',' << Exact(b.model_at_mid) << ',' << Exact(b.mc.mean) << ','
            << Exact(b.mc.std_error) << ',' << Exact(b.rel_error) << ',' << Exact(b.z_score) << ','
            << (resolved ? 1 : 0) << ',' << '"' << DescribeFlags(b.flags) << '"' << '\n';
    }
}

void AppendProvenance(std::ostringstream& out, std::span<const MediumComparison> media,
                      const ReportContext& context, const char* prefix) {
    out << prefix << "program: sssval compare\n"
        << prefix << "version: " << kVersion << '\n'
        << prefix << "git: " << kGitRevision << '\n'
        << prefix << "command: " << context.command_line << '\n'
        << prefix
        << "units: r in mm, profiles in mm^-2 per incident photon; specular reflection "
           "excluded\n";
    for (size_t i = 0; i < media.size(); ++i) {
        const MediumComparison& m = media[i];
        out << prefix << "medium[" << i << "]: " << m.name << ": " << DescribeMedium(m) << '\n'
            << prefix << "mc[" << i << "]: " << DescribeMc(m.mc) << "; produced by " << m.mc.version
            << "; config " << m.mc.config.dump() << '\n';
    }
    if (!media.empty()) {
        const CompareOptions& o = media.front().options;
        out << prefix << "r_range_mfp: " << Exact(o.range_mfp.min) << ',' << Exact(o.range_mfp.max)
            << '\n'
            << prefix << "max_mc_rel_stderr: " << Exact(o.max_mc_rel_stderr) << '\n'
            << prefix << "model: annulus average over each bin (quadrature rel. tol. "
            << Exact(o.quadrature_rel_tol) << ")\n";
    }
}

// ---- JSON -------------------------------------------------------------------------------

json RangeJson(const RangeMetrics& r) {
    return {{"r_range_mm", {Json(r.range.min), Json(r.range.max)}},
            {"covered_mm", {Json(r.covered_lo), Json(r.covered_hi)}},
            {"bins", r.bins},
            {"resolved_bins", r.resolved_bins},
            {"model_integral", Json(r.model_integral)},
            {"mc_integral", Json(r.mc_integral)},
            {"mc_integral_stderr", Json(r.mc_integral_stderr)},
            {"integral_rel_error", Json(r.integral_rel_error)},
            {"l1", Json(r.l1)},
            {"l2", Json(r.l2)},
            {"mc_noise_l1", Json(r.mc_noise_l1)},
            {"max_abs_rel_error", Json(r.max_abs_rel_error)},
            {"r_at_max_mm", r.max_abs_rel_error ? Json(r.r_at_max) : json(nullptr)},
            {"max_abs_z", Json(r.max_abs_z)},
            {"fraction_within_2sigma", Json(r.fraction_within_2sigma)},
            {"flags", DescribeFlags(r.flags)}};
}

json QuantityJson(const QuantityComparison& q) {
    const TotalComparison& t = q.total;
    return {{"total",
             {{"model", Json(t.model)},
              {"mc", Json(t.mc)},
              {"mc_stderr", Json(t.mc_stderr)},
              {"rel_error", Json(t.rel_error)},
              {"z_score", Json(t.z_score)},
              {"flags", DescribeFlags(t.flags)}}},
            {"all", RangeJson(q.metrics.all)},
            {"near", RangeJson(q.metrics.near)},
            {"mid", RangeJson(q.metrics.mid)},
            {"far", RangeJson(q.metrics.far)}};
}

json TotalJson(const McTotal& t) {
    return {{"mean", Json(t.mean)}, {"stderr", Json(t.std_error)}};
}

// ---- Markdown ---------------------------------------------------------------------------

std::string Flags(const QuantityComparison& q) {
    return DescribeFlags(q.metrics.all.flags | q.total.flags);
}

void AppendQuantityTables(std::ostringstream& out, const MediumComparison& m, bool transmittance) {
    const char* name = transmittance ? "Transmittance T(r)" : "Reflectance Rd(r)";
    const RadialRange& range = m.options.range_mfp;
    bool any = false;
    for (const RowComparison& row : m.rows) any |= !transmittance || row.has_transmittance;
    if (!any) return;
    out << "\n### " << name << " over " << Number(range.min) << "–" << Number(range.max)
        << " mfp\n\n"
        << "| row | vs MC | total: model | total: MC ± σ | total err | in-range err | L1 | L2 "
           "| max abs err | at r (mm) | MC noise L1 | flags |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const RowComparison& row : m.rows) {
        if (transmittance && !row.has_transmittance) continue;
        if (!row.error.empty()) {
            out << "| " << row.pairing.id << " | " << ToString(row.pairing.tally)
                << " | model rejected the medium: " << row.error << " |||||||||\n";
            continue;
        }
        const QuantityComparison& q = transmittance ? row.transmittance : row.reflectance;
        const RangeMetrics& a = q.metrics.all;
        out << "| " << row.pairing.id << " | " << ToString(row.pairing.tally) << " | "
            << Printf("%.5g", q.total.model) << " | " << Printf("%.5g", q.total.mc) << " ± "
            << Printf("%.2g", q.total.mc_stderr) << " | " << Percent(q.total.rel_error) << " | "
            << Percent(a.integral_rel_error) << " | " << Percent(a.l1, false) << " | "
            << Percent(a.l2, false) << " | " << Percent(a.max_abs_rel_error, false) << " | "
            << (a.max_abs_rel_error ? Number(a.r_at_max) : "-") << " | "
            << Percent(a.mc_noise_l1, false) << " | " << Flags(q) << " |\n";
    }
    out << "\n"
        << name << " by band (L1 / L2 / max abs err; bins resolved)\n\n"
        << "| row | near < 1 mfp | mid 1–5 mfp | far > 5 mfp |\n|---|---|---|---|\n";
    auto cell = [](const RangeMetrics& b) {
        if (b.bins == 0) return std::string("no bins");
        return Percent(b.l1, false) + " / " + Percent(b.l2, false) + " / " +
               Percent(b.max_abs_rel_error, false) + " (" + std::to_string(b.resolved_bins) + "/" +
               std::to_string(b.bins) + ")";
    };
    for (const RowComparison& row : m.rows) {
        if ((transmittance && !row.has_transmittance) || !row.error.empty()) continue;
        const ProfileMetrics& p = (transmittance ? row.transmittance : row.reflectance).metrics;
        out << "| " << row.pairing.id << " | " << cell(p.near) << " | " << cell(p.mid) << " | "
            << cell(p.far) << " |\n";
    }
}

}  // namespace

std::string Slug(std::string_view label) {
    std::string out;
    for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return out.empty() ? "medium" : out;
}

std::string FormatErrorsCsv(std::span<const MediumComparison> media, const ReportContext& context) {
    std::ostringstream out;
    AppendProvenance(out, media, context, "# ");
    out << "medium,row,models,mc_tally,quantity,r_lo,r_hi,r_mid,r_mid_mfp,band,in_range,model,"
           "model_at_mid,mc,mc_stderr,rel_error,z_score,resolved,flags\n";
    for (const MediumComparison& m : media)
        for (const RowComparison& row : m.rows) {
            if (!row.error.empty()) continue;
            AppendCsvBins(out, m, row, "R", row.reflectance);
            if (row.has_transmittance) AppendCsvBins(out, m, row, "T", row.transmittance);
        }
    return out.str();
}

json SummaryJson(std::span<const MediumComparison> media, const ReportContext& context) {
    json out = {{"program", "sssval compare"},
                {"version", kVersion},
                {"git", kGitRevision},
                {"command", context.command_line},
                {"conventions",
                 "r in mm, profiles in mm^-2, totals per incident photon; specular reflection "
                 "excluded; model values are annulus averages over the MC bins; mfp = "
                 "1/sigma_t'; near < 1 mfp <= mid < 5 mfp <= far"}};
    json list = json::array();
    for (size_t i = 0; i < media.size(); ++i) {
        const MediumComparison& m = media[i];
        const OpticalParams& p = m.params;
        json rows = json::array();
        for (const RowComparison& row : m.rows) {
            json r = {{"id", row.pairing.id},
                      {"models", ModelNames(row.pairing.models)},
                      {"mc_tally", ToString(row.pairing.tally)},
                      {"pairing", row.pairing.description},
                      {"error", row.error.empty() ? json(nullptr) : json(row.error)},
                      {"model_seconds", Json(row.model_seconds)}};
            r["R"] = row.error.empty() ? QuantityJson(row.reflectance) : json(nullptr);
            r["T"] = row.has_transmittance ? QuantityJson(row.transmittance) : json(nullptr);
            rows.push_back(std::move(r));
        }
        list.push_back(
            {{"label", m.name},
             {"medium",
              {{"sigma_a_per_mm", Json(p.sigma_a)},
               {"sigma_s_per_mm", Json(p.sigma_s)},
               {"g", Json(p.g)},
               {"eta", Json(p.eta)},
               {"thickness_mm", Json(p.thickness)},
               {"eta_below", Json(p.EtaBelow())},
               {"mfp_mm", Json(m.MeanFreePath())}}},
             {"options",
              {{"models", ModelNames(m.options.models)},
               {"r_range_mfp", {Json(m.options.range_mfp.min), Json(m.options.range_mfp.max)}},
               {"max_mc_rel_stderr", Json(m.options.max_mc_rel_stderr)},
               {"quadrature_rel_tol", Json(m.options.quadrature_rel_tol)}}},
             {"mc",
              {{"photons", m.mc.photons},
               {"seed", m.mc.seed},
               {"wall_seconds", Json(m.mc.wall_seconds)},
               {"entry_transmittance", Json(m.mc.entry_transmittance)},
               {"source", m.mc.source},
               {"from_cache", m.mc.from_cache},
               {"version", m.mc.version},
               {"config", m.mc.config},
               {"Rd", TotalJson(m.mc.rd_total)},
               {"Rd_single", TotalJson(m.mc.rd_single_total)},
               {"Rd_multiple", TotalJson(m.mc.rd_multiple_total)},
               {"Tt", TotalJson(m.mc.tt_total)}}},
             {"plots", i < context.plots.size() ? json(context.plots[i]) : json::array()},
             {"rows", std::move(rows)}});
    }
    out["media"] = std::move(list);
    return out;
}

std::string FormatReportMarkdown(std::span<const MediumComparison> media,
                                 const ReportContext& context) {
    std::ostringstream out;
    out << "# sssval compare: Monte Carlo against the diffusion models\n\n";
    out << "Produced by sssval " << kVersion << " (git " << kGitRevision << "): `"
        << context.command_line << "`\n\n"
        << "Conventions: r in mm, Rd(r) and T(r) in mm^-2 per incident photon, totals "
           "dimensionless; specular reflection excluded, and the MC totals exclude the "
           "unscattered light (a slab's ballistic beam) too, since no model describes it. "
           "The models describe the light that entered the medium: their values are "
           "multiplied by the entry transmittance 1 − F_r(θ_i) (exact Fresnel; 0.98299 at "
           "η = 1.3 and normal incidence), as in MC-versus-diffusion comparisons since MCML. "
           "Each model value is the model's "
           "average over the MC bin's annulus (adaptive quadrature), not a point value. "
           "Errors are (model − MC) / MC. 1 mfp = 1/σ_t'. Metrics over the declared range: "
           "in-range err = error of ∫2πr R dr over the range; L1, L2 = r-weighted relative "
           "L1 and L2 errors of 2πr R(r); max abs err = largest |error| over bins the MC "
           "resolves (relative standard error ≤ "
        << (media.empty() ? std::string("?")
                          : Percent(media.front().options.max_mc_rel_stderr, false))
        << "); MC noise L1 = the L1 a perfect model would score from MC noise alone. "
           "Bands: near < 1 mfp ≤ mid < 5 mfp ≤ far. The full per-bin data is in errors.csv, "
           "every metric in summary.json.\n\n";
    if (!media.empty() && !media.front().rows.empty()) {
        out << "Rows and the MC tally each is compared against:\n\n"
               "| row | models | vs MC | pairing |\n|---|---|---|---|\n";
        for (const RowComparison& row : media.front().rows)
            out << "| " << row.pairing.id << " | " << JoinModels(row.pairing) << " | "
                << ToString(row.pairing.tally) << " | " << row.pairing.description << " |\n";
    }
    for (size_t i = 0; i < media.size(); ++i) {
        const MediumComparison& m = media[i];
        out << "\n## " << m.name << "\n\n"
            << "Medium: " << DescribeMedium(m) << ".\n\n"
            << "Monte Carlo: " << DescribeMc(m.mc) << ". Totals: Rd = " << Estimate(m.mc.rd_total)
            << " (single " << Estimate(m.mc.rd_single_total) << ", multiple "
            << Estimate(m.mc.rd_multiple_total) << ")";
        if (!m.params.IsSemiInfinite()) out << ", Tt = " << Estimate(m.mc.tt_total);
        out << ".\n";
        AppendQuantityTables(out, m, false);
        AppendQuantityTables(out, m, true);
        if (i < context.plots.size() && !context.plots[i].empty()) {
            out << "\n";
            for (const std::string& plot : context.plots[i])
                out << "![" << m.name << ": " << plot << "](" << plot << ")\n";
        }
    }
    return out.str();
}

std::string FormatErrorTable(std::span<const MediumComparison> media) {
    std::ostringstream out;
    bool flagged_rows = false;
    for (const MediumComparison& m : media) {
        out << m.name << ": " << DescribeMedium(m) << "\n  MC: " << DescribeMc(m.mc) << "\n";
        for (bool transmittance : {false, true}) {
            bool any = false;
            for (const RowComparison& row : m.rows) any |= !transmittance || row.has_transmittance;
            if (!any) continue;
            out << "  " << (transmittance ? "T(r)" : "Rd(r)") << ", errors over "
                << Number(m.options.range_mfp.min) << "-" << Number(m.options.range_mfp.max)
                << " mfp (total err: whole-profile total)\n";
            char line[256];
            std::snprintf(line, sizeof line, "  %-15s %-9s %10s %9s %9s %9s %9s %9s %9s\n", "row",
                          "vs MC", "total err", "L1", "L2", "max|err|", "near L1", "mid L1",
                          "far L1");
            out << line;
            for (const RowComparison& row : m.rows) {
                if (transmittance && !row.has_transmittance) continue;
                if (!row.error.empty()) {
                    out << "  " << row.pairing.id << ": model rejected the medium: " << row.error
                        << '\n';
                    continue;
                }
                const QuantityComparison& q = transmittance ? row.transmittance : row.reflectance;
                const ProfileMetrics& p = q.metrics;
                const bool flagged = (p.all.flags | q.total.flags) != kValid;
                flagged_rows |= flagged;
                const std::string id = row.pairing.id + (flagged ? "*" : "");
                std::snprintf(line, sizeof line, "  %-15s %-9s %10s %9s %9s %9s %9s %9s %9s\n",
                              id.c_str(), ToString(row.pairing.tally),
                              Percent(q.total.rel_error).c_str(), Percent(p.all.l1, false).c_str(),
                              Percent(p.all.l2, false).c_str(),
                              Percent(p.all.max_abs_rel_error, false).c_str(),
                              Percent(p.near.l1, false).c_str(), Percent(p.mid.l1, false).c_str(),
                              Percent(p.far.l1, false).c_str());
                out << line;
            }
        }
        out << '\n';
    }
    if (flagged_rows)
        out << "  * the model set validity flags (e.g. semi-infinite-only): see report.md\n";
    return out.str();
}

}  // namespace sssval
