#pragma once
// `sssval sweep` (issue 4, section 2): a grid of homogeneous media over the single-scattering
// albedo, g, eta and thickness, the Monte Carlo reference of each (cached), every report row
// against it, and the errors as functions of the parameters: a tidy CSV, PNG curves and the
// error table behind `--model auto` (compare/model_selection.h).
//
// Media: sigma_t is fixed (default 1 / mm, so lengths are in mean free paths 1 / sigma_t), and
// sigma_s = albedo sigma_t, sigma_a = (1 - albedo) sigma_t. The MC bins and the metric ranges
// scale with the transport mean free path 1 / sigma_t' of each medium (compare/mc_reference.h).
//
// Parallelism (measured choice): the MC of each case already uses every core and dominates
// the time, so cases run their MC one after another; the model comparisons (annulus
// quadrature of every row over every bin, which for ext and pbd is not cheap) then run in
// parallel over cases on `jobs` threads, one case per thread at a time.

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/eval_cost.h"
#include "compare/mc_reference.h"
#include "compare/model_selection.h"
#include "compare/oblique.h"
#include "core/errors.h"

namespace sssval {

struct SweepGrid {
    std::vector<double> albedo{0.9};  ///< sigma_s / sigma_t, in (0, 1]
    std::vector<double> g{0.0};
    std::vector<double> eta{1.3};
    std::vector<double> thickness{kInfinity};  ///< mm (inf = semi-infinite)
    /// Polar angles of the pencil beam (degrees, [0, 90)); 0 = normal incidence.
    std::vector<double> incidence_deg{0.0};
    double sigma_t = 1.0;  ///< mm^-1
};

struct SweepCase {
    std::size_t index = 0;
    double albedo = 0.0, g = 0.0, eta = 1.0, thickness = kInfinity;
    double incidence_deg = 0.0;
    OpticalParams params;
    std::string label;  ///< "albedo=0.9 g=0 eta=1.3 d=inf" (and " theta_i=60" when oblique)
};

/// One report row of an oblique case: the row's one model over the MC's Rd(x, y) map
/// (compare/oblique.h), against the map of the row's MC light (the multiply scattered map
/// for a row against the MC's multiple light, the whole map for one against the total), without
/// its cells, and what its evaluation costs.
struct ObliqueSweepRow : ObliqueRow {
    EvaluationCost cost;
};

struct SweepCaseResult {
    SweepCase sweep_case;
    MediumComparison comparison;        ///< normal incidence: every row against Rd(r)
    std::vector<EvaluationCost> costs;  ///< per comparison row (empty when not measured)
    /// Oblique incidence (incidence_deg > 0): the rows over the Rd(x, y) map instead (the
    /// comparison then holds only the MC's provenance, no rows).
    std::vector<ObliqueSweepRow> oblique;
};

struct SweepOptions {
    std::vector<const ModelInfo*> models = AllModelInfos();
    RadialRange range_mfp{0.1, 20.0};
    McReferenceSettings mc;
    int jobs = 0;              ///< comparison threads, 0 = all cores
    bool measure_cost = true;  ///< time each row (the error table's cost column)
    /// The Rd(x, y) map of the oblique cases (McReferenceSettings::xy_bins, xy_half_width_mfp;
    /// mc.xy_bins itself is set per case).
    int xy_bins = 60;
    double xy_half_width_mfp = 6.0;
};

struct SweepResult {
    SweepGrid grid;
    SweepOptions options;
    std::vector<SweepCaseResult> cases;  ///< grid order: albedo fastest, then g, eta, thickness
    double mc_seconds = 0.0;             ///< wall time getting the MC references
    double compare_seconds = 0.0;        ///< wall time of the comparisons
};

/// \brief The cases of a grid (albedo varies fastest, incidence angle slowest).
/// \throw BadInput naming the parameter for an invalid value or an empty list
std::vector<SweepCase> ExpandGrid(const SweepGrid& grid);

/// \brief Runs the sweep. progress (optional) gets one line per step.
SweepResult RunSweep(const SweepGrid& grid, const SweepOptions& options,
                     const McReferenceProvider& provider,
                     const std::function<void(const std::string&)>& progress = {});

/// \brief |metric| values of one quantity under ErrorTableMetricKeys() names (absent metrics
///        are left out).
std::map<std::string, double> MetricValues(const QuantityComparison& q);

/// \brief sweep.csv: provenance lines, then one row per case, report row and quantity:
///   case,albedo,g,eta,thickness_mm,thickness_mfp,sigma_t,alpha_reduced,photons,seed,row,
///   models,mc_tally,quantity,<ErrorTableMetricKeys()>,ns_per_eval,precompute_us,flags,error
/// (metrics are absolute values; an undefined metric is an empty field).
std::string FormatSweepCsv(const SweepResult& result, const std::vector<std::string>& provenance);

/// \brief The error table of the sweep (reflectance metrics of every row without error).
ErrorTable MakeErrorTable(const SweepResult& result, const nlohmann::json& provenance);

/// \brief Error-versus-parameter PNGs into out_dir: for each parameter with several values,
///        and each combination of the others (at most max_combinations), the |total error|,
///        l1, near_l1 and far_l1 of the rows against the MC total and (separately) against
///        the multiply-scattered MC light.
/// \return the file names written (relative to out_dir)
std::vector<std::string> WriteSweepPlots(const SweepResult& result, const std::string& out_dir,
                                         int max_combinations = 6);

/// \brief Console summary: per case, the l1 and |total error| of every row.
std::string FormatSweepTable(const SweepResult& result);

}  // namespace sssval
