#pragma once
// NVIDIA's FLIP image difference (docs/rendering.md#41-flip): LDR-FLIP (Andersson et al.,
// "FLIP: A Difference Evaluator for Alternating Images", HPG 2020) for display-referred images
// and HDR-FLIP (Andersson et al., "Visualizing Errors in Rendered High Dynamic Range Images",
// Eurographics 2021 short paper) for linear HDR images, which sssval's EXRs are. Written from
// the papers in double precision; checked against the reference implementation
// (tests/compare/test_flip.cpp says how its numbers were produced).
//
// Images here are linear RGB, 3 values per pixel, row-major from the top-left. A FLIP map has
// one value per pixel in [0, 1]: 0 where a viewer at the given pixels per degree sees no
// difference when flipping between the two images, 1 for the largest difference.

#include <cstddef>
#include <vector>

#include "core/errors.h"

namespace sssval {

/// \brief Pixels per degree of visual angle of a display: a viewer at distance_m from a monitor
///        width_m wide showing resolution_px pixels across, ppd = d (r / w) pi / 180.
double FlipPixelsPerDegree(double distance_m, double resolution_px, double width_m);

/// The papers' default: 0.7 m from a 0.7 m wide monitor of 3840 pixels across,
/// 3840 pi / 180 = 67.0206 ppd (the papers round it to 67.02).
inline constexpr double kFlipDefaultPpd = 0.7 * (3840.0 / 0.7) * (3.14159265358979323846 / 180.0);

/// \brief LDR-FLIP of two linear RGB images (values clamped to [0, 1] first: display-referred
///        content; an sRGB-encoded image is decoded to linear before).
/// \return width * height values in [0, 1]
/// \throw BadParameter "ppd" unless finite and > 0; BadInput for sizes that do not match
std::vector<double> LdrFlip(const std::vector<double>& reference, const std::vector<double>& test,
                            int width, int height, double ppd);

/// The exposures of HDR-FLIP, from the reference's luminance (docs/rendering.md#41-flip).
struct HdrFlipExposures {
    double start = 0.0, stop = 0.0;  ///< stops: the brightest / the median pixel maps to 0.85
    int count = 2;                   ///< max(2, ceil(stop - start)), evenly spaced, both ends in
    /// how the stop exposure was found: "median" (of every pixel's luminance), "median of the
    /// lit pixels" (more than half of the pixels are black), "black reference" (start = stop = 0)
    const char* stop_source = "median";
};

/// \brief The exposure range of HDR-FLIP for a linear RGB reference (negative values count as 0).
HdrFlipExposures HdrFlipExposureRange(const std::vector<double>& reference, int width, int height);

/// \brief The ACES filmic tone curve HDR-FLIP uses (Narkowicz's fit with the 0.6 pre-exposure
///        folded in), per channel: (a x^2 + b x) / (c x^2 + d x + e).
double FlipToneMap(double x);

struct HdrFlipResult {
    std::vector<double> error;     ///< per pixel: the maximum over the exposures' LDR-FLIP
    std::vector<double> exposure;  ///< per pixel: (k / (count - 1)) of the first maximising one
    HdrFlipExposures exposures;
};

/// \brief HDR-FLIP: per exposure c_k, both images scaled by 2^c_k, tone mapped, clamped to
///        [0, 1], and compared by LDR-FLIP; the per-pixel maximum over the exposures. Negative
///        values are taken as 0 (no display shows negative light). Rows run on up to `jobs`
///        threads (0 = all cores); the result does not depend on it.
/// \throw as LdrFlip
HdrFlipResult HdrFlip(const std::vector<double>& reference, const std::vector<double>& test,
                      int width, int height, double ppd, int jobs = 1);

/// Statistics of a FLIP map over a set of pixels.
struct FlipStats {
    std::size_t values = 0;                  ///< pixels; 0 = every other member undefined
    double mean = 0.0;                       ///< the paper's summary number
    double p50 = 0.0, p95 = 0.0, max = 0.0;  ///< nearest-rank percentiles and the maximum
};

/// \brief The statistics of map over the given pixel indices.
FlipStats FlipStatistics(const std::vector<double>& map, const std::vector<std::size_t>& pixels);

}  // namespace sssval
