#pragma once
// The Monte Carlo reference of one homogeneous medium for the studies that need many of them
// (`sssval gate`, `sssval sweep`, `sssval bench speed-error`): how it is run, expressed in
// units of the medium's transport mean free path so one setting suits every medium, and how
// it is obtained (from the MC cache when the same configuration ran before).
//
// Radial bins: as `sssval compare` makes them by default, `bins` bins out to r_max_mfp
// mean free paths 1 / sigma_t', logarithmic from r_min_mfp (one bin [0, r_min) first) unless
// log_bins is false, so a gate and a compare of the same medium share cached runs. A
// fixed-count run simulates
// `photons`; a target run stops once every bin whose centre lies in target_range_mfp has a
// relative standard error <= target_rel_error, or at max_photons (mc/run/run_loop.h). Pencil
// beam at normal incidence unless incidence_angle is set, weighted estimator, and the MC's
// default boundary mode.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "compare/comparison.h"
#include "compare/metrics.h"
#include "core/errors.h"
#include "core/optical_params.h"
#include "core/process_group.h"
#include "mc/run/config.h"

namespace sssval {

/// How a Monte Carlo reference is run (none of it depends on the machine).
struct McReferenceSettings {
    std::uint64_t photons = 100000;           ///< photon count (fixed-count runs)
    std::optional<double> target_rel_error;   ///< run until every bin in range reaches this
    RadialRange target_range_mfp{0.1, 20.0};  ///< radii (mfp) the target applies to
    std::uint64_t max_photons = 10000000;     ///< cap for target runs
    std::uint64_t seed = 1;
    int bins = 100;                  ///< radial bins
    bool log_bins = true;            ///< [0, r_min), then log-spaced edges to r_max
    double r_min_mfp = 0.01;         ///< first log edge (mfp)
    double r_max_mfp = 25.0;         ///< outer edge of the last bin (mfp)
    double max_mc_rel_stderr = 0.1;  ///< metrics: a bin is "resolved" below this
    /// Oblique incidence (the sweep's oblique cases, compare/sweep.h): the pencil beam tilts
    /// towards +x by this polar angle (radians, in [0, pi/2)), and with xy_bins > 0 the run
    /// keeps an Rd(x, y) map of xy_bins^2 cells over +-xy_half_width_mfp mean free paths
    /// 1 / sigma_t', with its multiply scattered part (tallies.xy_multiple).
    double incidence_angle = 0.0;
    int xy_bins = 0;
    double xy_half_width_mfp = 6.0;
};

/// \brief The full MC configuration for a medium (validated).
/// \throw BadInput naming the field when the medium or settings are invalid
McConfig MakeReferenceConfig(const OpticalParams& medium, const McReferenceSettings& settings);

/// How to obtain references (none of it changes a result).
struct McReferenceControl {
    std::string cache_dir;  ///< where cached runs live (empty: kDefaultMcCacheDir)
    bool use_cache = true;  ///< false: always run, never read or write the cache
    /// Without the cache, each run's files go to fresh_dir/mc_<label slug>; empty = a
    /// temporary directory that is removed once the result is read.
    std::string fresh_dir;
    int threads = 0;        ///< MC worker threads, 0 = all cores
    bool progress = false;  ///< MC progress line on stderr
    /// The processes each MC run is spread over (MPI ranks; null or one: this process). Every
    /// process must ask for the same references in the same order; rank 0 alone reads and
    /// writes the cache and sends a hit to the others, and a run's files are rank 0's.
    const ProcessGroup* processes = nullptr;
};

/// Supplies the MC tallies of a medium; label names it in messages.
using McReferenceProvider = std::function<McTallies(
    const OpticalParams& medium, const McReferenceSettings& settings, const std::string& label)>;

/// \brief The provider backed by the MC cache (mc/run/cache.h): a configuration that ran
///        before is read back; otherwise it runs and is stored (unless use_cache is false).
McReferenceProvider CachedMcReferences(const McReferenceControl& control);

}  // namespace sssval
