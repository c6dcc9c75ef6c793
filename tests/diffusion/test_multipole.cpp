// Classical multipole [DonnerJensen2005] against docs/formulas.md#7-multipole and its own limits.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/quadrature.h"
#include "diffusion/multipole.h"
#include "printed_precision.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using sssval::test::WithinDecimals;

namespace {

OpticalParams Slab(double sigma_a, double sigma_s_prime, double eta, double d) {
    OpticalParams p = FromReduced(sigma_a, sigma_s_prime, eta);
    p.thickness = d;
    return p;
}

double NumericTotal(const MultipoleCoeffs& c, int poles, bool transmit) {
    auto integrand = [&](double r) {
        const double v = transmit ? TMultipole(r, c, poles).value : RMultipole(r, c, poles).value;
        return 2.0 * std::numbers::pi * r * v;
    };
    return IntegrateToInfinity(integrand, 0.0, 1e-11).value;
}

}  // namespace

TEST_CASE("Multipole pole-count convergence, docs/formulas.md §7 (sigma_s' 1, sigma_a 0.01, d 1)",
          "[multipole]") {
    // Reproduced with the Fdr4 fit (MomentMethod::Fit); exact moments give 0.371070 at n = 10.
    const MultipoleCoeffs c = DeriveMultipole(Slab(0.01, 1.0, 1.3, 1.0), MomentMethod::Fit);
    CHECK_THAT(RMultipoleTotal(c, 0), WithinDecimals(0.6458, 4));
    CHECK_THAT(RMultipoleTotal(c, 1), WithinDecimals(0.4298, 4));
    CHECK_THAT(RMultipoleTotal(c, 3), WithinDecimals(0.3738, 4));
    CHECK_THAT(RMultipoleTotal(c, 10), WithinDecimals(0.371138, 6));
    CHECK_THAT(TMultipoleTotal(c, 10), WithinDecimals(0.594469, 6));
    const MultipoleCoeffs exact = DeriveMultipole(Slab(0.01, 1.0, 1.3, 1.0), MomentMethod::Exact);
    CHECK(std::abs(RMultipoleTotal(exact, 10) - 0.371138) > 5e-5);  // the fit is what matches
}

TEST_CASE("Multipole: the closed-form all-image totals equal the long finite sums", "[multipole]") {
    for (double d : {0.3, 1.0, 5.0}) {
        for (double sigma_a : {0.05, 0.5}) {
            const MultipoleCoeffs c =
                DeriveMultipole(Slab(sigma_a, 1.0, 1.4, d), MomentMethod::Exact);
            CAPTURE(d, sigma_a);
            // 400 pairs leave a tail below e^{-2 sigma_tr L 400} ~ 1e-30: only rounding differs.
            CHECK_THAT(RMultipoleTotal(c, -1), WithinRel(RMultipoleTotal(c, 400), 1e-12));
            CHECK_THAT(TMultipoleTotal(c, -1), WithinRel(TMultipoleTotal(c, 400), 1e-12));
        }
    }
}

TEST_CASE("Numeric integrals of the multipole R(r), T(r) equal the closed-form totals",
          "[multipole]") {
    OpticalParams p = Slab(0.02, 1.0, 1.3, 2.0);
    p.eta_below = 1.0;
    for (const OpticalParams& params : {Slab(0.01, 1.0, 1.3, 1.0), Slab(0.1, 2.0, 1.5, 0.7), p}) {
        const MultipoleCoeffs c = DeriveMultipole(params, MomentMethod::Exact);
        for (int poles : {10, -1}) {
            CAPTURE(params.Describe(), poles);
            // 1e-6 is the bar; the quadrature is converged to 1e-11.
            CHECK_THAT(NumericTotal(c, poles, false), WithinRel(RMultipoleTotal(c, poles), 1e-6));
            CHECK_THAT(NumericTotal(c, poles, true), WithinRel(TMultipoleTotal(c, poles), 1e-6));
        }
    }
}

