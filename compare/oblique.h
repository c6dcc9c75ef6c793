#pragma once
// The oblique-incidence comparison (issue 26, section 1): every model against the MC's
// Rd(x, y) map of a pencil beam at incidence theta_i (mc/run/output.h, McXyMap). A model with
// a direction dependence (dirpole) is evaluated as Rd(x, y; theta_i); every other model at
// the distance sqrt(x^2 + y^2) from the entry point, as renderers use a radial profile
// (diffusion/profile.h, Profile::ReflectanceAt). Models are per unit power that entered and
// are multiplied by the entry transmittance 1 - F_r(theta_i).
// Like for like (docs/rendering.md#like-for-like-pairs), one row per report row
// (compare/pairing.h): a multiple-scattering model M is row "M" against the map of the light
// that scattered two or more times (McXyMap::multiple, the run's tallies.xy_multiple) and row
// "M@total" against the whole map; a total-light model (burley, dirpole) against the whole map.
// A run without the multiply scattered map gives the "M" rows no comparison (they say why).
// M+ss and single-scattering-only rows (ss, ss-exact) have no oblique form and are left out;
// the report states the MC's singly scattered share.
//
// Metrics over the cells whose centre lies in the declared radial range (mean free paths):
//   total error   (sum of model cell power - sum of MC cell power) / sum of MC cell power
//   L1            sum |model - MC| area / sum MC area (the light-weighted relative L1)
//   noise floor   sum sqrt(2/pi) stderr area / sum MC area: the L1 that MC noise alone gives
//   forward share the in-range light at x > 0 (downstream of the beam) over that at x != 0,
//                 model and MC: the directional effect in one number
// and the line cut along the plane of incidence (the cells next to y = 0).

#include <span>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/metrics.h"
#include "compare/pairing.h"
#include "core/optical_params.h"
#include "mc/run/output.h"

namespace sssval {

/// The metrics of one model's cells against one MC map (the file comment defines them,
/// docs/formulas.md#20-oblique-incidence-in-the-error-table); NaN where a denominator is 0.
struct ObliqueMetrics {
    double total_error = 0.0, l1 = 0.0, near_l1 = 0.0, mid_l1 = 0.0, far_l1 = 0.0;
    double forward_share = 0.0;
    double mc_in_range = 0.0;       ///< sum of MC cell power in range
    double mc_forward_share = 0.0;  ///< the MC's forward share
    double noise_floor_l1 = 0.0;    ///< sum sqrt(2/pi) stderr area / sum MC area
};

/// One report row of the oblique comparison: a pairing (compare/pairing.h, one model) against
/// the map of its MC light.
struct ObliqueRow {
    Pairing pairing;            ///< the row id ("bd", "bd@total", "dirpole"), tally, model
    bool directional = false;   ///< the model depends on theta_i (else: profile at the distance)
    std::string error;          ///< why not compared (then nothing else is set)
    std::vector<double> cells;  ///< cell averages times 1 - F_r(theta_i), [iy * bins + ix]
    unsigned flags = kValid;    ///< union over the in-range cells
    ObliqueMetrics metrics;

    const std::string& ModelName() const { return pairing.models[0]->name; }
};

/// One medium at one incidence angle.
struct ObliqueComparison {
    std::string name;
    OpticalParams params;
    double theta_i = 0.0;              ///< radians, in the medium above
    double entry_transmittance = 1.0;  ///< 1 - F_r(theta_i)
    McXyMap map;
    RadialRange range_mfp{0.1, 20.0};
    double mc_in_range = 0.0;  ///< sum of MC cell power in range (per incident photon)
    double mc_forward_share = 0.0;
    double noise_floor_l1 = 0.0;
    double mc_single_share = 0.0;  ///< Rd_single / Rd (the whole run's totals)
    std::vector<ObliqueRow> rows;
};

/// One model's values over a map's cells.
struct ObliqueCells {
    std::vector<double> cells;  ///< cell averages times 1 - F_r(theta_i), [iy * bins + ix]
    unsigned flags = kValid;    ///< union over the in-range cells
    bool directional = false;   ///< Profile::DependsOnIncidence
};

/// \brief A model's cell averages over the map's cells (4x4 Gauss-Legendre per cell, on 4x4
///        sub-cells within one cell of the entry point), times the entry transmittance.
/// \param mfp the medium's mean free path 1 / sigma_t' (mm), for the in-range cells' flags
ObliqueCells ObliqueModelCells(const Profile& profile, const McXyMap& map, double theta_i,
                               double entry_transmittance, RadialRange range_mfp, double mfp);

/// \brief The metrics of model_cells against mc_cells (the map's total or multiply scattered
///        cells, McXyMap::cells or McXyMap::multiple), over the cells whose centre lies in
///        range_mfp (mean free paths; mfp in mm).
ObliqueMetrics ObliqueMetricsAgainst(const std::vector<double>& model_cells,
                                     const std::vector<mc::Estimate>& mc_cells, const McXyMap& map,
                                     RadialRange range_mfp, double mfp);

/// \brief The oblique cases' rows: every row of `models` that is one model of the multiply
///        scattered or the total light (M, M@total, burley, dirpole, ...). The M+ss rows and the
///        single-scattering rows have no oblique counterpart (no oblique single-scattering
///        model), so an oblique case leaves them out.
std::vector<Pairing> ObliquePairings(std::span<const ModelInfo* const> models);

/// \brief The rows of `models` (resolved registry models; ObliquePairings) against the map,
///        each against its MC light (see the file comment); each model's cells are computed once
///        for all its rows. A model that rejects the medium gives a row with `error` set, not an
///        exception. Shared by CompareOblique and the sweep's oblique cases.
/// \param keep_cells keep each row's cells (the CSVs need them; a sweep does not)
std::vector<ObliqueRow> CompareObliqueRows(const OpticalParams& params, const McXyMap& map,
                                           double theta_i, double entry_transmittance,
                                           std::span<const ModelInfo* const> models,
                                           RadialRange range_mfp, const ModelOptions& model_options,
                                           bool keep_cells);

/// \brief Compares the rows of `models` (resolved registry models; ObliquePairings) with the
///        map, each against its MC light (see the file comment).
/// \param theta_i the run's incidence angle (radians)
/// \param rd_total, rd_single_total the run's totals, for the singly scattered share
/// A model that rejects the medium gives a row with `error` set, not an exception.
ObliqueComparison CompareOblique(std::string name, const OpticalParams& params, double theta_i,
                                 double entry_transmittance, McXyMap map,
                                 const std::vector<const ModelInfo*>& models, RadialRange range_mfp,
                                 double rd_total, double rd_single_total,
                                 const ModelOptions& model_options);

/// \brief oblique.md: per comparison the table of rows and what the columns mean.
std::string FormatObliqueMarkdown(const std::vector<ObliqueComparison>& comparisons,
                                  const std::string& command_line);

/// \brief oblique_map_<slug>.csv: x_lo,x_hi,y_lo,y_hi,mc,mc_stderr,<model>... per cell.
std::string FormatObliqueMapCsv(const ObliqueComparison& c, const std::string& command_line);

/// \brief oblique_cut_<slug>.csv: the line cut along the plane of incidence (the one or two
///        rows of cells next to y = 0, averaged): x_lo,x_hi,x_mid,mc,mc_stderr,<model>...
std::string FormatObliqueCutCsv(const ObliqueComparison& c, const std::string& command_line);

/// \brief The console lines of one comparison.
std::string FormatObliqueTable(const ObliqueComparison& c);

}  // namespace sssval
