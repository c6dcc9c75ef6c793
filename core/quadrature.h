#pragma once
// Deterministic adaptive quadrature for exact references (docs/design.md#conventions: quadrature is
// explicit, with its tolerance a parameter, never a hidden fixed sample count).
//
// Gauss-Kronrod 7/15 on each interval (nodes and weights as in QUADPACK's qk15), global
// adaptive bisection of the interval with the largest error estimate, and a compensated sum
// of the interval contributions.

#include <cmath>
#include <cstddef>
#include <limits>
#include <queue>
#include <vector>

namespace sssval {

struct QuadratureResult {
    double value = 0.0;
    double error_estimate = 0.0;
    int evaluations = 0;
    bool converged = false;
};

/// Kahan-Babuska (Neumaier) compensated sum: exact-order accumulation for quadrature pieces
/// and tallies, where plain summation loses the small terms to cancellation.
struct CompensatedSum {
    double sum = 0.0, compensation = 0.0;
    void Add(double v) {
        const double t = sum + v;
        compensation += std::abs(sum) >= std::abs(v) ? (sum - t) + v : (v - t) + sum;
        sum = t;
    }
    double Value() const { return sum + compensation; }
};

namespace quadrature_detail {

// Gauss-Kronrod 15-point abscissae on [-1, 1] (positive half, descending) and weights;
// kGaussWeights are the 7-point Gauss weights at the odd-indexed Kronrod nodes (and 0).
inline constexpr double kKronrodNodes[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
inline constexpr double kKronrodWeights[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
inline constexpr double kGaussWeights[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct Interval {
    double a, b, value, error;
    bool operator<(const Interval& other) const { return error < other.error; }
};

template <typename F>
Interval Kronrod15(const F& f, double a, double b) {
    const double center = 0.5 * (a + b), half = 0.5 * (b - a);
    const double f_center = f(center);
    double kronrod = f_center * kKronrodWeights[7];
    double gauss = f_center * kGaussWeights[3];
    for (int j = 0; j < 7; ++j) {
        const double dx = half * kKronrodNodes[j];
        const double pair = f(center - dx) + f(center + dx);
        kronrod += kKronrodWeights[j] * pair;
        if (j % 2 == 1) gauss += kGaussWeights[j / 2] * pair;
    }
    return {a, b, kronrod * half, std::abs((kronrod - gauss) * half)};
}

}  // namespace quadrature_detail

/// \brief Adaptive integral of f over the finite interval [a, b].
/// \param rel_tol stop when the total error estimate is below rel_tol * |integral|
/// \param abs_tol ... or below abs_tol
/// \param max_intervals bound on the number of subintervals (converged = false when reached)
template <typename F>
QuadratureResult Integrate(const F& f, double a, double b, double rel_tol = 1e-10,
                           double abs_tol = 0.0, int max_intervals = 20000) {
    using quadrature_detail::Interval;
    QuadratureResult result;
    if (!(b > a)) return result;
    std::priority_queue<Interval> queue;
    queue.push(quadrature_detail::Kronrod15(f, a, b));
    result.evaluations = 15;
    double total = queue.top().value, error = queue.top().error;
    while (error > std::max(abs_tol, rel_tol * std::abs(total)) &&
           static_cast<int>(queue.size()) < max_intervals) {
        Interval worst = queue.top();
        queue.pop();
        const double mid = 0.5 * (worst.a + worst.b);
        if (!(mid > worst.a && mid < worst.b)) {  // interval at machine resolution: keep it
            queue.push(worst);
            break;
        }
        const Interval left = quadrature_detail::Kronrod15(f, worst.a, mid);
        const Interval right = quadrature_detail::Kronrod15(f, mid, worst.b);
        result.evaluations += 30;
        total += left.value + right.value - worst.value;
        error += left.error + right.error - worst.error;
        queue.push(left);
        queue.push(right);
    }
    // Re-sum the final partition with a compensated (Kahan-Babuska) sum: the running totals
    // above accumulate cancellation from every split.
    CompensatedSum sum;
    double err = 0.0;
    while (!queue.empty()) {
        sum.Add(queue.top().value);
        err += queue.top().error;
        queue.pop();
    }
    result.value = sum.Value();
    result.error_estimate = err;
    result.converged = err <= std::max(abs_tol, rel_tol * std::abs(result.value));
    return result;
}

/// \brief Adaptive integral of f over [a, inf) via the substitution x = a + t/(1-t), t in [0,1).
template <typename F>
QuadratureResult IntegrateToInfinity(const F& f, double a, double rel_tol = 1e-10,
                                     double abs_tol = 0.0, int max_intervals = 20000) {
    auto mapped = [&](double t) {
        const double one_minus = 1.0 - t;
        if (one_minus <= 0) return 0.0;
        const double x = a + t / one_minus;
        const double v = f(x) / (one_minus * one_minus);
        return std::isfinite(v) ? v : 0.0;
    };
    return Integrate(mapped, 0.0, 1.0, rel_tol, abs_tol, max_intervals);
}

/// \brief Sum of adaptive integrals over consecutive [points[i], points[i+1]] (breakpoints at
/// the integrand's kinks or peaks), plus [points.back(), inf) when to_infinity; the pieces are
/// added with a compensated sum and the result is converged only if every piece is.
template <typename F>
QuadratureResult IntegratePiecewise(const F& f, const std::vector<double>& points, bool to_infinity,
                                    double rel_tol) {
    QuadratureResult result;
    result.converged = true;
    CompensatedSum sum;
    auto add = [&](const QuadratureResult& piece) {
        result.converged = result.converged && piece.converged;
        result.error_estimate += piece.error_estimate;
        result.evaluations += piece.evaluations;
        sum.Add(piece.value);
    };
    for (std::size_t i = 0; i + 1 < points.size(); ++i)
        add(Integrate(f, points[i], points[i + 1], rel_tol));
    if (to_infinity) add(IntegrateToInfinity(f, points.back(), rel_tol));
    result.value = sum.Value();
    return result;
}

}  // namespace sssval
