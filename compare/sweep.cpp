// `sssval sweep`: grids of media, their MC references and every row's errors; see sweep.h.
#include "compare/sweep.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "compare/line_plot.h"
#include "core/errors.h"
#include "core/format.h"
#include "core/parallel_loop.h"
#include "mc/run/config.h"

namespace sssval {
namespace {

// Shortest text that reads back as the same double ("inf" for infinity): CSV values are exact.
std::string FormatExact(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::array<char, 32> buffer{};
    const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
    return ec == std::errc() ? std::string(buffer.data(), end) : FormatSignificant(v, 6);
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

const RangeMetrics& BandOf(const ProfileMetrics& m, const std::string& band) {
    if (band == "near") return m.near;
    if (band == "mid") return m.mid;
    if (band == "far") return m.far;
    return m.all;
}

std::optional<double> MetricOf(const RangeMetrics& m, const std::string& metric) {
    if (metric == "integral_rel_error") return m.integral_rel_error;
    if (metric == "l1") return m.l1;
    if (metric == "l2") return m.l2;
    if (metric == "max_rel_error") return m.max_abs_rel_error;
    return std::nullopt;
}

}  // namespace

namespace {

// One oblique case: each model's cells once
// (docs/formulas.md#20-oblique-incidence-in-the-error-table), then each row's metrics against the
// map of its MC light: the multiply scattered map for a row against the MC's multiple light, the
// whole map for one against the total (docs/rendering.md#like-for-like-pairs).
void CompareObliqueCase(const SweepCase& c, const McTallies& reference, const SweepOptions& options,
                        const ModelOptions& model_options, SweepCaseResult& out) {
    out.comparison.name = c.label;
    out.comparison.params = c.params;
    out.comparison.mc = reference;
    out.comparison.mc.xy.reset();  // the map is summarised below, not kept per case
    const McXyMap& map = *reference.xy;
    const double theta = RadiansOf(c.incidence_deg);
    const double mfp = c.params.MeanFreePath();
    for (ObliqueRow& compared :
         CompareObliqueRows(c.params, map, theta, reference.entry_transmittance, options.models,
                            options.range_mfp, model_options, false)) {
        ObliqueSweepRow row;
        static_cast<ObliqueRow&>(row) = std::move(compared);
        if (options.measure_cost && row.error.empty()) {
            const RadialRange range{options.range_mfp.min * mfp, options.range_mfp.max * mfp};
            row.cost = MeasureEvaluationCost(row.pairing, c.params, model_options, range);
        }
        out.oblique.push_back(std::move(row));
    }
}

// The table's metrics of an oblique row (absolute values; a metric without light in its band
// is left out).
std::map<std::string, double> ObliqueMetricValues(const ObliqueMetrics& m) {
    std::map<std::string, double> values;
    const std::pair<const char*, double> all[] = {{"total_rel_error", m.total_error},
                                                  {"l1", m.l1},
                                                  {"near_l1", m.near_l1},
                                                  {"mid_l1", m.mid_l1},
                                                  {"far_l1", m.far_l1}};
    for (const auto& [key, v] : all)
        if (std::isfinite(v)) values[key] = std::abs(v);
    return values;
}

}  // namespace

std::vector<SweepCase> ExpandGrid(const SweepGrid& grid) {
    auto require = [](const std::vector<double>& values, const char* name) {
        if (values.empty()) throw BadInput(std::string(name) + ": empty list");
    };
    require(grid.albedo, "albedo");
    require(grid.g, "g");
    require(grid.eta, "eta");
    require(grid.thickness, "thickness");
    require(grid.incidence_deg, "incidence angle");
    for (double deg : grid.incidence_deg)
        if (!(deg >= 0 && deg < 90))
            throw BadParameter{"incidence-angle", "each angle must be in [0, 90) degrees, got " +
                                                      FormatSignificant(deg, 6)};
    if (!(grid.sigma_t > 0) || std::isinf(grid.sigma_t))
        throw BadInput("sigma_t = " + FormatSignificant(grid.sigma_t, 6) +
                       ": must be finite and > 0");
    for (double a : grid.albedo)
        if (!(a > 0 && a <= 1))
            throw BadInput("albedo = " + FormatSignificant(a, 6) + ": must be in (0, 1]");
    std::vector<SweepCase> cases;
    for (double theta : grid.incidence_deg)
        for (double d : grid.thickness)
            for (double eta : grid.eta)
                for (double g : grid.g)
                    for (double a : grid.albedo) {
                        SweepCase c;
                        c.index = cases.size();
                        c.albedo = a;
                        c.g = g;
                        c.eta = eta;
                        c.thickness = d;
                        c.incidence_deg = theta;
                        c.params.sigma_s = a * grid.sigma_t;
                        c.params.sigma_a = (1.0 - a) * grid.sigma_t;
                        c.params.g = g;
                        c.params.eta = eta;
                        c.params.thickness = d;
                        c.params.Validate();  // names g, eta or thickness
                        c.label =
                            "albedo=" + FormatSignificant(a, 6) + " g=" + FormatSignificant(g, 6) +
                            " eta=" + FormatSignificant(eta, 6) + " d=" + FormatSignificant(d, 6) +
                            (theta != 0 ? " theta_i=" + FormatSignificant(theta, 6) : "");
                        cases.push_back(std::move(c));
                    }
    return cases;
}

SweepResult RunSweep(const SweepGrid& grid, const SweepOptions& options,
                     const McReferenceProvider& provider,
                     const std::function<void(const std::string&)>& progress) {
    SweepResult result;
    result.grid = grid;
    result.options = options;
    const std::vector<SweepCase> cases = ExpandGrid(grid);
    const std::size_t n = cases.size();

    // MC references one after another: each uses every core already.
    std::vector<McTallies> references(n);
    const auto mc_start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i) {
        if (progress)
            progress("[" + std::to_string(i + 1) + "/" + std::to_string(n) + "] MC " +
                     cases[i].label);
        McReferenceSettings settings = options.mc;
        if (cases[i].incidence_deg != 0) {
            // An oblique case: the tilted beam, and the Rd(x, y) map with its multiply
            // scattered part (the radial bins stay, for the run's own provenance).
            settings.incidence_angle = RadiansOf(cases[i].incidence_deg);
            settings.xy_bins = options.xy_bins;
            settings.xy_half_width_mfp = options.xy_half_width_mfp;
        }
        references[i] = provider(cases[i].params, settings, cases[i].label);
        if (cases[i].incidence_deg != 0 &&
            (!references[i].xy || references[i].xy->multiple.empty()))
            throw std::logic_error("sweep: the oblique case " + cases[i].label +
                                   " has no multiply scattered Rd(x, y) map");
    }
    result.mc_seconds = SecondsSince(mc_start);

