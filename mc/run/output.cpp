// Writers of the `sssval mc` output files (output.h). The reader is output_reader.cpp.
#include "mc/run/output.h"

#include <charconv>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "sssval/version.h"

namespace sssval {
namespace {

using Json = nlohmann::ordered_json;

// Shortest text that reads back as the same double (std::to_chars without a format).
std::string Num(double x) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
    return std::string(buffer, result.ptr);
}

// One CSV line: the cells in shortest round-trip form, comma-separated.
void Row(std::ostringstream& out, std::initializer_list<double> cells) {
    const char* separator = "";
    for (double x : cells) {
        out << separator << Num(x);
        separator = ",";
    }
    out << '\n';
}

void Header(std::ostringstream& out, const std::vector<std::string>& names) {
    const char* separator = "";
    for (const std::string& name : names) {
        out << separator << name;
        separator = ",";
    }
    out << '\n';
}

Json EstimateJson(const mc::Estimate& e) {
    return Json{{"mean", e.mean}, {"stderr", e.std_error}};
}

std::string OneLine(const std::string& text) {
    std::string out = text;
    for (char& c : out)
        if (c == '\n' || c == '\r') c = ' ';
    return out;
}

void Provenance(std::ostringstream& out, const std::string& key, const std::string& value) {
    out << "# " << key << ": " << OneLine(value) << '\n';
}

std::string Describe(const mc::Estimate& e) {
    return Num(e.mean) + " (stderr " + Num(e.std_error) + ")";
}

// The provenance block every CSV output starts with (docs/design.md#file-contracts: resolved
// configuration, seed, photon count, program version and git revision).
void ProvenanceBlock(std::ostringstream& out, const McRunRecord& record, const std::string& what) {
    const mc::Results& r = record.results;
    Provenance(out, "program", "sssval mc");
    Provenance(out, "version", kVersion);
    Provenance(out, "git", kGitRevision);
    Provenance(out, "quantity", what);
    Provenance(out, "config", McConfigToJson(record.config).dump());
    Provenance(out, "seed", std::to_string(record.config.simulation.seed));
    Provenance(out, "photons", std::to_string(r.photons));
    Provenance(out, "events", std::to_string(r.events));
    Provenance(out, "partial", record.stop_reason == McStopReason::kInterrupted ? "true" : "false");
    Provenance(out, "stop_reason", ToString(record.stop_reason));
    Provenance(out, "specular",
               "excluded (R_specular = " + Describe(r.r_specular) +
                   " is reported separately in summary.json)");
    Provenance(out, "stderr", "standard error of the mean from per-photon second moments");
}

std::string RadialCsv(const McRunRecord& record, bool transmission) {
    const mc::Results& r = record.results;
    std::ostringstream out;
    const std::string q = transmission ? "tt" : "rd";
    ProvenanceBlock(out, record,
                    transmission
                        ? "transmittance T(r): power leaving the bottom surface per unit area per "
                          "unit incident power (mm^-2)"
                        : "diffuse reflectance Rd(r): power leaving the top surface per unit area "
                          "per unit incident power (mm^-2)");
    Provenance(out, "columns",
               "r_lo, r_hi: annulus edges (mm); r: bin midpoint (linear bins) or geometric mean "
               "(log bins); " +
                   q + ": all light, " + q + "_single: after exactly one scattering, " + q +
                   "_multiple: after two or more (" + q + " - " + q + "_single - " + q +
                   "_multiple is the unscattered part); *_stderr: standard errors");
    if (transmission) {
        Provenance(out, "Tt", Describe(r.tt_total));
        Provenance(out, "Tt_unscattered", Describe(r.tt_unscattered));
        Provenance(out, "Tt_overflow", Describe(r.tt_overflow) + ", beyond r_max, not binned");
    } else {
        Provenance(out, "Rd", Describe(r.rd_total));
        Provenance(out, "Rd_overflow", Describe(r.rd_overflow) + ", beyond r_max, not binned");
    }
    const std::array<std::string, 9> columns = McRadialColumns(q);
    Header(out, std::vector<std::string>(columns.begin(), columns.end()));
    const auto& total = transmission ? r.tt : r.rd;
    const auto& single = transmission ? r.tt_single_r : r.rd_single_r;
    const auto& multiple = transmission ? r.tt_multiple_r : r.rd_multiple_r;
    for (std::size_t i = 0; i < r.r_lo.size(); ++i) {
        Row(out, {r.r_lo[i], r.r_hi[i], r.r_mid[i], total[i].mean, total[i].std_error,
                  single[i].mean, single[i].std_error, multiple[i].mean, multiple[i].std_error});
    }
    return out.str();
}

std::string AngleCsv(const McRunRecord& record) {
    const mc::Results& r = record.results;
    std::ostringstream out;
    ProvenanceBlock(out, record,
                    "angle-resolved diffuse reflectance Rd(r, theta_exit) (mm^-2 sr^-1); theta is "
                    "the exit polar angle in the medium above (radians)");
    Header(out, {"r_lo", "r_hi", "theta_lo", "theta_hi", "rd", "rd_stderr"});
    for (std::size_t i = 0; i < r.rd_angle.size(); ++i)
        for (std::size_t j = 0; j < r.rd_angle[i].size(); ++j)
            Row(out, {r.r_lo[i], r.r_hi[i], r.theta_lo[j], r.theta_hi[j], r.rd_angle[i][j].mean,
                      r.rd_angle[i][j].std_error});
    return out.str();
}

std::string XyCsv(const McRunRecord& record) {
    const mc::Results& r = record.results;
    std::ostringstream out;
    ProvenanceBlock(out, record,
                    "diffuse reflectance Rd(x, y) on the top surface (mm^-2); the beam tilts "
                    "towards +x");
    Header(out, {"x_lo", "x_hi", "y_lo", "y_hi", "rd", "rd_stderr"});
    for (std::size_t iy = 0; iy < r.rd_xy.size(); ++iy)
        for (std::size_t ix = 0; ix < r.rd_xy[iy].size(); ++ix)
            Row(out, {r.xy_edges[ix], r.xy_edges[ix + 1], r.xy_edges[iy], r.xy_edges[iy + 1],
                      r.rd_xy[iy][ix].mean, r.rd_xy[iy][ix].std_error});
    return out.str();
}

std::string PathCsv(const McRunRecord& record) {
    const mc::Results& r = record.results;
    std::ostringstream out;
    ProvenanceBlock(out, record,
                    "diffuse reflectance by total path length in the medium (per mm of path; "
                    "time = path / (c / n))");
    Header(out, {"path_lo", "path_hi", "rd", "rd_stderr"});
    for (std::size_t i = 0; i < r.rd_path.size(); ++i)
        Row(out, {r.path_edges[i], r.path_edges[i + 1], r.rd_path[i].mean, r.rd_path[i].std_error});
    return out.str();
}

// A(z) per mm of depth (tallies.z_bins).
std::string DepthCsv(const McRunRecord& record) {
    const mc::Results& r = record.results;
    std::ostringstream out;
    ProvenanceBlock(out, record,
                    "absorption by depth A(z): power absorbed per mm of depth per unit incident "
                    "power (mm^-1); sums with A_overflow to A");
    Provenance(out, "A", Describe(r.absorbed));
    Provenance(out, "A_overflow",
               Describe(r.a_z_overflow) +
                   ", absorbed below z_hi of the last "
                   "bin, not binned");
    Header(out, {"z_lo", "z_hi", "a_z", "a_z_stderr"});
    for (std::size_t i = 0; i < r.a_z.size(); ++i)
        Row(out, {r.z_edges[i], r.z_edges[i + 1], r.a_z[i].mean, r.a_z[i].std_error});
    return out.str();
}

// A(r, z) per mm^3 (tallies.z_bins), then the r overflow row as fractions.
std::string RadialDepthCsv(const McRunRecord& record) {
    const mc::Results& r = record.results;
    std::ostringstream out;
    ProvenanceBlock(out, record,
                    "absorption A(r, z): power absorbed per unit volume per unit incident power "
                    "(mm^-3), r the lateral distance from the beam axis");
    Provenance(out, "beyond r_max",
               "the rows with r_lo = r_max, r_hi = inf hold the fraction absorbed at r >= "
               "r_max in each z bin (dimensionless, not per volume)");
    Header(out, {"r_lo", "r_hi", "z_lo", "z_hi", "a_rz", "a_rz_stderr"});
    for (std::size_t i = 0; i < r.a_rz.size(); ++i)
        for (std::size_t j = 0; j < r.a_rz[i].size(); ++j)
            Row(out, {r.r_lo[i], r.r_hi[i], r.z_edges[j], r.z_edges[j + 1], r.a_rz[i][j].mean,
                      r.a_rz[i][j].std_error});
    const double r_max = r.r_hi.empty() ? 0.0 : r.r_hi.back();
    const double beyond = std::numeric_limits<double>::infinity();  // written "inf"
    for (std::size_t j = 0; j < r.a_rz_r_overflow.size(); ++j)
        Row(out, {r_max, beyond, r.z_edges[j], r.z_edges[j + 1], r.a_rz_r_overflow[j].mean,
                  r.a_rz_r_overflow[j].std_error});
    return out.str();
}

// Rd(alpha) or Tt(alpha) per sr (tallies.alpha_bins).
std::string AlphaCsv(const McRunRecord& record, bool transmission) {
    const mc::Results& r = record.results;
    std::ostringstream out;
    const std::string q = transmission ? "tt" : "rd";
    ProvenanceBlock(out, record,
                    std::string(transmission ? "transmittance" : "diffuse reflectance") +
                        " by exit angle alpha outside the medium, all radii: power per sr per "
                        "unit incident power (sr^-1); solid angle 2 pi (cos alpha_lo - cos "
                        "alpha_hi)");
    Header(out, {"alpha_lo", "alpha_hi", q, q + "_stderr"});
    const auto& values = transmission ? r.tt_alpha : r.rd_alpha;
    for (std::size_t i = 0; i < values.size(); ++i)
        Row(out, {r.alpha_edges[i], r.alpha_edges[i + 1], values[i].mean, values[i].std_error});
    return out.str();
}

// Rd(r, alpha) or Tt(r, alpha) per mm^2 per sr (tallies.alpha_bins).
std::string RadialAlphaCsv(const McRunRecord& record, bool transmission) {
    const mc::Results& r = record.results;
    std::ostringstream out;
    const std::string q = transmission ? "tt" : "rd";
    ProvenanceBlock(out, record,
                    std::string(transmission ? "transmittance" : "diffuse reflectance") +
                        " by radius and exit angle alpha outside: power per mm^2 per sr per "
                        "unit incident power (mm^-2 sr^-1); the light beyond r_max is only in " +
                        q + "_alpha.csv");
    Header(out, {"r_lo", "r_hi", "alpha_lo", "alpha_hi", q, q + "_stderr"});
    const auto& values = transmission ? r.tt_r_alpha : r.rd_r_alpha;
    for (std::size_t i = 0; i < values.size(); ++i)
        for (std::size_t j = 0; j < values[i].size(); ++j)
            Row(out, {r.r_lo[i], r.r_hi[i], r.alpha_edges[j], r.alpha_edges[j + 1],
                      values[i][j].mean, values[i][j].std_error});
    return out.str();
}

std::string RdAlphaCsv(const McRunRecord& record) {
    return AlphaCsv(record, false);
}
std::string TtAlphaCsv(const McRunRecord& record) {
    return AlphaCsv(record, true);
}
std::string RdRadialAlphaCsv(const McRunRecord& record) {
    return RadialAlphaCsv(record, false);
}
std::string TtRadialAlphaCsv(const McRunRecord& record) {
    return RadialAlphaCsv(record, true);
}

}  // namespace

