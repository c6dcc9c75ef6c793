// FLIP (compare/image/flip.h); every step follows docs/rendering.md#41-flip, in its order.
#include "compare/image/flip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/parallel_loop.h"

namespace sssval {

namespace {

constexpr double kPi = 3.14159265358979323846;

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;

// Linear sRGB -> CIE XYZ (D65), the exact rational form of the sRGB matrix
// (docs/rendering.md#41-flip, step 1). Its row sums are the white point: RGB (1, 1, 1) is the
// reference white, with Cx = Cz = 0 and a* = b* = 0.
constexpr Mat3 kRgbToXyz = {
    {{10135552.0 / 24577794.0, 8788810.0 / 24577794.0, 4435075.0 / 24577794.0},
     {2613072.0 / 12288897.0, 8788810.0 / 12288897.0, 887015.0 / 12288897.0},
     {1425312.0 / 73733382.0, 8788810.0 / 73733382.0, 70074185.0 / 73733382.0}}};

Vec3 Multiply(const Mat3& m, const Vec3& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

// The inverse by cofactors, in double (not a rounded published table).
Mat3 Inverse(const Mat3& m) {
    Mat3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            c[j][i] = m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1];  // transposed cofactor
        }
    const double det = m[0][0] * c[0][0] + m[0][1] * c[1][0] + m[0][2] * c[2][0];
    for (Vec3& row : c)
        for (double& v : row) v /= det;
    return c;
}

const Mat3& XyzToRgb() {
    static const Mat3 inverse = Inverse(kRgbToXyz);
    return inverse;
}

Vec3 White() {
    return Multiply(kRgbToXyz, {1.0, 1.0, 1.0});
}

// Step 1: XYZ -> YCxCz, CIELAB without its cube root (linear in XYZ, so it may be filtered).
Vec3 XyzToYcxcz(const Vec3& xyz, const Vec3& white) {
    const double x = xyz[0] / white[0], y = xyz[1] / white[1], z = xyz[2] / white[2];
    return {116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)};
}

Vec3 YcxczToXyz(const Vec3& ycc, const Vec3& white) {
    const double y = (ycc[0] + 16.0) / 116.0;
    return {(y + ycc[1] / 500.0) * white[0], y * white[1], (y - ycc[2] / 200.0) * white[2]};
}

