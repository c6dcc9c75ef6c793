#include "compare/eval_cost.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/cpu_time.h"

namespace sssval {

EvaluationCost MeasureEvaluationCost(const Pairing& row, const OpticalParams& medium,
                                     const ModelOptions& options, RadialRange range_mm,
                                     double min_seconds, int repetitions) {
    // The calling thread's CPU time, not wall time: a sweep's cost column (which `auto` ranks
    // models by) must not depend on what else the machine runs while it is measured.
    auto seconds_since = [](double start) { return ThreadCpuSeconds() - start; };
    const double r_hi = std::isfinite(range_mm.max) ? range_mm.max : 20.0 * medium.MeanFreePath();
    const double r_lo = range_mm.min > 0 ? range_mm.min : r_hi * 1e-3;
    std::vector<double> radii(64);
    for (std::size_t i = 0; i < radii.size(); ++i)
        radii[i] = r_lo * std::pow(r_hi / r_lo, static_cast<double>(i) / (radii.size() - 1.0));

    EvaluationCost best;
    best.ns_per_eval = best.precompute_us = kInfinity;
    // A sink the optimizer cannot drop.
    volatile double sink = 0.0;
    for (int rep = 0; rep < std::max(1, repetitions); ++rep) {
        long long builds = 0;
        const double build_start = ThreadCpuSeconds();
        double build_seconds = 0.0;
        do {
            const CombinedProfile profile(row, medium, options);
            sink = sink + profile.Reflectance(radii[0]).value;
            ++builds;
            build_seconds = seconds_since(build_start);
        } while (build_seconds < min_seconds && builds < 100000);

        const CombinedProfile profile(row, medium, options);
        long long evaluations = 0;
        const double eval_start = ThreadCpuSeconds();
        double eval_seconds = 0.0;
        do {
            for (double r : radii) sink = sink + profile.Reflectance(r).value;
            evaluations += static_cast<long long>(radii.size());
            eval_seconds = seconds_since(eval_start);
        } while (eval_seconds < min_seconds);
        // The construction loop also evaluated once per build: negligible next to a build.
        const double precompute_us = 1e6 * build_seconds / static_cast<double>(builds);
        const double ns = 1e9 * eval_seconds / static_cast<double>(evaluations);
        if (ns < best.ns_per_eval) {
            best.ns_per_eval = ns;
            best.evaluations = evaluations;
        }
        best.precompute_us = std::min(best.precompute_us, precompute_us);
    }
    return best;
}

}  // namespace sssval