const char* ToString(McStopReason reason) {
    switch (reason) {
        case McStopReason::kPhotons:
            return "photons";
        case McStopReason::kTargetReached:
            return "target_rel_error";
        case McStopReason::kTimeLimit:
            return "time_limit";
        case McStopReason::kInterrupted:
            return "interrupted";
    }
    return "photons";
}

nlohmann::ordered_json McSummaryJson(const McRunRecord& record) {
    const mc::Results& r = record.results;
    const McConfig& config = record.config;
    Json s;
    s["config"] = McConfigToJson(config);
    s["photons"] = r.photons;
    s["seed"] = config.simulation.seed;
    s["wall_seconds"] = record.wall_seconds;
    s["events"] = r.events;
    s["Rd"] = EstimateJson(r.rd_total);
    s["Rd_single"] = EstimateJson(r.rd_single);
    s["Rd_multiple"] = EstimateJson(r.rd_multiple);
    s["R_specular"] = EstimateJson(r.r_specular);
    s["Tt"] = EstimateJson(r.tt_total);
    s["A"] = EstimateJson(r.absorbed);
    s["version"] = kVersion;
    s["git"] = kGitRevision;
    s["Rd_unscattered"] = EstimateJson(r.rd_unscattered);
    s["Rd_overflow"] = EstimateJson(r.rd_overflow);
    s["Tt_unscattered"] = EstimateJson(r.tt_unscattered);
    s["Tt_single"] = EstimateJson(r.tt_single);
    s["Tt_multiple"] = EstimateJson(r.tt_multiple);
    s["Tt_overflow"] = EstimateJson(r.tt_overflow);
    Json layers = Json::array();
    for (const mc::Estimate& e : r.absorbed_per_layer) layers.push_back(EstimateJson(e));
    s["A_layers"] = layers;
    if (record.config.simulation.tallies.z_bins > 0)
        s["A_z_overflow"] = EstimateJson(r.a_z_overflow);
    s["roulette_gain"] = EstimateJson(r.roulette_gain);
    s["lost"] = EstimateJson(r.lost);
    // Energy closure: equals 1 + roulette_gain up to the fixed-point rounding of the tallies.
    s["energy_sum"] =
        r.rd_total.mean + r.tt_total.mean + r.absorbed.mean + r.r_specular.mean + r.lost.mean;
    s["specular_included"] = false;
    s["partial"] = record.stop_reason == McStopReason::kInterrupted;
    Json stop;
    stop["reason"] = ToString(record.stop_reason);
    stop["photons_requested"] = config.ResolvedPhotons();
    if (config.stop.target_rel_error) {
        stop["target_rel_error"] = *config.stop.target_rel_error;
        stop["r_range"] = McConfigToJson(config)["stop"]["r_range"];
        stop["worst_rel_error"] = record.worst_rel_error ? Json(*record.worst_rel_error) : Json();
    }
    if (config.stop.time_limit_seconds)
        stop["time_limit_seconds"] = *config.stop.time_limit_seconds;
    s["stop"] = stop;
    s["units"] = {{"length", "mm"},
                  {"coefficients", "mm^-1"},
                  {"totals", "fraction of the incident power"},
                  {"Rd(r), T(r)", "mm^-2 (per unit area per unit incident power)"},
                  {"stderr", "standard error of the mean from per-photon second moments"}};
    return s;
}

