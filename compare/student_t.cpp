// Student's t distribution; see student_t.h.
#include "compare/student_t.h"

#include <cmath>
#include <limits>

namespace sssval {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The continued fraction of I_x(a, b) (A&S 26.5.8) by the modified Lentz algorithm (Numerical
// Recipes 3rd ed. section 6.4, "betacf"); converges fast for x < (a + 1) / (a + b + 2).
double BetaContinuedFraction(double a, double b, double x) {
    constexpr double kTiny = 1e-300;
    constexpr double kEps = 1e-16;
    const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
    double c = 1.0;
    double d = 1.0 - qab * x / qap;
    if (std::abs(d) < kTiny) d = kTiny;
    d = 1.0 / d;
    double h = d;
    for (int m = 1; m <= 10000; ++m) {
        const double m2 = 2.0 * m;
        double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if (std::abs(d) < kTiny) d = kTiny;
        c = 1.0 + aa / c;
        if (std::abs(c) < kTiny) c = kTiny;
        d = 1.0 / d;
        h *= d * c;
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if (std::abs(d) < kTiny) d = kTiny;
        c = 1.0 + aa / c;
        if (std::abs(c) < kTiny) c = kTiny;
        d = 1.0 / d;
        const double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1.0) < kEps) break;
    }
    return h;
}

// log(x) given x and 1 - x, accurate also for x near 1.
double LogOf(double x, double one_minus_x) {
    return one_minus_x < 0.5 ? std::log1p(-one_minus_x) : std::log(x);
}

// x^a (1 - x)^b / (a B(a, b)), the prefactor of the continued fraction, in logarithms.
double BetaPrefactor(double a, double b, double x, double one_minus_x) {
    const double log_beta = std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
    return std::exp(a * LogOf(x, one_minus_x) + b * LogOf(one_minus_x, x) - log_beta) / a;
}

// Beyond this many degrees of freedom the t tail is the normal one: they differ by less than
// (1 + t^4) / nu relative (4e-5 at t = 8), about what lgamma's cancellation in log B(nu/2, 1/2)
// would leave of the beta evaluation (~1e-16 lgamma(nu/2) absolute: 1e-6 at nu = 1e9).
constexpr double kNormalDof = 1e8;

}  // namespace

double RegularizedIncompleteBeta(double a, double b, double x, double one_minus_x) {
    if (one_minus_x < 0) one_minus_x = 1.0 - x;
    if (!(a > 0 && b > 0) || std::isnan(x) || std::isnan(one_minus_x))
        return std::numeric_limits<double>::quiet_NaN();
    if (x <= 0) return 0.0;
    if (one_minus_x <= 0) return 1.0;
    if (x < (a + 1.0) / (a + b + 2.0))
        return BetaPrefactor(a, b, x, one_minus_x) * BetaContinuedFraction(a, b, x);
    return 1.0 - BetaPrefactor(b, a, one_minus_x, x) * BetaContinuedFraction(b, a, one_minus_x);
}

double StudentTTwoSidedP(double t, double dof) {
    if (std::isnan(t) || !(dof > 0)) return std::numeric_limits<double>::quiet_NaN();
    t = std::abs(t);
    if (std::isinf(t)) return 0.0;
    if (dof >= kNormalDof) return std::erfc(t / std::sqrt(2.0));
    // x = nu / (nu + t^2) and 1 - x = t^2 / (nu + t^2), both without cancellation; for t^2
    // beyond the double range the tail is 0 (t = 1e160 with nu = 1 gives ~6e-161, still fine).
    const double t2 = t * t;
    if (std::isinf(t2)) return 0.0;
    const double denominator = dof + t2;
    return RegularizedIncompleteBeta(0.5 * dof, 0.5, dof / denominator, t2 / denominator);
}

double StudentTTwoSidedQuantile(double alpha, double dof) {
    if (!(alpha > 0 && alpha < 1) || !(dof > 0)) return std::numeric_limits<double>::quiet_NaN();
    // Bracket: the tail falls monotonically from 1 at t = 0; double hi until it is below alpha
    // (for nu = 1 and alpha = 1e-300 that is t ~ 6e299, still a double).
    double lo = 0.0, hi = 1.0;
    while (StudentTTwoSidedP(hi, dof) > alpha) {
        lo = hi;
        hi *= 2.0;
        if (std::isinf(hi)) return kInfinity;
    }
    for (int i = 0; i < 2000; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (StudentTTwoSidedP(mid, dof) > alpha ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

double WelchSatterthwaiteDof(double v1, double nu1, double v2, double nu2) {
    const double sum = v1 + v2;
    if (!(sum > 0)) return kInfinity;
    // In the shares w_i = v_i / (v1 + v2): 1 / (w1^2 / nu1 + w2^2 / nu2), scale-free (no
    // underflow of v^2 for tiny variances).
    const double w1 = v1 / sum, w2 = v2 / sum;
    const double denominator =
        (std::isinf(nu1) ? 0.0 : w1 * w1 / nu1) + (std::isinf(nu2) ? 0.0 : w2 * w2 / nu2);
    if (!(denominator > 0)) return kInfinity;
    return 1.0 / denominator;
}

}  // namespace sssval
