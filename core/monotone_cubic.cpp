// The interpolant of core/monotone_cubic.h.
#include "core/monotone_cubic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/cubic_hermite.h"
#include "core/errors.h"

namespace sssval {
namespace {

// Hyman's filter of one slope against the secants on its two sides (one side at an end).
double Filter(double slope, double secant_left, double secant_right) {
    if (secant_left * secant_right <= 0) return 0.0;  // an extremum (or a flat piece) of the data
    if (slope * secant_left <= 0) return 0.0;
    const double bound = 3.0 * std::min(std::abs(secant_left), std::abs(secant_right));
    return std::copysign(std::min(std::abs(slope), bound), secant_left);
}

}  // namespace

MonotoneCubic::MonotoneCubic(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
    const size_t n = x_.size();
    if (n < 2) throw BadInput("an interpolant needs at least two nodes");
    if (y_.size() != n) throw BadInput("an interpolant needs one value per node");
    for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(x_[i]) || !std::isfinite(y_[i]))
            throw BadInput("an interpolant's nodes must be finite");
        if (i > 0 && !(x_[i] > x_[i - 1]))
            throw BadInput("an interpolant's nodes must be strictly increasing");
    }
    std::vector<double> h(n - 1), secant(n - 1);
    for (size_t i = 0; i + 1 < n; ++i) {
        h[i] = x_[i + 1] - x_[i];
        secant[i] = (y_[i + 1] - y_[i]) / h[i];
    }
    slope_.assign(n, secant[0]);
    if (n == 2) return;  // the straight line
    for (size_t i = 1; i + 1 < n; ++i) {
        // Derivative at x_i of the parabola through nodes i-1, i, i+1.
        const double parabola = (h[i] * secant[i - 1] + h[i - 1] * secant[i]) / (h[i - 1] + h[i]);
        slope_[i] = Filter(parabola, secant[i - 1], secant[i]);
    }
    // One-sided derivatives at the ends: of the cubic through the four end nodes (the
    // parabola through three when there are only three), filtered against the end secant.
    const size_t k = std::min<size_t>(n, 4);
    std::vector<size_t> first(k), last(k);
    for (size_t i = 0; i < k; ++i) {
        first[i] = i;
        last[i] = n - 1 - i;
    }
    slope_[0] = Filter(InterpolatingSlope(first), secant[0], secant[0]);
    slope_[n - 1] = Filter(InterpolatingSlope(last), secant[n - 2], secant[n - 2]);
}

double MonotoneCubic::InterpolatingSlope(const std::vector<size_t>& nodes) const {
    // d/dt of the Lagrange polynomial through the nodes, at the first of them (x0):
    // L_0'(x0) = sum_{k != 0} 1 / (x0 - x_k), L_j'(x0) = prod_{k != 0, j} (x0 - x_k) /
    // prod_{k != j} (x_j - x_k).
    const double x0 = x_[nodes[0]];
    double slope = 0.0;
    for (size_t j = 0; j < nodes.size(); ++j) {
        double weight = 0.0;
        if (j == 0) {
            for (size_t k = 1; k < nodes.size(); ++k) weight += 1.0 / (x0 - x_[nodes[k]]);
        } else {
            double numerator = 1.0, denominator = 1.0;
            for (size_t k = 0; k < nodes.size(); ++k) {
                if (k == j) continue;
                if (k != 0) numerator *= x0 - x_[nodes[k]];
                denominator *= x_[nodes[j]] - x_[nodes[k]];
            }
            weight = numerator / denominator;
        }
        slope += weight * y_[nodes[j]];
    }
    return slope;
}

double MonotoneCubic::operator()(double t) const {
    t = std::clamp(t, x_.front(), x_.back());
    const size_t j = std::min<size_t>(
        static_cast<size_t>(std::upper_bound(x_.begin(), x_.end(), t) - x_.begin()) - 1,
        x_.size() - 2);
    const double h = x_[j + 1] - x_[j];
    const double s = (t - x_[j]) / h;
    return CubicHermite(s)(y_[j], slope_[j], y_[j + 1], slope_[j + 1], h);
}

}  // namespace sssval
