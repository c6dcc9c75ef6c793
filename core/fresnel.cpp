#include "core/fresnel.h"

#include <algorithm>
#include <cmath>

#include "core/quadrature.h"

namespace sssval {

double RefractedCosine(double cos_i, double n_ratio) {
    cos_i = std::clamp(cos_i, 0.0, 1.0);
    const double sin2_i = (1.0 - cos_i) * (1.0 + cos_i);
    const double sin2_t = n_ratio * n_ratio * sin2_i;  // Snell: n_i sin_i = n_t sin_t
    if (sin2_t >= 1.0) return 0.0;
    return std::sqrt((1.0 - sin2_t));
}

double FresnelReflectance(double cos_i, double n_ratio) {
    if (n_ratio == 1.0) return 0.0;
    cos_i = std::clamp(cos_i, 0.0, 1.0);
    const double sin2_t = n_ratio * n_ratio * (1.0 - cos_i) * (1.0 + cos_i);
    if (sin2_t >= 1.0) return 1.0;  // total internal reflection
    const double cos_t = std::sqrt(1.0 - sin2_t);
    // Fresnel equations with n_i/n_t = n_ratio, divided through by n_t.
    const double r_s = (n_ratio * cos_i - cos_t) / (n_ratio * cos_i + cos_t);
    const double r_p = (cos_i - n_ratio * cos_t) / (cos_i + n_ratio * cos_t);
    return 0.5 * (r_s * r_s + r_p * r_p);
}

const char* ToString(MomentMethod method) {
    return method == MomentMethod::Exact ? "exact" : "fit";
}

namespace {

// Exact moment int_0^1 F_r(mu; x) mu^k dmu. Beyond the critical cosine mu_c (x > 1) F_r = 1,
// which integrates in closed form; on [mu_c, 1] F_r has a square-root kink at mu_c, removed by
// mu = mu_c + (1 - mu_c) t^2 so the Gauss-Kronrod rule sees a smooth integrand.
double ExactMoment(double x, int k) {
    if (x == 1.0) return 0.0;
    const double mu_c = x > 1.0 ? std::sqrt(1.0 - 1.0 / (x * x)) : 0.0;
    const double tir_part = std::pow(mu_c, k + 1) / (k + 1);
    const double span = 1.0 - mu_c;
    auto integrand = [&](double t) {
        const double mu = mu_c + span * t * t;
        return FresnelReflectance(mu, x) * std::pow(mu, k) * 2.0 * span * t;
    };
    return tir_part + Integrate(integrand, 0.0, 1.0, 1e-14, 1e-16).value;
}

double Polynomial(const double* c, int n, double x) {
    double v = 0.0;
    for (int i = n - 1; i >= 0; --i) v = v * x + c[i];
    return v;
}

// d'Eon & Irving 2011 polynomial fits of 2C1 and 3C2 (docs/formulas.md#12-moment-fits, thesis eqs.
// 4.4, 4.5).
double TwoC1Fit(double eta) {
    static constexpr double below[6] = {0.919317, -3.4793, 6.75335, -7.80989, 4.98554, -1.36881};
    static constexpr double above[6] = {-9.23372, 22.2272, -20.9292, 10.2291, -2.54396, 0.254913};
    return Polynomial(eta < 1.0 ? below : above, 6, eta);
}

double ThreeC2Fit(double eta) {
    if (eta < 1.0) {
        static constexpr double below[6] = {0.828421, -2.62051, 3.36231,
                                            -1.95284, 0.236494, 0.145787};
        return Polynomial(below, 6, eta);
    }
    const double inv = 1.0 / eta;
    return -1641.1 + 135.926 * inv * inv * inv - 656.175 * inv * inv + 1376.53 * inv +
           1213.67 * eta - 568.556 * eta * eta + 164.798 * eta * eta * eta -
           27.0181 * std::pow(eta, 4) + 1.91826 * std::pow(eta, 5);
}

}  // namespace

double FresnelMoment1(double n_ratio, MomentMethod method) {
    return method == MomentMethod::Exact ? ExactMoment(n_ratio, 1) : 0.5 * TwoC1Fit(n_ratio);
}

double FresnelMoment2(double n_ratio, MomentMethod method) {
    return method == MomentMethod::Exact ? ExactMoment(n_ratio, 2) : ThreeC2Fit(n_ratio) / 3.0;
}

double FdrJensen(double eta) {
    return -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta;
}

double FdrTwoBranch(double eta) {
    if (eta >= 1.0) return -1.4399 / (eta * eta) + 0.7099 / eta + 0.6681 + 0.0636 * eta;
    return -0.4399 + 0.7099 / eta - 0.3319 / (eta * eta) + 0.0636 / (eta * eta * eta);
}

BoundaryCoeffs ComputeBoundary(double eta, MomentMethod method) {
    BoundaryCoeffs b{};
    b.eta = eta;
    b.c1 = FresnelMoment1(eta, method);
    b.c2 = FresnelMoment2(eta, method);
    b.fdr = method == MomentMethod::Exact ? 2.0 * b.c1 : FdrTwoBranch(eta);
    b.c1_external = FresnelMoment1(1.0 / eta, method);
    b.a_classical = (1.0 + b.fdr) / (1.0 - b.fdr);
    b.a_grosjean = (1.0 + 3.0 * b.c2) / (1.0 - 2.0 * b.c1);
    b.c_phi = 0.25 * (1.0 - 2.0 * b.c1);
    b.c_e = 0.5 * (1.0 - 3.0 * b.c2);
    return b;
}

}  // namespace sssval
