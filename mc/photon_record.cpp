#include "mc/photon_record.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sssval::mc {

RadialBinner::RadialBinner(const RadialBins& bins)
    : r_max_(bins.r_max), bins_(bins.bins), log_(bins.log_spacing), edges_(bins.Edges()) {
    if (!log_) {
        inv_width_ = bins.bins / bins.r_max;
    } else {
        r_min_ = edges_[1];
        inv_log_ratio_ = (bins.bins - 1) / std::log(bins.r_max / r_min_);
    }
}

int RadialBinner::LogBin(double r) const {
    if (r < r_min_) return 0;
    return std::clamp(1 + static_cast<int>(std::log(r / r_min_) * inv_log_ratio_), 1, bins_ - 1);
}

PhotonRecord::PhotonRecord(const TallyLayout& layout, const TallyOptions& options)
    : layout_(layout),
      radial_(options.radial),
      options_(options),
      x_(static_cast<std::size_t>(layout.Cells()), 0.0),
      flag_(static_cast<std::size_t>(layout.Cells()), 0),
      touched_(static_cast<std::size_t>(std::min(layout.Cells(), 256)), 0),
      absorbed_(static_cast<std::size_t>(layout.layers), 0.0) {
    if (options.angle_bins > 0) inv_angle_width_ = options.angle_bins / (0.5 * std::numbers::pi);
    if (options.xy_bins > 0) inv_xy_width_ = options.xy_bins / (2.0 * options.xy_half_width);
    if (options.path_bins > 0) inv_path_width_ = options.path_bins / options.path_max;
    if (options.z_bins > 0) {
        inv_dz_ = 1.0 / options.dz;
        z_bins_ = layout.z_bins;
        depth_base_ = layout.DepthIndex(0);
        radial_depth_base_ = layout.RadialDepthIndex(0, 0);
    }
    // MCML's da = pi / (2 na) [Wang1995, mcmlio.c ReadNzNrNa]; ia = floor(alpha / da).
    if (options.alpha_bins > 0) inv_alpha_width_ = options.alpha_bins / (0.5 * std::numbers::pi);
}

[[gnu::noinline]] void PhotonRecord::GrowTouched() {
    // Called only when every slot is in use, so touched_count_ <= Cells() cells are listed;
    // Add writes one slot past the listed cells, hence up to Cells() + 1 slots. Doubling keeps
    // the growth rare.
    const std::size_t cells = x_.size();
    touched_.resize(std::min(cells + 1, std::max<std::size_t>(2 * touched_.size(), 1)));
}

void PhotonRecord::Exit(bool transmitted, const Vec3& pos, double cos_exit, double w, int scatters,
                        double path) {
    const int part = ScatterClass(scatters);  // 0 unscattered, 1 single, 2 multiple
    const double x = pos.x, y = pos.y;
    const int bin = radial_.Bin(Radius(pos));
    if (layout_.alpha_bins > 0) {
        // The exit angle outside, binned as MCML's RecordR / RecordT do (the last bin also
        // takes alpha = pi/2 exactly); r beyond r_max goes to the overflow row.
        const double alpha = std::acos(std::clamp(cos_exit, 0.0, 1.0));
        const int ia = std::min(static_cast<int>(alpha * inv_alpha_width_), layout_.alpha_bins - 1);
        Add(layout_.AlphaIndex(transmitted, ia), w);
        Add(layout_.RadialAlphaIndex(transmitted, bin < 0 ? layout_.radial_bins : bin, ia), w);
    }
    if (transmitted) {
        Add(kTtTotal, w);
        Add(kTtUnscattered + part, w);
        if (bin < 0) {
            Add(kTtOverflow, w);
            return;
        }
        Add(layout_.ArrayIndex(kTtR, bin), w);
        if (part == 1) Add(layout_.ArrayIndex(kTtSingleR, bin), w);
        if (part == 2) Add(layout_.ArrayIndex(kTtMultipleR, bin), w);
        return;
    }
    Add(kRdTotal, w);
    Add(kRdUnscattered + part, w);
    if (bin < 0) {
        Add(kRdOverflow, w);
    } else {
        Add(layout_.ArrayIndex(kRdR, bin), w);
        if (part == 1) Add(layout_.ArrayIndex(kRdSingleR, bin), w);
        if (part == 2) Add(layout_.ArrayIndex(kRdMultipleR, bin), w);
        if (layout_.angle_bins > 0) {
            const double theta = std::acos(std::clamp(cos_exit, 0.0, 1.0));
            const int a =
                std::min(static_cast<int>(theta * inv_angle_width_), layout_.angle_bins - 1);
            Add(layout_.AngleIndex(bin, a), w);
        }
    }
    if (layout_.xy_bins > 0) {
        const double fx = (x + options_.xy_half_width) * inv_xy_width_;
        const double fy = (y + options_.xy_half_width) * inv_xy_width_;
        if (fx >= 0 && fy >= 0 && fx < layout_.xy_bins && fy < layout_.xy_bins) {
            const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
            Add(layout_.XyIndex(ix, iy), w);
            if (layout_.xy_multiple && part == 2) Add(layout_.XyMultipleIndex(ix, iy), w);
        }
    }
    if (layout_.path_bins > 0) {
        const double f = path * inv_path_width_;
        if (f < layout_.path_bins) Add(layout_.PathIndex(static_cast<int>(f)), w);
    }
}

void PhotonRecord::Finish(Tally& tally, std::uint64_t collisions) {
    double absorbed = 0.0;
    for (int region = 0; region < layout_.layers; ++region) {
        double& a = absorbed_[static_cast<std::size_t>(region)];
        if (a != 0.0) {
            Add(layout_.AbsorbedIndex(region), a);
            absorbed += a;
            a = 0.0;
        }
    }
    if (absorbed != 0.0) Add(kAbsorbedTotal, absorbed);
    if (specular_ != 0.0) Add(kRSpecular, specular_);
    if (roulette_ != 0.0) Add(kRouletteGain, roulette_);
    if (lost_ != 0.0) Add(kLost, lost_);
    specular_ = roulette_ = lost_ = 0.0;

    tally.AddPhoton(x_.data(), touched_.data(), touched_count_, collisions);
    for (int k = 0; k < touched_count_; ++k) {
        const auto cell = static_cast<std::size_t>(touched_[static_cast<std::size_t>(k)]);
        x_[cell] = 0.0;
        flag_[cell] = 0;
    }
    touched_count_ = 0;
}

}  // namespace sssval::mc
