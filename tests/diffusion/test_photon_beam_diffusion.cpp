// Photon beam diffusion (pbrt-v3 BeamDiffusionMS) against docs/formulas.md sections 10.5 / 10.7
// item 6 and against closed forms. The docs/formulas.md#105-skin1-profiles columns were made with
// the Fresnel-moment fits (checked in test_quantized_diffusion.cpp), so those tests use
// MomentMethod::Fit.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/quadrature.h"
#include "diffusion/extended_source.h"
#include "diffusion/photon_beam_diffusion.h"
#include "diffusion/profile.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

ModelOptions FitOptions() {
    ModelOptions o;
    o.moments = MomentMethod::Fit;
    return o;
}

OpticalParams Skin1(int channel) {  // Jensen 2001 skin1, g = 0, eta = 1.3 (docs/formulas.md §10.3)
    constexpr double kSigmaA[3] = {0.032, 0.17, 0.48};
    constexpr double kSigmaSPrime[3] = {0.74, 0.88, 1.01};
    return FromReduced(kSigmaA[channel], kSigmaSPrime[channel], 1.3);
}

// Brute-force int_0^inf Rd_N(r) 2 pi r dr: geometric pieces out to 64 / sigma_tr (e^{-64} of
// the far field), a check independent of the closed-form-plus-deficit split of the code.
double RadialQuadratureTotal(const PhotonBeamDiffusion& pbd) {
    const GrosjeanCoeffs& c = pbd.coeffs;
    auto f = [&](double r) { return 2 * std::numbers::pi * r * PbdReflectance(pbd, r).value; };
    double total = 0.0, a = 0.0;
    for (double b = c.z_r / 16; a < 64.0 / c.sigma_tr; b *= 2) {
        total += Integrate(f, a, b, 1e-12).value;
        a = b;
    }
    return total;
}

}  // namespace

TEST_CASE("PBD reproduces docs/formulas.md §10.5 for skin1 (fit moments)", "[pbd]") {
    struct Point {
        int channel;
        double r, exact_kappa, pbrt_ms, ext;
    };
    constexpr Point kPoints[] = {{0, 0.01, 0.216154, 0.220057, 1.98689},
                                 {0, 0.1, 8.95449e-2, 8.95670e-2, 1.97710e-1},
                                 {0, 1, 1.47732e-2, 1.47739e-2, 1.59991e-2},
                                 {0, 10, 7.82955e-5, 7.83397e-5, 7.82955e-5},
                                 {2, 1, 4.89161e-3, 4.89171e-3, 4.97849e-3}};
    for (const Point& p : kPoints) {
        const PhotonBeamDiffusion pbd = PreparePhotonBeamDiffusion(Skin1(p.channel), FitOptions());
        INFO("channel " << p.channel << " r = " << p.r);
        // The table has 6 significant digits: 1e-5 relative.
        CHECK_THAT(PbdReflectance(pbd, p.r).value, WithinRel(p.pbrt_ms, 1e-5));
        CHECK_THAT(PbdReflectanceExact(p.r, pbd.coeffs, true).value,
                   WithinRel(p.exact_kappa, 1e-5));
        // kappa = 1 gives the extended-source profile, the "ext" column.
        CHECK_THAT(PbdReflectanceExact(p.r, pbd.coeffs, false).value, WithinRel(p.ext, 1e-5));
    }
    // docs/formulas.md#64-photon-beam-diffusion: the 100-sample sum is finite at r = 0 (0.3280 for
    // skin1-R, 4 digits) and +1.8 % above the exact kappa integral at r = 0.01 mm, where it misses
    // the near peak.
    const PhotonBeamDiffusion pbd = PreparePhotonBeamDiffusion(Skin1(0), FitOptions());
    CHECK_THAT(PbdReflectance(pbd, 0.0).value, WithinAbs(0.3280, 5e-5));
    const double near =
        PbdReflectance(pbd, 0.01).value / PbdReflectanceExact(0.01, pbd.coeffs, true).value;
    CHECK_THAT(near - 1.0, WithinAbs(0.018, 5e-4));
}

TEST_CASE("PBD-MS with 100 samples is within 0.1 % of the exact kappa integral", "[pbd]") {
    // docs/formulas.md#107-checklist item 6: for r sigma_t' >~ 0.1. Checked out to 30 mean free
    // paths.
    for (int ch = 0; ch < 3; ++ch) {
        const PhotonBeamDiffusion pbd = PreparePhotonBeamDiffusion(Skin1(ch), ModelOptions{});
        for (double x : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0}) {
            const double r = x / pbd.coeffs.sigma_t_prime;
            const Evaluation exact = PbdReflectanceExact(r, pbd.coeffs, true);
            INFO("channel " << ch << " r sigma_t' = " << x);
            REQUIRE(exact.flags == kValid);
            CHECK_THAT(PbdReflectance(pbd, r).value, WithinRel(exact.value, 1e-3));
        }
    }
}

TEST_CASE("PBD quantile rule converges to the exact integral as N grows", "[pbd]") {
    const OpticalParams p = Skin1(0);
    const GrosjeanCoeffs c = DeriveGrosjean(p, MomentMethod::Exact);
    for (double r : {0.3, 1.0, 5.0}) {
        const double exact = PbdReflectanceExact(r, c, true, 1e-12).value;
        double previous = 1.0;
        for (int n : {10, 100, 1000, 10000}) {
            ModelOptions o;
            o.pbd_samples = n;
            const double error =
                std::abs(PbdReflectance(PreparePhotonBeamDiffusion(p, o), r).value / exact - 1.0);
            INFO("r = " << r << " N = " << n);
            CHECK(error < previous);
            previous = error;
        }
        CHECK(previous < 1e-6);  // midpoint rule in the quantile, O(1/N^2) away from r -> 0
    }
}

