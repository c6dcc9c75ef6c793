// `sssval sweep`: grids of media, their MC references and every row's errors; see sweep.h.
#include "compare/sweep.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "compare/line_plot.h"
#include "core/errors.h"
#include "core/format.h"
#include "core/parallel_loop.h"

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

std::vector<SweepCase> ExpandGrid(const SweepGrid& grid) {
    auto require = [](const std::vector<double>& values, const char* name) {
        if (values.empty()) throw BadInput(std::string(name) + ": empty list");
    };
    require(grid.albedo, "albedo");
    require(grid.g, "g");
    require(grid.eta, "eta");
    require(grid.thickness, "thickness");
    if (!(grid.sigma_t > 0) || std::isinf(grid.sigma_t))
        throw BadInput("sigma_t = " + FormatSignificant(grid.sigma_t, 6) +
                                    ": must be finite and > 0");
    for (double a : grid.albedo)
        if (!(a > 0 && a <= 1))
            throw BadInput("albedo = " + FormatSignificant(a, 6) +
                                        ": must be in (0, 1]");
    std::vector<SweepCase> cases;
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
                    c.params.sigma_s = a * grid.sigma_t;
                    c.params.sigma_a = (1.0 - a) * grid.sigma_t;
                    c.params.g = g;
                    c.params.eta = eta;
                    c.params.thickness = d;
                    c.params.Validate();  // names g, eta or thickness
                    c.label = "albedo=" + FormatSignificant(a, 6) +
                              " g=" + FormatSignificant(g, 6) +
                              " eta=" + FormatSignificant(eta, 6) + " d=" + FormatSignificant(d, 6);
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
        references[i] = provider(cases[i].params, options.mc, cases[i].label);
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
        out.comparison = CompareMedium(cases[i].label, cases[i].params, references[i], compare);
        if (options.measure_cost) {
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
    out << "case,albedo,g,eta,thickness_mm,thickness_mfp,sigma_t,alpha_reduced,photons,seed,row,"
           "models,mc_tally,quantity";
    for (const std::string& k : keys) out << "," << k;
    out << ",ns_per_eval,precompute_us,flags,error\n";
    for (const SweepCaseResult& c : result.cases) {
        const SweepCase& s = c.sweep_case;
        for (std::size_t r = 0; r < c.comparison.rows.size(); ++r) {
            const RowComparison& row = c.comparison.rows[r];
            for (int quantity = 0; quantity < 2; ++quantity) {
                if (quantity == 1 && !row.has_transmittance) continue;
                const QuantityComparison& q = quantity == 0 ? row.reflectance : row.transmittance;
                const std::string models = JoinModelNames(row.pairing.models);
                out << s.index << "," << FormatExact(s.albedo) << "," << FormatExact(s.g) << ","
                    << FormatExact(s.eta) << "," << FormatExact(s.thickness) << ","
                    << FormatExact(s.thickness * result.grid.sigma_t) << ","
                    << FormatExact(result.grid.sigma_t) << ","
                    << FormatExact(s.params.AlbedoReduced()) << "," << c.comparison.mc.photons
                    << "," << c.comparison.mc.seed << "," << row.pairing.id << "," << models << ","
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
                    << ",";
                // The error text is free-form: quote it for CSV.
                std::string error = row.error;
                std::string quoted;
                for (char ch : error)
                    quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
                if (!error.empty()) out << '"' << quoted << '"';
                out << "\n";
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
        e.photons = c.comparison.mc.photons;
        e.seed = c.comparison.mc.seed;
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
    const Axis axes[4] = {{"albedo", result.grid.albedo, &SweepCase::albedo},
                          {"g", result.grid.g, &SweepCase::g},
                          {"eta", result.grid.eta, &SweepCase::eta},
                          {"thickness", result.grid.thickness, &SweepCase::thickness}};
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
    std::vector<std::string> files;
    for (int a = 0; a < 4; ++a) {
        if (axes[a].values.size() < 2) continue;
        // Combinations of the other axes, in grid order, up to max_combinations.
        std::vector<std::vector<const SweepCaseResult*>> groups;
        std::vector<std::string> group_labels;
        for (const SweepCaseResult& c : result.cases) {
            std::string label;
            for (int b = 0; b < 4; ++b)
                if (b != a)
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
                                            : axes[a].name;
                    plot.log_x = albedo || a == 3;
                    plot.y_label = metric.label;
                    plot.log_y = true;
                    std::vector<std::string> rows;
                    for (const SweepCaseResult* c : groups[gi])
                        for (const RowComparison& row : c->comparison.rows)
                            if (row.pairing.tally == tally &&
                                std::find(rows.begin(), rows.end(), row.pairing.id) == rows.end())
                                rows.push_back(row.pairing.id);
                    for (const std::string& id : rows) {
                        PlotSeries series;
                        series.title = id;
                        for (const SweepCaseResult* c : groups[gi]) {
                            for (const RowComparison& row : c->comparison.rows) {
                                if (row.pairing.id != id || !row.error.empty()) continue;
                                const auto values = MetricValues(row.reflectance);
                                const auto v = values.find(metric.key);
                                if (v == values.end()) continue;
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
