// Extended-source reference (docs/formulas.md sections 4, 5.3, 5.4, 10.2, 10.5, 10.6).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/quadrature.h"
#include "diffusion/better_dipole.h"
#include "diffusion/extended_source.h"
#include "printed_precision.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using sssval::test::WithinDecimals;
using sssval::test::WithinPrinted;

namespace {

GrosjeanCoeffs Coeffs(double sigma_a, double sigma_s_prime, double eta, double d, MomentMethod m) {
    OpticalParams p = FromReduced(sigma_a, sigma_s_prime, eta);
    p.thickness = d;
    return DeriveGrosjean(p, m);
}

// int_0^inf 2 pi r f(r) dr: the 1/r near field of the profile makes 2 pi r f(r) finite at 0.
template <typename F>
double PlaneIntegral(const F& f) {
    auto integrand = [&](double r) { return 2.0 * std::numbers::pi * r * f(r); };
    return IntegrateToInfinity(integrand, 0.0, 1e-10).value;
}

}  // namespace

TEST_CASE("Extended source, canonical semi-infinite targets of docs/formulas.md §10.6",
          "[extended_source]") {
    // docs/formulas.md#106-canonical-qd used the d'Eon-Irving fits: they reproduce all digits,
    // exact moments do not.
    const GrosjeanCoeffs fit = Coeffs(0.01, 1.0, 1.3, kInfinity, MomentMethod::Fit);
    const double radii[4] = {0.1, 1.0, 3.0, 10.0};
    const double expected[4] = {2.806833e-1, 2.358269e-2, 4.280284e-3, 1.499185e-4};
    for (int i = 0; i < 4; ++i) {
        const Evaluation e = RdExtended(radii[i], fit);
        CHECK(e.flags == kValid);
        CHECK_THAT(e.value, WithinPrinted(expected[i], 7));
    }
    CHECK_THAT(RdExtendedTotal(fit).value, WithinPrinted(0.6520305, 7));
    const GrosjeanCoeffs exact = Coeffs(0.01, 1.0, 1.3, kInfinity, MomentMethod::Exact);
    CHECK(std::abs(RdExtended(0.1, exact).value / 2.806833e-1 - 1.0) > 1e-3);
    CHECK(std::abs(RdExtendedTotal(exact).value - 0.6520305) > 1e-4);
}

TEST_CASE("Extended source, skin1 column of docs/formulas.md §10.5", "[extended_source]") {
    const GrosjeanCoeffs red = Coeffs(0.032, 0.74, 1.3, kInfinity, MomentMethod::Fit);
    CHECK_THAT(RdExtended(0.01, red).value, WithinPrinted(1.98689, 6));
    CHECK_THAT(RdExtended(0.1, red).value, WithinPrinted(1.97710e-1, 6));
    CHECK_THAT(RdExtended(1.0, red).value, WithinPrinted(1.59991e-2, 6));
    CHECK_THAT(RdExtended(10.0, red).value, WithinPrinted(7.82955e-5, 6));
    const GrosjeanCoeffs green = Coeffs(0.17, 0.88, 1.3, kInfinity, MomentMethod::Fit);
    const GrosjeanCoeffs blue = Coeffs(0.48, 1.01, 1.3, kInfinity, MomentMethod::Fit);
    CHECK_THAT(RdExtended(1.0, blue).value, WithinPrinted(4.97849e-3, 6));
    CHECK_THAT(RdExtendedSemiInfiniteTotal(red), WithinDecimals(0.425199, 6));
    CHECK_THAT(RdExtendedSemiInfiniteTotal(green), WithinDecimals(0.188898, 6));
    CHECK_THAT(RdExtendedSemiInfiniteTotal(blue), WithinDecimals(0.089028, 6));
}

