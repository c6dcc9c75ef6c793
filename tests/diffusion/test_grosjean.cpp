// Grosjean coefficients against docs/formulas.md sections 1 and 10.1.
#include <catch2/catch.hpp>
#include <cmath>

#include "diffusion/grosjean.h"
#include "diffusion/profile.h"
#include "printed_precision.h"

using namespace sssval;
using Catch::Matchers::WithinRel;
using sssval::test::WithinDecimals;

TEST_CASE("Grosjean boundary coefficients match docs/formulas.md §10.1", "[grosjean]") {
    struct Row {
        double eta, a_g_fit, a_g_exact, c_phi_fit, c_e_fit, one_minus_2c1_external_fit;
    };
    const Row rows[] = {
        {1.0, 0.997482, 1.0, 0.248917, 0.503420, 0.995667},
        {1.3, 2.338986, 2.340532, 0.138676, 0.351276, 0.938884},
        {1.4, 2.948953, 2.948493, 0.117529, 0.306826, 0.923212},
        {1.5, 3.625171, 3.627933, 0.100865, 0.268695, 0.908226},
        {0.8, 1.086136, 1.086133, 0.236774, 0.485662, 0.605791},
    };
    for (const Row& row : rows) {
        CAPTURE(row.eta);
        const GrosjeanCoeffs fit =
            DeriveGrosjean(FromReduced(0.01, 1.0, row.eta), MomentMethod::Fit);
        const GrosjeanCoeffs exact =
            DeriveGrosjean(FromReduced(0.01, 1.0, row.eta), MomentMethod::Exact);
        CHECK_THAT(fit.a_g_top, WithinDecimals(row.a_g_fit, 6));
        CHECK_THAT(exact.a_g_top, WithinDecimals(row.a_g_exact, 6));
        CHECK_THAT(fit.c_phi_top, WithinDecimals(row.c_phi_fit, 6));
        CHECK_THAT(fit.c_e_top, WithinDecimals(row.c_e_fit, 6));
        CHECK_THAT(1.0 / BssrdfNormalization(fit.top),
                   WithinDecimals(row.one_minus_2c1_external_fit, 6));
    }
}

TEST_CASE("Grosjean derived lengths follow docs/formulas.md §1 (skin1-R, 10.4 intermediates)",
          "[grosjean]") {
    const GrosjeanCoeffs c = DeriveGrosjean(FromReduced(0.032, 0.74, 1.3), MomentMethod::Fit);
    CHECK_THAT(c.d_g, WithinDecimals(0.449677, 6));
    CHECK_THAT(c.sigma_tr, WithinDecimals(0.266763, 6));
    CHECK_THAT(c.z_b_top, WithinDecimals(2.103574, 6));
    CHECK_THAT(c.ZVirtual(), WithinDecimals(5.502484, 6));
    CHECK_THAT(c.z_r * c.sigma_t_prime, WithinRel(1.0, 1e-15));
    CHECK_THAT(c.alpha_prime, WithinRel(0.74 / 0.772, 1e-15));
    CHECK(c.IsSemiInfinite());
}

TEST_CASE("Grosjean slab faces: bottom from eta_below, L = d + z_b(top) + z_b(bottom)",
          "[grosjean]") {
    OpticalParams p = FromReduced(0.01, 1.0, 1.3);
    p.thickness = 2.0;
    p.eta_below = 1.0;
    const GrosjeanCoeffs c = DeriveGrosjean(p, MomentMethod::Exact);
    // Exact moments at eta = 1 vanish: A_G = 1, C_phi = 1/4, C_E = 1/2
    // (docs/formulas.md#61-fresnel-fits).
    CHECK(c.a_g_bottom == 1.0);
    CHECK(c.c_phi_bottom == 0.25);
    CHECK(c.c_e_bottom == 0.5);
    CHECK_THAT(c.z_b_bottom, WithinRel(2.0 * c.d_g, 1e-15));
    CHECK_THAT(c.ExtrapolatedThickness(), WithinRel(2.0 + c.z_b_top + c.z_b_bottom, 1e-15));
    CHECK(c.z_b_top > c.z_b_bottom);
}

TEST_CASE("Grosjean: non-physical fitted boundaries are rejected, fit range is flagged",
          "[grosjean]") {
    // docs/formulas.md#61-fresnel-fits: at eta = 3 the fits give 2C1 = 1.154 > 1.
    CHECK_THROWS_WITH(DeriveGrosjean(FromReduced(0.01, 1.0, 3.0), MomentMethod::Fit),
                      Catch::Contains("eta = 3"));
    CHECK_NOTHROW(DeriveGrosjean(FromReduced(0.01, 1.0, 3.0), MomentMethod::Exact));
    OpticalParams slab = FromReduced(0.01, 1.0, 1.3);
    slab.thickness = 1.0;
    slab.eta_below = 3.0;
    CHECK_THROWS_WITH(DeriveGrosjean(slab, MomentMethod::Fit), Catch::Contains("eta_below"));
    CHECK(BoundaryFlags(2.5, MomentMethod::Fit) == kFitOutOfRange);
    CHECK(BoundaryFlags(2.5, MomentMethod::Exact) == kValid);
    CHECK(BoundaryFlags(slab, MomentMethod::Fit) == kFitOutOfRange);
    slab.thickness = kInfinity;  // the bottom face does not exist
    CHECK(BoundaryFlags(slab, MomentMethod::Fit) == kValid);
}
