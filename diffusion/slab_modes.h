#pragma once
// Modal (eigenfunction) form of the slab diffusion Green's function, the far-field companion of
// the image series (diffusion/image_series.h).
//
// The Donner-Jensen images (docs/formulas.md sections 5.3, 7) make the fluence vanish on the
// extrapolated faces z = -z_b(top) and z = d + z_b(bottom), a strip of width L. Summed over ALL
// images they equal
//   G(r, z; z') = sum_{n>=1} (2/L) sin(k_n (z + z_b)) sin(k_n (z' + z_b)) K0(kappa_n r) / (2 pi D),
//   k_n = n pi / L,  kappa_n = sqrt(sigma_tr^2 + k_n^2),
// the Green's function of -D lap(phi) + sigma_a phi = delta in the strip. Far from the source
// (r >~ L) the images cancel to many digits (their sum decays like e^{-kappa_1 r}, each image like
// e^{-sigma_tr r}) while the modes converge after a handful of terms, ~e^{-n pi r / L}. Near the
// source the modes need ~13 L / r terms but stay accurate (1e-14 against converged images down to
// r = 1e-4 L); the images converge faster there unless absorption is weak (only algebraically at
// sigma_a = 0). PreferSlabModes encodes the choice; a mode sum that cancels (SlabModeSum::Precise)
// falls back to the images.
//
// References: [DonnerJensen2005]; the strip eigenfunction expansion is standard (e.g. Carslaw
// and Jaeger's Green's functions, or [Kienle1997] for slabs).

#include <cmath>
#include <numbers>

namespace sssval {

/// \brief Whether a slab model with all images (poles < 0) should use the modes at radius r:
///        for r >= 0.01 L (at most ~1300 modes, and the images there already cancel to a few
///        digits as r approaches L); under weak damping (2 sigma_tr L < 1, where the images
///        converge slowly, at sigma_a = 0 only algebraically) down to r = 1e-4 L (~1.3e5 modes,
///        a few ms). Nearer the source the images converge faster.
inline bool PreferSlabModes(double r, double sigma_tr, double length, int poles) {
    if (poles >= 0) return false;  // an explicit pole count asks for the truncated images
    const double nearest = 2.0 * sigma_tr * length < 1.0 ? 1e-4 : 1e-2;
    return r >= nearest * length;
}

/// \brief Modified Bessel function K0(x) (x > 0); 0 where it underflows (x > 740).
inline double BesselK0(double x) {
    return x > 740.0 ? 0.0 : std::cyl_bessel_k(0.0, x);
}

/// A mode sum and the sum of its terms' magnitudes. The modes can cancel, too: the transmittance
/// of a thick absorbing slab near the axis is ~e^{-sigma_tr d}, far below the individual modes.
struct SlabModeSum {
    double value = 0.0;
    double magnitude = 0.0;  ///< sum of |terms|
    /// \brief Whether rounding of the terms (~1e-15 each, K0 included) leaves 1e-10 relative.
    bool Precise() const { return 1e-15 * magnitude <= 1e-10 * std::abs(value); }
};

/// \brief sum_{n>=1} weight(n, k_n) K0(kappa_n r) for r > 0 (mm), with enough modes that the
///        neglected K0(kappa_n r) ~ e^{-kappa_n r} are below e^{-40} of the first, i.e. up to
///        kappa_N = kappa_1 + 40/r (capped at 200000 modes). Under strong absorption
///        (sigma_tr >> k_n) kappa_n grows only quadratically in n, so this is more than 40/(k_1 r).
/// \param weight callable (int n, double k_n) -> double, bounded by a polynomial in n
template <typename Weight>
SlabModeSum SumSlabModes(double r, double sigma_tr, double length, const Weight& weight) {
    const double k1 = std::numbers::pi / length;
    const double kappa_last = std::hypot(sigma_tr, k1) + 40.0 / r;
    const double k_last = std::sqrt((kappa_last - sigma_tr) * (kappa_last + sigma_tr));
    const int modes = static_cast<int>(std::fmin(std::ceil(k_last / k1) + 2.0, 2e5));
    SlabModeSum sum;
    for (int n = modes; n >= 1; --n) {  // smallest terms first
        const double k = n * k1;
        const double term = weight(n, k) * BesselK0(std::hypot(sigma_tr, k) * r);
        sum.value += term;
        sum.magnitude += std::abs(term);
    }
    return sum;
}

/// \brief int_0^d e^{-a z} sin(k z + b) dz in closed form (a >= 0, d > 0 finite), the overlap
///        of the first-collision source with a strip eigenfunction.
inline double ExpSinIntegral(double a, double k, double b, double d) {
    auto antiderivative = [&](double z, double decay) {
        return decay * (-a * std::sin(k * z + b) - k * std::cos(k * z + b)) / (a * a + k * k);
    };
    return antiderivative(d, std::exp(-a * d)) - antiderivative(0.0, 1.0);
}

}  // namespace sssval
