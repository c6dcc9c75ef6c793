#pragma once
// The contributions of ONE photon to every tally cell, collected while it is traced and
// added to a Tally (with their squares) when it ends: the per-photon second moments of
// tally.h. A dense scratch array plus a list of the cells touched keeps the per-photon cost
// proportional to what the photon did, not to the number of bins; nothing is allocated per
// photon once the lists have grown to their working size.

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec3.h"
#include "mc/tally.h"

namespace sssval::mc {

/// Maps a radius to its bin of RadialBins (same edges as RadialBins::Edges()).
class RadialBinner {
  public:
    explicit RadialBinner(const RadialBins& bins);
    /// \brief Bin of radius r >= 0 (mm), or -1 when r >= r_max (overflow).
    int Bin(double r) const {
        if (!(r < r_max_)) return -1;
        int bin = log_ ? LogBin(r) : static_cast<int>(r * inv_width_);
        // The formula can be one bin off where r is within rounding of an edge; the edges
        // decide, so the binning is exactly the one RadialBins::Edges() describes.
        if (bin > bins_ - 1) bin = bins_ - 1;
        while (bin > 0 && r < edges_[bin]) --bin;
        while (bin < bins_ - 1 && r >= edges_[bin + 1]) ++bin;
        return bin;
    }

  private:
    int LogBin(double r) const;

    double r_max_, inv_width_ = 0.0, r_min_ = 0.0, inv_log_ratio_ = 0.0;
    int bins_;
    bool log_;
    std::vector<double> edges_;
};

/// Which part of the light an exit belongs to, by the photon's number of scattering events.
inline int ScatterClass(int scatters) {
    return scatters < 2 ? scatters : 2;
}

class PhotonRecord {
  public:
    /// \brief Scratch for photons tallied into tallies of `layout` with bins from `options`.
    PhotonRecord(const TallyLayout& layout, const TallyOptions& options);

    /// Weight reflected specularly at the first surface.
    void Specular(double w) { specular_ += w; }
    /// Absorbed weight in region `region` (accumulated by the caller per collision).
    double& Absorbed(int region) { return absorbed_[region]; }
    /// \brief Weight dw absorbed at `pos` (the A(z), A(r, z) tallies, TallyOptions::z_bins).
    /// The kernel calls it only when those tallies are on (TracePhoton's kAbsorptionAt), on
    /// top of Absorbed(region), which keeps the per-layer and total absorption.
    /// Called at every collision: the cell indices come from offsets fixed at construction
    /// (depth_base_, radial_depth_base_), not from TallyLayout's chain of section sizes.
    void AbsorbAt(const Vec3& pos, double dw) {
        const double fz = pos.z * inv_dz_;
        // z < 0 cannot happen inside flat layers; a mesh's z can be anything: clamp to 0.
        const int iz = fz < z_bins_ ? (fz > 0 ? static_cast<int>(fz) : 0) : z_bins_;
        const int bin = radial_.Bin(Radius(pos));
        const int ir = bin < 0 ? layout_.radial_bins : bin;
        Add(depth_base_ + iz, dw);                              // layout_.DepthIndex(iz)
        Add(radial_depth_base_ + ir * (z_bins_ + 1) + iz, dw);  // RadialDepthIndex(ir, iz)
    }
    /// Net weight created by roulette (+ survival boost, - termination).
    void RouletteGain(double dw) { roulette_ += dw; }
    /// Weight of a photon stopped by the step cap.
    void Lost(double w) { lost_ += w; }

    /// \brief A weight w leaving the medium.
    /// \param transmitted false: through the top (reflectance), true: the bottom
    /// \param pos exit point (mm); x, y are the lateral coordinates of the xy tally
    /// \param cos_exit cosine of the exit direction to the normal
    /// \param scatters scattering events so far \param path path length in the medium (mm)
    void Exit(bool transmitted, const Vec3& pos, double cos_exit, double w, int scatters,
              double path);

    /// \brief Bin exits by their Euclidean distance from `center` (curved geometry: distance
    /// from the entry point) instead of the lateral distance sqrt(x^2 + y^2) of flat layers.
    void MeasureRadiusFrom(const Vec3& center) {
        euclidean_ = true;
        center_ = center;
    }

    /// \brief Adds the photon to `tally` and clears the scratch for the next photon.
    void Finish(Tally& tally, std::uint64_t collisions);

  private:
    double Radius(const Vec3& pos) const {
        return euclidean_ ? Length(pos - center_) : std::sqrt(pos.x * pos.x + pos.y * pos.y);
    }
    // A cell is listed once per photon however often it is hit, so touched_ never needs more
    // than every cell (plus the one spare slot below); it grows out of line (GrowTouched), so
    // that the hot path holds no reallocation code (a push_back's kept AbsorbAt from being
    // inlined into the kernel).
    // Without a branch on "first hit of this cell": the cell is written into the next free
    // slot every time and counted only when its flag was clear, so the list is the same as
    // with the branch. On MCML's skin tallies about 40 % of a photon's deposits open a new
    // cell, in no pattern a predictor can learn; the mispredicted branch cost about as much
    // as the rest of the tallies (mc/README.md, "MCML's tallies").
    void Add(int cell, double v) {
        if (touched_count_ == static_cast<int>(touched_.size())) GrowTouched();
        touched_[static_cast<std::size_t>(touched_count_)] = cell;
        const int seen = flag_[cell];
        flag_[cell] = 1;
        touched_count_ += 1 - seen;
        x_[cell] += v;
    }

    TallyLayout layout_;
    RadialBinner radial_;
    TallyOptions options_;
    double inv_angle_width_ = 0.0, inv_xy_width_ = 0.0, inv_path_width_ = 0.0;
    double inv_dz_ = 0.0, inv_alpha_width_ = 0.0;
    int z_bins_ = 0, depth_base_ = 0, radial_depth_base_ = 0;  // AbsorbAt's cells
    std::vector<double> x_;
    std::vector<unsigned char> flag_;
    void GrowTouched();
    std::vector<int> touched_;  ///< at most Cells() + 1 entries, the first touched_count_ in use
    int touched_count_ = 0;
    std::vector<double> absorbed_;
    double specular_ = 0.0, roulette_ = 0.0, lost_ = 0.0;
    bool euclidean_ = false;
    Vec3 center_;
};

}  // namespace sssval::mc
