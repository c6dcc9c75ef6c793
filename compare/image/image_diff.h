#pragma once
// Error metrics between a reference image and a test image, layer by layer (issue 10 section 1,
// docs/rendering.md#4-error-maps): the library behind `sssval imgdiff` and `sssval
// validate-render`.
//
// For a pair (reference layer r, test layer t, or a sum of test layers) over a set of pixels P
// (the crop, and the crop inside the mask), per channel c in {r, g, b}, for the Rec.709
// luminance Y = 0.2126 R + 0.7152 G + 0.0722 B (ITU-R BT.709 on linear values), and for "rgb"
// (the three channels pooled, 3 |P| values), with d = t - r:
//   mean_reference, mean_test          means over P;
//   bias_percent = 100 (mean_test - mean_reference) / mean_reference   (absent when it is 0);
//   mae   = mean |d|;            rmse  = sqrt(mean d^2);
//   relmse = mean d^2 / (r^2 + eps)              (eps default 1e-2, printed with every number);
//   mrse   = mean d^2 / (r + 0.01)^2             (pbrt's MRSE; its fixed 0.01, not eps);
//   smape  = mean |d| / (|t| + |r| + 0.01);  mape = mean |d| / (|r| + eps);
//   relative error e = d / (|r| + eps) per value: p50, p95, p99 and max of |e|
//   (nearest-rank percentiles: the value of rank ceil(p n / 100) of the n sorted |e|).
// With standard errors (the reference's "<aov>_stderr", the test's when it has them; 0 when
// not): z = d / sqrt(s_t^2 + s_r^2) per value; values with s_t = s_r = 0 have no z and are
// counted separately (equal or different), never as NaN and never in the fractions below.
// The Sidak-corrected acceptance test (Mitsuba 3's render tests): per-image alpha (default
// 0.01) over the N values with a z, per-value alpha_p = 1 - (1 - alpha)^(1/N), a value accepts
// when |z| <= z_c = Phi^-1(1 - alpha_p / 2), and the pair passes when at least 99.75 % of the
// values accept. Why this rule and not "no value beyond z_c": the strict rule fails on one
// firefly or one pixel whose standard error is itself badly estimated at a finite sample
// count, which a correct render has; the 99.75 % rule keeps the false-failure rate below alpha
// for N >= 400 (it needs ceil(0.0025 N) rejections, each of probability alpha_p ~ alpha / N)
// while a bias of a few standard errors rejects most values. Both outcomes are reported.
// The correction assumes independent values; for correlated Gaussian z (the channels of one
// pixel, pooled in "rgb") Sidak's inequality (Sidak 1967) makes the two-sided test
// conservative, not wrong.
// Two noisy images (issue 22 section 2; Welch's t-test per pixel as in Jung, Hanika &
// Dachsbacher, "Detecting Bias in Monte Carlo Renderers using Welch's t-test", JCGT 9(2), 2020):
// when a side's standard errors are themselves estimates with nu degrees of freedom
// (options reference_dof / test_dof: spp - 1 for an MC render's per-sample variance, N - 1 for
// the spread of N renders with different seeds), the same statistic t = (t - r) /
// sqrt(s_t^2 + s_r^2) is Welch's t, and a value accepts when its two-sided Student-t p-value
// P(|T_nu| > |t|) >= alpha_p (compare/student_t.h), with nu = min(nu_r, nu_t) over the sides
// whose standard error is > 0 at that value. That dof is the conservative one of the
// Behrens-Fisher problem (Mickey & Brown, Ann. Math. Statist. 37, 1966: the tail of Welch's t is
// bounded by that of t with min(n1, n2) - 1 dof for every variance ratio). The
// Welch-Satterthwaite dof is NOT used per value: estimated from the two sample variances it is
// large exactly when a chance-small variance estimate makes t too large, and measured on a
// correct copy (reference 64 spp, theirs 2 renders, tests/compare/test_image_diff_ztest.cpp) it
// rejected 0.27 % of the values at alpha_p = 8e-7, failing the pass rule; with the min dof none.
// The price: with N = 2 renders (1 dof) the per-value test only sees gross errors; the region
// bias below sees small ones. A side without a dof is exact (infinite), and with both exact
// this is the normal test above. Same Sidak correction, same pass rule; the family-wise
// false-failure rate is at most alpha when both variance estimates are right (independent,
// Gaussian means).
// The bias of the mean over regions (issue 22 section 2): a bias too small for any single
// pixel is visible in the mean over many. Per pair, R, G, B pooled, over each region R of the
// crop's pixels: "mask" (without a mask: "all"), and with a mask its "edge" band (mask pixels
// within kEdgeBandPixels, Chebyshev, of a pixel outside the mask; the crop's border does not
// count as outside) and "interior" (the rest), and each row "row_Y" (Y in crop coordinates)
// with at least one pixel of the mask (of the crop).
//   A = sum over the pixels p of R of sum_c t_pc, B = the same of r;
//   bias = A / B - 1 (the ratio of the means, test / reference, minus 1);
//   Var A = sum_p (sum_c s_t,pc)^2 (pixels independent; the channels of a pixel taken as fully
//   correlated, the bound the luminance uses), Var B likewise, and by the delta method
//   se^2 = Var A / B^2 + A^2 Var B / B^4, with the Welch-Satterthwaite dof of that sum of
//   per-pixel variance terms (each with the dof of its side).
// The family of tested regions (at least kMinRegionPixels pixels, bias defined, se > 0) is
// Sidak-corrected like the pixels:
// alpha_region = 1 - (1 - region_alpha)^(1/m) over the m tested regions; a region rejects when
// |bias| > k se with k = t_{1 - alpha_region / 2}(dof), and the test passes when none rejects
// (false-failure rate <= region_alpha: the regions overlap, and Sidak's inequality makes the
// correction conservative for correlated two-sided Gaussian tests). Reported per region: the
// smallest bias the test detects with 90 % probability, (k + z_0.9) se, z_0.9 = 1.2816.
//
// The reference's noise floor: when the reference has layers "<aov>_half0" and "<aov>_half1"
// (two independent half-sample estimates), the same metrics of half1 against half0. A perfect
// test against the full reference would score about a quarter of the halves' relmse (the
// difference of two halves has 4 times the variance of the full estimate).

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compare/image/flip.h"
#include "core/errors.h"
#include "render/exr_io.h"
#include "render/image.h"

