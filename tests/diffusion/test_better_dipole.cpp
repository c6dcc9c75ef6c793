// Better dipole [dEon2012] against docs/formulas.md sections 3, 10.2, 10.4.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/quadrature.h"
#include "diffusion/better_dipole.h"
#include "printed_precision.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using sssval::test::WithinDecimals;
using sssval::test::WithinPrinted;

TEST_CASE("Better dipole Rd(r) and totals match docs/formulas.md §10.4 (d'Eon-Irving fits)",
          "[better_dipole]") {
    struct Row {
        double sigma_s, sigma_a, eta, rd[4], total;
    };
    const Row rows[] = {
        {0.74, 0.032, 1.3, {2.643710e-02, 2.625665e-02, 1.549942e-02, 8.419031e-05}, 0.404969},
        {0.88, 0.17, 1.3, {3.018931e-02, 2.975946e-02, 1.130774e-02, 1.622673e-06}, 0.162932},
        {1.01, 0.48, 1.3, {3.335984e-02, 3.232727e-02, 5.771856e-03, 3.688568e-09}, 0.070235},
        {2.19, 0.0021, 1.3, {2.609677e-01, 2.483386e-01, 4.620243e-02, 1.198107e-04}, 0.871839},
        {2.62, 0.0041, 1.3, {3.724904e-01, 3.471665e-01, 4.844481e-02, 6.965340e-05}, 0.839338},
        {3.00, 0.0071, 1.3, {4.866998e-01, 4.440928e-01, 4.888654e-02, 3.696354e-05}, 0.806309},
        {2.19, 0.0021, 1.5, {2.001007e-01, 1.905689e-01, 3.847398e-02, 1.543471e-04}, 0.834583},
        {2.62, 0.0041, 1.5, {2.854522e-01, 2.663407e-01, 4.141675e-02, 9.034506e-05}, 0.794442},
        {3.00, 0.0071, 1.5, {3.727219e-01, 3.405701e-01, 4.274633e-02, 4.809984e-05}, 0.754400},
    };
    const double radii[4] = {0.01, 0.1, 1.0, 10.0};
    for (const Row& row : rows) {
        const GrosjeanCoeffs c =
            DeriveGrosjean(FromReduced(row.sigma_a, row.sigma_s, row.eta), MomentMethod::Fit);
        CAPTURE(row.sigma_s, row.sigma_a, row.eta);
        for (int i = 0; i < 4; ++i)
            CHECK_THAT(RdBetterDipole(radii[i], c), WithinPrinted(row.rd[i], 7));
        CHECK_THAT(RdBetterDipoleTotal(c), WithinDecimals(row.total, 6));
    }
}

TEST_CASE("Better dipole totals of docs/formulas.md §10.2 (fits and exact moments)",
          "[better_dipole]") {
    const double albedos[4] = {0.5, 0.9, 0.99, 0.999};
    const double fit[2][4] = {{0.046078, 0.344110, 0.738065, 0.911428},
                              {0.028939, 0.243444, 0.642056, 0.869249}};
    const double exact[2][4] = {{0.045985, 0.343806, 0.737854, 0.911345},
                                {0.028893, 0.243285, 0.641937, 0.869200}};
    const double etas[2] = {1.0, 1.3};
    for (int e = 0; e < 2; ++e) {
        for (int i = 0; i < 4; ++i) {
            const OpticalParams p = FromReduced(1 - albedos[i], albedos[i], etas[e]);
            CAPTURE(etas[e], albedos[i]);
            CHECK_THAT(RdBetterDipoleTotal(DeriveGrosjean(p, MomentMethod::Fit)),
                       WithinDecimals(fit[e][i], 6));
            CHECK_THAT(RdBetterDipoleTotal(DeriveGrosjean(p, MomentMethod::Exact)),
                       WithinDecimals(exact[e][i], 6));
        }
    }
}

