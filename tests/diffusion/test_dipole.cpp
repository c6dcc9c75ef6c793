// Classical dipole [Jensen2001] against docs/formulas.md sections 2, 10.2, 10.3, 10.4.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/quadrature.h"
#include "diffusion/dipole.h"
#include "printed_precision.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using sssval::test::WithinDecimals;
using sssval::test::WithinPrinted;

namespace {

// Jensen 2001 skin1 and marble (docs/formulas.md#103-jensen-2001-media), g = 0, per colour channel
// R, G, B.
constexpr double kSkin1SigmaS[3] = {0.74, 0.88, 1.01}, kSkin1SigmaA[3] = {0.032, 0.17, 0.48};
constexpr double kMarbleSigmaS[3] = {2.19, 2.62, 3.00}, kMarbleSigmaA[3] = {0.0021, 0.0041, 0.0071};

double NumericTotal(const DipoleCoeffs& c) {
    auto integrand = [&](double r) { return 2.0 * std::numbers::pi * r * RdClassicalDipole(r, c); };
    return IntegrateToInfinity(integrand, 0.0, 1e-12).value;
}

}  // namespace

TEST_CASE("Classical dipole intermediate values for skin1-R (docs/formulas.md §10.4)", "[dipole]") {
    const DipoleCoeffs c = DeriveClassical(FromReduced(0.032, 0.74, 1.3), MomentMethod::Fit);
    CHECK_THAT(c.diffusion, WithinPrinted(0.431779, 6));
    CHECK_THAT(c.sigma_tr, WithinPrinted(0.272235, 6));
    CHECK_THAT(c.a, WithinPrinted(2.602598, 7));
    CHECK_THAT(c.z_r, WithinPrinted(1.295337, 7));
    CHECK_THAT(c.z_b, WithinPrinted(2.247494, 7));
    CHECK_THAT(c.z_v, WithinPrinted(5.790325, 7));
}

TEST_CASE("Classical dipole Rd(r) and totals match docs/formulas.md §10.4 (Fdr4 fit)", "[dipole]") {
    struct Row {
        double sigma_s, sigma_a, eta, rd[4], total;
    };
    const Row rows[] = {
        {kSkin1SigmaS[0],
         kSkin1SigmaA[0],
         1.3,
         {4.442650e-02, 4.403454e-02, 2.201851e-02, 7.425514e-05},
         0.435931},
        {kSkin1SigmaS[1],
         kSkin1SigmaA[1],
         1.3,
         {6.281220e-02, 6.171235e-02, 1.823325e-02, 1.031947e-06},
         0.227322},
        {kSkin1SigmaS[2],
         kSkin1SigmaA[2],
         1.3,
         {8.922182e-02, 8.591314e-02, 1.009595e-02, 7.661676e-10},
         0.130996},
        {kMarbleSigmaS[0],
         kMarbleSigmaA[0],
         1.3,
         {3.998719e-01, 3.741219e-01, 4.052759e-02, 1.253574e-04},
         0.866526},
        {kMarbleSigmaS[1],
         kMarbleSigmaA[1],
         1.3,
         {5.716472e-01, 5.201075e-01, 4.098817e-02, 7.315380e-05},
         0.833786},
        {kMarbleSigmaS[2],
         kMarbleSigmaA[2],
         1.3,
         {7.484545e-01, 6.618771e-01, 4.083833e-02, 3.886094e-05},
         0.800973},
        {kMarbleSigmaS[0],
         kMarbleSigmaA[0],
         1.5,
         {3.904673e-01, 3.647676e-01, 3.484393e-02, 1.567150e-04},
         0.830167},
        {kMarbleSigmaS[1],
         kMarbleSigmaA[1],
         1.5,
         {5.582188e-01, 5.067817e-01, 3.432661e-02, 9.252675e-05},
         0.790932},
        {kMarbleSigmaS[2],
         kMarbleSigmaA[2],
         1.5,
         {7.309136e-01, 6.445117e-01, 3.367121e-02, 4.942394e-05},
         0.752578},
    };
    const double radii[4] = {0.01, 0.1, 1.0, 10.0};
    for (const Row& row : rows) {
        const DipoleCoeffs c =
            DeriveClassical(FromReduced(row.sigma_a, row.sigma_s, row.eta), MomentMethod::Fit);
        CAPTURE(row.sigma_s, row.sigma_a, row.eta);
        for (int i = 0; i < 4; ++i)
            CHECK_THAT(RdClassicalDipole(radii[i], c), WithinPrinted(row.rd[i], 7));
        CHECK_THAT(RdClassicalDipoleTotal(c), WithinDecimals(row.total, 6));
    }
}

