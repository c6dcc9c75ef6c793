#pragma once
// What a model costs a renderer: the time to prepare it for a medium (precomputation) and the
// time per evaluation of R(r). Used by `sssval sweep` (cost column of the error table behind
// `--model auto`) and `sssval bench speed-error`.
//
// Method: the row's models are constructed repeatedly, and R(r) is evaluated over 64 radii
// spaced logarithmically across the declared range, repeated until each timing covers at
// least min_seconds of the calling thread's CPU time (not wall time, which other processes'
// load stretches); the whole measurement is repeated and the fastest repetition is kept (the
// minimum is the estimate least disturbed by cache and scheduler effects of other work).

#include "compare/metrics.h"
#include "compare/pairing.h"
#include "core/errors.h"
#include "core/optical_params.h"

namespace sssval {

struct EvaluationCost {
    double ns_per_eval = 0.0;    ///< one R(r) evaluation of the row (sum of its models), ns
    double precompute_us = 0.0;  ///< constructing the row's models for the medium, us
    long long evaluations = 0;   ///< R(r) evaluations timed in the kept repetition
};

/// \brief Measures the cost of one report row for one medium.
/// \param range_mm radii to evaluate at (mm); min 0 is replaced by max * 1e-3
/// \param min_seconds minimum thread CPU time of each timed loop
/// \param repetitions the fastest of this many repetitions is reported (>= 1)
/// \throw BadInput when a model rejects the medium
EvaluationCost MeasureEvaluationCost(const Pairing& row, const OpticalParams& medium,
                                     const ModelOptions& options, RadialRange range_mm,
                                     double min_seconds = 2e-3, int repetitions = 3);

}  // namespace sssval
