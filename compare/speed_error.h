#pragma once
// Speed against error (issue 4, section 3): what each model costs per evaluation and how
// wrong it is against the Monte Carlo on a declared set of media, and how the Monte Carlo's
// own error falls with photons and wall time (the measured 1/sqrt(N) law, and the photons a
// target error needs).
//
// Models: for every report row (compare/pairing.h), the cost is measured by
// MeasureEvaluationCost (compare/eval_cost.h) on each medium and the error is one metric of
// compare/metrics.h against that medium's MC reference (cached). A row is on the Pareto front
// of its light part (rows compared against the same MC tally) when no other row is both
// cheaper and more accurate in the worst case over the media.
//
// Monte Carlo: runs of N = N_0 2^k photons (seed + 1, so they are independent of the
// reference run of the same medium), each timed, each scored by the relative standard error of
// total Rd and by the r-weighted relative L1 distance of its Rd(r) from the reference over the
// declared range (the reference's own noise is subtracted in quadrature). Fits: err = c N^-p by
// least squares in log-log (p measured) and with p = 1/2 fixed (c used to predict the photons
// for a target error, N = (c / E)^2, and the wall time at the measured photon rate).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/eval_cost.h"
#include "compare/mc_reference.h"
#include "core/errors.h"

namespace sssval {

/// A medium of the study.
struct StudyMedium {
    std::string label;  ///< e.g. "skin1:R"
    OpticalParams params;
};

/// One report row over all media.
struct RowSpeedError {
    std::string row;
    std::string tally;                          ///< MC part it is compared against
    std::vector<std::optional<double>> errors;  ///< |metric| per medium (absent: undefined)
    std::vector<EvaluationCost> costs;          ///< per medium
    std::optional<double> worst_error;          ///< max over media (absent if any undefined)
    std::optional<double> mean_error;
    double mean_ns_per_eval = 0.0;
    double mean_precompute_us = 0.0;
    bool pareto = false;  ///< on the front of its tally
    std::string error;    ///< a model rejected a medium (then nothing set)
};

/// One Monte Carlo run of the convergence study.
struct McConvergencePoint {
    std::uint64_t photons = 0;
    double wall_seconds = 0.0;
    double rel_stderr_total = 0.0;          ///< of total Rd
    std::optional<double> l1_vs_reference;  ///< relative L1 distance of Rd(r), noise-corrected
};

/// err = c N^-p fits.
struct PowerLawFit {
    double c = 0.0;
    double p = 0.5;
};

struct McConvergence {
    std::string label;  ///< medium
    std::vector<McConvergencePoint> points;
    PowerLawFit total_free, total_half;  ///< rel stderr of total Rd: free p, and p = 1/2
    PowerLawFit l1_free, l1_half;        ///< L1 distance (when defined at >= 2 points)
    bool has_l1 = false;
    double photons_per_second = 0.0;  ///< of the largest run
    double target_error = 0.01;
    double photons_for_target_total = 0.0;  ///< (c / E)^2 with the p = 1/2 fit
    double photons_for_target_l1 = 0.0;
    double seconds_for_target_total = 0.0;
    double seconds_for_target_l1 = 0.0;
};

struct SpeedErrorOptions {
    std::string metric = "l1";  ///< one of ErrorTableMetricKeys()
    RadialRange range_mfp{0.1, 20.0};
    std::vector<const ModelInfo*> models = AllModelInfos();
    McReferenceSettings reference;        ///< reference MC of each medium
    std::uint64_t mc_min_photons = 4096;  ///< first convergence run
    int mc_steps = 6;                     ///< convergence runs: min_photons * 2^k, k < steps
    int threads = 0;                      ///< MC threads of the timed runs
    double target_error = 0.01;
    double cost_min_seconds = 2e-3;  ///< see MeasureEvaluationCost
};

struct SpeedErrorResult {
    std::vector<StudyMedium> media;
    std::vector<MediumComparison> comparisons;
    std::vector<RowSpeedError> rows;
    McConvergence mc;  ///< on media[0]
    SpeedErrorOptions options;
};

/// \brief Runs the study. progress (optional) gets one line per step.
/// \throw BadInput for an unknown metric or empty media
SpeedErrorResult RunSpeedError(const std::vector<StudyMedium>& media,
                               const SpeedErrorOptions& options,
                               const McReferenceProvider& references,
                               const std::function<void(const std::string&)>& progress = {});

/// \brief err = c N^-p by least squares of log err on log N (fix_half: p = 1/2, c only).
/// \return c = 0 when fewer than one (fixed) or two (free) positive points
PowerLawFit FitPowerLaw(const std::vector<double>& n, const std::vector<double>& err,
                        bool fix_half);

/// \brief The console table: rows by cost, with errors, and the MC convergence summary.
std::string FormatSpeedErrorTable(const SpeedErrorResult& result);
/// \brief speed_error.json: everything above with provenance.
nlohmann::json SpeedErrorJson(const SpeedErrorResult& result, const nlohmann::json& provenance);
/// \brief pareto.png (cost vs worst error, one point per row, front drawn per tally) and
///        mc_convergence.png (MC error vs photons, and vs wall time, with the fits).
/// \return file names written, relative to out_dir
std::vector<std::string> WriteSpeedErrorPlots(const SpeedErrorResult& result,
                                              const std::string& out_dir);

}  // namespace sssval
