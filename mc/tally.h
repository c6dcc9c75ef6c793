#pragma once
// Tallies: exact, mergeable sums of per-photon contributions and of their squares.
//
// Every tallied quantity is a "cell". While a photon is traced, its contributions to each
// cell are added up in double (PhotonRecord); when the photon ends, that per-photon total x
// is rounded to a fixed-point integer k = round(x * 2^60) (resolution 8.7e-19) and k and k^2
// are added to the cell's integer accumulators (128 and 192 bits). The standard error of a
// cell's mean is the per-photon sample standard deviation over sqrt(N) (results.h): the
// "per-photon second moment" method, with no batches and no batch size to choose.
//
// Integer addition is exact, associative and commutative, so merging is exact: the tally of
// a set of photons is bitwise the same for any split into chunks, threads, processes or
// resumed runs, in any merge order; and the variance N sum k^2 - (sum k)^2 is computed
// exactly too (it is exactly 0 for a deterministic quantity). A photon's total in one cell is
// normally below 1, but Russian roulette can boost a long-lived photon again and again, so
// rare totals of several units occur with aggressive roulette; the accumulators (192 and 320
// bits) are exact for |x| < 2^40 per photon and 2^63 photons, and larger totals (physically
// impossible) are rejected with std::logic_error.

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <vector>

#include "core/errors.h"

namespace sssval {
class ProcessGroup;
}

namespace sssval::mc {

/// Radial bins of Rd(r) and T(r). Linear: edges i * r_max / bins. Logarithmic: [0, r_min),
/// then bins - 1 bins with log-spaced edges from r_min to r_max. Light beyond r_max goes to
/// the overflow cell, never into the last bin.
struct RadialBins {
    double r_max = 10.0;  ///< mm, finite, > 0
    int bins = 200;       ///< >= 1 (>= 2 for log spacing)
    bool log_spacing = false;
    double r_min = 0.0;  ///< mm, first log edge, in (0, r_max); 0 = r_max * 1e-3 (log only)

    /// The bins + 1 edges (mm), edges[0] = 0, edges[bins] = r_max.
    std::vector<double> Edges() const;
};

/// Optional tallies, each off when its bin count is 0.
struct TallyOptions {
    RadialBins radial;
    /// Rd(r, theta_exit): the radial bins times `angle_bins` uniform bins of the exit polar
    /// angle theta in [0, pi/2] in the medium above; per unit area and unit solid angle.
    int angle_bins = 0;
    /// Rd(x, y) on the square [-xy_half_width, xy_half_width]^2 in xy_bins^2 cells (mm^-2);
    /// light outside the square is not binned (the radial overflow reports it).
    int xy_bins = 0;
    double xy_half_width = 0.0;  ///< mm, > 0 when xy_bins > 0
    /// A second Rd(x, y) map of the multiply scattered light only (two or more scattering
    /// events), on the same cells: what a diffusion model of LightPart::kMultiple describes
    /// (docs/rendering.md#like-for-like-pairs). Off by default: it doubles the map's cells.
    bool xy_multiple = false;
    /// Reflectance by total path length travelled inside the medium (mm): path_bins uniform
    /// bins on [0, path_max] (per mm of path; divide by c/n for time); beyond path_max is not
    /// binned.
    int path_bins = 0;
    double path_max = 0.0;  ///< mm, > 0 when path_bins > 0
    /// Absorption by depth A(z) and by radius and depth A(r, z) (MCML's A_z, A_rz): z_bins
    /// bins of width dz from the top surface, plus one overflow bin for z >= z_bins * dz; A(r, z)
    /// uses the radial bins plus one overflow row for r >= r_max. The weighted estimator
    /// tallies each collision's deposit w (1 - albedo) where it happens, the analog one the
    /// absorbed photon's position, so the bins sum to A exactly (up to double rounding).
    int z_bins = 0;
    double dz = 0.0;  ///< mm, > 0 when z_bins > 0
    /// Rd and Tt by exit angle alpha (MCML's Rd_a, Tt_a, Rd_ra, Tt_ra): alpha_bins uniform
    /// bins of the polar angle of the exit direction outside, alpha in [0, pi/2] (MCML's da =
    /// pi / (2 na)); the (r, alpha) arrays have one overflow row for r >= r_max.
    int alpha_bins = 0;

    /// \brief Throws BadInput naming "tallies.radial.bins" and so on.
    void Validate() const;
};

/// Exact moments of one cell: sum of k and sum of k^2 over photons, k = round(x * 2^60).
/// One cache line each (64 bytes, aligned): a photon's update of a cell touches one line.
struct alignas(64) CellSums {
    std::uint64_t s1[3] = {0, 0, 0};        ///< sum of k, signed 192-bit two's complement
    std::uint64_t s2[5] = {0, 0, 0, 0, 0};  ///< sum of k^2, unsigned 320-bit (little-endian)