TEST_CASE("Numeric integral of the better dipole equals its closed-form total", "[better_dipole]") {
    for (double albedo : {0.3, 0.9, 0.999, 1.0}) {
        for (double eta : {0.8, 1.0, 1.5}) {
            const GrosjeanCoeffs c =
                DeriveGrosjean(FromReduced(1 - albedo, albedo, eta), MomentMethod::Exact);
            auto integrand = [&](double r) {
                return 2.0 * std::numbers::pi * r * RdBetterDipole(r, c);
            };
            CAPTURE(albedo, eta);
            // 1e-6 is the bar; the quadrature is converged to 1e-12.
            CHECK_THAT(IntegrateToInfinity(integrand, 0.0, 1e-12).value,
                       WithinRel(RdBetterDipoleTotal(c), 1e-6));
        }
    }
}

TEST_CASE("Better dipole total tends to 1 as alpha' -> 1 and is 1 at sigma_a = 0",
          "[better_dipole]") {
    for (MomentMethod m : {MomentMethod::Exact, MomentMethod::Fit}) {
        for (double eta : {0.8, 1.0, 1.3, 1.5}) {
            CAPTURE(eta);
            // 4 A_G C_phi + 2 C_E = 2 holds for any C1, C2 (fits included): only rounding remains.
            CHECK_THAT(RdBetterDipoleTotal(DeriveGrosjean(FromReduced(0.0, 3.0, eta), m)),
                       WithinAbs(1.0, 1e-14));
            const double near =
                RdBetterDipoleTotal(DeriveGrosjean(FromReduced(1e-12, 1.0, eta), m));
            CHECK(near < 1.0);
            CHECK_THAT(near,
                       WithinAbs(1.0, 1e-5));  // the deficit grows like sqrt(1 - alpha') ~ 1e-6
        }
    }
}

TEST_CASE("Better dipole: the virtual C_phi term is subtracted (docs/formulas.md §11, eq. 4.12)",
          "[better_dipole]") {
    // With both signs '+' the thesis form integrates to 1.80 at alpha' = 0.99; the correct one to
    // 0.642.
    const GrosjeanCoeffs c = DeriveGrosjean(FromReduced(0.01, 0.99, 1.3), MomentMethod::Fit);
    CHECK_THAT(RdBetterDipoleTotal(c), WithinDecimals(0.642056, 6));
    // (The profile's sign is pinned by the docs/formulas.md#104-dipole-profiles table above.)
}

TEST_CASE("Better dipole profile: flags, input checks and degenerate media", "[better_dipole]") {
    OpticalParams p = FromReduced(0.032, 0.74, 1.3);
    const auto half_space = MakeBetterDipoleProfile(p, {});
    p.thickness = 0.5;
    p.eta_below = 3.0;  // irrelevant to a half-space model; must not be rejected with the fits
    ModelOptions fit;
    fit.moments = MomentMethod::Fit;
    const auto slab = MakeBetterDipoleProfile(p, fit);
    CHECK(half_space->Reflectance(0.3).flags == kValid);
    CHECK(slab->Reflectance(0.3).flags == kSemiInfiniteOnly);
    CHECK(slab->Transmittance(0.3).flags == kNotDefined);
    CHECK(std::isfinite(half_space->Reflectance(0.0).value));
    CHECK_THROWS_AS(half_space->Reflectance(-0.1), std::invalid_argument);
    const auto absorber = MakeBetterDipoleProfile(FromReduced(2.0, 0.0, 1.3), {});
    CHECK(absorber->Reflectance(0.0).value == 0.0);
    CHECK(absorber->TotalReflectance().value == 0.0);
    const auto conservative = MakeBetterDipoleProfile(FromReduced(0.0, 1.0, 1.3), {});
    CHECK(std::isfinite(conservative->Reflectance(1e3).value));
    CHECK(conservative->Reflectance(1e3).value > 0.0);
}
