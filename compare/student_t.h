#pragma once
// Student's t distribution for the tests of two noisy estimates (issue 22 section 2: Welch's
// t-test per pixel of compare/image/image_diff.h, the region bias of the same file).
//
// The two-sided tail P(|T_nu| > t) = I_x(nu / 2, 1 / 2) with x = nu / (nu + t^2), I the
// regularized incomplete beta function (Abramowitz & Stegun 26.7.1 and 26.5.27). I_x(a, b) is
// evaluated by its continued fraction (A&S 26.5.8) with the modified Lentz algorithm (Press et
// al., Numerical Recipes, 3rd ed., section 6.4), on the side x < (a + 1) / (a + b + 2) where it
// converges fast, and through I_x(a, b) = 1 - I_{1-x}(b, a) on the other side, with 1 - x passed
// in exactly (t^2 / (nu + t^2)) so that no tail is lost to cancellation. Relative accuracy about
// 1e-14 (tests/compare/test_student_t.cpp: the closed forms for nu = 1 and 2, tabulated
// quantiles, the normal limit).
//
// No Debian package the project already depends on has these (Eigen and libcerf do not; Boost
// is not a dependency), hence this file.
//
// Infinite degrees of freedom mean a standard error known exactly: the normal distribution,
// P(|Z| > z) = erfc(z / sqrt 2); so do more than 1e8 (where t and normal tails differ by less
// than (1 + t^4) / nu relative, and lgamma's cancellation would cost about as much).

namespace sssval {

/// \brief The regularized incomplete beta function I_x(a, b), a, b > 0, 0 <= x <= 1.
/// \param one_minus_x 1 - x, given separately so that x near 1 keeps its precision; pass
///        a negative value to have it computed as 1 - x
double RegularizedIncompleteBeta(double a, double b, double x, double one_minus_x = -1.0);

/// \brief P(|T| > |t|) for Student's t with dof > 0 degrees of freedom (infinity: normal).
double StudentTTwoSidedP(double t, double dof);

/// \brief The t_c > 0 with P(|T| > t_c) = alpha, 0 < alpha < 1 (bisection on the monotone tail,
///        to the last bits of a double); infinity: the normal quantile Phi^-1(1 - alpha / 2).
double StudentTTwoSidedQuantile(double alpha, double dof);

/// \brief The Welch-Satterthwaite degrees of freedom of the variance v1 + v2 of a sum of two
///        independent estimates whose variances v1, v2 >= 0 carry nu1, nu2 > 0 degrees of
///        freedom (infinity: known exactly): (v1 + v2)^2 / (v1^2 / nu1 + v2^2 / nu2). Infinity
///        when both are exact or v1 + v2 = 0.
double WelchSatterthwaiteDof(double v1, double nu1, double v2, double nu2);

}  // namespace sssval