TEST_CASE("PBD totals: against radial quadrature, and energy at alpha' = 1", "[pbd]") {
    for (int ch = 0; ch < 3; ++ch) {
        for (bool kappa : {true, false}) {
            ModelOptions o;
            o.pbd_kappa = kappa;
            const PhotonBeamDiffusion pbd = PreparePhotonBeamDiffusion(Skin1(ch), o);
            const Evaluation total = PbdTotalReflectance(pbd);
            INFO("channel " << ch << " kappa " << kappa);
            CHECK(total.flags == kValid);
            // Both quadratures run at <= 1e-10 relative: 1e-8 leaves room for their sums.
            CHECK_THAT(total.value, WithinRel(RadialQuadratureTotal(pbd), 1e-8));
            if (!kappa) {
                // N = 100 quantiles of Q: near Rd_ext,tot (docs/formulas.md#4-extended-source), not
                // equal (~1e-3 off).
                CHECK_THAT(total.value, WithinRel(RdExtendedSemiInfiniteTotal(pbd.coeffs), 2e-3));
            }
        }
    }
    // sigma_a = 0: each dipole's total is alpha'^2 (2 A_G C_phi + C_E) = 1 at any depth.
    ModelOptions no_kappa;
    no_kappa.pbd_kappa = false;
    const OpticalParams lossless = FromReduced(0.0, 1.0, 1.3);
    CHECK_THAT(PbdTotalReflectance(PreparePhotonBeamDiffusion(lossless, no_kappa)).value,
               WithinAbs(1.0, 1e-12));
    // kappa < 1 removes energy, most of it near the entry point: less than 1, more than 0.9.
    const double with_kappa =
        PbdTotalReflectance(PreparePhotonBeamDiffusion(lossless, ModelOptions{})).value;
    CHECK(with_kappa < 1.0);
    CHECK(with_kappa > 0.9);
    // Totals rise towards those limits with alpha'.
    double previous = 0.0;
    for (double albedo : {0.5, 0.9, 0.99, 0.999, 1.0}) {
        const PhotonBeamDiffusion pbd =
            PreparePhotonBeamDiffusion(FromReduced(1 - albedo, albedo, 1.3), ModelOptions{});
        const double total = PbdTotalReflectance(pbd).value;
        CHECK(total > previous);
        previous = total;
    }
    CHECK(previous == with_kappa);
}

TEST_CASE("Exact PBD kappa integral grows logarithmically as r -> 0", "[pbd]") {
    // docs/formulas.md#64-photon-beam-diffusion, skin1-R: 0.216 (r = 0.01 mm), 0.496 (1e-4), 0.778
    // (1e-6), i.e. a growth of C_E alpha'^2 sigma_t'^2 ln(10) / pi per decade. 3-digit figures:
    // +-1e-3.
    const GrosjeanCoeffs c = DeriveGrosjean(Skin1(0), MomentMethod::Fit);
    const double at4 = PbdReflectanceExact(1e-4, c, true).value;
    const double at6 = PbdReflectanceExact(1e-6, c, true).value;
    CHECK_THAT(at4, WithinAbs(0.496, 1e-3));
    CHECK_THAT(at6, WithinAbs(0.778, 1e-3));
    const double ap = c.alpha_prime, st = c.sigma_t_prime;
    const double slope = c.c_e_top * ap * ap * st * st * std::log(10.0) / std::numbers::pi;
    CHECK_THAT((at6 - at4) / 2.0, WithinRel(slope, 2e-3));  // asymptotic: O(r) corrections
    CHECK(PbdReflectanceExact(0.0, c, true).flags == kNotDefined);
}

TEST_CASE("PBD kappa, options, slabs and the Profile interface", "[pbd]") {
    CHECK(PbdKappa(0.0, 0.0, 1.0) == 0.0);
    CHECK_THAT(PbdKappa(3.0, 4.0, 0.5), WithinRel(1.0 - std::exp(-9.0), 1e-15));
    CHECK_THAT(PbdKappa(1e-9, 0.0, 1.0), WithinRel(2e-9, 1e-8));  // expm1 keeps small values

    ModelOptions bad;
    bad.pbd_samples = 0;
    CHECK_THROWS_AS(PreparePhotonBeamDiffusion(Skin1(0), bad), std::invalid_argument);

    OpticalParams slab = Skin1(0);
    slab.thickness = 2.0;
    const auto profile = MakeProfile("pbd", slab);
    CHECK((profile->Reflectance(1.0).flags & kSemiInfiniteOnly) != 0);
    CHECK(profile->Transmittance(1.0).flags == kNotDefined);
    const PhotonBeamDiffusion pbd = PreparePhotonBeamDiffusion(Skin1(0), ModelOptions{});
    CHECK(profile->Reflectance(1.0).value == PbdReflectance(pbd, 1.0).value);
    CHECK(profile->TotalReflectance().value == PbdTotalReflectance(pbd).value);
    CHECK_THROWS_AS(PbdReflectance(pbd, -1.0), std::invalid_argument);
    CHECK(PbdReflectance(pbd, kInfinity).value == 0.0);
}
