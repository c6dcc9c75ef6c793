// Quantized diffusion [dEonIrving2011]: docs/formulas.md sections 5.1-5.5 and 6.3.
// References: [dEonIrving2011], [dEon2012], [DonnerJensen2005], [Habel13cid].
#include "diffusion/quantized_diffusion.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/format.h"
#include "core/special_functions.h"
#include "diffusion/point_source.h"

namespace sssval {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInvSqrtPi = std::numbers::inv_sqrtpi;

// The schedule ends where the bucket weight e^{-sigma_a tau} (or the slab's slowest mode) has
// fallen below e^{-50} ~ 2e-22 of its start (docs/formulas.md#51-time-quantization: "until sigma_a
// tau >= 40-60").
constexpr double kDecayExponent = 50.0;
// Relative size of the first omitted image pair, per Gaussian (docs/formulas.md#54-r-and-t-weights:
// 1e-12 tail).
constexpr double kImageTail = 1e-12;
// Semi-infinite tail held beyond nu_max when absorption cannot end the schedule.
constexpr double kZeroAbsorptionTail = 1e-8;
// Thesis ch. 5 stopping threshold on w_R(i) w_i, with w_i read as the bucket's dimensionless
// share e^{-sigma_a tau_i} - e^{-sigma_a tau_{i+1}} (sigma_a times the mm weight of
// docs/formulas.md#51-time-quantization) and w_R(i) in mm^-1, lengths in mm: the one reading that
// gives the thesis's 36 Gaussians for skin1-red (diffusion/README.md, "QD time schedule", lists the
// readings tried).
constexpr double kThesisEpsilon = 1e-6;

// One endpoint z of the depth integral for offset m (docs/formulas.md#55-stable-evaluation):
//   t = e^{m sigma + sigma^2 nu / 2} erfc(a*),     a* = (m + sigma nu + z) / sqrt(2 nu)
//   u = E / sqrt(2 pi nu) - (sigma / 2) t,         E  = e^{-sigma z - (z + m)^2 / (2 nu)}
// so that wphi = (alpha' sigma / 2)(t1 - t2) and wE = D sigma alpha' (u1 - u2).
struct Endpoint {
    double t = 0.0, u = 0.0;
};

Endpoint EvaluateEndpoint(double nu, double z, double m, double sigma) {
    if (z == kInfinity) return {};  // erfc(inf) = 0 and E = 0
    const double sqrt_two_nu = std::sqrt(2.0 * nu);
    const double a = (m + sigma * nu + z) / sqrt_two_nu;
    const double zm = z + m;
    const double e = std::exp(-sigma * z - zm * zm / (2.0 * nu));
    Endpoint p;
    if (a >= 0.0) {
        // e^{m sigma + sigma^2 nu/2} erfc(a) = erfcx(a) E exactly: no huge exponential.
        const double erfcx_a = Erfcx(a);
        p.t = erfcx_a * e;
        // u = (E / sqrt(2 nu)) [ (1/sqrt(pi) - a erfcx(a)) + b erfcx(a) ], b = (z+m)/sqrt(2 nu),
        // because sigma sqrt(2 nu) / 2 = a - b: removes the cancellation of
        // docs/formulas.md#63-quantized-diffusion.
        p.u = e / sqrt_two_nu * (ErfcxDefect(a) + zm / sqrt_two_nu * erfcx_a);
    } else {
        // a < 0 forces m < -sigma nu - z, so the exponent m sigma + sigma^2 nu/2 is negative.
        p.t = ExpTimesErfc(m * sigma + 0.5 * sigma * sigma * nu, a);
        p.u = e / (sqrt_two_nu * std::sqrt(kPi)) - 0.5 * sigma * p.t;
    }
    return p;
}

// Image pairs needed for a Gaussian of variance nu: the omitted pairs |j| > n sit at least
// 2 n L from the face, where G1D has fallen to e^{-(2nL)^2/(2 nu)} <= kImageTail.
int AutomaticImagePairs(double nu, double extrapolated_thickness) {
    const double reach = std::sqrt(2.0 * nu * -std::log(kImageTail));
    return static_cast<int>(std::ceil(reach / (2.0 * extrapolated_thickness)));
}

// w_R(i) and w_T(i) of docs/formulas.md#54-r-and-t-weights (semi-infinite: 5.3 with j = 0 and d =
// inf).
struct FaceWeights {
    double r = 0.0, t = 0.0;
};

FaceWeights GaussianFaceWeights(double nu, int pairs, const GrosjeanCoeffs& c) {
    const double d = c.thickness;
    if (c.IsSemiInfinite()) {
        // Real source at depth z (m = 0), negative image at -z - 2 z_b (m = 2 z_b).
        const QdSourceWeights real = ComputeQdSourceWeights(nu, 0.0, kInfinity, 0.0, c);
        const QdSourceWeights image =
            ComputeQdSourceWeights(nu, 0.0, kInfinity, 2.0 * c.z_b_top, c);
        return {c.c_phi_top * (real.phi - image.phi) + c.c_e_top * (real.e + image.e), 0.0};
    }
    const double two_l = 2.0 * c.ExtrapolatedThickness();
    double phi_r = 0.0, e_r = 0.0, phi_t = 0.0, e_t = 0.0;
    for (int j = -pairs; j <= pairs; ++j) {
        // docs/formulas.md#53-source-offsets: positive sources at z + m_r, negative at -z + m_v.
        const double m_r = j * two_l;
        const double m_v = j * two_l - 2.0 * c.z_b_top;
        const QdSourceWeights r_real = ComputeQdSourceWeights(nu, 0.0, d, m_r, c);
        const QdSourceWeights r_image = ComputeQdSourceWeights(nu, 0.0, d, -m_v, c);
        const QdSourceWeights t_real = ComputeQdSourceWeights(nu, 0.0, d, m_r - d, c);
        const QdSourceWeights t_image = ComputeQdSourceWeights(nu, 0.0, d, d - m_v, c);
        // docs/formulas.md#54-r-and-t-weights (eqs. 4.30, 4.32): R subtracts the image fluence and
        // adds its flux; T (outward normal +z at z = d) negates both flux terms.
        phi_r += r_real.phi - r_image.phi;
        e_r += r_real.e + r_image.e;
        phi_t += t_real.phi - t_image.phi;
        e_t += -t_real.e - t_image.e;
    }
    return {c.c_phi_top * phi_r + c.c_e_top * e_r, c.c_phi_bottom * phi_t + c.c_e_bottom * e_t};
}

// w_i = int_{lo}^{hi} e^{-sigma_a tau} dtau in the expm1 form of
// docs/formulas.md#63-quantized-diffusion: exact at
// sigma_a = 0 (w_i = hi - lo) and free of the cancellation of (e^{-a lo} - e^{-a hi}) / a.
double BucketWeight(double sigma_a, double lo, double hi) {
    if (sigma_a == 0.0) return hi - lo;
    return std::exp(-sigma_a * lo) * -std::expm1(-sigma_a * (hi - lo)) / sigma_a;
}

struct Bucket {
    double lo, hi;
};

void AddGaussian(QuantizedDiffusion& qd, const Bucket& b, int fixed_pairs) {
    const GrosjeanCoeffs& c = qd.coeffs;
    // nu_i = D_G (tau_i + tau_{i+1}), docs/formulas.md#51-time-quantization
    const double nu = c.d_g * (b.lo + b.hi);
    const int pairs = c.IsSemiInfinite() ? 0
                      : fixed_pairs >= 0 ? fixed_pairs
                                         : AutomaticImagePairs(nu, c.ExtrapolatedThickness());
    const FaceWeights w = GaussianFaceWeights(nu, pairs, c);
    const double w_i = BucketWeight(c.sigma_a, b.lo, b.hi);
    qd.gaussians.push_back({nu, c.alpha_prime * w.r * w_i, c.alpha_prime * w.t * w_i, pairs});
}

// docs/formulas.md#51-time-quantization "Recommended": tau_0 = 0, tau_1 = nu_min / D_G, tau_{i+1} =
// s tau_i.
void BuildCompleteSchedule(QuantizedDiffusion& qd, const ModelOptions& options) {
    const GrosjeanCoeffs& c = qd.coeffs;
    const double s = qd.ratio;
    // With no absorption the semi-infinite tail beyond nu falls like sqrt(nu_scale / nu),
    // nu_scale = (z_r + 2 z_b)^2 the real-to-image separation squared.
    const double separation = c.z_r + 2.0 * c.z_b_top;
    const double nu_max = separation * separation / (kZeroAbsorptionTail * kZeroAbsorptionTail);
    const bool slab_modes = !c.IsSemiInfinite() && options.poles < 0;
    const double l = c.ExtrapolatedThickness();
    const double mode_rate = slab_modes ? c.d_g * kPi * kPi / (l * l) : 0.0;
    auto finished = [&](double tau) {
        return c.sigma_a * tau >= kDecayExponent || 2.0 * c.d_g * tau >= nu_max ||
               mode_rate * tau >= kDecayExponent;
    };
    Bucket b{0.0, qd.nu_min / c.d_g};
    while (true) {
        AddGaussian(qd, b, options.poles);
        if (finished(b.hi)) break;
        b = {b.hi, s * b.hi};
    }
}

// Thesis ch. 5: nu from nu_peak = 2 D_G / sigma_a downwards by 1/s, tau_i = nu_i/(D_G (1+s)).
void BuildThesisSchedule(QuantizedDiffusion& qd, const ModelOptions& options) {
    const GrosjeanCoeffs& c = qd.coeffs;
    const double s = qd.ratio;
    constexpr int kMaxGaussians = 10000;
    double nu = 2.0 * c.d_g / c.sigma_a;
    for (int k = 0;; ++k) {
        if (k == kMaxGaussians || !(nu > 0.0)) {
            qd.flags |= kNotConverged;
            break;
        }
        const double tau = nu / (c.d_g * (1.0 + s));
        AddGaussian(qd, {tau, s * tau}, options.poles);
        const QdGaussian& g = qd.gaussians.back();
        // weight_* = alpha' w(i) w_i (w_i in mm); the criterion is on w(i) sigma_a w_i.
        if (std::max(g.weight_r, g.weight_t) * c.sigma_a < kThesisEpsilon * c.alpha_prime) break;
        nu /= s;
    }
    std::reverse(qd.gaussians.begin(), qd.gaussians.end());
}

double KahanSum(const std::vector<QdGaussian>& gaussians, double QdGaussian::*field) {
    double sum = 0.0, compensation = 0.0;
    for (const QdGaussian& g : gaussians) {
        const double y = g.*field - compensation;
        const double t = sum + y;
        compensation = (t - sum) - y;
        sum = t;
    }
    return sum;
}

// sum_i coef_i e^{-r^2 k_i}, largest variance first; stops once the exponent underflows
// (k_i grows as i falls, so every remaining term would be exactly 0).
double SumGaussians(const std::vector<double>& coef, const std::vector<double>& k, double r) {
    const double r2 = r * r;
    double sum = 0.0;
    for (std::size_t i = coef.size(); i-- > 0;) {
        const double x = r2 * k[i];
        if (x > 745.0) break;
        sum += coef[i] * std::exp(-x);
    }
    return sum;
}

Evaluation Finish(const QuantizedDiffusion& qd, double r, double value) {
    Evaluation ev{value, qd.flags};
    if (r < 2.0 * std::sqrt(qd.nu_min)) ev.flags |= kNearFieldUnreliable;  // docs/formulas.md §6.3
    if (!(value >= 0.0)) {
        // Only round-off in the far tail of a slab (alternating image sums) can do this.
        ev.value = 0.0;
        ev.flags |= kNotConverged;
    }
    return ev;
}

class QuantizedDiffusionProfile final : public Profile {
  public:
    explicit QuantizedDiffusionProfile(QuantizedDiffusion qd) : qd_(std::move(qd)) {}
    Evaluation Reflectance(double r) const override { return QdReflectance(qd_, r); }
    Evaluation Transmittance(double r) const override { return QdTransmittance(qd_, r); }
    Evaluation TotalReflectance() const override { return {qd_.total_r, qd_.flags}; }
    Evaluation TotalTransmittance() const override {
        if (qd_.coeffs.IsSemiInfinite()) return {0.0, kNotDefined};
        return {qd_.total_t, qd_.flags};
    }