// Step 3: CIELAB (CIE 15), with the linear segment below (6/29)^3.
Vec3 XyzToLab(const Vec3& xyz, const Vec3& white) {
    constexpr double delta = 6.0 / 29.0;
    auto f = [](double t) {
        return t > delta * delta * delta ? std::cbrt(t) : t / (3.0 * delta * delta) + 4.0 / 29.0;
    };
    const double fx = f(xyz[0] / white[0]), fy = f(xyz[1] / white[1]), fz = f(xyz[2] / white[2]);
    return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

// Step 3: the Hunt effect (chroma seen lower at low luminance): a, b scaled by L / 100.
Vec3 Hunt(const Vec3& lab) {
    return {lab[0], 0.01 * lab[0] * lab[1], 0.01 * lab[0] * lab[2]};
}

Vec3 HuntLabOfLinearRgb(const Vec3& rgb, const Vec3& white) {
    return Hunt(XyzToLab(Multiply(kRgbToXyz, rgb), white));
}

// Step 4: HyAB, city block in L and Euclidean in (a, b).
double HyAB(const Vec3& p, const Vec3& q) {
    return std::abs(p[0] - q[0]) + std::hypot(p[1] - q[1], p[2] - q[2]);
}

constexpr double kQc = 0.7, kPc = 0.4, kPt = 0.95;  // colour compression
constexpr double kFeatureWidth = 0.082;             // w, degrees
constexpr double kQf = 0.5;                         // feature exponent

// Step 4: the largest colour difference, that of pure green and pure blue, raised to qc.
double Cmax(const Vec3& white) {
    return std::pow(HyAB(HuntLabOfLinearRgb({0.0, 1.0, 0.0}, white),
                         HuntLabOfLinearRgb({0.0, 0.0, 1.0}, white)),
                    kQc);
}

// Step 4: e^qc mapped piecewise linearly: [0, pc cmax] -> [0, pt], [pc cmax, cmax] -> [pt, 1].
double CompressColourError(double hyab, double cmax) {
    const double e = std::pow(hyab, kQc);
    const double knee = kPc * cmax;
    return e < knee ? e * (kPt / knee) : kPt + (e - knee) / (cmax - knee) * (1.0 - kPt);
}

// One Gaussian term a sqrt(pi / b) exp(-pi^2 r^2 / b) of a contrast sensitivity function in
// the spatial domain (r in degrees).
struct CsfTerm {
    double a, b;
};
// Step 2: per YCxCz channel, the CSF of the paper (achromatic, red-green, blue-yellow).
const std::vector<CsfTerm> kCsf[3] = {
    {{1.0, 0.0047}}, {{1.0, 0.0053}}, {{34.1, 0.04}, {13.5, 0.025}}};
constexpr double kCsfLargestB = 0.04;

int SpatialRadius(double ppd) {
    return static_cast<int>(std::ceil(3.0 * std::sqrt(kCsfLargestB / (2.0 * kPi * kPi)) * ppd));
}

// A separable 2D kernel sum_i w_i g_i(x) g_i(y), as its 1D factors and weights.
struct SeparableSum {
    std::vector<std::vector<double>> factors;  // g_i at offsets -r..r
    std::vector<double> weights;               // w_i, normalised: the 2D kernel sums to 1
};

SeparableSum CsfKernel(const std::vector<CsfTerm>& terms, int radius, double ppd) {
    SeparableSum k;
    double total = 0.0;
    for (const CsfTerm& t : terms) {
        std::vector<double> g(2 * radius + 1);
        double sum = 0.0;
        for (int i = -radius; i <= radius; ++i) {
            const double x = i / ppd;
            g[i + radius] = std::exp(-kPi * kPi * x * x / t.b);
            sum += g[i + radius];
        }
        const double w = t.a * std::sqrt(kPi / t.b);
        k.factors.push_back(std::move(g));
        k.weights.push_back(w);
        total += w * sum * sum;  // the 2D sum of this term
    }
    for (double& w : k.weights) w /= total;
    return k;
}

template <typename Body>
void Rows(int height, int jobs, const Body& body) {
    const auto rows = static_cast<std::size_t>(height);
    ParallelItems(rows, ParallelWorkers(jobs, rows),
                  [&](unsigned, std::size_t y) { body(static_cast<int>(y)); });
}

// out = in convolved with kernel along x (axis 0) or y (axis 1); the border clamps to the
// edge pixel (the image continued by its last row or column).
void Convolve1D(const std::vector<double>& in, std::vector<double>& out, int width, int height,
                const std::vector<double>& kernel, int axis, int jobs) {
    const int r = static_cast<int>(kernel.size() / 2);
    out.assign(in.size(), 0.0);
    Rows(height, jobs, [&](int y) {
        for (int x = 0; x < width; ++x) {
            double sum = 0.0;
            for (int i = -r; i <= r; ++i) {
                const int xx = axis == 0 ? std::clamp(x + i, 0, width - 1) : x;
                const int yy = axis == 1 ? std::clamp(y + i, 0, height - 1) : y;
                sum += kernel[i + r] * in[static_cast<std::size_t>(yy) * width + xx];
            }
            out[static_cast<std::size_t>(y) * width + x] = sum;
        }
    });
}

std::vector<double> Filter2D(const std::vector<double>& in, int width, int height,
                             const SeparableSum& k, int jobs) {
    std::vector<double> out(in.size(), 0.0), tmp, term;
    for (std::size_t i = 0; i < k.factors.size(); ++i) {
        Convolve1D(in, tmp, width, height, k.factors[i], 0, jobs);
        Convolve1D(tmp, term, width, height, k.factors[i], 1, jobs);
        for (std::size_t p = 0; p < out.size(); ++p) out[p] += k.weights[i] * term[p];
    }
    return out;
}

// Step 5: the feature detectors' 1D factors: a Gaussian (sum 1), its first and second
// derivatives (positive weights summing to 1, negative ones to -1, so that each detector
// gives 0 on a flat image and at most 1 on a unit step or spike).
struct FeatureKernels {
    std::vector<double> g, dg, ddg;
};

FeatureKernels MakeFeatureKernels(double ppd) {
    const double sigma = 0.5 * kFeatureWidth * ppd;  // pixels
    const int r = static_cast<int>(std::ceil(3.0 * sigma));
    FeatureKernels k{std::vector<double>(2 * r + 1), std::vector<double>(2 * r + 1),
                     std::vector<double>(2 * r + 1)};
    double g_sum = 0.0, d_pos = 0.0, d_neg = 0.0, dd_pos = 0.0, dd_neg = 0.0;
    for (int i = -r; i <= r; ++i) {
        const double x = i;
        const double g = std::exp(-x * x / (2.0 * sigma * sigma));
        const double dg = -x * g;
        const double ddg = (x * x / (sigma * sigma) - 1.0) * g;
        k.g[i + r] = g;
        k.dg[i + r] = dg;
        k.ddg[i + r] = ddg;
        g_sum += g;
        (dg > 0 ? d_pos : d_neg) += std::abs(dg);
        (ddg > 0 ? dd_pos : dd_neg) += std::abs(ddg);
    }
    for (std::size_t i = 0; i < k.g.size(); ++i) {
        k.g[i] /= g_sum;
        k.dg[i] /= k.dg[i] > 0 ? d_pos : d_neg;
        k.ddg[i] /= k.ddg[i] > 0 ? dd_pos : dd_neg;
    }
    return k;
}

// Step 5: per pixel, the edge and point magnitudes of an achromatic image.
struct Features {
    std::vector<double> edge, point;
};

Features DetectFeatures(const std::vector<double>& grey, int width, int height,
                        const FeatureKernels& k, int jobs) {
    std::vector<double> gx, dx, ddx, ex, ey, px, py;
    Convolve1D(grey, gx, width, height, k.g, 0, jobs);
    Convolve1D(grey, dx, width, height, k.dg, 0, jobs);
    Convolve1D(grey, ddx, width, height, k.ddg, 0, jobs);
    Convolve1D(dx, ex, width, height, k.g, 1, jobs);    // d/dx G(x) G(y)
    Convolve1D(gx, ey, width, height, k.dg, 1, jobs);   // G(x) d/dy G(y)
    Convolve1D(ddx, px, width, height, k.g, 1, jobs);   // d2/dx2 G(x) G(y)
    Convolve1D(gx, py, width, height, k.ddg, 1, jobs);  // G(x) d2/dy2 G(y)
    Features f{std::vector<double>(grey.size()), std::vector<double>(grey.size())};
    for (std::size_t p = 0; p < grey.size(); ++p) {
        f.edge[p] = std::hypot(ex[p], ey[p]);
        f.point[p] = std::hypot(px[p], py[p]);
    }
    return f;
}

void CheckInputs(const std::vector<double>& reference, const std::vector<double>& test, int width,
                 int height, double ppd) {
    if (!(std::isfinite(ppd) && ppd > 0)) throw BadParameter("ppd", "must be a finite number > 0");
    if (width < 1 || height < 1)
        throw BadInput("FLIP: image size " + std::to_string(width) + "x" + std::to_string(height) +
                       " is empty");
    const std::size_t n = static_cast<std::size_t>(width) * height * 3;
    if (reference.size() != n || test.size() != n)
        throw BadInput("FLIP: the images do not have 3 x " + std::to_string(width) + " x " +
                       std::to_string(height) + " values");
}

// LDR-FLIP on inputs already clamped to [0, 1].
std::vector<double> LdrFlipClamped(const std::vector<double>& reference,
                                   const std::vector<double>& test, int width, int height,
                                   double ppd, int jobs) {
    const Vec3 white = White();
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    // Step 1: YCxCz planes of both images.
    std::array<std::vector<double>, 3> ref_ycc, test_ycc;
    for (int c = 0; c < 3; ++c) {
        ref_ycc[c].resize(pixels);
        test_ycc[c].resize(pixels);
    }
    for (std::size_t p = 0; p < pixels; ++p) {
        const Vec3 r = XyzToYcxcz(
            Multiply(kRgbToXyz, {reference[3 * p], reference[3 * p + 1], reference[3 * p + 2]}),
            white);
        const Vec3 t =
            XyzToYcxcz(Multiply(kRgbToXyz, {test[3 * p], test[3 * p + 1], test[3 * p + 2]}), white);
        for (int c = 0; c < 3; ++c) {
            ref_ycc[c][p] = r[c];
            test_ycc[c][p] = t[c];
        }
    }
    // Step 2: each channel through its CSF.
    const int radius = SpatialRadius(ppd);
    std::array<std::vector<double>, 3> ref_f, test_f;
    for (int c = 0; c < 3; ++c) {
        const SeparableSum kernel = CsfKernel(kCsf[c], radius, ppd);
        ref_f[c] = Filter2D(ref_ycc[c], width, height, kernel, jobs);
        test_f[c] = Filter2D(test_ycc[c], width, height, kernel, jobs);
    }
    // Steps 3-4: back to linear RGB (clamped: filtering can leave the gamut), Hunt-adjusted
    // CIELAB, HyAB, compression.
    const double cmax = Cmax(white);
    const Mat3& to_rgb = XyzToRgb();
    auto hunt_lab = [&](const std::array<std::vector<double>, 3>& ycc, std::size_t p) {
        Vec3 rgb = Multiply(to_rgb, YcxczToXyz({ycc[0][p], ycc[1][p], ycc[2][p]}, white));
        for (double& v : rgb) v = std::clamp(v, 0.0, 1.0);
        return HuntLabOfLinearRgb(rgb, white);
    };
    // Step 5: features of the achromatic channel, Y / Y_white = (Y_ycc + 16) / 116, of the
    // unfiltered images.
    std::vector<double> ref_grey(pixels), test_grey(pixels);
    for (std::size_t p = 0; p < pixels; ++p) {
        ref_grey[p] = (ref_ycc[0][p] + 16.0) / 116.0;
        test_grey[p] = (test_ycc[0][p] + 16.0) / 116.0;
    }
    const FeatureKernels fk = MakeFeatureKernels(ppd);
    const Features ref_features = DetectFeatures(ref_grey, width, height, fk, jobs);
    const Features test_features = DetectFeatures(test_grey, width, height, fk, jobs);
    // Step 6: FLIP = colour error ^ (1 - feature error).
    std::vector<double> flip(pixels);
    for (std::size_t p = 0; p < pixels; ++p) {
        const double colour =
            CompressColourError(HyAB(hunt_lab(ref_f, p), hunt_lab(test_f, p)), cmax);
        const double edge = std::abs(ref_features.edge[p] - test_features.edge[p]);
        const double point = std::abs(ref_features.point[p] - test_features.point[p]);
        const double feature = std::pow(std::max(edge, point) / std::sqrt(2.0), kQf);
        flip[p] = std::clamp(std::pow(colour, 1.0 - feature), 0.0, 1.0);
    }
    return flip;
}

// The tone curve's coefficients: numerator a x^2 + b x + 0, denominator c x^2 + d x + e.
constexpr double kToneA = 0.6 * 0.6 * 2.51, kToneB = 0.6 * 0.03, kToneC = 0.6 * 0.6 * 2.43,
                 kToneD = 0.6 * 0.59, kToneE = 0.14;
constexpr double kExposureTarget = 0.85;

// The x > 0 with FlipToneMap(x) = 0.85: the larger root of
// (a - 0.85 c) x^2 + (b - 0.85 d) x - 0.85 e = 0.
double ToneMapInverseOfTarget() {
    const double qa = kToneA - kExposureTarget * kToneC, qb = kToneB - kExposureTarget * kToneD,
                 qc = -kExposureTarget * kToneE;
    const double disc = std::sqrt(qb * qb - 4.0 * qa * qc);
    // Stable form of the root of larger value (qa > 0, qc < 0: one positive root).
    return qb >= 0 ? (2.0 * qc) / (-qb - disc) : (-qb + disc) / (2.0 * qa);
}

double Luminance(const std::vector<double>& rgb, std::size_t p) {
    auto v = [&](int c) { return std::max(rgb[3 * p + c], 0.0); };
    return 0.2126 * v(0) + 0.7152 * v(1) + 0.0722 * v(2);
}

double NearestRankValue(std::vector<double> v, double fraction) {
    const std::size_t rank =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(fraction * v.size())));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(rank - 1), v.end());
    return v[rank - 1];
}

}  // namespace

