#include "mc/results.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/errors.h"

namespace sssval::mc {

Estimate CellEstimate(const Tally& tally, int cell) {
    const std::uint64_t photons = tally.photons();
    if (photons == 0) return {};
    const CellSums& sums = tally.Cell(cell);
    const double n = static_cast<double>(photons);
    const double mean = sums.Sum() / n;
    if (photons < 2) return {mean, std::abs(mean)};  // no spread from one photon: 100 % error
    // s^2 / N = (N sum x^2 - (sum x)^2) / (N^2 (N - 1)), numerator exact in integers (tally.h).
    const double numerator = sums.ScaledVarianceNumerator(photons) * 0x1p-120;
    return {mean, std::sqrt(numerator / (n * n * (n - 1.0)))};
}

namespace {

Estimate Scaled(const Estimate& e, double factor) {
    return {e.mean * factor, e.std_error * factor};
}

}  // namespace

Results Summarize(const Tally& tally, const SimulationConfig& config) {
    const TallyOptions& options = config.tallies;
    const int layers = static_cast<int>(config.stack.layers.size());
    const TallyLayout& layout = tally.layout();
    if (!(layout == LayoutFor(options, layers)))
        throw BadInput("Summarize: the tally's layout does not match the configuration");

    Results r;
    r.photons = tally.photons();
    r.events = tally.events();
    auto scalar = [&](ScalarCell cell) { return CellEstimate(tally, layout.ScalarIndex(cell)); };
    r.rd_total = scalar(kRdTotal);
    r.rd_unscattered = scalar(kRdUnscattered);
    r.rd_single = scalar(kRdSingle);
    r.rd_multiple = scalar(kRdMultiple);
    r.rd_overflow = scalar(kRdOverflow);
    r.tt_total = scalar(kTtTotal);
    r.tt_unscattered = scalar(kTtUnscattered);
    r.tt_single = scalar(kTtSingle);
    r.tt_multiple = scalar(kTtMultiple);
    r.tt_overflow = scalar(kTtOverflow);
    r.r_specular = scalar(kRSpecular);
    r.absorbed = scalar(kAbsorbedTotal);
    r.roulette_gain = scalar(kRouletteGain);
    r.lost = scalar(kLost);
    for (int i = 0; i < layers; ++i)
        r.absorbed_per_layer.push_back(CellEstimate(tally, layout.AbsorbedIndex(i)));

    const std::vector<double> edges = options.radial.Edges();
    const int bins = options.radial.bins;
    for (int b = 0; b < bins; ++b) {
        const double lo = edges[b], hi = edges[b + 1];
        r.r_lo.push_back(lo);
        r.r_hi.push_back(hi);
        const bool log_bin = options.radial.log_spacing && b > 0;
        r.r_mid.push_back(log_bin ? std::sqrt(lo * hi) : 0.5 * (lo + hi));
        const double per_area = 1.0 / (std::numbers::pi * (hi - lo) * (hi + lo));
        auto binned = [&](ArrayCell array) {
            return Scaled(CellEstimate(tally, layout.ArrayIndex(array, b)), per_area);
        };
        r.rd.push_back(binned(kRdR));
        r.rd_single_r.push_back(binned(kRdSingleR));
        r.rd_multiple_r.push_back(binned(kRdMultipleR));
        r.tt.push_back(binned(kTtR));
        r.tt_single_r.push_back(binned(kTtSingleR));
        r.tt_multiple_r.push_back(binned(kTtMultipleR));
        if (options.angle_bins > 0) {
            std::vector<Estimate> row;
            for (int a = 0; a < options.angle_bins; ++a) {
                const double t_lo = 0.5 * std::numbers::pi * a / options.angle_bins;
                const double t_hi = 0.5 * std::numbers::pi * (a + 1) / options.angle_bins;
                const double solid_angle =
                    2.0 * std::numbers::pi * (std::cos(t_lo) - std::cos(t_hi));
                row.push_back(
                    Scaled(CellEstimate(tally, layout.AngleIndex(b, a)), per_area / solid_angle));
            }
            r.rd_angle.push_back(std::move(row));
        }
    }
    for (int a = 0; a < options.angle_bins; ++a) {
        r.theta_lo.push_back(0.5 * std::numbers::pi * a / options.angle_bins);
        r.theta_hi.push_back(0.5 * std::numbers::pi * (a + 1) / options.angle_bins);
    }
    if (options.xy_bins > 0) {
        const double width = 2.0 * options.xy_half_width / options.xy_bins;
        for (int i = 0; i <= options.xy_bins; ++i)
            r.xy_edges.push_back(-options.xy_half_width + width * i);
        for (int iy = 0; iy < options.xy_bins; ++iy) {
            std::vector<Estimate> row;
            for (int ix = 0; ix < options.xy_bins; ++ix)
                row.push_back(
                    Scaled(CellEstimate(tally, layout.XyIndex(ix, iy)), 1.0 / (width * width)));
            r.rd_xy.push_back(std::move(row));
        }
        if (layout.xy_multiple)
            for (int iy = 0; iy < options.xy_bins; ++iy) {
                std::vector<Estimate> row;
                for (int ix = 0; ix < options.xy_bins; ++ix)
                    row.push_back(Scaled(CellEstimate(tally, layout.XyMultipleIndex(ix, iy)),
                                         1.0 / (width * width)));
                r.rd_xy_multiple.push_back(std::move(row));
            }
    }
    if (options.path_bins > 0) {
        const double width = options.path_max / options.path_bins;
        for (int i = 0; i <= options.path_bins; ++i) r.path_edges.push_back(width * i);
        for (int i = 0; i < options.path_bins; ++i)
            r.rd_path.push_back(Scaled(CellEstimate(tally, layout.PathIndex(i)), 1.0 / width));
    }
    if (options.z_bins > 0) {
        const int nz = options.z_bins;
        for (int i = 0; i <= nz; ++i) r.z_edges.push_back(options.dz * i);
        for (int iz = 0; iz < nz; ++iz)
            r.a_z.push_back(Scaled(CellEstimate(tally, layout.DepthIndex(iz)), 1.0 / options.dz));
        r.a_z_overflow = CellEstimate(tally, layout.DepthIndex(nz));
        for (int b = 0; b < bins; ++b) {
            // Annulus volume pi (r_hi^2 - r_lo^2) dz: exact for any bin edges.
            const double per_volume = 1.0 / (std::numbers::pi * (edges[b + 1] - edges[b]) *
                                             (edges[b + 1] + edges[b]) * options.dz);
            std::vector<Estimate> row;
            for (int iz = 0; iz < nz; ++iz)
                row.push_back(
                    Scaled(CellEstimate(tally, layout.RadialDepthIndex(b, iz)), per_volume));
            r.a_rz.push_back(std::move(row));
        }
        for (int iz = 0; iz < nz; ++iz)
            r.a_rz_r_overflow.push_back(CellEstimate(tally, layout.RadialDepthIndex(bins, iz)));
    }
    if (options.alpha_bins > 0) {
        const int na = options.alpha_bins;
        std::vector<double> per_sr;
        for (int i = 0; i <= na; ++i) r.alpha_edges.push_back(0.5 * std::numbers::pi * i / na);
        r.alpha_edges[na] = 0.5 * std::numbers::pi;
        for (int ia = 0; ia < na; ++ia)  // exact solid angle of the cone shell
            per_sr.push_back(1.0 /
                             (2.0 * std::numbers::pi *
                              (std::cos(r.alpha_edges[ia]) - std::cos(r.alpha_edges[ia + 1]))));
        for (int ia = 0; ia < na; ++ia) {
            r.rd_alpha.push_back(
                Scaled(CellEstimate(tally, layout.AlphaIndex(false, ia)), per_sr[ia]));
            r.tt_alpha.push_back(
                Scaled(CellEstimate(tally, layout.AlphaIndex(true, ia)), per_sr[ia]));
        }
        for (int b = 0; b < bins; ++b) {
            const double per_area =
                1.0 / (std::numbers::pi * (edges[b + 1] - edges[b]) * (edges[b + 1] + edges[b]));
            std::vector<Estimate> rd_row, tt_row;
            for (int ia = 0; ia < na; ++ia) {
                rd_row.push_back(Scaled(CellEstimate(tally, layout.RadialAlphaIndex(false, b, ia)),
                                        per_area * per_sr[ia]));
                tt_row.push_back(Scaled(CellEstimate(tally, layout.RadialAlphaIndex(true, b, ia)),
                                        per_area * per_sr[ia]));
            }
            r.rd_r_alpha.push_back(std::move(rd_row));
            r.tt_r_alpha.push_back(std::move(tt_row));
        }
    }
    return r;
}

}  // namespace sssval::mc