  private:
    QuantizedDiffusion qd_;
};

}  // namespace

double QuantizationBias(double s) {
    if (!(s > 1.0) || !std::isfinite(s)) RejectValue("qd_ratio", s, "must be finite and > 1");
    // A bucket [tau, s tau] of a 1/tau integrand holds ln s; QD puts w_i = (s-1) tau at
    // variance D (1+s) tau, i.e. the value of 1/tau' at tau' = (1+s) tau / 2.
    return 2.0 * (s - 1.0) / ((s + 1.0) * std::log(s));
}

double ErfcxDefect(double a) {
    if (a < 8.0) return kInvSqrtPi - a * Erfcx(a);  // loses at most ~2 of 16 digits below 8
    // Asymptotic series (1/(2 sqrt(pi) a^2)) sum_k (-1)^k (2k+1)!! / (2 a^2)^k, truncated at
    // its smallest term, which is below e^{-a^2} ~ 1e-28 relative for a >= 8.
    const double x = 1.0 / (2.0 * a * a);
    double term = 1.0, sum = 1.0;
    for (int k = 1; k < 64; ++k) {
        const double next = -term * (2.0 * k + 1.0) * x;
        if (std::abs(next) >= std::abs(term) || std::abs(next) < 1e-18 * std::abs(sum)) break;
        term = next;
        sum += term;
    }
    return kInvSqrtPi * x * sum;
}

