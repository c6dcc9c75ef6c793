#pragma once
// "Model only what a scene needs" (issue 4, section 3): `--model auto --max-error E` picks, per
// medium, the cheapest report row (compare/pairing.h) whose validated error is <= E, from a
// table of measured errors that `sssval sweep --error-table FILE` writes (its "_provenance"
// records the command; the intended shipped table is data/model_errors.json).
//
// Why a table over (albedo, g, eta, thickness) is enough: in units of the mean free path 1/sigma_t
// the transport problem and every model depend only on the single-scattering albedo
// alpha = sigma_s / sigma_t, g, eta and the thickness d sigma_t; the metrics are ratios over
// ranges declared in transport mean free paths, so they are scale-invariant too. A medium is
// therefore located on the sweep grid by (alpha, g, eta, d sigma_t), whatever its sigma_t.
//
// "Validated error" at a medium: the WORST error over the sweep cases that bracket it (for each
// parameter, the grid value it equals, or the two grid values either side). The incidence
// angle is bracketed first, on the angles the table has; at each bracketing angle the medium
// is bracketed on the grid of that angle's cases alone, so an oblique part may have a coarser
// grid than the normal-incidence one (a medium off the oblique grid is then not validated at
// that angle). Between grid points
// the error is assumed to stay within its neighbours' values; a medium outside the grid (or
// with eta_below != eta, or a parameter the grid does not vary set differently) is not
// validated, and the selection says so. A medium of finite thickness takes only rows whose every
// model handles a slab (ModelInfo::handles_slab); the others are listed as "not for a slab".
// Cost is the measured time per evaluation of the row's models (the worst over the same cases),
// so "cheapest" is what a renderer pays per lookup.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compare/metrics.h"
#include "core/errors.h"
#include "core/optical_params.h"

namespace sssval {

/// Errors and cost of one report row at one sweep case.
struct RowErrors {
    std::map<std::string, double> metrics;  ///< |metric| by key, e.g. "l1", "far_l1" (table keys)
    double ns_per_eval = 0.0;               ///< R(r) evaluation cost of the row's models (ns)
    double precompute_us = 0.0;             ///< construction cost of the row's models (us)
    std::string tally;                      ///< MC tally compared against: total|multiple|single
};

/// One point of the sweep grid with every row's errors there.
struct ErrorTableCase {
    double albedo = 0.0;  ///< sigma_s / sigma_t
    double g = 0.0;
    double eta = 1.0;
    double thickness_mfp = kInfinity;  ///< d * sigma_t (inf = semi-infinite)
    /// Polar angle of the pencil beam in the medium above (degrees, [0, 90)); key
    /// "incidence_deg", absent = 0 (normal incidence). An oblique case's metrics are those of
    /// the Rd(x, y) map (compare/oblique.h), each row against the like MC light.
    double incidence_deg = 0.0;
    std::uint64_t photons = 0;
    std::uint64_t seed = 0;
    std::map<std::string, RowErrors> rows;  ///< by pairing id
};

struct ErrorTable {
    nlohmann::json provenance;         ///< "_provenance" object: command, version, git, date
    RadialRange range_mfp{0.1, 20.0};  ///< declared range the metrics were computed over
    std::vector<ErrorTableCase> cases;
    std::string source;  ///< file it was read from
};

/// \brief Metric keys a table holds for each row: for metric m in total_rel_error,
///        integral_rel_error, l1, l2, max_rel_error: "m" (declared range) and, except for
///        total_rel_error, "near_m", "mid_m", "far_m" (bands of compare/metrics.h).
std::vector<std::string> ErrorTableMetricKeys();

/// \brief Reads a table; errors name the key and its line (JsonInputError, exit status 2).
ErrorTable LoadErrorTable(const std::string& path);
ErrorTable ParseErrorTable(std::string text, std::string name);
/// \brief The JSON form LoadErrorTable reads (numbers round-trip exactly).
nlohmann::json ErrorTableToJson(const ErrorTable& table);

/// What the caller asks for.
struct SelectionRequest {
    double max_error = 0.05;    ///< E: bound on the metric, >= 0
    std::string metric = "l1";  ///< one of ErrorTableMetricKeys()
    /// Which light the renderer needs from the profile: "total" (all scattering orders; rows
    /// compared against the MC total, e.g. "bd+ss", "burley") or "multiple" (it adds single
    /// scattering itself; rows compared against the MC multiply-scattered light, e.g. "bd").
    std::string light = "total";
    /// The case's incidence angle (degrees in [0, 90); 0 = normal incidence): bracketed on the
    /// table's angles like the other coordinates.
    double incidence_deg = 0.0;
};

/// One row considered for a medium.
struct SelectionCandidate {
    std::string row;                    ///< pairing id, e.g. "bd+ss"
    std::optional<double> worst_error;  ///< over the bracketing cases; absent if not validated
    double ns_per_eval = 0.0;           ///< worst over the bracketing cases
    bool qualifies = false;             ///< worst_error <= max_error
    std::string note;                   ///< why not validated, when worst_error is absent
};

struct Selection {
    std::string medium_coordinates;              ///< "albedo=0.9587 g=0 eta=1.3 d=inf mfp"
    std::vector<std::string> evidence;           ///< the bracketing cases, one line each
    bool validated_region = false;               ///< the medium lies inside the table's grid
    std::string region_note;                     ///< why not, when it does not
    std::vector<SelectionCandidate> candidates;  ///< cheapest first
    std::optional<SelectionCandidate> chosen;    ///< cheapest that qualifies
    std::optional<SelectionCandidate> closest;   ///< smallest worst_error (when none qualifies)
    SelectionRequest request;
    RadialRange range_mfp;

    /// \brief The registry models of the chosen row ("bd+ss" -> {"bd", "ss"}); empty if none.
    std::vector<const ModelInfo*> ChosenModels() const;
    /// \brief A few lines: the choice (or that nothing qualifies and the closest), the
    ///        evidence, and each cheaper row that was rejected with its error.
    std::string Describe() const;
};

/// \brief Picks the cheapest row whose validated error is <= request.max_error.
/// \throw BadInput for an unknown metric or light, or a negative/NaN max_error
Selection SelectModel(const ErrorTable& table, const OpticalParams& medium,
                      const SelectionRequest& request);

}  // namespace sssval
