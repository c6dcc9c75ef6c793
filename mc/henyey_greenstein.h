#pragma once
// Henyey-Greenstein phase function [HenyeyGreenstein1941]: Sample / PDF / Invert triplet in
// the cosine of the scattering angle (docs/design.md#tests).
//
//   p(cos theta) = (1 - g^2) / (2 (1 + g^2 - 2 g cos theta)^(3/2))   per unit cos theta,
//   i.e. p / (2 pi) per steradian; mean cosine g. g = 0 is isotropic, p = 1/2.
//
// Sampling inverts the CDF exactly [Wang1995, eq. 3.28; Witt1977]:
//   cos theta = (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g).
// That form cancels catastrophically as g -> 0; multiplying out with a = 2u - 1 gives the
// algebraically identical, cancellation-free
//   cos theta = (a (1 + g^2) + g (a^2 + 3) / 2 + g^3 (a^2 - 1) / 2) / (1 + g a)^2,
// which is exactly a = 2u - 1 (isotropic) at g = 0.
//
// References: [HenyeyGreenstein1941] L. G. Henyey, J. L. Greenstein, Astrophys. J. 93, 70;
// [Witt1977] A. N. Witt, Astrophys. J. Suppl. 35, 1; [Wang1995] MCML manual.

#include <algorithm>
#include <cmath>

namespace sssval::mc {

/// \brief Samples cos theta of HG scattering from one uniform.
/// \param g mean cosine, |g| < 1
/// \param u uniform in [0, 1]
/// \return cos theta in [-1, 1]; increasing in u
inline double SampleHenyeyGreenstein(double g, double u) {
    const double a = 2.0 * u - 1.0;
    const double denominator = 1.0 + g * a;
    const double numerator =
        a * (1.0 + g * g) + 0.5 * g * (a * a + 3.0) + 0.5 * g * g * g * (a * a - 1.0);
    // Rounding can carry the quotient a few ulp past +-1 at the ends.
    return std::clamp(numerator / (denominator * denominator), -1.0, 1.0);
}

/// \brief HG density per unit cos theta (integrates to 1 over [-1, 1]).
inline double HenyeyGreensteinPdf(double g, double cos_theta) {
    const double d = 1.0 + g * g - 2.0 * g * cos_theta;
    return 0.5 * (1.0 - g * g) / (d * std::sqrt(d));
}

/// \brief CDF of cos theta, P(cos <= c): the u that SampleHenyeyGreenstein maps to c.
inline double InvertHenyeyGreensteinSample(double g, double cos_theta) {
    if (g == 0.0) return 0.5 * (1.0 + cos_theta);
    // CDF(c) = (1 - g^2) / (2 g) (1 / sqrt(1 + g^2 - 2 g c) - 1 / (1 + g)).
    const double d = std::sqrt(1.0 + g * g - 2.0 * g * cos_theta);
    return (1.0 - g * g) / (2.0 * g) * (1.0 / d - 1.0 / (1.0 + g));
}

}  // namespace sssval::mc