QdSourceWeights ComputeQdSourceWeights(double nu, double z1, double z2, double m,
                                       const GrosjeanCoeffs& coeffs) {
    const double sigma = coeffs.sigma_t_prime;
    const Endpoint p1 = EvaluateEndpoint(nu, z1, m, sigma);
    const Endpoint p2 = EvaluateEndpoint(nu, z2, m, sigma);
    // docs/formulas.md#52-gaussian-weights, eq. 4.31: wphi = (alpha' sigma/2)[erfc-terms], wE = D
    // sigma(-wphi + ...).
    return {0.5 * coeffs.alpha_prime * sigma * (p1.t - p2.t),
            coeffs.d_g * sigma * coeffs.alpha_prime * (p1.u - p2.u)};
}

QuantizedDiffusion PrepareQuantizedDiffusion(const OpticalParams& params,
                                             const ModelOptions& options, double r_min) {
    if (!(options.qd_ratio > 1.0) || !std::isfinite(options.qd_ratio))
        RejectValue("qd_ratio", options.qd_ratio, "must be finite and > 1");
    if (!(options.qd_nu_min >= 0.0) || !std::isfinite(options.qd_nu_min))
        RejectValue("qd_nu_min", options.qd_nu_min, "must be finite and >= 0 (0 = default)");
    if (options.poles < -1) RejectValue("poles", options.poles, "must be >= 0, or -1 (automatic)");
    if (!(r_min >= 0.0) || !std::isfinite(r_min)) RejectValue("r_min", r_min, "must be >= 0");

    QuantizedDiffusion qd;
    qd.coeffs = DeriveGrosjean(params, options.moments);
    qd.flags = BoundaryFlags(params, options.moments);
    qd.ratio = options.qd_ratio;
    const GrosjeanCoeffs& c = qd.coeffs;
    if (options.qd_schedule == QdSchedule::kThesisPeak) {
        if (!(c.sigma_a > 0.0))
            RejectValue(
                "sigma_a", c.sigma_a,
                "the thesis-peak QD schedule needs sigma_a > 0 (nu_peak = 2 D_G / sigma_a)");
        BuildThesisSchedule(qd, options);
    } else {
        double nu_min = options.qd_nu_min;
        if (nu_min == 0.0) {
            nu_min = 1e-4 / (c.sigma_t_prime * c.sigma_t_prime);
            if (r_min > 0.0) nu_min = std::min(nu_min, r_min * r_min / 10.0);
        }
        qd.nu_min = nu_min;  // sets tau_1 = nu_min / D_G
        BuildCompleteSchedule(qd, options);
    }
    qd.nu_min = qd.gaussians.front().nu;  // nu_0 of either schedule

    // A fixed image count leaves pairs |j| > n out; they carry ~ e^{-2 sigma_tr L (n+1)} of
    // the steady-state value (docs/formulas.md#54-r-and-t-weights). Flag when that exceeds 1e-6.
    if (!c.IsSemiInfinite() && options.poles >= 0 &&
        -2.0 * c.sigma_tr * c.ExtrapolatedThickness() * (options.poles + 1) > std::log(1e-6))
        qd.flags |= kNotConverged;

    qd.total_r = KahanSum(qd.gaussians, &QdGaussian::weight_r);
    qd.total_t = KahanSum(qd.gaussians, &QdGaussian::weight_t);
    // G2D(nu, r) = e^{-r^2 / (2 nu)} / (2 pi nu) (docs/formulas.md#51-time-quantization).
    for (const QdGaussian& g : qd.gaussians) {
        qd.coef_r.push_back(g.weight_r / (2.0 * kPi * g.nu));
        qd.coef_t.push_back(g.weight_t / (2.0 * kPi * g.nu));
        qd.inv_two_nu.push_back(1.0 / (2.0 * g.nu));
    }
    return qd;
}

Evaluation QdReflectance(const QuantizedDiffusion& qd, double r) {
    CheckRadius(r);
    return Finish(qd, r, SumGaussians(qd.coef_r, qd.inv_two_nu, r));
}

Evaluation QdTransmittance(const QuantizedDiffusion& qd, double r) {
    CheckRadius(r);
    if (qd.coeffs.IsSemiInfinite()) return {0.0, kNotDefined};
    return Finish(qd, r, SumGaussians(qd.coef_t, qd.inv_two_nu, r));
}

std::unique_ptr<Profile> MakeQuantizedDiffusionProfile(const OpticalParams& params,
                                                       const ModelOptions& options) {
    return std::make_unique<QuantizedDiffusionProfile>(PrepareQuantizedDiffusion(params, options));
}

}  // namespace sssval