namespace sssval {

/// A reference layer and the test layers whose sum is compared with it ("subsurface=sss+single").
struct ImageLayerPair {
    std::string reference;          ///< a layer of the reference image
    std::vector<std::string> test;  ///< layers of the test image, summed; not empty
    /// \brief "reference" when test == {reference}, else "reference=a+b" (file names use
    ///        PairFileName).
    std::string Label() const;
};

/// \brief Parses "--layers": "beauty" (the same layer in both), "ref=a+b" (a sum of test
///        layers), comma-separated.
/// \throw BadParameter "layers", "'TEXT': reason" for an empty or malformed list or a
///        name that is not a valid layer name
std::vector<ImageLayerPair> ParseImageLayerPairs(std::string_view text);

/// A pixel rectangle [x0, x1) x [y0, y1), top-left origin.
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int Width() const { return x1 - x0; }
    int Height() const { return y1 - y0; }
};

/// \brief Parses "--crop x0,y0,x1,y1" (integers, half-open); checked against the image size by
///        DiffImages.
/// \throw BadParameter "crop", "'TEXT': reason"
PixelRect ParseCrop(std::string_view text);

struct ImageDiffOptions {
    /// Pairs to compare; empty = every layer both images have that is an estimate in the
    /// reference (has "_stderr"; all common layers when the reference has no estimate),
    /// except the "_half0"/"_half1" layers of the noise floor.
    std::vector<ImageLayerPair> pairs;
    std::optional<std::string> mask;  ///< a reference layer; a pixel with any channel != 0 is in
    std::optional<PixelRect> crop;    ///< default: the whole image
    double eps = 1e-2;                ///< of relmse, mape and the relative error; > 0
    double alpha = 0.01;              ///< per-image significance of the Sidak test, in (0, 1)
    double min_accepted_fraction = 0.9975;  ///< Mitsuba 3's pass rule, in (0, 1]
    /// Degrees of freedom of the reference's / the test's standard errors (> 0): the
    /// per-pixel sample count minus 1 (spp - 1 for an MC render, N - 1 for the spread of N
    /// renders); absent = exact (the normal z test). Any present: Welch's t-test per value.
    std::optional<double> reference_dof, test_dof;
    double region_alpha = 0.01;  ///< family-wise significance of the region bias, in (0, 1)
    /// HDR-FLIP of every pair's RGB over the crop (compare/image/flip.h), at flip_ppd pixels
    /// per degree (finite, > 0); off by default (it costs a filtered LDR-FLIP per exposure).
    bool flip = false;
    double flip_ppd = kFlipDefaultPpd;
};

