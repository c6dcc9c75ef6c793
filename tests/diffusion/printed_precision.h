#pragma once
// Matching a value against a reference printed to a given number of significant digits
// (docs/formulas.md#10-sanity-numbers). The band is one unit in the last printed digit: half a unit
// for the rounding of the printed value, and half a unit of allowance for the reference's own
// numerical error (its quadratures were converged to about that level, not to machine precision).

#include <catch2/catch.hpp>
#include <cmath>

namespace sssval::test {

/// \brief Catch matcher: |value - printed| <= one unit in the last of `digits` significant digits.
inline Catch::Matchers::Floating::WithinAbsMatcher WithinPrinted(double printed, int digits) {
    const double exponent = std::floor(std::log10(std::abs(printed)));
    return Catch::Matchers::WithinAbs(printed, std::pow(10.0, exponent - digits + 1));
}

/// \brief As WithinPrinted for a value printed with a fixed number of decimals (0.087728: 6).
inline Catch::Matchers::Floating::WithinAbsMatcher WithinDecimals(double printed, int decimals) {
    return Catch::Matchers::WithinAbs(printed, std::pow(10.0, -decimals));
}

}  // namespace sssval::test
