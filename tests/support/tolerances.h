#pragma once
// Named tolerances for tests (docs/design.md#tests).
//
// Deterministic code: relative, absolute and "mollified" error |e - c| / max(|c|, 1).
// Monte Carlo: |MC - ref| <= k * sigma, with k chosen so that the family-wise false-failure
// probability over n comparisons is alpha (Sidak correction, two-sided normal quantile).

#include <string>

namespace sssval::test {

/// \brief Two-sided standard-normal quantile z with P(|Z| > z) = p, for p in (0, 1).
double TwoSidedNormalQuantile(double p);

/// \brief k such that n independent |Z_i| <= k all hold with probability 1 - alpha.
double SidakSigmaBound(double alpha, int comparisons);

/// \brief |computed - expected| / |expected| (inf if expected is 0 and computed is not).
double RelativeError(double computed, double expected);

/// \brief Number of standard errors between an MC mean and a reference value.
double ZScore(double mc_mean, double mc_stderr, double reference);

/// \brief One line describing a comparison, for Catch2 INFO/CAPTURE.
std::string DescribeComparison(double computed, double expected);

}  // namespace sssval::test