double FlipPixelsPerDegree(double distance_m, double resolution_px, double width_m) {
    return distance_m * (resolution_px / width_m) * (kPi / 180.0);
}

double FlipToneMap(double x) {
    return (kToneA * x * x + kToneB * x) / (kToneC * x * x + kToneD * x + kToneE);
}

std::vector<double> LdrFlip(const std::vector<double>& reference, const std::vector<double>& test,
                            int width, int height, double ppd) {
    CheckInputs(reference, test, width, height, ppd);
    std::vector<double> r = reference, t = test;
    for (double& v : r) v = std::clamp(v, 0.0, 1.0);
    for (double& v : t) v = std::clamp(v, 0.0, 1.0);
    return LdrFlipClamped(r, t, width, height, ppd, 1);
}

HdrFlipExposures HdrFlipExposureRange(const std::vector<double>& reference, int width, int height) {
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    std::vector<double> y(pixels), lit;
    for (std::size_t p = 0; p < pixels; ++p) {
        y[p] = Luminance(reference, p);
        if (y[p] > 0) lit.push_back(y[p]);
    }
    HdrFlipExposures e;
    if (lit.empty()) {
        e.stop_source = "black reference";
        return e;  // start = stop = 0: the images are compared as they are
    }
    // The median as the paper's implementation takes it: the element of index floor(n / 2)
    // (0-based) of the sorted values.
    auto median = [](std::vector<double> v) {
        const std::size_t m = v.size() / 2;
        std::nth_element(v.begin(), v.begin() + static_cast<long>(m), v.end());
        return v[m];
    };
    double y_median = median(y);
    if (!(y_median > 0)) {  // more than half black (an object on a black background)
        y_median = median(lit);
        e.stop_source = "median of the lit pixels";
    }
    const double y_max = *std::max_element(lit.begin(), lit.end());
    const double x = ToneMapInverseOfTarget();
    e.start = std::log2(x / y_max);
    e.stop = std::log2(x / y_median);
    e.count = std::max(2, static_cast<int>(std::ceil(e.stop - e.start)));
    return e;
}

