// Evaluating a gate spec; rules in gate_run.h.
#include "compare/gate_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "compare/check_table.h"
#include "compare/pairing.h"
#include "core/format.h"
#include "core/parallel_loop.h"

namespace sssval {
namespace {

const RangeMetrics& Band(const ProfileMetrics& m, GateBand band) {
    switch (band) {
        case GateBand::kNear:
            return m.near;
        case GateBand::kMid:
            return m.mid;
        case GateBand::kFar:
            return m.far;
        case GateBand::kAll:
            break;
    }
    return m.all;
}

}  // namespace

std::vector<const ModelInfo*> ModelsForCase(const GateSpec& spec, std::size_t index) {
    // The rows of the registry as it is now (it holds the user models of this run: a gate
    // spec's tables), so not cached.
    const std::vector<Pairing> rows = MakePairings(AllModelInfos());
    std::vector<const ModelInfo*> models;
    for (const GateCheck& check : spec.checks) {
        if (check.case_index != index) continue;
        for (const Pairing& row : rows) {
            if (row.id != check.model) continue;  // the spec reader rejects unknown rows
            for (const ModelInfo* m : row.models)
                if (std::find(models.begin(), models.end(), m) == models.end()) models.push_back(m);
        }
    }
    // Report order, so that the comparison's rows come out in a stable order.
    std::vector<const ModelInfo*> ordered;
    for (const ModelInfo* info : AllModelInfos())
        if (std::find(models.begin(), models.end(), info) != models.end()) ordered.push_back(info);
    return ordered;
}

GateCheckResult EvaluateCheck(const GateCheck& check, const GateCase& gate_case,
                              const MediumComparison& comparison) {
    GateCheckResult result;
    result.check = check;
    result.case_id = gate_case.id;
    const auto row =
        std::find_if(comparison.rows.begin(), comparison.rows.end(),
                     [&](const RowComparison& r) { return r.pairing.id == check.model; });
    if (row == comparison.rows.end()) {
        result.error = "row " + check.model + " was not compared";
        return result;
    }
    result.seconds = row->model_seconds;
    if (!row->error.empty()) {
        result.error = "the model rejected the medium: " + row->error;
        return result;
    }
    const bool transmittance = check.quantity == GateQuantity::kTransmittance;
    if (transmittance && !row->has_transmittance) {
        result.error = "no transmittance comparison for row " + check.model;
        return result;
    }
    const QuantityComparison& q = transmittance ? row->transmittance : row->reflectance;

    if (check.metric == GateMetric::kTotalRelError) {
        result.flags = q.total.flags;
        if (!q.total.rel_error) {
            result.error = "the MC total is 0";
            return result;
        }
        result.measured = std::abs(*q.total.rel_error);
        result.evidence = "model total " + FormatSignificant(q.total.model, 4) + ", MC " +
                          FormatSignificant(q.total.mc, 4) + " +- " +
                          FormatSignificant(q.total.mc_stderr, 4);
    } else {
        const ProfileMetrics metrics = ComputeProfileMetrics(
            q.bins, check.r_range_mfp, comparison.MeanFreePath(), gate_case.mc.max_mc_rel_stderr);
        const RangeMetrics& m = Band(metrics, check.band);
        result.flags = m.flags;
        std::optional<double> value;
        switch (check.metric) {
            case GateMetric::kIntegralRelError:
                value = m.integral_rel_error;
                break;
            case GateMetric::kL1:
                value = m.l1;
                break;
            case GateMetric::kL2:
                value = m.l2;
                break;
            case GateMetric::kMaxRelError:
                value = m.max_abs_rel_error;
                break;
            case GateMetric::kMaxAbsZ:
                value = m.max_abs_z;
                break;
            case GateMetric::kTotalRelError:
                break;
        }
        std::ostringstream evidence;
        evidence << m.bins << " bins (" << m.resolved_bins << " resolved) in ["
                 << FormatSignificant(m.covered_lo, 4) << ", " << FormatSignificant(m.covered_hi, 4)
                 << ") mm";
        if (check.metric == GateMetric::kMaxRelError && value)
            evidence << ", max at r = " << FormatSignificant(m.r_at_max, 4) << " mm";
        if (check.metric == GateMetric::kL1 && m.mc_noise_l1)
            evidence << ", MC noise floor of l1 " << FormatSignificant(*m.mc_noise_l1, 4);
        result.evidence = evidence.str();
        if (!value) {
            result.error = m.bins == 0 ? "no MC bin in the range"
                           : check.metric == GateMetric::kMaxRelError
                               ? "no resolved MC bin in the range (relative standard error <= " +
                                     FormatSignificant(gate_case.mc.max_mc_rel_stderr, 4) + ")"
                               : "the MC tally is 0 or has no error estimate in the range";
            return result;
        }
        result.measured = std::abs(*value);
    }
    result.passed = *result.measured <= check.bound;
    return result;
}

GateResult RunGate(const GateSpec& spec, const McReferenceProvider& provider,
                   const std::function<void(const std::string&)>& progress, int jobs) {
    const auto start = std::chrono::steady_clock::now();
    GateResult result;
    // MC references one after another (each uses every core), then the comparisons of the
    // cases in parallel (each is single-threaded model quadrature).
    std::vector<McTallies> references;
    for (std::size_t i = 0; i < spec.cases.size(); ++i) {
        const GateCase& c = spec.cases[i];
        if (progress)
            progress("case " + std::to_string(i + 1) + "/" + std::to_string(spec.cases.size()) +
                     " " + c.id + " (" + c.medium_label + ")");
        // A case with an MCML reference ("mco") needs no run: read with the spec.
        references.push_back(c.mco_tallies ? *c.mco_tallies : provider(c.medium, c.mc, c.id));
    }
    result.cases.resize(spec.cases.size());
    const std::size_t cases = spec.cases.size();
    ParallelItems(cases, ParallelWorkers(jobs, cases), [&](unsigned, std::size_t i) {
        const GateCase& c = spec.cases[i];
        CompareOptions options;
        options.models = ModelsForCase(spec, i);
        options.max_mc_rel_stderr = c.mc.max_mc_rel_stderr;
        result.cases[i].gate_case = c;
        result.cases[i].comparison = CompareMedium(c.id, c.medium, references[i], options);
    });
    for (const GateCheck& check : spec.checks) {
        const GateCase& c = spec.cases[check.case_index];
        result.checks.push_back(EvaluateCheck(check, c, result.cases[check.case_index].comparison));
        const GateCheckResult& r = result.checks.back();
        result.failed += r.measured && !r.passed;
        result.errors += !r.measured;
    }
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

std::string FormatGateTable(const GateSpec& spec, const GateResult& result) {
    std::vector<CheckTableRow> rows;
    for (const GateCheckResult& r : result.checks)
        rows.push_back({r.case_id, r.check.Title(), r.measured, r.check.bound, r.passed, r.error,
                        r.flags == kValid ? "" : DescribeFlags(r.flags)});
    return FormatCheckTable(spec.name, rows, result.seconds);
}

JUnitSuite GateJUnitSuite(const GateSpec& spec, const GateResult& result) {
    JUnitSuite suite = GateSuite(spec.name, spec.source, result.seconds);
    for (const GateCaseResult& c : result.cases) {
        const McTallies& mc = c.comparison.mc;
        suite.properties.emplace_back(
            "case." + c.gate_case.id,
            c.gate_case.medium_label + "; MC " + std::to_string(mc.photons) + " photons, seed " +
                std::to_string(mc.seed) + (mc.from_cache ? ", from cache " : ", run ") + mc.source);
    }
    for (const GateCheckResult& r : result.checks) {
        std::string details = r.Message() + "\n" + r.evidence +
                              (r.flags == kValid ? "" : "\nflags: " + DescribeFlags(r.flags)) +
                              "\nspec line " + std::to_string(r.check.line);
        JUnitTestCase t =
            GateCheckCase("sssval.gate." + r.case_id, r.check.Title(), r.check.bound,
                          r.measured.has_value(), r.passed, r.Message(), std::move(details));
        t.seconds = r.seconds;
        suite.cases.push_back(std::move(t));
    }
    return suite;
}

}  // namespace sssval
