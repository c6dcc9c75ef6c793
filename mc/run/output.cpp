// Writers of the `sssval mc` output files (output.h). The reader is output_reader.cpp.
#include "mc/run/output.h"

#include <charconv>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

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

// The CSV outputs are tables (docs/design.md#file-contracts): the provenance block, the
// quantity's own provenance lines, a header row of column names, then one row per bin. Each
// output below is only its table: what it is, and which column holds what.

// One column: its name and its value in every row.
struct Column {
    std::string name;
    std::vector<double> values;
};

// A CSV output: the "quantity" provenance line, further provenance lines, and the columns (of
// equal length).
struct CsvTable {
    std::string quantity;
    std::vector<std::pair<std::string, std::string>> notes;
    std::vector<Column> columns;
};

std::string Csv(const McRunRecord& record, const CsvTable& table) {
    std::ostringstream out;
    ProvenanceBlock(out, record, table.quantity);
    for (const auto& [key, value] : table.notes) Provenance(out, key, value);
    const char* separator = "";
    for (const Column& column : table.columns) {
        out << separator << column.name;
        separator = ",";
    }
    out << '\n';
    const std::size_t rows = table.columns.empty() ? 0 : table.columns.front().values.size();
    for (std::size_t k = 0; k < rows; ++k) {
        separator = "";
        for (const Column& column : table.columns) {
            out << separator << Num(column.values[k]);  // shortest round-trip form
            separator = ",";
        }
        out << '\n';
    }
    return out.str();
}

// The rows of a binned tally, outer bin by outer bin and the inner bins within each: row k is
// cell (outer[k], inner[k]). A one-dimensional tally has outer[k] = inner[k] = k.
struct Rows {
    std::vector<std::size_t> outer, inner;
    std::vector<mc::Estimate> cells;

    explicit Rows(const std::vector<mc::Estimate>& bins) : cells(bins) {
        for (std::size_t k = 0; k < bins.size(); ++k) {
            outer.push_back(k);
            inner.push_back(k);
        }
    }
    explicit Rows(const std::vector<std::vector<mc::Estimate>>& grid) {
        for (std::size_t i = 0; i < grid.size(); ++i)
            for (std::size_t j = 0; j < grid[i].size(); ++j) {
                outer.push_back(i);
                inner.push_back(j);
                cells.push_back(grid[i][j]);
            }
    }

    // A column of the outer (Outer) or inner (Inner) bins' values.
    Column Outer(std::string name, const std::vector<double>& v) const {
        return Pick(name, v, outer);
    }
    Column Inner(std::string name, const std::vector<double>& v) const {
        return Pick(name, v, inner);
    }
    // The cells' means and standard errors: columns NAME and NAME_stderr.
    std::vector<Column> Estimates(const std::string& name) const {
        Column mean{name, {}}, error{name + "_stderr", {}};
        for (const mc::Estimate& e : cells) {
            mean.values.push_back(e.mean);
            error.values.push_back(e.std_error);
        }
        return {mean, error};
    }

  private:
    static Column Pick(std::string name, const std::vector<double>& v,
                       const std::vector<std::size_t>& index) {
        Column column{std::move(name), {}};
        for (std::size_t i : index) column.values.push_back(v[i]);
        return column;
    }
};

// The lower and upper edges of the bins between consecutive `edges`.
std::vector<double> Lower(const std::vector<double>& edges) {
    return {edges.begin(), edges.end() - (edges.empty() ? 0 : 1)};
}
std::vector<double> Upper(const std::vector<double>& edges) {
    return {edges.begin() + (edges.empty() ? 0 : 1), edges.end()};
}

std::vector<Column> Join(std::initializer_list<std::vector<Column>> parts) {
    std::vector<Column> all;
    for (const std::vector<Column>& part : parts) all.insert(all.end(), part.begin(), part.end());
    return all;
}

// rd.csv, tt.csv: Rd(r) or T(r) with its single and multiple scattering parts.
CsvTable RadialTable(const McRunRecord& record, bool transmission) {
    const mc::Results& r = record.results;
    const std::string q = transmission ? "tt" : "rd";
    CsvTable table;
    table.quantity = transmission
                         ? "transmittance T(r): power leaving the bottom surface per unit area per "
                           "unit incident power (mm^-2)"
                         : "diffuse reflectance Rd(r): power leaving the top surface per unit "
                           "area per unit incident power (mm^-2)";
    table.notes.emplace_back(
        "columns",
        "r_lo, r_hi: annulus edges (mm); r: bin midpoint (linear bins) or geometric mean "
        "(log bins); " +
            q + ": all light, " + q + "_single: after exactly one scattering, " + q +
            "_multiple: after two or more (" + q + " - " + q + "_single - " + q +
            "_multiple is the unscattered part); *_stderr: standard errors");
    if (transmission) {
        table.notes.emplace_back("Tt", Describe(r.tt_total));
        table.notes.emplace_back("Tt_unscattered", Describe(r.tt_unscattered));
        table.notes.emplace_back("Tt_overflow",
                                 Describe(r.tt_overflow) + ", beyond r_max, not binned");
    } else {
        table.notes.emplace_back("Rd", Describe(r.rd_total));
        table.notes.emplace_back("Rd_overflow",
                                 Describe(r.rd_overflow) + ", beyond r_max, not binned");
    }
    const Rows rows(transmission ? r.tt : r.rd);
    table.columns =
        Join({{rows.Outer("r_lo", r.r_lo), rows.Outer("r_hi", r.r_hi), rows.Outer("r", r.r_mid)},
              rows.Estimates(q),
              Rows(transmission ? r.tt_single_r : r.rd_single_r).Estimates(q + "_single"),
              Rows(transmission ? r.tt_multiple_r : r.rd_multiple_r).Estimates(q + "_multiple")});
    return table;
}