HdrFlipResult HdrFlip(const std::vector<double>& reference, const std::vector<double>& test,
                      int width, int height, double ppd, int jobs) {
    CheckInputs(reference, test, width, height, ppd);
    HdrFlipResult result;
    result.exposures = HdrFlipExposureRange(reference, width, height);
    const HdrFlipExposures& e = result.exposures;
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    result.error.assign(pixels, 0.0);
    result.exposure.assign(pixels, 0.0);
    std::vector<double> r(reference.size()), t(test.size());
    for (int k = 0; k < e.count; ++k) {
        const double c = e.start + k * (e.stop - e.start) / (e.count - 1);
        const double scale = std::exp2(c);
        for (std::size_t i = 0; i < r.size(); ++i) {
            r[i] = std::clamp(FlipToneMap(std::max(reference[i], 0.0) * scale), 0.0, 1.0);
            t[i] = std::clamp(FlipToneMap(std::max(test[i], 0.0) * scale), 0.0, 1.0);
        }
        const std::vector<double> ldr = LdrFlipClamped(r, t, width, height, ppd, jobs);
        for (std::size_t p = 0; p < pixels; ++p)
            if (ldr[p] > result.error[p]) {
                result.error[p] = ldr[p];
                result.exposure[p] = static_cast<double>(k) / (e.count - 1);
            }
    }
    return result;
}

FlipStats FlipStatistics(const std::vector<double>& map, const std::vector<std::size_t>& pixels) {
    FlipStats s;
    s.values = pixels.size();
    if (pixels.empty()) return s;
    std::vector<double> v;
    v.reserve(pixels.size());
    double sum = 0.0;
    for (std::size_t p : pixels) {
        v.push_back(map[p]);
        sum += map[p];
    }
    s.mean = sum / static_cast<double>(v.size());
    s.p50 = NearestRankValue(v, 0.50);
    s.p95 = NearestRankValue(v, 0.95);
    s.max = *std::max_element(v.begin(), v.end());
    return s;
}

}  // namespace sssval
