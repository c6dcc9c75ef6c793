#pragma once
// Special functions with stable formulations (docs/formulas.md#55-stable-evaluation,
// docs/formulas.md#18-numerics).
// erfcx comes from libcerf (S. G. Johnson's Faddeeva algorithms); never exp(x^2)*erfc(x).

namespace sssval {

/// \brief Scaled complementary error function erfcx(x) = exp(x^2) erfc(x), any real x.
double Erfcx(double x);

/// \brief exp(log_scale) * erfc(x) without overflow or 0*inf.
///
/// For x >= 0 uses erfcx(x) * exp(log_scale - x^2) (docs/formulas.md#55-stable-evaluation); for x <
/// 0 erfc(x) is in (1, 2], so the product is exp(log_scale) * erfc(x) directly.
double ExpTimesErfc(double log_scale, double x);

/// \brief log(erfc(x)) for any real x, finite even where erfc(x) underflows.
double LogErfc(double x);

}  // namespace sssval