// rd_angle.csv: Rd(r, theta_exit).
CsvTable AngleTable(const McRunRecord& record) {
    const mc::Results& r = record.results;
    const Rows rows(r.rd_angle);
    return {
        "angle-resolved diffuse reflectance Rd(r, theta_exit) (mm^-2 sr^-1); theta is the "
        "exit polar angle in the medium above (radians)",
        {},
        Join({{rows.Outer("r_lo", r.r_lo), rows.Outer("r_hi", r.r_hi),
               rows.Inner("theta_lo", r.theta_lo), rows.Inner("theta_hi", r.theta_hi)},
              rows.Estimates("rd")})};
}

// rd_xy.csv: Rd(x, y), rows by y then x.
CsvTable XyTable(const McRunRecord& record) {
    const mc::Results& r = record.results;
    const Rows rows(r.rd_xy);
    CsvTable table{
        "diffuse reflectance Rd(x, y) on the top surface (mm^-2); the beam tilts towards +x",
        {},
        Join({{rows.Inner("x_lo", Lower(r.xy_edges)), rows.Inner("x_hi", Upper(r.xy_edges)),
               rows.Outer("y_lo", Lower(r.xy_edges)), rows.Outer("y_hi", Upper(r.xy_edges))},
              rows.Estimates("rd")})};
    // tallies.xy_multiple: the multiply scattered part on the same cells, as rd.csv has it.
    if (!r.rd_xy_multiple.empty()) {
        table.notes.emplace_back("columns",
                                 "rd: all light; rd_multiple: after two or more scattering "
                                 "events; *_stderr: standard errors");
        const std::vector<Column> multiple = Rows(r.rd_xy_multiple).Estimates("rd_multiple");
        table.columns.insert(table.columns.end(), multiple.begin(), multiple.end());
    }
    return table;
}

// rd_path.csv: Rd by path length.
CsvTable PathTable(const McRunRecord& record) {
    const mc::Results& r = record.results;
    const Rows rows(r.rd_path);
    return {
        "diffuse reflectance by total path length in the medium (per mm of path; time = "
        "path / (c / n))",
        {},
        Join({{rows.Outer("path_lo", Lower(r.path_edges)),
               rows.Outer("path_hi", Upper(r.path_edges))},
              rows.Estimates("rd")})};
}

// a_z.csv: A(z) per mm of depth (tallies.z_bins).
CsvTable DepthTable(const McRunRecord& record) {
    const mc::Results& r = record.results;
    const Rows rows(r.a_z);
    return {
        "absorption by depth A(z): power absorbed per mm of depth per unit incident power "
        "(mm^-1); sums with A_overflow to A",
        {{"A", Describe(r.absorbed)},
         {"A_overflow", Describe(r.a_z_overflow) + ", absorbed below z_hi of the last bin, "
                                                   "not binned"}},
        Join({{rows.Outer("z_lo", Lower(r.z_edges)), rows.Outer("z_hi", Upper(r.z_edges))},
              rows.Estimates("a_z")})};
}

// a_rz.csv: A(r, z) per mm^3 (tallies.z_bins), then one more outer row, r in [r_max, inf),
// of the fractions absorbed beyond r_max.
CsvTable RadialDepthTable(const McRunRecord& record) {
    const mc::Results& r = record.results;
    std::vector<std::vector<mc::Estimate>> grid = r.a_rz;
    grid.push_back(r.a_rz_r_overflow);
    std::vector<double> r_lo(r.r_lo.begin(),
                             r.r_lo.begin() + static_cast<std::ptrdiff_t>(r.a_rz.size()));
    std::vector<double> r_hi(r.r_hi.begin(),
                             r.r_hi.begin() + static_cast<std::ptrdiff_t>(r.a_rz.size()));
    r_lo.push_back(r.r_hi.empty() ? 0.0 : r.r_hi.back());
    r_hi.push_back(std::numeric_limits<double>::infinity());  // written "inf"
    const Rows rows(grid);
    return {
        "absorption A(r, z): power absorbed per unit volume per unit incident power "
        "(mm^-3), r the lateral distance from the beam axis",
        {{"beyond r_max",
          "the rows with r_lo = r_max, r_hi = inf hold the fraction absorbed at r >= r_max "
          "in each z bin (dimensionless, not per volume)"}},
        Join({{rows.Outer("r_lo", r_lo), rows.Outer("r_hi", r_hi),
               rows.Inner("z_lo", Lower(r.z_edges)), rows.Inner("z_hi", Upper(r.z_edges))},
              rows.Estimates("a_rz")})};
}