TEST_CASE("Classical totals reproduce Jensen's table (docs/formulas.md §10.3)", "[dipole]") {
    const double skin1[3] = {0.4359, 0.2273, 0.1310}, marble[3] = {0.8302, 0.7909, 0.7526};
    for (int ch = 0; ch < 3; ++ch) {
        const auto skin = DeriveClassical(FromReduced(kSkin1SigmaA[ch], kSkin1SigmaS[ch], 1.3),
                                          MomentMethod::Fit);
        const auto stone = DeriveClassical(FromReduced(kMarbleSigmaA[ch], kMarbleSigmaS[ch], 1.5),
                                           MomentMethod::Fit);
        CHECK_THAT(RdClassicalDipoleTotal(skin), WithinDecimals(skin1[ch], 4));
        CHECK_THAT(RdClassicalDipoleTotal(stone), WithinDecimals(marble[ch], 4));
    }
}

TEST_CASE("Classical totals of docs/formulas.md §10.2 (sigma_t' = 1)", "[dipole]") {
    const double albedos[4] = {0.5, 0.9, 0.99, 0.999};
    const double fit_eta1[4] = {0.087728, 0.385273, 0.746454, 0.912342};
    const double exact_eta1[4] = {0.087808, 0.385584, 0.746714, 0.912451};  // A = 1 exactly
    const double fit_eta13[4] = {0.074506, 0.299114, 0.644497, 0.863901};
    for (int i = 0; i < 4; ++i) {
        const double a = albedos[i];
        CAPTURE(a);
        CHECK_THAT(
            RdClassicalDipoleTotal(DeriveClassical(FromReduced(1 - a, a, 1.0), MomentMethod::Fit)),
            WithinDecimals(fit_eta1[i], 6));
        CHECK_THAT(RdClassicalDipoleTotal(
                       DeriveClassical(FromReduced(1 - a, a, 1.0), MomentMethod::Exact)),
                   WithinDecimals(exact_eta1[i], 6));
        CHECK_THAT(
            RdClassicalDipoleTotal(DeriveClassical(FromReduced(1 - a, a, 1.3), MomentMethod::Fit)),
            WithinDecimals(fit_eta13[i], 6));
    }
}

TEST_CASE("Numeric integral of the classical profile equals the closed-form total", "[dipole]") {
    for (double albedo : {0.3, 0.9, 0.999, 1.0}) {
        for (double eta : {0.8, 1.0, 1.4}) {
            const DipoleCoeffs c =
                DeriveClassical(FromReduced(1 - albedo, albedo, eta), MomentMethod::Exact);
            CAPTURE(albedo, eta);
            // 1e-6 is the bar; the quadrature itself is converged to 1e-12.
            CHECK_THAT(NumericTotal(c), WithinRel(RdClassicalDipoleTotal(c), 1e-6));
        }
    }
}

TEST_CASE("Classical total tends to 1 as alpha' -> 1 and is 1 at sigma_a = 0", "[dipole]") {
    for (MomentMethod m : {MomentMethod::Exact, MomentMethod::Fit}) {
        // sigma_tr = 0: both sources contribute e^0 / 2 exactly; only rounding remains.
        CHECK_THAT(RdClassicalDipoleTotal(DeriveClassical(FromReduced(0.0, 2.0, 1.3), m)),
                   WithinAbs(1.0, 1e-15));
        // 1 - Rd_tot ~ (1 + 2A/3) sqrt(3 (1 - alpha')) ~ 1e-5 here.
        const double near =
            RdClassicalDipoleTotal(DeriveClassical(FromReduced(1e-11, 1.0, 1.3), m));
        CHECK(near < 1.0);
        CHECK_THAT(near, WithinAbs(1.0, 3e-5));
    }
}

TEST_CASE("Dipole profile: semi-infinite flag for slabs, input checks, finite values", "[dipole]") {
    OpticalParams p = FromReduced(0.032, 0.74, 1.3);
    const auto half_space = MakeDipoleProfile(p, {});
    p.thickness = 2.0;
    const auto slab = MakeDipoleProfile(p, {});
    CHECK(half_space->Reflectance(1.0).flags == kValid);
    CHECK(slab->Reflectance(1.0).flags == kSemiInfiniteOnly);
    CHECK(slab->Reflectance(1.0).value == half_space->Reflectance(1.0).value);
    CHECK(slab->Transmittance(1.0).flags == kNotDefined);
    CHECK(std::isfinite(half_space->Reflectance(0.0).value));  // d_r >= z_r: finite at r = 0
    CHECK(half_space->Reflectance(kInfinity).value == 0.0);
    CHECK_THROWS_AS(half_space->Reflectance(-1.0), std::invalid_argument);
    CHECK_THROWS_AS(half_space->Reflectance(std::nan("")), std::invalid_argument);
    OpticalParams bad = p;
    bad.sigma_a = -1.0;
    CHECK_THROWS_WITH(MakeDipoleProfile(bad, {}), Catch::Contains("sigma_a"));
    ModelOptions fit;
    fit.moments = MomentMethod::Fit;
    CHECK(MakeDipoleProfile(FromReduced(0.01, 1.0, 2.5), fit)->TotalReflectance().flags &
          kFitOutOfRange);
    // A pure absorber reflects nothing (alpha' = 0), without NaN.
    const auto absorber = MakeDipoleProfile(FromReduced(1.0, 0.0, 1.3), {});
    CHECK(absorber->Reflectance(0.5).value == 0.0);
    CHECK(absorber->TotalReflectance().value == 0.0);
}
