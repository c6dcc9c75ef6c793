#pragma once
// Summation of the Donner-Jensen image series of slab models (docs/formulas.md sections 5.3, 5.4,
// 7).
//
// Image pair j = +-k of a slab with extrapolated thickness L sits about 2 k L away from the
// exit plane, so its contribution is damped by about e^{-2 sigma_tr L k}
// (docs/formulas.md#54-r-and-t-weights) and, at
// sigma_tr -> 0, only algebraically: the +k and -k pairs cancel to leading order and the pair
// term falls like k^-3. A tail after k is then bounded by
//   t_k * min(k/2, 1/expm1(2 sigma_tr L))          (sum_{i>k} (k/i)^3 <= k/2; geometric series)
// which is the automatic stopping rule below. At sigma_a = 0 this needs ~1e6 pairs for a 1e-12
// tail, so the series is capped and the result flagged as not converged; the slab models then
// use the strip's eigenfunction series instead wherever it is affordable (slab_modes.h).
//
// References: [DonnerJensen2005], [dEonIrving2011].

#include <cmath>
#include <limits>

#include "core/quadrature.h"

namespace sssval {

/// Result of an image series: the sum, the number of pairs k = 1..pairs used, and whether it can
/// be trusted: converged is false when the automatic rule hit its cap, or when the images cancel
/// so much that the terms' own rounding (~4e-16 sum |t_k|) exceeds 1e-8 of the sum. The latter
/// happens far from the source, r >> L, where the slab profile decays faster than any single
/// image (e^{-sqrt(sigma_tr^2 + (pi/L)^2) r} against e^{-sigma_tr r}); the value there is noise.
struct ImageSeriesSum {
    double value = 0.0;
    int pairs = 0;
    bool converged = true;
    double magnitude = 0.0;  ///< sum of |term(k)|, the scale of the rounding error
    double error = 0.0;      ///< absolute error bound: rounding, plus the tail bound if capped
};

/// Controls of SumImagePairs.
struct ImageSeriesControl {
    int poles = -1;          ///< >= 0: exactly this many pairs; < 0: automatic
    double damping = 0.0;    ///< 2 sigma_tr L (dimensionless), >= 0
    int min_pairs = 2;       ///< automatic: never stop before this k (use > r / (2L) + 1)
    int max_pairs = 100000;  ///< automatic: cap; reaching it leaves converged = false
    double rel_tol = 1e-12;  ///< automatic: bound on the neglected tail relative to the sum
};

/// \brief The control of a slab profile at radius r (mm) with extrapolated thickness L (mm).
///
/// min_pairs guards against stopping while the pair terms are still flat in k (2kL < r). That
/// can only fool the rule under strong damping: when 2 sigma_tr L <= 1 the tail factor stays
/// >= 0.58 and no flat run of terms can pass the 1e-12 test, so the guard is dropped there.
inline ImageSeriesControl SlabImageControl(double r, double sigma_tr, double length, int poles,
                                           int max_pairs) {
    ImageSeriesControl control;
    control.poles = poles;
    control.damping = 2.0 * sigma_tr * length;
    control.max_pairs = max_pairs;
    if (control.damping > 1.0)
        control.min_pairs = static_cast<int>(std::fmin(std::ceil(r / (2.0 * length)), 1e6)) + 2;
    return control;
}

/// \brief True when every image at lateral distance >= r has e^{-sigma_tr rho} = 0 in double
///        (sigma_tr r > 800, beyond the smallest subnormal e^{-745}): the profile is exactly 0.
inline bool AllImagesUnderflow(double r, double sigma_tr) {
    return sigma_tr * r > 800.0;
}

/// \brief Sums term(0) + sum_{k>=1} term(k), where term(k) is the contribution of the image pairs
///        j = +k and j = -k together.
template <typename Term>
ImageSeriesSum SumImagePairs(const Term& term, const ImageSeriesControl& control) {
    constexpr double kTermRounding = 4e-16;  // relative rounding of one pair term
    ImageSeriesSum sum;
    const double first = term(0);
    // Compensated (Neumaier): pair terms alternate in size over many decades.
    CompensatedSum total;
    total.Add(first);
    double magnitude = std::abs(first);
    auto add = [&](double t) {
        total.Add(t);
        magnitude += std::abs(t);
    };
    bool capped = false;
    double last_tail = 0.0;
    if (control.poles >= 0) {
        for (int k = 1; k <= control.poles; ++k) add(term(k));
        sum.pairs = control.poles;
    } else {
        const double geometric = control.damping > 0 ? 1.0 / std::expm1(control.damping)
                                                     : std::numeric_limits<double>::infinity();
        int small_in_a_row = 0, k = 1;
        for (; k <= control.max_pairs; ++k) {
            const double t = term(k);
            add(t);
            const double tail = std::abs(t) * std::fmin(0.5 * k + 1.0, geometric);
            last_tail = tail;
            // Small: below the tolerance, or below the rounding floor of the terms already summed.
            const bool small = tail <= control.rel_tol * std::abs(total.Value()) ||
                               tail <= 0.1 * kTermRounding * magnitude;
            // Two in a row: one alone may sit at a sign change of the pair term.
            small_in_a_row = small ? small_in_a_row + 1 : 0;
            if (k >= control.min_pairs && small_in_a_row >= 2) break;
        }
        capped = k > control.max_pairs;
        sum.pairs = capped ? control.max_pairs : k;
    }
    sum.value = total.Value();
    sum.magnitude = magnitude;
    sum.error = kTermRounding * magnitude + (capped ? last_tail : 0.0);
    sum.converged = !capped && kTermRounding * magnitude <= 1e-8 * std::abs(sum.value);
    return sum;
}

/// \brief Closed-form sum over all images of sgn(c + 2jL) e^{-s |c + 2jL|}, j in Z:
///        sinh(s (L - c')) / sinh(s L) with c' = c mod 2L in (0, 2L); (L - c')/L at s = 0.
///        The plane integral of the flux of a whole image column (diffusion/point_source.h).
/// \param s sigma_tr (mm^-1) >= 0, \param length L (mm) > 0
inline double ImageColumnFluxTotal(double c, double s, double length) {
    const double two_l = 2.0 * length;
    double cp = std::fmod(c, two_l);
    if (cp < 0) cp += two_l;
    const double x = length - cp;  // |x| <= L
    if (s == 0.0) return x / length;
    // sinh(s x)/sinh(s L) = sgn(x) e^{s(|x|-L)} (1 - e^{-2s|x|}) / (1 - e^{-2sL}): no overflow.
    return std::copysign(std::exp(s * (std::abs(x) - length)), x) *
           std::expm1(-2.0 * s * std::abs(x)) / std::expm1(-2.0 * s * length);
}

/// \brief Closed-form sum over all images of [e^{-s|a + 2jL|} - e^{-s|b + 2jL|}] / (2 D s),
///        j in Z: the plane integral of the fluence of a column of positive images at a + 2jL
///        minus one of negative images at b + 2jL. Equals
///        2 sinh(s p) sinh(s q) / (sinh(s L) 2 D s), p = L - (a'+b')/2, q = (b'-a')/2,
///        with a', b' = a, b mod 2L; tends to p q / (L D) at s = 0.
inline double ImageColumnFluenceDifferenceTotal(double a, double b, double s, double length,
                                                double diffusion) {
    const double two_l = 2.0 * length;
    double ap = std::fmod(a, two_l), bp = std::fmod(b, two_l);
    if (ap < 0) ap += two_l;
    if (bp < 0) bp += two_l;
    const double p = length - 0.5 * (ap + bp), q = 0.5 * (bp - ap);  // |p| + |q| <= L
    if (s == 0.0) return p * q / (length * diffusion);
    // sinh(s x) = sgn(x) e^{s|x|} (-expm1(-2s|x|)) / 2 for each factor; the exponents combine
    // to e^{s(|p|+|q|-L)} <= 1.
    auto half_sinh_scaled = [s](double x) { return -std::expm1(-2.0 * s * std::abs(x)); };
    const double sign = std::copysign(1.0, p) * std::copysign(1.0, q);
    return sign * std::exp(s * (std::abs(p) + std::abs(q) - length)) * half_sinh_scaled(p) *
           half_sinh_scaled(q) / (half_sinh_scaled(length) * 2.0 * diffusion * s);
}

}  // namespace sssval