// rd_alpha.csv, tt_alpha.csv: Rd(alpha) or Tt(alpha) per sr (tallies.alpha_bins).
CsvTable AlphaTable(const McRunRecord& record, bool transmission) {
    const mc::Results& r = record.results;
    const std::string q = transmission ? "tt" : "rd";
    const Rows rows(transmission ? r.tt_alpha : r.rd_alpha);
    return {std::string(transmission ? "transmittance" : "diffuse reflectance") +
                " by exit angle alpha outside the medium, all radii: power per sr per unit "
                "incident power (sr^-1); solid angle 2 pi (cos alpha_lo - cos alpha_hi)",
            {},
            Join({{rows.Outer("alpha_lo", Lower(r.alpha_edges)),
                   rows.Outer("alpha_hi", Upper(r.alpha_edges))},
                  rows.Estimates(q)})};
}

// rd_r_alpha.csv, tt_r_alpha.csv: Rd(r, alpha) or Tt(r, alpha) per mm^2 per sr.
CsvTable RadialAlphaTable(const McRunRecord& record, bool transmission) {
    const mc::Results& r = record.results;
    const std::string q = transmission ? "tt" : "rd";
    const Rows rows(transmission ? r.tt_r_alpha : r.rd_r_alpha);
    return {std::string(transmission ? "transmittance" : "diffuse reflectance") +
                " by radius and exit angle alpha outside: power per mm^2 per sr per unit "
                "incident power (mm^-2 sr^-1); the light beyond r_max is only in " +
                q + "_alpha.csv",
            {},
            Join({{rows.Outer("r_lo", r.r_lo), rows.Outer("r_hi", r.r_hi),
                   rows.Inner("alpha_lo", Lower(r.alpha_edges)),
                   rows.Inner("alpha_hi", Upper(r.alpha_edges))},
                  rows.Estimates(q)})};
}

// Every CSV output of a run: its file, whether this run writes it, and its table.
struct CsvOutput {
    const char* file;
    bool (*written)(const McRunRecord&);
    CsvTable (*table)(const McRunRecord&);
};

bool IsSlab(const McRunRecord& record) {
    return !record.config.simulation.stack.IsSemiInfinite();
}
const mc::TallyOptions& Tallies(const McRunRecord& record) {
    return record.config.simulation.tallies;
}

// In the order they are written; rd.csv always.
constexpr CsvOutput kCsvOutputs[] = {
    {"rd.csv", [](const McRunRecord&) { return true; },
     [](const McRunRecord& record) { return RadialTable(record, false); }},
    {"tt.csv", IsSlab, [](const McRunRecord& record) { return RadialTable(record, true); }},
    {"rd_angle.csv", [](const McRunRecord& record) { return Tallies(record).angle_bins > 0; },
     AngleTable},
    {"rd_xy.csv", [](const McRunRecord& record) { return Tallies(record).xy_bins > 0; }, XyTable},
    {"rd_path.csv", [](const McRunRecord& record) { return Tallies(record).path_bins > 0; },
     PathTable},
    {"a_z.csv", [](const McRunRecord& record) { return Tallies(record).z_bins > 0; }, DepthTable},
    {"a_rz.csv", [](const McRunRecord& record) { return Tallies(record).z_bins > 0; },
     RadialDepthTable},
    {"rd_alpha.csv", [](const McRunRecord& record) { return Tallies(record).alpha_bins > 0; },
     [](const McRunRecord& record) { return AlphaTable(record, false); }},
    {"rd_r_alpha.csv", [](const McRunRecord& record) { return Tallies(record).alpha_bins > 0; },
     [](const McRunRecord& record) { return RadialAlphaTable(record, false); }},
    {"tt_alpha.csv",
     [](const McRunRecord& record) { return IsSlab(record) && Tallies(record).alpha_bins > 0; },
     [](const McRunRecord& record) { return AlphaTable(record, true); }},
    {"tt_r_alpha.csv",
     [](const McRunRecord& record) { return IsSlab(record) && Tallies(record).alpha_bins > 0; },
     [](const McRunRecord& record) { return RadialAlphaTable(record, true); }},
};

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
    return Csv(record, RadialTable(record, false));
}
std::string McTtCsv(const McRunRecord& record) {
    return Csv(record, RadialTable(record, true));
}

void WriteMcOutputs(const std::string& dir, const McRunRecord& record) {
    // Files a previous run in the same directory may have left and this one does not produce
    // are removed, so the directory never mixes two runs.
    for (const CsvOutput& output : kCsvOutputs) {
        const std::string path = dir + "/" + output.file;
        if (output.written(record)) {
            WriteFileAtomically(path, Csv(record, output.table(record)));
        } else {
            std::remove(path.c_str());
        }
    }
    // Written last: a complete summary.json means the other files are there.
    WriteFileAtomically(dir + "/summary.json", McSummaryJson(record).dump(2) + "\n");
}

}  // namespace sssval
