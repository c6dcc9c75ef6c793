#pragma once
// One medium's Monte Carlo result against every report row (issue 4, section 1): bin-averaged
// model values, per-bin relative errors and z-scores, metrics over the declared range and its
// bands, and the totals. The library entry point behind `sssval compare`, `sweep` and `gate`.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compare/metrics.h"
#include "compare/pairing.h"
#include "core/optical_params.h"
#include "diffusion/profile.h"
#include "mc/run/output.h"

namespace sssval {

/// A total with its standard error (dimensionless).
struct McTotal {
    double mean = 0.0;
    double std_error = 0.0;
};

/// What a comparison needs from one Monte Carlo run (see McTalliesFromResult in mc_tallies.h).
struct McTallies {
    std::vector<McBin> rd;           ///< Rd(r), all orders (mm^-2)
    std::vector<McBin> rd_single;    ///< exactly one scattering event
    std::vector<McBin> rd_multiple;  ///< two or more
    std::vector<McBin> tt;           ///< T(r) for slabs (empty for a semi-infinite medium)
    std::vector<McBin> tt_single;
    std::vector<McBin> tt_multiple;
    /// Totals (dimensionless). rd_total and tt_total count the light that scattered at least
    /// once: the unscattered part (a slab's ballistic beam, at r = 0) is excluded, since no
    /// model describes it. The binned rd and tt hold all light; for the normally incident
    /// pencil beam the unscattered part lies in the first bin [0, r_1) only.
    McTotal rd_total, rd_single_total, rd_multiple_total;
    McTotal tt_total, tt_single_total, tt_multiple_total;
    /// Fraction of the incident light that enters the medium, 1 - F_r(theta_i) (exact Fresnel
    /// at the source's incidence angle). The MC counts per incident photon; the models describe
    /// the light that entered, so their values are multiplied by it before comparing.
    double entry_transmittance = 1.0;
    std::uint64_t photons = 0;
    std::uint64_t seed = 0;
    double wall_seconds = 0.0;  ///< of the run that produced it (not of a cache look-up)
    nlohmann::json config;      ///< the run's resolved configuration (provenance)
    std::string version;        ///< program version and git revision that produced it
    std::string source;         ///< result directory it was read from
    bool from_cache = false;    ///< true when a cached result was reused
    /// The run's Rd(x, y) map (with its multiply scattered part when tallied), when the run
    /// had one (tallies.xy_bins > 0): what the oblique comparisons read (compare/oblique.h).
    std::optional<McXyMap> xy;
    double theta_i = 0.0;  ///< the run's incidence angle (radians, in the medium above)

    const std::vector<McBin>& Reflectance(McTally tally) const;
    McTotal ReflectanceTotal(McTally tally) const;
    const std::vector<McBin>& Transmittance(McTally tally) const;
    McTotal TransmittanceTotal(McTally tally) const;
};

/// Options of a comparison (CLI: sssval compare).
struct CompareOptions {
    std::vector<const ModelInfo*> models = AllModelInfos();  ///< resolved registry models
    RadialRange range_mfp{0.1, 20.0};  ///< declared range in mean free paths 1 / sigma_t'
    double max_mc_rel_stderr = 0.1;    ///< bins noisier than this are not "resolved"
    double quadrature_rel_tol = 1e-8;  ///< of the annulus averages
    ModelOptions model_options;
};

/// Reflectance or transmittance of one row against the MC.
struct QuantityComparison {
    std::vector<BinComparison> bins;
    ProfileMetrics metrics;
    TotalComparison total;
};

/// One report row for one medium.
struct RowComparison {
    Pairing pairing;
    std::string error;  ///< non-empty when a model rejected the medium (then nothing else set)
    QuantityComparison reflectance;
    /// Slab, a row of one model alone ("M+ss" would repeat "M"), and the model defines
    /// T(r); T is compared with the same MC part as R.
    bool has_transmittance = false;
    QuantityComparison transmittance;
    double model_seconds = 0.0;  ///< wall time to evaluate the row's models over all bins
};

/// All rows for one medium.
struct MediumComparison {
    std::string name;  ///< e.g. "skin1:R"
    OpticalParams params;
    McTallies mc;
    CompareOptions options;
    std::vector<RowComparison> rows;

    double MeanFreePath() const { return params.MeanFreePath(); }
};

/// \brief Compares every row of options.models against the MC tallies of one medium.
/// A model that rejects the medium gives a row with `error` set, not an exception.
MediumComparison CompareMedium(std::string name, const OpticalParams& params, McTallies mc,
                               const CompareOptions& options);

}  // namespace sssval