/// Width of the edge band of a mask, in pixels (Chebyshev distance to the nearest pixel outside).
inline constexpr int kEdgeBandPixels = 2;

/// \brief Per pixel of a width x height grid (row-major): 1 for a pixel of the mask within
///        kEdgeBandPixels (Chebyshev) of a pixel outside it. Pixels beyond the grid do not
///        count as outside: an object may fill the frame.
std::vector<char> EdgeBand(const std::vector<char>& mask, int width, int height);

/// Fewest pixels of a tested region: over fewer, a sum of a few variance estimates of 1 or 2
/// dof each is itself too uncertain for its Welch-Satterthwaite dof (a region with fewer pixels
/// is reported, not tested).
inline constexpr std::size_t kMinRegionPixels = 8;

/// The bias of the mean over one region (definitions in the file comment).
struct RegionBias {
    std::string region;  ///< "mask" ("all" without a mask), "edge", "interior", "row_Y"
    std::size_t pixels = 0;
    double mean_reference = 0.0, mean_test = 0.0;  ///< per value, R, G, B pooled
    std::optional<double> bias;  ///< mean_test / mean_reference - 1; absent: no pixel or B = 0
    double std_error = 0.0;      ///< of bias; 0 without standard errors
    double dof = 0.0;            ///< Welch-Satterthwaite; infinity = exact (not in the files)
    bool tested = false;         ///< >= kMinRegionPixels pixels, bias defined, std_error > 0
    double threshold = 0.0;      ///< k: rejects when |bias| > k std_error (tested only)
    bool rejected = false;
    double detectable_bias = 0.0;  ///< (k + 1.2816) std_error: detected with 90 % probability
};

/// The region-bias test of one pair.
struct RegionBiasTest {
    double alpha = 0.01;            ///< family-wise
    double alpha_per_region = 0.0;  ///< 1 - (1 - alpha)^(1/tested)
    std::size_t tested = 0;
    std::size_t rejected = 0;
    bool passed = false;              ///< tested > 0 and no tested region rejects
    std::vector<RegionBias> regions;  ///< the object (mask/all), edge, interior, then the rows
};

/// Outcome of the z statistics over one set of values.
struct ZTestResult {
    std::size_t values = 0;            ///< values with a z (s_t or s_r > 0): N
    std::size_t undefined_equal = 0;   ///< s_t = s_r = 0 and t == r: no z, consistent
    std::size_t undefined_differ = 0;  ///< s_t = s_r = 0 and t != r: no z, reported only
    double fraction_above_3 = 0.0;     ///< of the N values with |z| > 3 (0 when N = 0)
    double max_abs_z = 0.0;
    double alpha = 0.01;             ///< per-image
    double alpha_per_value = 0.0;    ///< 1 - (1 - alpha)^(1/N)
    double z_threshold = 0.0;        ///< Phi^-1(1 - alpha_per_value / 2)
    std::size_t accepted = 0;        ///< values with |z| <= z_threshold
    double accepted_fraction = 1.0;  ///< accepted / N (1 when N = 0)
    /// accepted_fraction >= min_accepted_fraction; false when N = 0 (no value to test: the
    /// test is undefined, which never passes)
    bool passed = false;
    bool none_beyond_threshold = true;  ///< the strict Sidak rule, for reference
    /// Welch's t-test (a side has degrees of freedom): the smallest per-value dof
    /// (min(nu_r, nu_t)) and the per-value threshold |t| at that dof (the widest one;
    /// z_threshold is the normal one, at infinite dof)
    std::optional<double> welch_min_dof, welch_max_threshold;
};

/// The metrics of one channel over one region (definitions in the file comment).
struct ErrorMetrics {
    /// pixels (or 3 x pixels for "rgb"); when 0 every other metric is undefined (left 0 here,
    /// null in metrics.json, absent from metrics.csv, failing every gate)
    std::size_t values = 0;
    double mean_reference = 0.0, mean_test = 0.0;
    std::optional<double> bias_percent;  ///< absent when mean_reference == 0
    double mae = 0.0, rmse = 0.0, relmse = 0.0, mrse = 0.0, smape = 0.0, mape = 0.0;
    double p50 = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;  ///< of |relative error|
    std::optional<ZTestResult> z;  ///< present when either image has standard errors
};

