// Student's t distribution (compare/student_t.h) against closed forms and tabulated values.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "compare/student_t.h"

using namespace sssval;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

TEST_CASE("the regularized incomplete beta matches its closed forms", "[student_t]") {
    for (double x : {1e-12, 0.01, 0.3, 0.5, 0.77, 0.999, 1.0 - 1e-9}) {
        // I_x(a, 1) = x^a; I_x(1, b) = 1 - (1 - x)^b; I_x(1/2, 1/2) = (2 / pi) asin(sqrt x).
        CHECK(RegularizedIncompleteBeta(2.5, 1.0, x) == Approx(std::pow(x, 2.5)).epsilon(1e-13));
        CHECK(RegularizedIncompleteBeta(1.0, 3.0, x) ==
              Approx(-std::expm1(3.0 * std::log1p(-x))).epsilon(1e-13));
        // (asin near 1 is ill-conditioned: use 1 - (2 / pi) asin(sqrt(1 - x)) there.)
        const double arcsine = x < 0.5 ? 2.0 / M_PI * std::asin(std::sqrt(x))
                                       : 1.0 - 2.0 / M_PI * std::asin(std::sqrt(1.0 - x));
        CHECK(RegularizedIncompleteBeta(0.5, 0.5, x) == Approx(arcsine).epsilon(1e-13));
    }
    CHECK(RegularizedIncompleteBeta(3.0, 4.0, 0.0) == 0.0);
    CHECK(RegularizedIncompleteBeta(3.0, 4.0, 1.0) == 1.0);
    CHECK(std::isnan(RegularizedIncompleteBeta(0.0, 4.0, 0.5)));
}

TEST_CASE("the t tail equals the closed forms for 1 and 2 degrees of freedom", "[student_t]") {
    // nu = 1 (Cauchy): P(|T| > t) = 1 - (2 / pi) atan t = (2 / pi) atan(1 / t);
    // nu = 2: P(|T| > t) = 1 - t / sqrt(2 + t^2). Deep tails included (t = 1e6: 6.4e-7 and 1e-12).
    for (double t : {0.0, 1e-6, 0.3, 1.0, 2.5, 12.7, 300.0, 1e6}) {
        const double cauchy = t == 0 ? 1.0 : 2.0 / M_PI * std::atan(1.0 / t);
        CHECK(StudentTTwoSidedP(t, 1.0) == Approx(cauchy).epsilon(1e-13));
        CHECK(StudentTTwoSidedP(-t, 1.0) == Approx(cauchy).epsilon(1e-13));
        // 1 - t / sqrt(2 + t^2) = 2 / (sqrt(2 + t^2) (sqrt(2 + t^2) + t)), no cancellation.
        const double root = std::sqrt(2.0 + t * t);
        CHECK(StudentTTwoSidedP(t, 2.0) == Approx(2.0 / (root * (root + t))).epsilon(1e-13));
    }
    CHECK(StudentTTwoSidedP(kInf, 3.0) == 0.0);
    // Huge dof: the normal tail (the beta form would lose everything to lgamma cancellation;
    // 1e300 once made every value accept); 1e7 still through the beta form, within the
    // (1 + t^4) / nu relative distance of the t tail from the normal one.
    for (double nu : {1e7, 1e9, 1e12, 1e300})
        for (double t : {0.5, 3.0, 6.0})
            CHECK(StudentTTwoSidedP(t, nu) ==
                  Approx(std::erfc(t / std::sqrt(2.0))).epsilon((1 + t * t * t * t) / nu + 1e-12));
    CHECK(StudentTTwoSidedP(1.0, kInf) == Approx(std::erfc(1.0 / std::sqrt(2.0))).epsilon(1e-15));
}

TEST_CASE("t quantiles equal the tabulated values", "[student_t]") {
    // Two-sided quantiles t_{1 - alpha/2}(nu): the tables' values (e.g. NIST/SEMATECH
    // e-Handbook 1.3.6.7.2: 12.706, 4.303, 2.228, 2.042, 4.032, 12.924) to 30 digits by mpmath
    // (findroot of betainc).
    CHECK(StudentTTwoSidedQuantile(0.05, 1.0) == Approx(12.7062047361747039).epsilon(1e-13));
    CHECK(StudentTTwoSidedQuantile(0.05, 2.0) == Approx(4.30265272974946372).epsilon(1e-13));
    CHECK(StudentTTwoSidedQuantile(0.05, 10.0) == Approx(2.22813885198627472).epsilon(1e-13));
    CHECK(StudentTTwoSidedQuantile(0.05, 30.0) == Approx(2.04227245630123828).epsilon(1e-13));
    CHECK(StudentTTwoSidedQuantile(0.01, 5.0) == Approx(4.03214298355522808).epsilon(1e-13));
    CHECK(StudentTTwoSidedQuantile(0.001, 3.0) == Approx(12.9239786366874831).epsilon(1e-13));
    // Deep tails at non-integer dof (mpmath betainc): the Sidak levels of the image tests.
    CHECK(StudentTTwoSidedP(50.0, 2.5) == Approx(8.13049508495872078e-5).epsilon(1e-12));
    CHECK(StudentTTwoSidedP(5.5, 63.0) == Approx(7.36756747077620154e-7).epsilon(1e-12));
    CHECK(StudentTTwoSidedP(9457.371541, 1.5) == Approx(8.19999999986893946e-7).epsilon(1e-11));
    CHECK(StudentTTwoSidedP(3.0, 200.0) == Approx(3.04304711390590280e-3).epsilon(1e-13));
    CHECK(StudentTTwoSidedQuantile(0.05, kInf) == Approx(1.959963984540054).epsilon(1e-14));
    // nu = 1 inverts in closed form: t = cot(pi alpha / 2), also for a Sidak-sized alpha.
    CHECK(StudentTTwoSidedQuantile(1e-7, 1.0) ==
          Approx(1.0 / std::tan(M_PI * 0.5e-7)).epsilon(1e-10));
    // Large nu tends to the normal: t_{0.995}(1e7) within 1e-6 of 2.5758293035489.
    CHECK(StudentTTwoSidedQuantile(0.01, 1e7) == Approx(2.5758293035489).epsilon(1e-6));
    CHECK(std::isnan(StudentTTwoSidedQuantile(0.0, 3.0)));
}

TEST_CASE("Welch-Satterthwaite degrees of freedom", "[student_t]") {
    // Equal variances with nu each: 2 nu; one side exact: the other side's nu scaled by
    // ((v1 + v2) / v1)^2; both exact or no variance: infinite.
    CHECK(WelchSatterthwaiteDof(2.0, 5.0, 2.0, 5.0) == Approx(10.0).epsilon(1e-15));
    CHECK(WelchSatterthwaiteDof(1.0, 1.0, 3.0, kInf) == Approx(16.0).epsilon(1e-15));
    CHECK(WelchSatterthwaiteDof(1e-300, 1.0, 1e-300, 1.0) == Approx(2.0).epsilon(1e-15));
    CHECK(std::isinf(WelchSatterthwaiteDof(1.0, kInf, 1.0, kInf)));
    CHECK(std::isinf(WelchSatterthwaiteDof(0.0, 3.0, 0.0, 3.0)));
}