std::array<std::string, 9> McRadialColumns(const std::string& q) {
    return {"r_lo",
            "r_hi",
            "r",
            q,
            q + "_stderr",
            q + "_single",
            q + "_single_stderr",
            q + "_multiple",
            q + "_multiple_stderr"};
}

std::string McRdCsv(const McRunRecord& record) {
    return RadialCsv(record, false);
}
std::string McTtCsv(const McRunRecord& record) {
    return RadialCsv(record, true);
}

void WriteMcOutputs(const std::string& dir, const McRunRecord& record) {
    const mc::TallyOptions& tallies = record.config.simulation.tallies;
    const bool slab = !record.config.simulation.stack.IsSemiInfinite();
    // Files a previous run in the same directory may have left and this one does not produce
    // are removed, so the directory never mixes two runs.
    auto optional = [&](const char* name, bool on, std::string (*make)(const McRunRecord&)) {
        const std::string path = dir + "/" + name;
        if (on) {
            WriteFileAtomically(path, make(record));
        } else {
            std::remove(path.c_str());
        }
    };
    WriteFileAtomically(dir + "/rd.csv", McRdCsv(record));
    optional("tt.csv", slab, &McTtCsv);
    optional("rd_angle.csv", tallies.angle_bins > 0, &AngleCsv);
    optional("rd_xy.csv", tallies.xy_bins > 0, &XyCsv);
    optional("rd_path.csv", tallies.path_bins > 0, &PathCsv);
    optional("a_z.csv", tallies.z_bins > 0, &DepthCsv);
    optional("a_rz.csv", tallies.z_bins > 0, &RadialDepthCsv);
    optional("rd_alpha.csv", tallies.alpha_bins > 0, &RdAlphaCsv);
    optional("rd_r_alpha.csv", tallies.alpha_bins > 0, &RdRadialAlphaCsv);
    optional("tt_alpha.csv", slab && tallies.alpha_bins > 0, &TtAlphaCsv);
    optional("tt_r_alpha.csv", slab && tallies.alpha_bins > 0, &TtRadialAlphaCsv);
    // Written last: a complete summary.json means the other files are there.
    WriteFileAtomically(dir + "/summary.json", McSummaryJson(record).dump(2) + "\n");
}

}  // namespace sssval
