#include "render/profile_table.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/cubic_hermite.h"
#include "core/errors.h"
#include "core/parallel_loop.h"
#include "core/quadrature.h"

namespace sssval::render {
namespace {

// Fritsch-Carlson node slopes for values y on a uniform grid of step h.
void MonotoneSlopes(const double* y, std::size_t n, double h, double* m) {
    std::vector<double> secant(n - 1);
    for (std::size_t j = 0; j + 1 < n; ++j) secant[j] = (y[j + 1] - y[j]) / h;
    m[0] = secant[0];
    m[n - 1] = secant[n - 2];
    for (std::size_t j = 1; j + 1 < n; ++j) {
        const double a = secant[j - 1], b = secant[j];
        // Harmonic mean of the neighbouring secants where they agree in sign, else flat
        // (Fritsch & Carlson's condition; the harmonic mean keeps alpha, beta <= 3 on a uniform
        // grid [Fritsch & Butland 1984]).
        m[j] = a * b > 0.0 ? 2.0 * a * b / (a + b) : 0.0;
    }
}

}  // namespace

const char* ToString(ProfileEval eval) {
    return eval == ProfileEval::kDirect ? "direct" : "table";
}

ProfileSet::ProfileSet(std::vector<Function> profiles, double r_min, double r_max, ProfileEval eval,
                       double sample_radius, int threads)
    : direct_(std::move(profiles)),
      eval_(eval),
      r_min_(r_min),
      r_max_(r_max),
      sample_radius_(sample_radius) {
    if (!(r_min > 0.0 && r_max > r_min && std::isfinite(r_max)))
        throw BadInput("profile table: the range must satisfy 0 < r_min < r_max");
    if (!(sample_radius >= 0.0 && std::isfinite(sample_radius)))
        throw BadInput("profile table: the sample radius must be >= 0");

    at_r_min_.resize(direct_.size());
    for (std::size_t k = 0; k < direct_.size(); ++k) {
        at_r_min_[k] = direct_[k](r_min);
        if (!std::isfinite(at_r_min_[k]))
            throw BadInput(
                "profile table: a profile is not finite at r = " + std::to_string(r_min) + " mm");
    }
    if (eval != ProfileEval::kTable) return;
    const double decades = std::log10(r_max / r_min);
    const auto nodes = static_cast<std::size_t>(std::ceil(decades * kNodesPerDecade)) + 1;
    log_r_min_ = std::log(r_min);
    step_ = (std::log(r_max) - log_r_min_) / static_cast<double>(nodes - 1);
    inv_step_ = 1.0 / step_;
    log_r_.resize(nodes);
    for (std::size_t j = 0; j < nodes; ++j) log_r_[j] = log_r_min_ + step_ * static_cast<double>(j);
    y_.resize(direct_.size() * nodes);
    m_.resize(y_.size());
    logarithmic_.resize(direct_.size());
    // The values, item k * nodes + j for profile k at node j (in parallel: each its own slot).
    ParallelItems(y_.size(), ParallelWorkers(threads, y_.size()), [&](unsigned, std::size_t i) {
        const std::size_t k = i / nodes, j = i % nodes;
        const double r = j == 0 ? r_min : (j + 1 == nodes ? r_max : std::exp(log_r_[j]));
        y_[i] = direct_[k](r);
        if (!std::isfinite(y_[i]))
            throw BadInput("profile table: a profile is not finite at r = " + std::to_string(r) +
                           " mm");
    });
    for (std::size_t k = 0; k < direct_.size(); ++k) {
        double* y = &y_[k * nodes];
        bool positive = true;
        for (std::size_t j = 0; j < nodes; ++j) positive = positive && y[j] > 0.0;
        logarithmic_[k] = positive ? 1 : 0;
        if (positive)
            for (std::size_t j = 0; j < nodes; ++j) y[j] = std::log(y[j]);
        MonotoneSlopes(y, nodes, step_, &m_[k * nodes]);
    }
    if (sample_radius_ == 0.0) return;
    // The disc-mean kernel on its own log grid [R / 100, 8 R].
    kernel_lo_ = std::log(kKernelInner * sample_radius_);
    const double kernel_hi = std::log(kKernelOuter * sample_radius_);
    const auto knodes = static_cast<std::size_t>(std::ceil((kernel_hi - kernel_lo_) /
                                                           std::log(10.0) * kNodesPerDecade)) +
                        1;
    kernel_step_ = (kernel_hi - kernel_lo_) / static_cast<double>(knodes - 1);
    kernel_nodes_ = knodes;
    ky_.resize(direct_.size() * knodes);
    km_.resize(ky_.size());
    // logarithmic_ holds the kernels' flags after the profiles' (k + Size()).
    logarithmic_.resize(2 * direct_.size(), 1);
    ParallelItems(ky_.size(), ParallelWorkers(threads, ky_.size()), [&](unsigned, std::size_t i) {
        const std::size_t k = i / knodes, j = i % knodes;
        ky_[i] = DiscMean(k, std::exp(kernel_lo_ + kernel_step_ * static_cast<double>(j)));
        if (!std::isfinite(ky_[i])) throw BadInput("profile table: a disc mean is not finite");
    });
    for (std::size_t k = 0; k < direct_.size(); ++k) {
        double* y = &ky_[k * knodes];
        bool positive = true;
        for (std::size_t j = 0; j < knodes; ++j) positive = positive && y[j] > 0.0;
        // As the profile itself: in ln K, or in K where a disc mean is <= 0 (a table model that
        // is 0 beyond its radii, the classical multipole's T where it goes negative).
        logarithmic_[direct_.size() + k] = positive ? 1 : 0;
        if (positive)
            for (std::size_t j = 0; j < knodes; ++j) y[j] = std::log(y[j]);
        MonotoneSlopes(y, knodes, kernel_step_, &km_[k * knodes]);
    }
}

double ProfileSet::DiscMean(std::size_t k, double d) const {
    // Mean of Rd over the disc of radius R centred at distance d from the origin, as a radial
    // integral: the circle of radius r meets the disc in an arc of angle 2 theta(r),
    // cos theta = (r^2 + d^2 - R^2) / (2 r d); for d < R the disc holds the whole circle for
    // r < R - d [e.g. the "disc overlap" integral of Jensen & Buhler 2002's near field].
    const double radius = sample_radius_, r2 = radius * radius;
    // Table mode: the table (below r_min it is held at r_min, as here).
    const bool table = eval_ == ProfileEval::kTable && !log_r_.empty();
    const Function& f = direct_[k];
    const double lo = r_min_;
    auto rd = [this, table, &f, k, lo](double r) {
        return table ? One(k, std::max(r, lo)) : f(std::max(r, lo));
    };
    auto full = [&rd](double r) { return rd(r) * 2.0 * std::numbers::pi * r; };
    auto arc = [&rd, d, r2](double r) {
        if (!(r > 0.0)) return 0.0;
        const double c = std::clamp((r * r + d * d - r2) / (2.0 * r * d), -1.0, 1.0);
        return rd(r) * 2.0 * std::acos(c) * r;
    };
    CompensatedSum sum;
    const double a = std::abs(radius - d), b = radius + d;
    if (d < radius) {
        // The inner full circles, split at r_min and geometrically (1/r profiles).
        double x = 0.0;
        for (double y : {std::min(lo, a), a / 64.0, a / 8.0, a}) {
            if (y > x) sum.Add(quadrature_detail::Kronrod15(full, x, y).value);
            x = std::max(x, y);
        }
    }
    // The arc part on [|R - d|, R + d], with r = a + (b - a) (1 - cos t) / 2, t in [0, pi]:
    // the arc angle's square-root ends become smooth in t. Pieces in t refine towards t = 0
    // (r -> 0 when d = R, where a 1/r profile times r varies fastest).
    auto arc_t = [&arc, a, b](double t) {
        const double r = a + 0.5 * (b - a) * (1.0 - std::cos(t));
        return arc(r) * 0.5 * (b - a) * std::sin(t);
    };
    const double pi = std::numbers::pi;
    const double cuts[] = {0.0, pi / 256, pi / 64, pi / 16, pi / 4, pi / 2, 3 * pi / 4, pi};
    for (std::size_t i = 0; i + 1 < std::size(cuts); ++i)
        sum.Add(quadrature_detail::Kronrod15(arc_t, cuts[i], cuts[i + 1]).value);
    return sum.Value() / (std::numbers::pi * r2);
}

void ProfileSet::Evaluate(double r, double* out) const {
    const std::size_t n = direct_.size();
    if (!(r > r_min_)) {
        for (std::size_t k = 0; k < n; ++k) out[k] = at_r_min_[k];
        return;
    }
    if (eval_ == ProfileEval::kDirect || !(r < r_max_)) {
        for (std::size_t k = 0; k < n; ++k) out[k] = direct_[k](r);
        return;
    }
    const std::size_t nodes = log_r_.size();
    const double s = (std::log(r) - log_r_min_) * inv_step_;
    const auto j = std::min(static_cast<std::size_t>(s), nodes - 2);
    const double t = s - static_cast<double>(j);
    const CubicHermite piece(t);  // on [j, j + 1], shared by every profile
    for (std::size_t k = 0; k < n; ++k) {
        const double* y = &y_[k * nodes + j];
        const double* m = &m_[k * nodes + j];
        const double v = piece(y[0], m[0], y[1], m[1], step_);
        out[k] = logarithmic_[k] ? std::exp(v) : v;
    }
}

double ProfileSet::One(std::size_t k, double r) const {
    if (!(r > r_min_)) return at_r_min_[k];
    if (eval_ == ProfileEval::kDirect || !(r < r_max_)) return direct_[k](r);
    const std::size_t nodes = log_r_.size();
    const double s = (std::log(r) - log_r_min_) * inv_step_;
    const auto j = std::min(static_cast<std::size_t>(s), nodes - 2);
    const double t = s - static_cast<double>(j);
    const double t2 = t * t, t3 = t2 * t;
    const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0, h10 = t3 - 2.0 * t2 + t;
    const double h01 = -2.0 * t3 + 3.0 * t2, h11 = t3 - t2;
    const double* y = &y_[k * nodes + j];
    const double* m = &m_[k * nodes + j];
    const double v = h00 * y[0] + h10 * step_ * m[0] + h01 * y[1] + h11 * step_ * m[1];
    return logarithmic_[k] ? std::exp(v) : v;
}

void ProfileSet::Mass(double rho, double* out) const {
    std::vector<double> values(direct_.size());
    for (std::size_t k = 0; k < direct_.size(); ++k) {
        // The windowed integral of the kernel K itself (what the points' weights estimate).
        auto ring = [&](double r) {
            Kernel(r, values.data());
            const double w = 1.0 - (r / rho) * (r / rho);
            return values[k] * 2.0 * std::numbers::pi * r * w * w;
        };
        CompensatedSum sum;
        for (int i = 0; i < 8; ++i)
            sum.Add(quadrature_detail::Kronrod15(ring, rho * i / 8.0, rho * (i + 1) / 8.0).value);
        out[k] = sum.Value();
    }
}

void ProfileSet::Kernel(double d, double* out) const {
    const double radius = sample_radius_;
    if (radius == 0.0 || d >= kKernelOuter * radius) return Evaluate(d, out);
    const std::size_t n = direct_.size();
    if (eval_ == ProfileEval::kDirect) {
        for (std::size_t k = 0; k < n; ++k)
            out[k] = DiscMean(k, std::max(d, kKernelInner * radius));
        return;
    }
    // Below R / 100 the disc mean is flat (it changes as (d / R)^2): held at R / 100.
    const double s =
        (std::max(std::log(std::max(d, 1e-300)), kernel_lo_) - kernel_lo_) / kernel_step_;
    const auto j = std::min(static_cast<std::size_t>(s), kernel_nodes_ - 2);
    const double t = s - static_cast<double>(j);
    const CubicHermite piece(t);
    for (std::size_t k = 0; k < n; ++k) {
        const double* y = &ky_[k * kernel_nodes_ + j];
        const double* m = &km_[k * kernel_nodes_ + j];
        const double v = piece(y[0], m[0], y[1], m[1], kernel_step_);
        out[k] = logarithmic_[n + k] ? std::exp(v) : v;
    }
}

}  // namespace sssval::render