TEST_CASE("Extended-source totals of docs/formulas.md §10.2 (fits)", "[extended_source]") {
    const double albedos[4] = {0.5, 0.9, 0.99, 0.999};
    const double eta1[4] = {0.062626, 0.381083, 0.747976, 0.912747};
    const double eta13[4] = {0.039332, 0.269600, 0.650678, 0.870507};
    for (int i = 0; i < 4; ++i) {
        const double a = albedos[i];
        CHECK_THAT(RdExtendedSemiInfiniteTotal(Coeffs(1 - a, a, 1.0, kInfinity, MomentMethod::Fit)),
                   WithinDecimals(eta1[i], 6));
        CHECK_THAT(RdExtendedSemiInfiniteTotal(Coeffs(1 - a, a, 1.3, kInfinity, MomentMethod::Fit)),
                   WithinDecimals(eta13[i], 6));
    }
}

TEST_CASE("Extended-source slabs of docs/formulas.md §10.6 (n = 10 image pairs, and automatic)",
          "[extended_source]") {
    ExtendedSourceOptions ten;
    ten.poles = 10;
    const double radii[3] = {0.1, 1.0, 3.0};
    struct Row {
        double d, r_tot, t_tot, r[3], t[3];
    };
    const Row rows[] = {
        {1.0,
         0.311810,
         0.286752,
         {2.704539e-1, 1.646713e-2, 1.721496e-3},
         {1.594642e-1, 1.626601e-2, 1.727709e-3}},
        {0.1,
         0.046284,
         0.046234,
         {1.025110e-1, 1.947716e-3, 1.443755e-4},
         {1.038224e-1, 1.951325e-3, 1.444034e-4}},
    };
    for (const Row& row : rows) {
        CAPTURE(row.d);
        const GrosjeanCoeffs c = Coeffs(0.01, 1.0, 1.3, row.d, MomentMethod::Fit);
        CHECK_THAT(RdExtendedTotal(c, ten).value, WithinDecimals(row.r_tot, 6));
        CHECK_THAT(TtExtendedTotal(c, ten).value, WithinDecimals(row.t_tot, 6));
        for (int i = 0; i < 3; ++i) {
            CHECK_THAT(RdExtended(radii[i], c, ten).value, WithinPrinted(row.r[i], 7));
            CHECK_THAT(TtExtended(radii[i], c, ten).value, WithinPrinted(row.t[i], 7));
            // "the values move by under 1e-5 relative" with a converged image series.
            CHECK_THAT(RdExtended(radii[i], c).value, WithinRel(row.r[i], 1.5e-5));
            CHECK_THAT(TtExtended(radii[i], c).value, WithinRel(row.t[i], 1.5e-5));
        }
    }
    const GrosjeanCoeffs thin = Coeffs(0.01, 1.0, 1.3, 0.1, MomentMethod::Fit);
    CHECK_THAT(RdExtendedTotal(thin).value, WithinPrinted(0.0462834, 6));
}

TEST_CASE("Numeric plane integrals of the extended-source profiles equal their totals",
          "[extended_source]") {
    for (double eta : {1.0, 1.4}) {
        for (double albedo : {0.5, 0.99}) {
            const GrosjeanCoeffs c =
                Coeffs(1 - albedo, albedo, eta, kInfinity, MomentMethod::Exact);
            CAPTURE(eta, albedo);
            // 1e-6 is the bar; the nested quadratures are converged to 1e-10.
            CHECK_THAT(PlaneIntegral([&](double r) { return RdExtended(r, c).value; }),
                       WithinRel(RdExtendedSemiInfiniteTotal(c), 1e-6));
        }
    }
    OpticalParams p = FromReduced(0.05, 1.0, 1.3);
    p.thickness = 0.5;
    p.eta_below = 1.0;  // asymmetric faces
    const GrosjeanCoeffs slab = DeriveGrosjean(p, MomentMethod::Exact);
    CHECK_THAT(PlaneIntegral([&](double r) { return RdExtended(r, slab).value; }),
               WithinRel(RdExtendedTotal(slab).value, 1e-6));
    CHECK_THAT(PlaneIntegral([&](double r) { return TtExtended(r, slab).value; }),
               WithinRel(TtExtendedTotal(slab).value, 1e-6));
}