/// One channel ("r", "g", "b", "y" luminance, "rgb" pooled) of a pair.
struct ChannelDiff {
    std::string channel;
    ErrorMetrics all;                             ///< every pixel of the crop
    std::optional<ErrorMetrics> in_mask;          ///< the crop's pixels inside the mask
    std::optional<ErrorMetrics> noise_floor_all;  ///< half1 against half0
    std::optional<ErrorMetrics> noise_floor_in_mask;
};

/// Channel names in the order of PairDiff::channels.
inline constexpr const char* kImageDiffChannels[5] = {"r", "g", "b", "y", "rgb"};

/// HDR-FLIP of one pair (docs/rendering.md#41-flip), over the crop.
struct PairFlip {
    HdrFlipExposures exposures;
    FlipStats all;                     ///< every pixel of the crop
    std::optional<FlipStats> in_mask;  ///< the crop's pixels inside the mask
    /// Per pixel (width x height): the FLIP value in [0, 1], and the exposure of its maximum as
    /// k / (count - 1) (0 = the start exposure, 1 = the stop exposure).
    std::vector<float> map, exposure_map;
};

/// The comparison of one pair, with per-pixel error maps over the crop (width x height x 3,
/// row-major from the crop's top-left, finite everywhere).
struct PairDiff {
    ImageLayerPair pair;
    std::vector<ChannelDiff> channels;    ///< kImageDiffChannels, in order
    std::vector<float> reference, test;   ///< the compared values (test: the sum)
    std::vector<float> abs_error;         ///< |t - r|
    std::vector<float> rel_error;         ///< |t - r| / (|r| + eps)
    std::vector<float> signed_rel_error;  ///< (t - r) / (|r| + eps)
    bool has_z = false;                   ///< standard errors on either side
    std::vector<float> z;                 ///< (t - r) / sqrt(s_t^2 + s_r^2); 0 where undefined
    std::vector<float> z_defined;         ///< 1 where z is defined, 0 where s_t = s_r = 0
    bool has_noise_floor = false;
    RegionBiasTest region_bias;  ///< over the mask (or the crop), the edge band and the rows
    /// Per pixel (width x height) for the strip's false-colour panels: the luminance's signed
    /// relative error (Y_t - Y_r) / (|Y_r| + eps) and z (0 where undefined), with z_defined.
    std::vector<float> luminance_signed_rel, luminance_z, luminance_z_defined;
    std::optional<PairFlip> flip;  ///< with ImageDiffOptions::flip
};

struct ImageDiffResult {
    ImageDiffOptions options;     ///< as given, with the pairs resolved and the crop filled in
    int width = 0, height = 0;    ///< of the crop
    std::size_t mask_pixels = 0;  ///< pixels of the crop inside the mask (0 without a mask)
    std::vector<PairDiff> pairs;
};

/// \brief Compares test with reference. Checks everything before computing: sizes equal,
///        every layer present (the message lists the layers there are), the crop inside the
///        image and not empty, the mask present, every used value finite.
/// \throw BadInput with one line: "reference and test differ in size (WxH, WxH)",
///        "test: no layer 'x' (layers: ...)", "--crop 'x0,y0,x1,y1': outside the 64x64 image",
///        "reference: layer 'beauty' pixel (x, y) channel G is not finite (nan)", bad options
ImageDiffResult DiffImages(const render::AovImage& reference, const render::AovImage& test,
                           const ImageDiffOptions& options);

/// \brief Checks that every mean of the layer is finite and every standard error finite and
///        not negative, over the whole image.
/// \throw BadInput "WHO: layer 'beauty' pixel (x, y) channel G is not finite (nan)"
void CheckLayerFinite(const render::AovImage& image, const std::string& layer,
                      const std::string& who);