    static constexpr double kScale = 0x1p60;            ///< integer units per 1.0
    static constexpr double kMaxContribution = 0x1p40;  ///< |x| bound (1.1e12)
    /// \brief Adds one photon's contribution x, |x| < 2^40 (rounded half away from zero).
    void Add(double x);
    void Add(const CellSums& other);
    /// Sum of the contributions (double, rounded once from the exact integer).
    double Sum() const;
    /// \brief Exact N sum k^2 - (sum k)^2 in units of 2^-120, as a double (>= 0).
    double ScaledVarianceNumerator(std::uint64_t n) const;
    bool operator==(const CellSums&) const = default;
};

/// Scalar cells (per-photon dimensionless weights).
enum ScalarCell : int {
    kRdUnscattered,  ///< reflected without any scattering (below the first surface)
    kRdSingle,       ///< reflected after exactly one scattering event
    kRdMultiple,     ///< reflected after two or more
    kRdTotal,        ///< all diffuse reflectance (excludes R_specular)
    kRdOverflow,     ///< reflected beyond r_max
    kTtUnscattered,  ///< transmitted without scattering (ballistic)
    kTtSingle,
    kTtMultiple,
    kTtTotal,
    kTtOverflow,
    kRSpecular,  ///< first-surface specular reflection
    kAbsorbedTotal,
    kRouletteGain,  ///< weight created (+) or destroyed (-) by Russian roulette; mean 0
    kLost,          ///< weight of photons stopped by the step cap (max_steps)
    kScalarCells,
};

/// Binned arrays (per-photon weight in the bin).
enum ArrayCell : int {
    kRdR,
    kRdSingleR,
    kRdMultipleR,
    kTtR,
    kTtSingleR,
    kTtMultipleR,
    kArrayCells
};

/// Which cells a tally holds: the scalar cells, absorption per layer, the radial arrays, then
/// the optional arrays.
struct TallyLayout {
    int layers = 1;
    int radial_bins = 0;
    int angle_bins = 0;
    int xy_bins = 0;
    bool xy_multiple = false;  ///< a second xy map, of the multiply scattered light
    int path_bins = 0;
    int z_bins = 0;      ///< A(z): z_bins + 1 cells (the last is z overflow)
    int alpha_bins = 0;  ///< Rd(alpha), Tt(alpha), Rd(r, alpha), Tt(r, alpha)

    bool operator==(const TallyLayout&) const = default;

    int ScalarIndex(ScalarCell cell) const { return cell; }
    int AbsorbedIndex(int layer) const { return kScalarCells + layer; }
    int ArrayIndex(ArrayCell array, int bin) const {
        return kScalarCells + layers + array * radial_bins + bin;
    }
    int AngleIndex(int radial_bin, int angle_bin) const {
        return ArrayEnd() + radial_bin * angle_bins + angle_bin;
    }
    int XyIndex(int ix, int iy) const { return AngleEnd() + iy * xy_bins + ix; }
    /// The multiply-scattered map's cell (xy_multiple only).
    int XyMultipleIndex(int ix, int iy) const {
        return AngleEnd() + xy_bins * xy_bins + iy * xy_bins + ix;
    }
    int PathIndex(int bin) const { return XyEnd() + bin; }
    /// iz in [0, z_bins]; z_bins is the overflow bin.
    int DepthIndex(int iz) const { return PathEnd() + iz; }
    /// ir in [0, radial_bins] (radial_bins: r >= r_max), iz in [0, z_bins].
    int RadialDepthIndex(int ir, int iz) const { return DepthEnd() + ir * (z_bins + 1) + iz; }
    /// transmitted: Tt, else Rd; ia in [0, alpha_bins).
    int AlphaIndex(bool transmitted, int ia) const {
        return RadialDepthEnd() + (transmitted ? alpha_bins : 0) + ia;
    }
    /// ir in [0, radial_bins] (radial_bins: r >= r_max), ia in [0, alpha_bins).
    int RadialAlphaIndex(bool transmitted, int ir, int ia) const {
        return AlphaEnd() + (transmitted ? (radial_bins + 1) * alpha_bins : 0) + ir * alpha_bins +
               ia;
    }
    int Cells() const { return AlphaEnd() + 2 * (radial_bins + 1) * alpha_bins; }

  private:
    int ArrayEnd() const { return kScalarCells + layers + kArrayCells * radial_bins; }
    int AngleEnd() const { return ArrayEnd() + radial_bins * angle_bins; }
    int XyEnd() const { return AngleEnd() + (xy_multiple ? 2 : 1) * xy_bins * xy_bins; }
    int PathEnd() const { return XyEnd() + path_bins; }
    int DepthEnd() const { return PathEnd() + (z_bins > 0 ? z_bins + 1 : 0); }
    int RadialDepthEnd() const {
        return DepthEnd() + (z_bins > 0 ? (radial_bins + 1) * (z_bins + 1) : 0);
    }
    int AlphaEnd() const { return RadialDepthEnd() + 2 * alpha_bins; }
};

class Tally {
  public:
    Tally() = default;
    explicit Tally(const TallyLayout& layout);

    const TallyLayout& layout() const { return layout_; }
    std::uint64_t photons() const { return photons_; }
    std::uint64_t events() const { return events_; }  ///< collisions (interaction steps)

    /// \brief Adds another tally (exact). Throws BadInput if layouts differ.
    void Merge(const Tally& other);

    /// \brief Lossless JSON (accumulators as hex strings), for checkpoints.
    nlohmann::json ToJson() const;
    /// \brief Inverse of ToJson; throws BadInput naming the bad key.
    static Tally FromJson(const nlohmann::json& json);

    bool operator==(const Tally&) const = default;  ///< bitwise equality

    const CellSums& Cell(int cell) const { return cells_[static_cast<std::size_t>(cell)]; }

    /// \brief Adds one finished photon: x[cell] for each cell in `touched`.
    void AddPhoton(const double* x, const int* touched, int touched_count,
                   std::uint64_t collisions);

  private:
    // Sums every accumulator over processes (mc/tally_reduce.h), whatever cells the layout has.
    friend void SumTallyOverProcesses(Tally& tally, const ProcessGroup& group,
                                      std::span<std::uint64_t> also);

    TallyLayout layout_;
    std::uint64_t photons_ = 0;
    std::uint64_t events_ = 0;
    std::vector<CellSums> cells_;
};

/// \brief The layout of the tallies a configuration asks for.
TallyLayout LayoutFor(const TallyOptions& options, int layers);

}  // namespace sssval::mc