TEST_CASE("Extended source near field: Rd_ext ~ C_E alpha'^2 sigma_t' / (4 pi r)",
          "[extended_source]") {
    const GrosjeanCoeffs c = Coeffs(0.01, 1.0, 1.3, kInfinity, MomentMethod::Exact);
    const double limit =
        c.c_e_top * c.alpha_prime * c.alpha_prime * c.sigma_t_prime / (4.0 * std::numbers::pi);
    // The relative correction shrinks like r log(1/r) (about 2e-6 at r = 1e-6).
    CHECK_THAT(1e-6 * RdExtended(1e-6, c).value / limit, WithinAbs(1.0, 1e-5));
    CHECK_THAT(1e-3 * RdExtended(1e-3, c).value / limit, WithinAbs(1.0, 2e-3));
    CHECK(RdExtended(0.0, c).flags == kNotDefined);
    // A slab's T has the same singularity at the bottom face, weighted by Q(d) / Q(0) = e^{-d}.
    const GrosjeanCoeffs slab = Coeffs(0.01, 1.0, 1.3, 1.0, MomentMethod::Exact);
    const double t_limit = c.c_e_top * c.alpha_prime * c.alpha_prime * c.sigma_t_prime *
                           std::exp(-c.sigma_t_prime * 1.0) / (4.0 * std::numbers::pi);
    // Here Q grows away from the singular face, and the correction is larger, ~2 sigma_t' r
    // ln(1/r).
    CHECK_THAT(1e-6 * TtExtended(1e-6, slab).value / t_limit, WithinAbs(1.0, 1e-4));
}

TEST_CASE("Extended-source slab tends to the half-space as d grows", "[extended_source]") {
    const GrosjeanCoeffs half = Coeffs(0.05, 1.0, 1.3, kInfinity, MomentMethod::Exact);
    const GrosjeanCoeffs thick = Coeffs(0.05, 1.0, 1.3, 200.0, MomentMethod::Exact);
    // The bottom face's influence is ~e^{-sigma_tr 2 d} ~ 1e-67: only quadrature error remains.
    for (double r : {0.01, 1.0, 5.0})
        CHECK_THAT(RdExtended(r, thick).value, WithinRel(RdExtended(r, half).value, 1e-9));
    CHECK_THAT(RdExtendedTotal(thick).value, WithinRel(RdExtendedSemiInfiniteTotal(half), 1e-9));
    CHECK(TtExtendedTotal(thick).value < 1e-20);
}

TEST_CASE("Extended-source slab profiles: images and modes agree; no loss of digits far out",
          "[extended_source]") {
    const GrosjeanCoeffs c = Coeffs(0.05, 1.0, 1.3, 0.5, MomentMethod::Exact);
    const double length = c.ExtrapolatedThickness();
    ExtendedSourceOptions images;
    images.poles = 100;  // explicit count: images everywhere, tail e^{-2 sigma_tr L 100} ~ e^{-200}
    for (double r : {0.01, 0.5 * length, length, 1.5 * length}) {
        CAPTURE(r);
        // Two independent representations of the same Green's function; 1e-10 is the quadrature.
        CHECK_THAT(RdExtended(r, c).value, WithinRel(RdExtended(r, c, images).value, 1e-10));
        CHECK_THAT(TtExtended(r, c).value, WithinRel(TtExtended(r, c, images).value, 1e-10));
    }
    // At r = 30 L the images cancel by ~15 digits and are flagged; the modes stay exact.
    CHECK(RdExtended(30.0 * length, c, images).flags & kNotConverged);
    const Evaluation far = RdExtended(30.0 * length, c);
    CHECK(far.flags == kValid);
    CHECK(far.value > 0.0);
    CHECK(far.value < RdExtended(20.0 * length, c).value * 1e-6);
}

