// erfcx from libcerf against high-precision values across its regions (issue 2: test it
// before relying on it). Reference values: erfcx(x) = exp(x^2) erfc(x) evaluated with 50-digit
// arithmetic (mpmath), rounded to 17 significant digits.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/special_functions.h"

using namespace sssval;
using Catch::Matchers::WithinRel;

TEST_CASE("erfcx matches high-precision values in every region") {
    struct Point {
        double x, erfcx;
    };
    // Negative (grows like 2 exp(x^2)), small, moderate, asymptotic (~ 1/(x sqrt(pi))).
    constexpr Point kPoints[] = {
        {-3.0, 16205.988853999587},   {-1.0, 5.0089800807622835},
        {-1e-3, 1.0011293799198486},  {0.0, 1.0},
        {1e-8, 0.99999998871620843},  {0.5, 0.61569034419292587},
        {1.0, 0.427583576155807},     {5.0, 0.11070463773306863},
        {30.0, 0.018795888861416751}, {1e3, 5.6418930145338765e-4},
        {1e8, 5.6418958354775626e-9},
    };
    for (const Point& p : kPoints) {
        INFO("x = " << p.x);
        CHECK_THAT(Erfcx(p.x), WithinRel(p.erfcx, 2e-14));  // libcerf claims ~1e-15 relative
    }
}

TEST_CASE("ExpTimesErfc stays finite where exp and erfc alone overflow or underflow") {
    // exp(a) erfc(x) with a = x^2 + log(2): equals 2 erfcx(x) in real arithmetic. Forming a
    // rounds it by up to half an ulp of x^2, so the bound is 1e-15 plus 2 ulp(x^2) relative.
    for (double x : {0.0, 1.0, 10.0, 30.0, 100.0, 1e4}) {
        INFO("x = " << x);
        const double v = ExpTimesErfc(x * x + std::log(2.0), x);
        CHECK(std::isfinite(v));
        const double a_rounding = 2 * std::numeric_limits<double>::epsilon() * x * x;
        CHECK_THAT(v, WithinRel(2 * Erfcx(x), 1e-15 + a_rounding));
    }
    CHECK(ExpTimesErfc(-800.0, -2.0) == 0.0);  // underflow to 0, not NaN
    CHECK_THAT(ExpTimesErfc(1.0, -2.0), WithinRel(std::exp(1.0) * std::erfc(-2.0), 1e-15));
    CHECK_THAT(LogErfc(40.0), WithinRel(std::log(Erfcx(40.0)) - 1600.0, 1e-15));
}