TEST_CASE("Multipole tends to the classical dipole as d -> infinity", "[multipole]") {
    const OpticalParams half_space = FromReduced(0.05, 1.0, 1.3);
    const DipoleCoeffs dipole = DeriveClassical(half_space, MomentMethod::Exact);
    // Semi-infinite: the n = 0 multipole is the dipole exactly (docs/formulas.md#7-multipole).
    const MultipoleCoeffs infinite = DeriveMultipole(half_space, MomentMethod::Exact);
    CHECK(RMultipoleTotal(infinite, -1) == RdClassicalDipoleTotal(dipole));
    CHECK(RMultipole(0.7, infinite, -1).value == RdClassicalDipole(0.7, dipole));
    // Thick slabs: the deviation falls like e^{-sigma_tr d} (sigma_tr = 0.39 here), down to
    // rounding (1e-14) at d = 100.
    double previous = 1.0;
    for (double d : {10.0, 30.0, 100.0}) {
        const double bound = std::fmax(2.0 * std::exp(-dipole.sigma_tr * d), 1e-14);
        const MultipoleCoeffs c = DeriveMultipole(Slab(0.05, 1.0, 1.3, d), MomentMethod::Exact);
        const double deviation =
            std::abs(RMultipoleTotal(c, -1) / RdClassicalDipoleTotal(dipole) - 1.0);
        CAPTURE(d, deviation);
        CHECK(deviation <= bound);
        CHECK(deviation <= previous);
        previous = deviation;
        CHECK_THAT(RMultipole(1.0, c, -1).value,
                   WithinRel(RdClassicalDipole(1.0, dipole), 1.5 * bound));
    }
}

TEST_CASE("Thin-slab multipole T < 0 is returned and flagged kOutsideDomain (docs/formulas.md §7)",
          "[multipole]") {
    // d = 0.1 / sigma_t': the real source (depth 1/sigma_t') lies below the slab.
    const OpticalParams p = Slab(0.01, 1.0, 1.3, 0.1 / 1.01);
    ModelOptions options;
    options.moments = MomentMethod::Fit;
    options.poles = 10;
    const auto profile = MakeMultipoleProfile(p, options);
    const Evaluation total = profile->TotalTransmittance();
    CHECK_THAT(total.value, WithinAbs(-0.23, 0.005));  // docs/formulas.md §7 prints -0.23
    CHECK(total.flags & kOutsideDomain);
    const Evaluation t = profile->Transmittance(0.5);
    CHECK(t.value < 0.0);
    CHECK(t.flags & kOutsideDomain);
    CHECK(profile->Reflectance(0.5).flags & kOutsideDomain);  // the whole slab is outside
    // A slab thicker than 1 mfp is valid where its values are positive.
    const auto thick = MakeMultipoleProfile(Slab(0.01, 1.0, 1.3, 2.0), options);
    CHECK(thick->TotalTransmittance().flags == kValid);
    CHECK(thick->Transmittance(0.5).flags == kValid);
}

TEST_CASE("Multipole at sigma_a = 0: all light leaves, R_tot + T_tot = 1", "[multipole]") {
    // Slabs thicker than 1 mfp (thinner ones are outside the model's domain: there R + T = 0).
    for (double d : {1.5, 2.0, 20.0}) {
        const MultipoleCoeffs c = DeriveMultipole(Slab(0.0, 1.0, 1.3, d), MomentMethod::Exact);
        CAPTURE(d);
        const double r = RMultipoleTotal(c, -1), t = TMultipoleTotal(c, -1);
        CHECK_THAT(r + t, WithinAbs(1.0, 1e-14));
        // The linear-fluence limit: T_tot = (l + z_b(0)) / L.
        CHECK_THAT(t, WithinRel((c.top.z_r + c.top.z_b) / c.ExtrapolatedThickness(), 1e-13));
        // The limit is continuous: a tiny absorption changes the totals by ~ sigma_tr L.
        const MultipoleCoeffs near = DeriveMultipole(Slab(1e-14, 1.0, 1.3, d), MomentMethod::Exact);
        CHECK_THAT(TMultipoleTotal(near, -1), WithinAbs(t, 1e-5));
    }
    // alpha' -> 1: R + T -> 1 from below.
    const MultipoleCoeffs weak = DeriveMultipole(Slab(1e-8, 1.0, 1.3, 1.0), MomentMethod::Exact);
    const double sum = RMultipoleTotal(weak, -1) + TMultipoleTotal(weak, -1);
    CHECK(sum < 1.0);
    CHECK_THAT(sum, WithinAbs(1.0, 1e-3));
}

