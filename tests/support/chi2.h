#pragma once
// Pooled Pearson chi-square goodness-of-fit test for samplers (docs/design.md#tests, after
// Mitsuba 3's chi2.py and pbrt-v4's Chi2Test, written fresh).
//
// Observed counts per cell are compared with expected counts (n times the cell probability,
// obtained by integrating the pdf over the cell, never from the sampler itself). Cells whose
// expected count is below min_expected (5) are pooled into one cell, as both anchors do, so
// the chi-square approximation of the statistic holds. The p-value is the upper tail
// Q(dof/2, X^2/2) of the chi-square distribution, by the regularized incomplete gamma function.
// A family of k tests is run at a Sidak-corrected level 1 - (1 - alpha)^(1/k).
//
// References: [Pearson1900]; Numerical Recipes sec. 6.2 (series and continued fraction of the
// incomplete gamma function); Mitsuba 3 src/python/python/chi2.py; pbrt-v4 bsdfs_test.cpp.

#include <functional>
#include <string>
#include <vector>

namespace sssval::test {

/// \brief Regularized lower incomplete gamma P(a, x) = gamma(a, x) / Gamma(a), a > 0, x >= 0.
double RegularizedLowerGamma(double a, double x);

/// \brief Upper tail probability of the chi-square distribution with dof degrees of freedom.
double ChiSquareSurvival(double statistic, int dof);

struct Chi2Result {
    double statistic = 0.0;  ///< Pearson X^2 after pooling
    int dof = 0;             ///< cells after pooling - 1
    double p_value = 1.0;    ///< P(chi2_dof >= statistic)
    int pooled = 0;          ///< cells merged into the pooled cell
    std::string table;       ///< cell-by-cell observed/expected, for INFO() on failure
};

/// \brief Pearson chi-square of observed against expected counts (same total assumed).
Chi2Result PearsonChi2(const std::vector<double>& observed, const std::vector<double>& expected,
                       double min_expected = 5.0);

/// \brief Tests a 1-D sampler on [lo, hi] split into `cells` equal cells.
/// \param sample draws one sample (must lie in [lo, hi])
/// \param pdf density on [lo, hi]; integrated over each cell by adaptive Gauss-Kronrod
/// \param samples number of samples drawn
Chi2Result Chi2TestLine(const std::function<double()>& sample,
                        const std::function<double(double)>& pdf, double lo, double hi, int cells,
                        long samples);

/// \brief Per-test significance level of a family of `tests` tests at overall level alpha.
double SidakLevel(double alpha, int tests);

}  // namespace sssval::test