TEST_CASE("Extended-source T of a thick absorbing slab: cancelling modes fall back to images",
          "[extended_source]") {
    // d = 100 mfp, sigma_tr = 1: T ~ e^{-sigma_tr d}, some 15 digits below the single modes.
    const GrosjeanCoeffs c = Coeffs(0.5, 0.5, 1.0, 100.0, MomentMethod::Exact);
    ExtendedSourceOptions images;
    images.poles = 40;  // tail ~e^{-2 sigma_tr L 40}: nothing
    for (double r : {3.0, 30.0, 100.0}) {
        CAPTURE(r);
        const Evaluation t = TtExtended(r, c);
        CHECK(t.flags == kValid);
        CHECK(t.value > 0.0);
        CHECK_THAT(t.value, WithinRel(TtExtended(r, c, images).value, 1e-9));  // quadrature
    }
}

TEST_CASE("Extended-source energy balance at sigma_a = 0", "[extended_source]") {
    // Semi-infinite: every photon leaves, Rd_tot = alpha'^2 (C_E + 2 A_G C_phi) = 1.
    for (double eta : {1.0, 1.3, 1.5})
        CHECK_THAT(
            RdExtendedSemiInfiniteTotal(Coeffs(0.0, 1.0, eta, kInfinity, MomentMethod::Exact)),
            WithinAbs(1.0, 1e-14));
    CHECK(RdExtendedSemiInfiniteTotal(Coeffs(1e-10, 1.0, 1.3, kInfinity, MomentMethod::Exact)) <
          1.0);
    // Slab: R + T = 1 - e^{-sigma_t' d}, the uncollided beam leaving through the bottom
    // unscattered.
    for (double d : {0.1, 1.0, 5.0}) {
        const GrosjeanCoeffs c = Coeffs(0.0, 1.0, 1.3, d, MomentMethod::Exact);
        CAPTURE(d);
        CHECK_THAT(RdExtendedTotal(c).value + TtExtendedTotal(c).value,
                   WithinAbs(-std::expm1(-d), 1e-12));
        // The profile at sigma_a = 0 uses the modes and integrates to the same totals.
        CHECK(RdExtended(0.3, c).flags == kValid);
    }
}

TEST_CASE("Extended-source profile wrapper: flags, input checks, never NaN", "[extended_source]") {
    OpticalParams p = FromReduced(0.01, 1.0, 1.3);
    const auto half = MakeExtendedSourceProfile(p, {});
    CHECK(half->Transmittance(1.0).flags == kNotDefined);
    CHECK(half->TotalTransmittance().flags == kNotDefined);
    CHECK(half->Reflectance(0.0).flags & kNotDefined);
    CHECK(half->Reflectance(0.0).value == 0.0);
    CHECK(half->Reflectance(kInfinity).value == 0.0);
    CHECK_THROWS_AS(half->Reflectance(-1e-3), std::invalid_argument);
    p.thickness = 2.0;
    const auto slab = MakeExtendedSourceProfile(p, {});
    CHECK(slab->Transmittance(1.0).flags == kValid);
    CHECK(slab->TotalTransmittance().value > 0.0);
    for (double r : {1e-8, 0.1, 10.0, 1e3, 1e6}) {
        CHECK(std::isfinite(slab->Reflectance(r).value));
        CHECK(std::isfinite(slab->Transmittance(r).value));
    }
    ModelOptions bad;
    bad.poles = -3;
    CHECK_THROWS_WITH(MakeExtendedSourceProfile(p, bad), Catch::Contains("poles"));
    bad = {};
    bad.quadrature_rel_tol = 0.0;
    CHECK_THROWS_WITH(MakeExtendedSourceProfile(p, bad), Catch::Contains("quadrature_rel_tol"));
    const auto absorber = MakeExtendedSourceProfile(FromReduced(1.0, 0.0, 1.3), {});
    CHECK(absorber->Reflectance(0.5).value == 0.0);
}
