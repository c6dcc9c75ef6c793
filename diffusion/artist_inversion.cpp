#include "diffusion/artist_inversion.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/errors.h"
#include "core/format.h"

namespace sssval {
namespace {

constexpr int kMaxIterations = 200;

}  // namespace

OpticalParams ArtistMedium(double alpha_prime, double mean_free_path,
                           const ArtistSurface& surface) {
    if (!(alpha_prime >= 0.0 && alpha_prime <= 1.0))
        throw BadInput("alpha' = " + FormatSignificant(alpha_prime, 17) + ": must be in [0, 1]");
    if (!(std::isfinite(mean_free_path) && mean_free_path > 0.0))
        throw BadInput("mean free path = " + FormatSignificant(mean_free_path, 17) +
                       ": must be finite and > 0 (mm)");
    OpticalParams p;
    const double sigma_t_prime = 1.0 / mean_free_path;
    // sigma_a from (1 - alpha') directly, not sigma_t' - sigma_s': exactly 0 at alpha' = 1.
    p.sigma_a = (1.0 - alpha_prime) * sigma_t_prime;
    p.g = surface.g;
    p.sigma_s = alpha_prime * sigma_t_prime / (1.0 - surface.g);
    p.eta = surface.eta;
    p.thickness = surface.thickness;
    p.eta_below = surface.eta_below;
    p.Validate();
    return p;
}

ArtistSolution InvertArtistTarget(std::string_view model, const ArtistTarget& target,
                                  const ArtistSurface& surface, const ModelOptions& options,
                                  double alpha_tolerance) {
    if (!FindModel(model)) throw BadInput("unknown model '" + std::string(model) + "'");
    if (std::isnan(target.albedo)) throw BadInput("albedo = nan: must be a number");
    ArtistMedium(1.0, target.mean_free_path, surface);  // validates l and the surface

    ArtistSolution solution;
    auto no_solution = [&](std::string reason) {
        solution.flags = kNoSolution;
        solution.reason = std::move(reason);
        return solution;
    };
    if (!(target.albedo > 0.0 && target.albedo < 1.0))
        return no_solution("albedo = " + FormatSignificant(target.albedo, 17) +
                           ": must be in (0, 1)");

    unsigned last_flags = kValid;
    auto total_at = [&](double alpha) {
        ++solution.evaluations;
        const Evaluation e =
            MakeProfile(model, ArtistMedium(alpha, target.mean_free_path, surface), options)
                ->TotalReflectance();
        last_flags = e.flags;
        return e.value;
    };

    // f(alpha') = Rd_tot(alpha') - A on [0, 1].
    double a = 0.0, fa = total_at(a) - target.albedo;
    double b = 1.0, fb = total_at(b) - target.albedo;
    if (fa > 0.0)
        return no_solution("albedo = " + FormatSignificant(target.albedo, 17) +
                           " is below the model's total " +
                           FormatSignificant(fa + target.albedo, 17) + " at alpha' = 0");
    if (fb < 0.0)
        return no_solution("albedo = " + FormatSignificant(target.albedo, 17) +
                           " exceeds the model's largest total " +
                           FormatSignificant(fb + target.albedo, 17) +
                           " (alpha' = 1, no absorption)");

    // Brent's method (Brent 1973, "zeroin"): inverse quadratic interpolation or secant steps,
    // falling back to bisection, always keeping the root bracketed by [b, c].
    double c = a, fc = fa, d = b - a, e = d;
    bool converged = fb == 0.0;
    for (int iteration = 0; iteration < kMaxIterations && !converged; ++iteration) {
        if ((fb > 0.0) == (fc > 0.0)) {
            c = a;
            fc = fa;
            d = e = b - a;
        }
        if (std::abs(fc) < std::abs(fb)) {
            a = b, fa = fb;
            b = c, fb = fc;
            c = a, fc = fa;
        }
        const double tolerance =
            2.0 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * alpha_tolerance;
        const double half = 0.5 * (c - b);
        if (std::abs(half) <= tolerance || fb == 0.0) {
            converged = true;
            break;
        }
        if (std::abs(e) >= tolerance && std::abs(fa) > std::abs(fb)) {
            double p, q;
            const double s = fb / fa;
            if (a == c) {  // secant
                p = 2.0 * half * s;
                q = 1.0 - s;
            } else {  // inverse quadratic interpolation
                const double qa = fa / fc, r = fb / fc;
                p = s * (2.0 * half * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0.0) q = -q;
            p = std::abs(p);
            if (2.0 * p < std::min(3.0 * half * q - std::abs(tolerance * q), std::abs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = half;
                e = d;
            }
        } else {
            d = half;
            e = d;
        }
        a = b, fa = fb;
        b += std::abs(d) > tolerance ? d : (half > 0.0 ? tolerance : -tolerance);
        fb = total_at(b) - target.albedo;
    }

    solution.alpha_prime = b;
    solution.params = ArtistMedium(b, target.mean_free_path, surface);
    solution.total = total_at(b);
    solution.flags = last_flags | (converged ? kValid : kNotConverged);
    return solution;
}

}  // namespace sssval