TEST_CASE(
    "Multipole automatic pole count: images near the source, modes far out and at sigma_a = 0",
    "[multipole]") {
    const MultipoleCoeffs strong = DeriveMultipole(Slab(0.01, 1.0, 1.3, 1.0), MomentMethod::Exact);
    const double length = strong.ExtrapolatedThickness();
    const ImageSeriesSum automatic = RMultipole(0.005 * length, strong, -1);
    CHECK(automatic.converged);
    CHECK(automatic.pairs > 0);  // r < 0.01 L with 2 sigma_tr L > 1: the image series
    CHECK(automatic.pairs < 60);
    // The automatic sum agrees with a generous fixed count to its 1e-12 target.
    CHECK_THAT(automatic.value, WithinRel(RMultipole(0.005 * length, strong, 200).value, 1e-11));
    // From r = 0.01 L on the strip modes take over; they equal the images where both are accurate.
    for (double r : {0.01 * length, 0.3 * length, length, 2.0 * length}) {
        CAPTURE(r);
        const ImageSeriesSum modes = RMultipole(r, strong, -1);
        CHECK(modes.pairs == 0);
        CHECK_THAT(modes.value, WithinRel(RMultipole(r, strong, 200).value, 1e-12));
        CHECK_THAT(TMultipole(r, strong, -1).value,
                   WithinRel(TMultipole(r, strong, 200).value, 1e-12));
    }
    // Far out the images cancel to noise (flagged), the modes do not.
    const double far = 12.0 * length;
    CHECK_FALSE(RMultipole(far, strong, 200).converged);
    CHECK(RMultipole(far, strong, -1).converged);
    CHECK(RMultipole(far, strong, -1).value > 0.0);

    // sigma_a = 0: pair terms fall only like k^-3. The modes (used down to r = 1e-4 L) agree with
    // 1e5 explicit pairs to their ~1/(2 n^2) = 5e-11 tail.
    const MultipoleCoeffs conservative =
        DeriveMultipole(Slab(0.0, 1.0, 1.3, 1.0), MomentMethod::Exact);
    const ImageSeriesSum modes = RMultipole(1.0, conservative, -1);
    CHECK(modes.converged);
    CHECK_THAT(modes.value, WithinRel(RMultipole(1.0, conservative, 100000).value, 1e-9));
    // Nearer than 1e-4 L the images are used, reach their cap and are flagged.
    const auto profile = MakeMultipoleProfile(Slab(0.0, 1.0, 1.3, 1.0), {});
    const Evaluation near = profile->Reflectance(1e-5);
    CHECK(near.flags & kNotConverged);
    CHECK(std::isfinite(near.value));
    CHECK(near.value > 0.0);
}

TEST_CASE("Multipole T of a thick absorbing slab: cancelling modes fall back to images",
          "[multipole]") {
    // d = 100 mfp: T ~ e^{-sigma_tr d} ~ 1e-56, some 15 digits below the single modes.
    const MultipoleCoeffs c = DeriveMultipole(Slab(0.5, 0.5, 1.0, 100.0), MomentMethod::Exact);
    for (double r : {3.0, 100.0}) {
        CAPTURE(r);
        const ImageSeriesSum t = TMultipole(r, c, -1);
        CHECK(t.converged);
        CHECK(t.pairs > 0);  // the images were used
        CHECK(t.value > 0.0);
        CHECK_THAT(t.value, WithinRel(TMultipole(r, c, 40).value, 1e-12));
    }
}

TEST_CASE("Multipole profile input checks", "[multipole]") {
    ModelOptions bad;
    bad.poles = -2;
    CHECK_THROWS_WITH(MakeMultipoleProfile(Slab(0.01, 1.0, 1.3, 1.0), bad),
                      Catch::Contains("poles"));
    const auto half_space = MakeMultipoleProfile(FromReduced(0.01, 1.0, 1.3), {});
    CHECK(half_space->Transmittance(1.0).flags == kNotDefined);
    CHECK(half_space->TotalTransmittance().flags == kNotDefined);
    CHECK_THROWS_AS(half_space->Reflectance(-1.0), std::invalid_argument);
}

TEST_CASE("Multipole with the real source exactly on the bottom face (d = 1/sigma_t')",
          "[multipole]") {
    // T(r) ~ 1/r^2 as r -> 0 there; T(0) is not a number the model can give.
    const auto profile = MakeMultipoleProfile(Slab(0.01, 0.99, 1.3, 1.0), {});
    const Evaluation at_zero = profile->Transmittance(0.0);
    CHECK(at_zero.flags & kNotDefined);
    CHECK(std::isfinite(at_zero.value));
    CHECK(std::isfinite(profile->Transmittance(1e-3).value));
    CHECK(profile->Transmittance(1e-3).value > profile->Transmittance(1e-2).value);
}
