// The tabulated Monte Carlo total reflectance (reference_total.h).
#include "diffusion/reference_total.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include "core/format.h"

namespace sssval {

#include "diffusion/reference_total_table.inc"

namespace {

// Monotone piecewise-cubic Hermite interpolation (Fritsch & Carlson 1980, with the harmonic-mean
// slopes of Fritsch & Butland 1984): no overshoot between the tabulated MC values, exact at the
// nodes, C1. x strictly increasing, x.front() <= t <= x.back().
// The basis stays in its factored form rather than core/cubic_hermite.h's expanded one: the two
// round differently, and moving would change this model's values in the last digits
// (docs/formulas.md#cubic-hermite-interpolation).
double MonotoneCubic(std::span<const double> x, std::span<const double> y, double t) {
    const std::size_t n = x.size();
    std::size_t k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), t) - x.begin());
    k = std::clamp<std::size_t>(k, 1, n - 1) - 1;  // interval [x_k, x_{k+1}]
    auto secant = [&](std::size_t i) { return (y[i + 1] - y[i]) / (x[i + 1] - x[i]); };
    auto slope = [&](std::size_t i) {
        if (i == 0) return secant(0);
        if (i == n - 1) return secant(n - 2);
        const double a = secant(i - 1), b = secant(i);
        if (a * b <= 0.0) return 0.0;
        const double ha = x[i] - x[i - 1], hb = x[i + 1] - x[i];
        // weighted harmonic mean (Fritsch-Butland): keeps the cubic monotone on each interval
        return 3.0 * (ha + hb) / ((2.0 * hb + ha) / a + (hb + 2.0 * ha) / b);
    };
    const double h = x[k + 1] - x[k], s = (t - x[k]) / h;
    const double h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s), h10 = s * (1.0 - s) * (1.0 - s);
    const double h01 = s * s * (3.0 - 2.0 * s), h11 = s * s * (s - 1.0);
    return h00 * y[k] + h10 * h * slope(k) + h01 * y[k + 1] + h11 * h * slope(k + 1);
}

}  // namespace

Evaluation ReferenceTotalReflectance(double reduced_albedo, double eta) {
    if (!(reduced_albedo >= 0.0 && reduced_albedo <= 1.0))
        RejectValue("alpha'", reduced_albedo, "must be in [0, 1] (reduced albedo)");
    if (!(eta > 0.0 && std::isfinite(eta))) RejectValue("eta", eta, "must be finite and > 0");
    using G = ReferenceTotalGrid;
    unsigned flags = kValid;
    const double eta_lo = G::kEta[0], eta_hi = G::kEta[G::kEtaPoints - 1];
    if (eta < eta_lo || eta > eta_hi) flags |= kFitOutOfRange;
    const double e = std::clamp(eta, eta_lo, eta_hi);
    const double u = std::sqrt(1.0 - reduced_albedo);
    double column[G::kEtaPoints];
    for (int j = 0; j < G::kEtaPoints; ++j) column[j] = MonotoneCubic(G::kU, G::kTotal[j], u);
    const double value = MonotoneCubic(G::kEta, column, e);
    return {std::clamp(value, 0.0, 1.0), flags};
}

}  // namespace sssval