    // Comparisons in parallel over cases.
    result.cases.resize(n);
    CompareOptions compare;
    compare.models = options.models;
    compare.range_mfp = options.range_mfp;
    compare.max_mc_rel_stderr = options.mc.max_mc_rel_stderr;
    std::atomic<std::size_t> done{0};
    std::mutex progress_mutex;
    const auto compare_start = std::chrono::steady_clock::now();
    ParallelItems(n, ParallelWorkers(options.jobs, n), [&](unsigned, std::size_t i) {
        SweepCaseResult& out = result.cases[i];
        out.sweep_case = cases[i];
        if (cases[i].incidence_deg != 0) {
            CompareObliqueCase(cases[i], references[i], options, compare.model_options, out);
        } else {
            out.comparison = CompareMedium(cases[i].label, cases[i].params, references[i], compare);
        }
        if (options.measure_cost && cases[i].incidence_deg == 0) {
            const double mfp = cases[i].params.MeanFreePath();
            const RadialRange range{options.range_mfp.min * mfp, options.range_mfp.max * mfp};
            for (const RowComparison& row : out.comparison.rows)
                out.costs.push_back(row.error.empty()
                                        ? MeasureEvaluationCost(row.pairing, cases[i].params,
                                                                compare.model_options, range)
                                        : EvaluationCost{});
        }
        const std::size_t finished = ++done;
        if (progress) {
            const std::lock_guard<std::mutex> lock(progress_mutex);
            progress("[" + std::to_string(finished) + "/" + std::to_string(n) + "] compared " +
                     cases[i].label);
        }
    });
    result.compare_seconds = SecondsSince(compare_start);
    return result;
}

std::map<std::string, double> MetricValues(const QuantityComparison& q) {
    std::map<std::string, double> values;
    if (q.total.rel_error) values["total_rel_error"] = std::abs(*q.total.rel_error);
    for (const std::string& key : ErrorTableMetricKeys()) {
        if (key == "total_rel_error") continue;
        const std::size_t underscore = key.find('_');
        const std::string prefix = key.substr(0, underscore);
        const bool banded = prefix == "near" || prefix == "mid" || prefix == "far";
        const std::string metric = banded ? key.substr(underscore + 1) : key;
        const std::optional<double> v =
            MetricOf(BandOf(q.metrics, banded ? prefix : "all"), metric);
        if (v) values[key] = std::abs(*v);
    }
    return values;
}

std::string FormatSweepCsv(const SweepResult& result, const std::vector<std::string>& provenance) {
    std::ostringstream out;
    for (const std::string& line : provenance) out << "# " << line << "\n";
    const std::vector<std::string> keys = ErrorTableMetricKeys();
    out << "case,albedo,g,eta,thickness_mm,thickness_mfp,incidence_deg,sigma_t,alpha_reduced,"
           "photons,seed,row,models,mc_tally,quantity";
    for (const std::string& k : keys) out << "," << k;
    out << ",ns_per_eval,precompute_us,flags,error\n";
    // The free-form error text, quoted for CSV.
    auto quoted = [](const std::string& error) {
        if (error.empty()) return std::string();
        std::string q = "\"";
        for (char ch : error) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        return q + "\"";
    };
    for (const SweepCaseResult& c : result.cases) {
        const SweepCase& s = c.sweep_case;
        auto case_columns = [&]() {
            std::ostringstream line;
            line << s.index << "," << FormatExact(s.albedo) << "," << FormatExact(s.g) << ","
                 << FormatExact(s.eta) << "," << FormatExact(s.thickness) << ","
                 << FormatExact(s.thickness * result.grid.sigma_t) << ","
                 << FormatExact(s.incidence_deg) << "," << FormatExact(result.grid.sigma_t) << ","
                 << FormatExact(s.params.AlbedoReduced()) << "," << c.comparison.mc.photons << ","
                 << c.comparison.mc.seed;
            return line.str();
        };
        // Oblique: one row per report row, quantity Rxy (the Rd(x, y) map's metrics).
        for (const ObliqueSweepRow& row : c.oblique) {
            out << case_columns() << "," << row.pairing.id << ","
                << JoinModelNames(row.pairing.models) << "," << ToString(row.pairing.tally)
                << ",Rxy";
            const std::map<std::string, double> values = row.error.empty()
                                                             ? ObliqueMetricValues(row.metrics)
                                                             : std::map<std::string, double>{};
            for (const std::string& k : keys) {
                out << ",";
                const auto v = values.find(k);
                if (v != values.end()) out << FormatExact(v->second);
            }
            const bool cost = result.options.measure_cost && row.error.empty();
            out << "," << (cost ? FormatExact(row.cost.ns_per_eval) : "") << ","
                << (cost ? FormatExact(row.cost.precompute_us) : "") << ","
                << (row.error.empty() ? DescribeFlags(row.flags) : "") << "," << quoted(row.error)
                << "\n";
        }
        for (std::size_t r = 0; r < c.comparison.rows.size(); ++r) {
            const RowComparison& row = c.comparison.rows[r];
            for (int quantity = 0; quantity < 2; ++quantity) {
                if (quantity == 1 && !row.has_transmittance) continue;
                const QuantityComparison& q = quantity == 0 ? row.reflectance : row.transmittance;
                const std::string models = JoinModelNames(row.pairing.models);
                out << case_columns() << "," << row.pairing.id << "," << models << ","
                    << ToString(row.pairing.tally) << "," << (quantity == 0 ? "R" : "T");
                const std::map<std::string, double> values =
                    row.error.empty() ? MetricValues(q) : std::map<std::string, double>{};
                for (const std::string& k : keys) {
                    out << ",";
                    const auto v = values.find(k);
                    if (v != values.end()) out << FormatExact(v->second);
                }
                const bool cost = r < c.costs.size() && row.error.empty();
                out << "," << (cost ? FormatExact(c.costs[r].ns_per_eval) : "") << ","
                    << (cost ? FormatExact(c.costs[r].precompute_us) : "") << ","
                    << (row.error.empty() ? DescribeFlags(q.metrics.all.flags | q.total.flags) : "")
                    << "," << quoted(row.error) << "\n";
            }
        }
    }
    return out.str();
}

ErrorTable MakeErrorTable(const SweepResult& result, const nlohmann::json& provenance) {
    ErrorTable table;
    table.provenance = provenance;
    table.range_mfp = result.options.range_mfp;
    for (const SweepCaseResult& c : result.cases) {
        ErrorTableCase e;
        e.albedo = c.sweep_case.albedo;
        e.g = c.sweep_case.g;
        e.eta = c.sweep_case.eta;
        e.thickness_mfp = c.sweep_case.thickness * result.grid.sigma_t;
        e.incidence_deg = c.sweep_case.incidence_deg;
        e.photons = c.comparison.mc.photons;
        e.seed = c.comparison.mc.seed;
        for (const ObliqueSweepRow& row : c.oblique) {
            if (!row.error.empty()) continue;
            RowErrors errors;
            errors.metrics = ObliqueMetricValues(row.metrics);
            errors.tally = ToString(row.pairing.tally);
            errors.ns_per_eval = row.cost.ns_per_eval;
            errors.precompute_us = row.cost.precompute_us;
            e.rows.emplace(row.pairing.id, std::move(errors));
        }
        for (std::size_t r = 0; r < c.comparison.rows.size(); ++r) {
            const RowComparison& row = c.comparison.rows[r];
            if (!row.error.empty()) continue;
            RowErrors errors;
            errors.metrics = MetricValues(row.reflectance);
            errors.tally = ToString(row.pairing.tally);
            if (r < c.costs.size()) {
                errors.ns_per_eval = c.costs[r].ns_per_eval;
                errors.precompute_us = c.costs[r].precompute_us;
            }
            e.rows.emplace(row.pairing.id, std::move(errors));
        }
        table.cases.push_back(std::move(e));
    }
    return table;
}

std::vector<std::string> WriteSweepPlots(const SweepResult& result, const std::string& out_dir,
                                         int max_combinations) {
    struct Axis {
        const char* name;
        std::vector<double> values;
        double SweepCase::*member;
    };
    constexpr int kAxes = 5;
    const Axis axes[kAxes] = {{"albedo", result.grid.albedo, &SweepCase::albedo},
                              {"g", result.grid.g, &SweepCase::g},
                              {"eta", result.grid.eta, &SweepCase::eta},
                              {"thickness", result.grid.thickness, &SweepCase::thickness},
                              {"incidence", result.grid.incidence_deg, &SweepCase::incidence_deg}};
    // Every row of a case with its tally and metrics: the radial rows at normal incidence, the
    // Rd(x, y) rows at oblique incidence.
    struct CaseRow {
        std::string id;
        McTally tally;
        std::map<std::string, double> values;
    };
    auto case_rows = [](const SweepCaseResult& c) {
        std::vector<CaseRow> rows;
        for (const RowComparison& row : c.comparison.rows)
            if (row.error.empty())
                rows.push_back({row.pairing.id, row.pairing.tally, MetricValues(row.reflectance)});
        for (const ObliqueSweepRow& row : c.oblique)
            if (row.error.empty())
                rows.push_back(
                    {row.pairing.id, row.pairing.tally, ObliqueMetricValues(row.metrics)});
        return rows;
    };
    struct Metric {
        const char* key;
        const char* label;
    };
    const Metric metrics[] = {
        {"total_rel_error", "|relative error| of total Rd"},
        {"l1", "r-weighted relative L1 error of 2 pi r Rd(r)"},
        {"near_l1", "relative L1 error, near band (< 1 mfp)"},
        {"far_l1", "relative L1 error, far band (> 5 mfp)"},
    };
    // A sweep at normal incidence alone keeps its plots' names (no "incidence-0" in them).
    const bool normal_only =
        result.grid.incidence_deg.size() == 1 && result.grid.incidence_deg[0] == 0;
    std::vector<std::string> files;
    for (int a = 0; a < kAxes; ++a) {
        if (axes[a].values.size() < 2) continue;
        // Combinations of the other axes, in grid order, up to max_combinations.
        std::vector<std::vector<const SweepCaseResult*>> groups;
        std::vector<std::string> group_labels;
        for (const SweepCaseResult& c : result.cases) {
            std::string label;
            for (int b = 0; b < kAxes; ++b)
                if (b != a && !(b == 4 && normal_only))
                    label += std::string(label.empty() ? "" : " ") + axes[b].name + "=" +
                             FormatSignificant(c.sweep_case.*axes[b].member, 6);
            const auto it = std::find(group_labels.begin(), group_labels.end(), label);
            if (it == group_labels.end()) {
                if (static_cast<int>(groups.size()) >= max_combinations) continue;
                group_labels.push_back(label);
                groups.push_back({&c});
            } else {
                groups[static_cast<std::size_t>(it - group_labels.begin())].push_back(&c);
            }
        }
        const bool albedo = a == 0;
        for (std::size_t gi = 0; gi < groups.size(); ++gi) {
            std::string slug;
            for (char ch : group_labels[gi]) slug += ch == ' ' ? '_' : ch == '=' ? '-' : ch;
            for (const Metric& metric : metrics) {
                for (const McTally tally : {McTally::kTotal, McTally::kMultiple}) {
                    LinePlot plot;
                    plot.title = std::string(metric.key) + " vs " + axes[a].name + ", rows vs MC " +
                                 ToString(tally) + " light; " + group_labels[gi] + "; range " +
                                 FormatSignificant(result.options.range_mfp.min, 6) + "-" +
                                 FormatSignificant(result.options.range_mfp.max, 6) + " mfp";
                    // High albedos crowd at 1: plot 1 - albedo on a log axis instead.
                    plot.x_label = albedo   ? "1 - single-scattering albedo (log scale)"
                                   : a == 3 ? "thickness (mm, sigma_t = " +
                                                  FormatSignificant(result.grid.sigma_t, 6) + "/mm)"
                                   : a == 4 ? std::string(
                                                  "incidence angle (degrees); oblique "
                                                  "cases over the Rd(x, y) map")
                                            : axes[a].name;
                    plot.log_x = albedo || a == 3;
                    plot.y_label = metric.label;
                    plot.log_y = true;
                    std::vector<std::string> rows;
                    for (const SweepCaseResult* c : groups[gi])
                        for (const CaseRow& row : case_rows(*c))
                            if (row.tally == tally &&
                                std::find(rows.begin(), rows.end(), row.id) == rows.end())
                                rows.push_back(row.id);
                    for (const std::string& id : rows) {
                        PlotSeries series;
                        series.title = id;
                        for (const SweepCaseResult* c : groups[gi]) {
                            for (const CaseRow& row : case_rows(*c)) {
                                if (row.id != id) continue;
                                const auto v = row.values.find(metric.key);
                                if (v == row.values.end()) continue;
                                const double x = c->sweep_case.*axes[a].member;
                                series.x.push_back(albedo ? 1.0 - x : x);
                                series.y.push_back(v->second);
                            }
                        }
                        plot.series.push_back(std::move(series));
                    }
                    const std::string name = std::string(metric.key) + "_vs_" + axes[a].name + "_" +
                                             ToString(tally) + "__" + slug + ".png";
                    WriteLinePlot(plot, out_dir + "/" + name);
                    files.push_back(name);
                }
            }
        }
    }
    return files;
}

std::string FormatSweepTable(const SweepResult& result) {
    std::ostringstream out;
    char line[256];
    for (const SweepCaseResult& c : result.cases) {
        out << c.sweep_case.label
            << " (alpha'=" << FormatSignificant(c.sweep_case.params.AlbedoReduced(), 6) << ", MC "
            << c.comparison.mc.photons << " photons"
            << (c.comparison.mc.from_cache ? ", cached" : "") << ")\n";
        std::snprintf(line, sizeof line, "  %-16s %-9s %12s %12s %12s %12s\n", "row", "vs MC",
                      "|total err|", "l1", "near l1", "far l1");
        out << line;
        for (const ObliqueSweepRow& row : c.oblique) {
            if (!row.error.empty()) {
                out << "  " << row.pairing.id << ": " << row.error << "\n";
                continue;
            }
            const auto v = ObliqueMetricValues(row.metrics);
            auto cell = [&](const char* key) {
                const auto it = v.find(key);
                return it == v.end() ? std::string("-") : FormatSignificant(it->second, 6);
            };
            std::snprintf(line, sizeof line, "  %-16s %-9s %12s %12s %12s %12s  (Rd(x, y))\n",
                          row.pairing.id.c_str(), ToString(row.pairing.tally),
                          cell("total_rel_error").c_str(), cell("l1").c_str(),
                          cell("near_l1").c_str(), cell("far_l1").c_str());
            out << line;
        }
        for (const RowComparison& row : c.comparison.rows) {
            if (!row.error.empty()) {
                out << "  " << row.pairing.id << ": " << row.error << "\n";
                continue;
            }
            const auto v = MetricValues(row.reflectance);
            auto cell = [&](const char* key) {
                const auto it = v.find(key);
                return it == v.end() ? std::string("-") : FormatSignificant(it->second, 6);
            };
            std::snprintf(line, sizeof line, "  %-16s %-9s %12s %12s %12s %12s\n",
                          row.pairing.id.c_str(), ToString(row.pairing.tally),
                          cell("total_rel_error").c_str(), cell("l1").c_str(),
                          cell("near_l1").c_str(), cell("far_l1").c_str());
            out << line;
        }
    }
    return out.str();
}

}  // namespace sssval
