// Fresnel reflectance, moments and boundary coefficients against
// docs/formulas.md#101-boundary-coefficients
// (independent double-precision evaluation) and exact identities.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/fresnel.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
struct BoundaryRow {
    double eta, two_c1_exact, two_c1_fit, three_c2_exact, three_c2_fit, fdr_jensen, fdr4, a_cl,
        a_g_fit, a_g_exact, c_phi_fit, c_e_fit, one_minus_2c1_inv_fit;
};
// docs/formulas.md#101-boundary-coefficients, printed to 6 decimals: compared to half a unit in the
// last place.
constexpr BoundaryRow kRows[] = {
    {1.0, 0, 0.004333, 0, -0.006840, 0.001600, 0.001700, 1.003406, 0.997482, 1, 0.248917, 0.503420,
     0.995667},
    {1.3, 0.444457, 0.445295, 0.300267, 0.297448, 0.444763, 0.444845, 2.602598, 2.338986, 2.340532,
     0.138676, 0.351276, 0.938884},
    {1.4, 0.528985, 0.529885, 0.388783, 0.386347, 0.529489, 0.529569, 3.251417, 2.948953, 2.948493,
     0.117529, 0.306826, 0.923212},
    {1.5, 0.596346, 0.596541, 0.464431, 0.462609, 0.596733, 0.596811, 3.960454, 3.625171, 3.627933,
     0.100865, 0.268695, 0.908226},
    {0.8, 0.052898, 0.052903, 0.028679, 0.028677, -0.643620, 0.053100, 1.112155, 1.086136, 1.086133,
     0.236774, 0.485662, 0.605791},
};
constexpr double kHalfUlp6 = 5.01e-7;
}  // namespace

TEST_CASE("Fresnel reflectance: normal incidence, matched index, total internal reflection") {
    CHECK(FresnelReflectance(1.0, 1.0) == 0.0);
    CHECK(FresnelReflectance(0.3, 1.0) == 0.0);
    // ((n-1)/(n+1))^2 at normal incidence, either direction.
    CHECK_THAT(FresnelReflectance(1.0, 1.5), WithinRel(0.04, 1e-14));
    CHECK_THAT(FresnelReflectance(1.0, 1.0 / 1.5), WithinRel(0.04, 1e-14));
    // Critical angle from inside n = 1.5: sin(theta_c) = 1/1.5.
    const double cos_c = std::sqrt(1.0 - 1.0 / 2.25);
    CHECK(FresnelReflectance(cos_c * 0.999, 1.5) == 1.0);
    CHECK(FresnelReflectance(cos_c * 1.001, 1.5) < 1.0);
    CHECK(FresnelReflectance(0.0, 1.0 / 1.5) == 1.0);  // grazing from outside
    // Reciprocity: R is the same for the two directions of one ray pair (Snell-related angles).
    const double cos_out = 0.6, cos_in = RefractedCosine(cos_out, 1.0 / 1.5);
    CHECK_THAT(FresnelReflectance(cos_in, 1.5),
               WithinRel(FresnelReflectance(cos_out, 1 / 1.5), 1e-13));
}

TEST_CASE("Fresnel moments and boundary coefficients match docs/formulas.md §10.1") {
    for (const BoundaryRow& row : kRows) {
        INFO("eta = " << row.eta);
        const BoundaryCoeffs exact = ComputeBoundary(row.eta, MomentMethod::Exact);
        const BoundaryCoeffs fit = ComputeBoundary(row.eta, MomentMethod::Fit);
        CHECK_THAT(2 * exact.c1, WithinAbs(row.two_c1_exact, kHalfUlp6));
        CHECK_THAT(3 * exact.c2, WithinAbs(row.three_c2_exact, kHalfUlp6));
        CHECK_THAT(2 * fit.c1, WithinAbs(row.two_c1_fit, kHalfUlp6));
        CHECK_THAT(3 * fit.c2, WithinAbs(row.three_c2_fit, kHalfUlp6));
        CHECK_THAT(FdrJensen(row.eta), WithinAbs(row.fdr_jensen, kHalfUlp6));
        CHECK_THAT(FdrTwoBranch(row.eta), WithinAbs(row.fdr4, kHalfUlp6));
        CHECK_THAT(fit.a_classical, WithinAbs(row.a_cl, kHalfUlp6));
        CHECK_THAT(fit.a_grosjean, WithinAbs(row.a_g_fit, kHalfUlp6));
        CHECK_THAT(exact.a_grosjean, WithinAbs(row.a_g_exact, kHalfUlp6));
        CHECK_THAT(fit.c_phi, WithinAbs(row.c_phi_fit, kHalfUlp6));
        CHECK_THAT(fit.c_e, WithinAbs(row.c_e_fit, kHalfUlp6));
        CHECK_THAT(1 - 2 * fit.c1_external, WithinAbs(row.one_minus_2c1_inv_fit, kHalfUlp6));
    }
}

TEST_CASE("Exact moments: reciprocity identity 1 - 2C1(eta) = (1 - 2C1(1/eta)) / eta^2") {
    for (double eta : {0.5, 0.8, 0.999, 1.0, 1.001, 1.3, 1.5, 2.0, 2.5, 3.0}) {
        INFO("eta = " << eta);
        const double lhs = 1 - 2 * FresnelMoment1(eta);
        const double rhs = (1 - 2 * FresnelMoment1(1 / eta)) / (eta * eta);
        CHECK_THAT(lhs, WithinAbs(rhs, 1e-13));  // docs/formulas.md §1.2: holds to 1e-15
    }
}

TEST_CASE("Exact moments are exactly zero at eta = 1 and A = A_G = 1") {
    const BoundaryCoeffs b = ComputeBoundary(1.0, MomentMethod::Exact);
    CHECK(b.c1 == 0.0);
    CHECK(b.c2 == 0.0);
    CHECK(b.a_classical == 1.0);
    CHECK(b.a_grosjean == 1.0);
    CHECK(b.c_phi == 0.25);
    CHECK(b.c_e == 0.5);
}

TEST_CASE("Moment fits agree with quadrature within the fits' accuracy over eta in [0.6, 2]") {
    // The fits' accuracy, measured against 30-digit quadrature on this grid: below eta = 1
    // both are within 1e-4; above, 2C1 within 1.7e-3 and 3C2 within 4.7e-3 (worst near 1.1;
    // docs/formulas.md#61-fresnel-fits quotes 3C2(1.3) = 0.29745 fit vs 0.30027 exact). Bounds have
    // ~10% margin.
    for (int i = 0; i <= 28; ++i) {
        const double eta = 0.6 + 0.05 * i;
        if (std::abs(eta - 1.0) < 0.03) continue;  // the fits' known jump at eta = 1
        INFO("eta = " << eta);
        const double bound_c1 = eta < 1 ? 1e-4 : 1.9e-3, bound_c2 = eta < 1 ? 1e-4 : 5.2e-3;
        CHECK_THAT(2 * FresnelMoment1(eta, MomentMethod::Fit),
                   WithinAbs(2 * FresnelMoment1(eta), bound_c1));
        CHECK_THAT(3 * FresnelMoment2(eta, MomentMethod::Fit),
                   WithinAbs(3 * FresnelMoment2(eta), bound_c2));
    }
}
