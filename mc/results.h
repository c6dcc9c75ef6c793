#pragma once
// Results derived from a Tally: every quantity as a mean per incident photon with its
// standard error from per-photon second moments (tally.h):
//   mean = S1 / N,   s^2 = (N S2 - S1^2) / (N (N - 1)),   std_error = s / sqrt(N),
// with S1 = sum x and S2 = sum x^2 over photons, the numerator computed exactly in integers.
// Binned quantities are divided by the bin's area (mm^-2), solid angle (sr) or width (mm).

#include <cstdint>
#include <vector>

#include "mc/simulation.h"
#include "mc/tally.h"

namespace sssval::mc {

struct Estimate {
    double mean = 0.0;
    double std_error = 0.0;  ///< standard error of the mean (0 for a deterministic quantity)
};

struct Results {
    std::uint64_t photons = 0;
    std::uint64_t events = 0;  ///< collisions (interaction steps)

    // Totals (dimensionless, per incident photon). Rd excludes the specular reflection.
    Estimate rd_total, rd_unscattered, rd_single, rd_multiple, rd_overflow;
    Estimate tt_total, tt_unscattered, tt_single, tt_multiple, tt_overflow;
    Estimate r_specular;
    Estimate absorbed;  ///< all layers
    std::vector<Estimate> absorbed_per_layer;
    Estimate roulette_gain;  ///< net weight created by roulette; 0 within its error
    Estimate lost;           ///< weight of photons stopped by the collision cap (normally 0)

    // Radial profiles (mm^-2): weight in the annulus / (pi (r_hi^2 - r_lo^2)).
    // rd = rd_single + rd_multiple + the unscattered part; likewise tt.
    std::vector<double> r_lo, r_hi;
    std::vector<double> r_mid;  ///< (r_lo + r_hi) / 2 (linear bins), sqrt(r_lo r_hi) (log bins)
    std::vector<Estimate> rd, rd_single_r, rd_multiple_r;
    std::vector<Estimate> tt, tt_single_r, tt_multiple_r;

    // Optional (empty when off).
    std::vector<double> theta_lo, theta_hi;       ///< exit polar angle edges (radians)
    std::vector<std::vector<Estimate>> rd_angle;  ///< [radial bin][angle bin], mm^-2 sr^-1
    std::vector<double> xy_edges;                 ///< xy_bins + 1 edges (mm), for x and y
    std::vector<std::vector<Estimate>> rd_xy;     ///< [iy][ix], mm^-2
    /// [iy][ix], mm^-2: the multiply scattered part of rd_xy (TallyOptions::xy_multiple)
    std::vector<std::vector<Estimate>> rd_xy_multiple;
    std::vector<double> path_edges;  ///< path_bins + 1 edges (mm)
    std::vector<Estimate> rd_path;   ///< per mm of path length in the medium

    // Absorption by depth (TallyOptions::z_bins; empty when off).
    std::vector<double> z_edges;  ///< z_bins + 1 edges (mm)
    std::vector<Estimate> a_z;    ///< A(z) per mm of depth, z in [0, z_bins dz)
    Estimate a_z_overflow;        ///< fraction absorbed at z >= z_bins dz (not binned)
    /// A(r, z) per unit volume (mm^-3) [radial bin][z bin], r < r_max, z < z_bins dz; the
    /// absorption beyond either edge is in a_z_overflow and a_rz_r_overflow.
    std::vector<std::vector<Estimate>> a_rz;
    std::vector<Estimate> a_rz_r_overflow;  ///< [z bin] fraction absorbed at r >= r_max (no area)

    // By exit angle alpha outside (TallyOptions::alpha_bins; empty when off).
    std::vector<double> alpha_edges;  ///< alpha_bins + 1 edges (radians), [0, pi/2]
    std::vector<Estimate> rd_alpha;   ///< Rd(alpha) per sr (all radii)
    std::vector<Estimate> tt_alpha;   ///< Tt(alpha) per sr (all radii)
    /// [radial bin][alpha bin] per mm^2 per sr, r < r_max (the light beyond is in rd_alpha).
    std::vector<std::vector<Estimate>> rd_r_alpha, tt_r_alpha;
};

/// \brief Means and standard errors of everything in `tally`; the bins come from `config`,
/// whose tally layout must match (throws BadInput otherwise).
Results Summarize(const Tally& tally, const SimulationConfig& config);

/// \brief Mean and standard error of one cell.
Estimate CellEstimate(const Tally& tally, int cell);

}  // namespace sssval::mc
