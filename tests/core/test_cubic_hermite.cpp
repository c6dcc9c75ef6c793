// core/cubic_hermite: one Hermite piece reproduces any cubic from its end values and exact end
// slopes, and takes the end values exactly.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/cubic_hermite.h"

using sssval::CubicHermite;

namespace {

// p(x) = 2 - x + 0.5 x^2 - 0.3 x^3 and its derivative, in Horner form.
double P(double x) {
    return 2.0 + x * (-1.0 + x * (0.5 - 0.3 * x));
}
double DP(double x) {
    return -1.0 + x * (1.0 - 0.9 * x);
}

}  // namespace

TEST_CASE("cubic Hermite: exact on a cubic with exact slopes", "[cubic_hermite]") {
    // Intervals of several widths and offsets, the cubic's terms of similar size on each: the
    // piece and p agree to a few units of rounding of the largest term (relative 1e-14).
    for (double x0 : {-2.0, 0.0, 0.7, 3.0}) {
        for (double h : {1e-3, 0.25, 1.0, 4.0}) {
            const double x1 = x0 + h;
            for (int i = 0; i <= 64; ++i) {
                const double s = i / 64.0;
                const double x = x0 + s * h;
                const double value = CubicHermite(s)(P(x0), DP(x0), P(x1), DP(x1), h);
                const double scale = 2.0 + std::abs(x) + 0.5 * x * x + 0.3 * std::abs(x * x * x);
                INFO("x0 " << x0 << ", h " << h << ", s " << s);
                CHECK(std::abs(value - P(x)) <= 1e-14 * scale);
            }
        }
    }
}

TEST_CASE("cubic Hermite: the end values exactly, the slopes matter only inside",
          "[cubic_hermite]") {
    CHECK(CubicHermite(0.0)(1.25, 7.0, -3.5, 11.0, 0.5) == 1.25);
    CHECK(CubicHermite(1.0)(1.25, 7.0, -3.5, 11.0, 0.5) == -3.5);
    // The middle of the interval: (y0 + y1) / 2 + h (m0 - m1) / 8.
    CHECK(CubicHermite(0.5)(1.0, 2.0, 3.0, -2.0, 0.5) ==
          Approx(2.0 + 0.5 * 4.0 / 8.0).epsilon(1e-15));
}