/// \brief One test image from N >= 2 renders of the same image with different seeds: per layer
///        that every render has, the mean of the N values and the standard error of that mean
///        from their spread, s = sqrt(sum_i (x_i - mean)^2 / (N (N - 1))), which has N - 1
///        degrees of freedom (give them as ImageDiffOptions::test_dof). The renders' own
///        standard errors are not used: the spread is the estimate that does not trust them.
/// \param names the renders' file names, for the messages
/// \throw BadInput for fewer than 2 renders, "NAME: 32x32, not the size of NAME0
///        (16x16)", "NAME: layer 'beauty' pixel (3, 4) channel G is not finite (nan)",
///        renders without a common layer
render::AovImage MeanOfRenders(const std::vector<const render::AovImage*>& renders,
                               const std::vector<std::string>& names);

/// \brief The pair's name in file and EXR layer names: the reference layer, or
///        "reference_vs_a_b" for a sum ("subsurface_vs_sss_single").
std::string PairFileName(const ImageLayerPair& pair);

/// Presentation of the PNG strips.
struct ImageStripOptions {
    double rel_range = 0.5;  ///< signed relative error mapped over [-rel_range, +rel_range]
    double z_range = 5.0;    ///< |z| mapped over [0, z_range]
    /// Stops applied to reference AND test (one shared exposure); absent = automatic:
    /// -log2 of the 99th percentile (nearest rank) of the reference's values of all pairs'
    /// crops, 0 when that is not positive.
    std::optional<double> exposure;
};

/// \brief The shared exposure the strips use (the options' or the automatic one).
double StripExposure(const ImageDiffResult& result, const ImageStripOptions& strip);

/// Where the inputs came from, for the metrics files.
struct ImageDiffSources {
    std::string reference_path, test_path;
};

/// \brief The text of metrics.json: the options, the sources, and every pair's metrics per
///        channel and region (what WriteImageDiffOutputs writes; the Python module returns it).
std::string ImageDiffMetricsJson(const ImageDiffResult& result, const ImageStripOptions& strip,
                                 const ImageDiffSources& sources);

/// \brief Writes into dir (which must exist), each file atomically: metrics.json,
///        metrics.csv (tidy: layer,channel,region,metric,value), errors.exr (layers
///        "<pair>_abs", "<pair>_rel", "<pair>_signed_rel", "<pair>_z", "<pair>_z_defined", with
///        FLIP "<pair>_flip" and "<pair>_flip_exposure"), and strip_<pair>.png per pair:
///        reference | test | signed relative error | |z| (| HDR-FLIP, magma).
/// \throw std::runtime_error "cannot write PATH: reason"
void WriteImageDiffOutputs(const std::string& dir, const ImageDiffResult& result,
                           const ImageStripOptions& strip, const ImageDiffSources& sources);

/// Bounds for exit status 1; each applies to every pair's "rgb" metrics over the mask when
/// there is one, else over all pixels.
struct ImageDiffGates {
    std::optional<double> max_relmse;
    std::optional<double> max_bias_percent;  ///< on |bias_percent|
    std::optional<double> max_p95;           ///< on p95 of |relative error|
    std::optional<double> max_z3_fraction;   ///< on fraction_above_3 (needs standard errors)
};

/// \brief One line per exceeded bound, naming the pair, metric, value and bound (empty = pass).
///        An undefined metric fails every bound on it: a z bound on a pair without standard
///        errors or without any value that has a z, and every bound over a region of 0 pixels
///        (an empty mask).
std::vector<std::string> CheckImageDiffGates(const ImageDiffResult& result,
                                             const ImageDiffGates& gates);

/// \brief The two-noisy-images verdict: one line per pair whose "rgb" values (over the mask
///        when there is one) fail the Sidak per-value test (z or Welch), or whose region bias
///        rejects a region (naming the worst regions), or where either test is undefined (no
///        standard errors, nothing tested). Empty = the images agree within their noise. Run
///        both tests at alpha / 2 (ImageDiffOptions alpha and region_alpha) for a family-wise
///        false-failure rate <= alpha (union bound).
std::vector<std::string> NoiseAgreementFailures(const ImageDiffResult& result);

/// \brief The degrees of freedom of an sssval MC render's standard errors from its EXR
///        attributes: spp - 1 when "method" is "mc" and "spp" an integer >= 2, else absent.
std::optional<double> McStandardErrorDof(const render::ExrAttributes& attributes);

/// \brief The one-line stdout summary: per pair relmse (eps), bias %, p95, |z|>3 fraction.
std::string ImageDiffSummaryLine(const ImageDiffResult& result);

}  // namespace sssval
