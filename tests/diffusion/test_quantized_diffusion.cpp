// Quantized diffusion [dEonIrving2011] against docs/formulas.md sections 10.5, 10.6, 10.7 and the
// exact extended-source references of diffusion/extended_source.h (independent adaptive depth
// quadrature of the better-dipole kernel, docs/formulas.md sections 4, 5.4).
//
// The docs/formulas.md sections 10.5 and 10.6 numbers were computed with the d'Eon-Irving
// polynomial fits of the Fresnel moments: QD(phi) sums with fits are 0.417924 / 0.185966 / 0.087651
// as printed, while exact moments give 0.417760 / 0.185809 / 0.087542 (checked below). Those tests
// therefore set MomentMethod::Fit.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/quadrature.h"
#include "diffusion/extended_source.h"
#include "diffusion/quantized_diffusion.h"
#include "tests/support/tolerances.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kGolden = 1.6180339887498949;

ModelOptions FitOptions() {
    ModelOptions o;
    o.moments = MomentMethod::Fit;
    return o;
}

// Jensen 2001 skin1 (mm^-1), g = 0, eta = 1.3 (docs/formulas.md#103-jensen-2001-media).
OpticalParams Skin1(int channel) {
    constexpr double kSigmaA[3] = {0.032, 0.17, 0.48};
    constexpr double kSigmaSPrime[3] = {0.74, 0.88, 1.01};
    return FromReduced(kSigmaA[channel], kSigmaSPrime[channel], 1.3);
}

OpticalParams Slab(OpticalParams p, double d, double eta_below) {
    p.thickness = d;
    p.eta_below = eta_below;
    return p;
}

}  // namespace

TEST_CASE("QuantizationBias is 2(s-1)/((s+1) ln s)", "[qd]") {
    // docs/formulas.md#51-time-quantization prints 0.98114 at s = phi (5 digits).
    CHECK_THAT(QuantizationBias(kGolden), WithinAbs(0.98114, 5e-6));
    // -0.93 %, -0.28 %, -0.08 %, -0.02 % of docs/formulas.md#51-time-quantization for s = 1.4, 1.2,
    // 1.1, 1.05 (2 digits).
    CHECK_THAT(QuantizationBias(1.4) - 1, WithinAbs(-0.0093, 5e-5));
    CHECK_THAT(QuantizationBias(1.2) - 1, WithinAbs(-0.0028, 5e-5));
    CHECK_THAT(QuantizationBias(1.1) - 1, WithinAbs(-0.0008, 5e-5));
    CHECK_THAT(QuantizationBias(1.05) - 1, WithinAbs(-0.0002, 5e-5));
    // s -> 1: 1 - (s-1)^2/12 + O((s-1)^3) (series of the closed form).
    CHECK_THAT(QuantizationBias(1.001), WithinAbs(1.0 - 1e-6 / 12, 1e-9));
    CHECK_THROWS_AS(QuantizationBias(1.0), std::invalid_argument);
}

TEST_CASE("ErfcxDefect equals its positive integral representation", "[qd]") {
    // 1/sqrt(pi) - a erfcx(a) = (2/sqrt(pi)) int_0^inf t e^{-t^2 - 2at} dt: no cancellation in
    // the integral, so quadrature at 1e-13 is an independent reference.
    for (double a : {0.0, 0.5, 2.0, 7.99, 8.01, 30.0, 1e3, 1e6}) {
        const double scale = 1.0 / (1.0 + a);  // the integrand lives on t < ~1/a
        auto f = [a](double t) { return t * std::exp(-t * t - 2.0 * a * t); };
        const double ref = 2.0 * std::numbers::inv_sqrtpi *
                           (Integrate(f, 0.0, 40.0 * scale, 1e-14).value +
                            IntegrateToInfinity(f, 40.0 * scale, 1e-14).value);
        INFO("a = " << a);
        // Direct branch (a < 8) loses up to ~2 digits to cancellation: 5e-13 covers it.
        CHECK_THAT(ErfcxDefect(a), WithinRel(ref, 5e-13));
    }
}

TEST_CASE("QD depth weights equal quadrature of their definitions, without overflow", "[qd]") {
    // docs/formulas.md#52-gaussian-weights: wphi = int alpha' s e^{-s z} G1D(nu, z+m) dz, wE = D
    // int (...)(z+m)/nu G1D. Includes the cases of docs/formulas.md sections 5.5/6.3: nu = 100, m =
    // 0 (naive 1 - erf fails there) and nu up to 2000 with m up to 800 (e^{m s + s^2 nu/2}
    // overflows double), plus negative m.
    const GrosjeanCoeffs c = DeriveGrosjean(FromReduced(0.01, 0.99, 1.3), MomentMethod::Exact);
    struct Case {
        double nu, z1, z2, m;
    };
    const Case cases[] = {
        {1e-4, 0, kInfinity, 0},   {0.5, 0, kInfinity, 2.0}, {100, 0, kInfinity, 0},
        {2000, 0, kInfinity, 800}, {2000, 0, 1.0, 800},      {3.0, 0, 1.0, -5.0},
        {50, 0, 0.1, -30},         {0.01, 0, 2.0, -1.0},     {400, 0, 10, 85}};
    for (const Case& k : cases) {
        const double s = c.sigma_t_prime;
        auto gauss = [&](double z) {
            const double x = z + k.m;
            return std::exp(-s * z - x * x / (2 * k.nu)) / std::sqrt(2 * std::numbers::pi * k.nu);
        };
        auto phi = [&](double z) { return c.alpha_prime * s * gauss(z); };
        auto flux = [&](double z) {
            return c.d_g * c.alpha_prime * s * (z + k.m) / k.nu * gauss(z);
        };
        // Split at the Gaussian's peak z = -m (if inside) so the adaptive rule sees it.
        auto integral = [&](auto f) {
            double peak = std::clamp(-k.m, k.z1, std::isfinite(k.z2) ? k.z2 : 1e300);
            double total = Integrate(f, k.z1, peak, 1e-13).value;
            total += std::isfinite(k.z2) ? Integrate(f, peak, k.z2, 1e-13).value
                                         : IntegrateToInfinity(f, peak, 1e-13).value;
            return total;
        };
        const QdSourceWeights w = ComputeQdSourceWeights(k.nu, k.z1, k.z2, k.m, c);
        INFO("nu = " << k.nu << " z2 = " << k.z2 << " m = " << k.m);
        REQUIRE(std::isfinite(w.phi));
        REQUIRE(std::isfinite(w.e));
        // 1e-9: closed forms are good to ~1e-13 here; the quadrature reference to ~1e-12.
        CHECK_THAT(w.phi, WithinRel(integral(phi), 1e-9));
        CHECK_THAT(w.e, WithinRel(integral(flux), 1e-9));
    }
}

TEST_CASE("QD reproduces docs/formulas.md §10.5 for skin1 (fit moments)", "[qd]") {
    struct Point {
        int channel;
        double r, qd;
    };
    // QD(phi) column; the table has 6 significant digits, so 1e-5 relative.
    constexpr Point kPoints[] = {{0, 0.01, 1.70605},
                                 {0, 0.1, 1.93989e-1},
                                 {0, 1, 1.57042e-2},
                                 {0, 10, 7.79586e-5},
                                 {2, 1, 4.91636e-3}};
    for (const Point& p : kPoints) {
        const QuantizedDiffusion qd = PrepareQuantizedDiffusion(Skin1(p.channel), FitOptions());
        INFO("channel " << p.channel << " r = " << p.r);
        CHECK_THAT(QdReflectance(qd, p.r).value, WithinRel(p.qd, 1e-5));
    }
    // Sums 0.417924 / 0.185966 / 0.087651 (6 decimals: half a unit is 5e-7).
    constexpr double kSums[3] = {0.417924, 0.185966, 0.087651};
    for (int ch = 0; ch < 3; ++ch) {
        const QuantizedDiffusion qd = PrepareQuantizedDiffusion(Skin1(ch), FitOptions());
        CHECK_THAT(qd.total_r, WithinAbs(kSums[ch], 5e-7));
        // Exact moments move the sums by > 1e-4: the table was made with the fits.
        const QuantizedDiffusion exact = PrepareQuantizedDiffusion(Skin1(ch), ModelOptions{});
        CHECK(std::abs(exact.total_r - kSums[ch]) > 1e-4);
    }
    // docs/formulas.md#63-quantized-diffusion: r = 0.01 mm < 2 sqrt(nu_0) = 0.0259 mm is the
    // unreliable near field (-14 %).
    const QuantizedDiffusion qd = PrepareQuantizedDiffusion(Skin1(0), FitOptions());
    CHECK((QdReflectance(qd, 0.01).flags & kNearFieldUnreliable) != 0);
    CHECK(QdReflectance(qd, 0.1).flags == kValid);
    // docs/formulas.md#51-time-quantization: 30-41 Gaussians for skin1 with s = phi.
    CHECK(qd.gaussians.size() >= 30);
    CHECK(qd.gaussians.size() <= 41);
}

TEST_CASE("Canonical QD test, docs/formulas.md §10.6 (fit moments)", "[qd]") {
    const OpticalParams semi = FromReduced(0.01, 1.0, 1.3);
    const QuantizedDiffusion qd = PrepareQuantizedDiffusion(semi, FitOptions());
    const double bias = QuantizationBias(kGolden);
    // Away from the near field QD = 0.98114 Rd_ext; the golden schedule's aliasing adds
    // < 1e-3 for r <= 3 and ~ +0.5 % at r = 10 (coarse extreme tail,
    // docs/formulas.md#63-quantized-diffusion).
    constexpr double kR[4] = {0.1, 1, 3, 10};
    constexpr double kExt[4] = {2.806833e-1, 2.358269e-2, 4.280284e-3, 1.499185e-4};
    for (int i = 0; i < 4; ++i) {
        INFO("r = " << kR[i]);
        CHECK_THAT(QdReflectance(qd, kR[i]).value / kExt[i], WithinAbs(bias, i < 3 ? 1e-3 : 6e-3));
    }
    // Total: bias, minus the near-field mass lost inside sqrt(nu_min)
    // (docs/formulas.md#51-time-quantization), plus
    // the aliasing of the schedule at the absorption cut-off sigma_a tau ~ 1 (measured +5e-4).
    CHECK_THAT(qd.total_r / 0.6520305, WithinAbs(bias, 2e-3));

    // Slabs with exactly n = 10 image pairs. Point values: the bias, to 1e-4 (the printed
    // targets have 7 digits; the aliasing at r <= 3 is below 1e-4, see the next test).
    struct SlabCase {
        double d, r_tot, t_tot, r[3], t[3];
    };
    constexpr SlabCase kSlabs[] = {{1.0,
                                    0.311810,
                                    0.286752,
                                    {2.704539e-1, 1.646713e-2, 1.721496e-3},
                                    {1.594642e-1, 1.626601e-2, 1.727709e-3}},
                                   {0.1,
                                    0.046284,
                                    0.046234,
                                    {1.025110e-1, 1.947716e-3, 1.443755e-4},
                                    {1.038224e-1, 1.951325e-3, 1.444034e-4}}};
    constexpr double kSlabR[3] = {0.1, 1, 3};
    for (const SlabCase& s : kSlabs) {
        ModelOptions o = FitOptions();
        o.poles = 10;
        const QuantizedDiffusion slab = PrepareQuantizedDiffusion(Slab(semi, s.d, 1.3), o);
        for (int i = 0; i < 3; ++i) {
            INFO("d = " << s.d << " r = " << kSlabR[i]);
            CHECK_THAT(QdReflectance(slab, kSlabR[i]).value / s.r[i], WithinAbs(bias, 1.5e-4));
            CHECK_THAT(QdTransmittance(slab, kSlabR[i]).value / s.t[i], WithinAbs(bias, 1.5e-4));
        }
        // Totals: the bias, less the near-field mass inside sqrt(nu_min)
        // (docs/formulas.md#51-time-quantization: under
        // 1.5 %), give or take the aliasing (< 1e-3); at d = 0.1
        // docs/formulas.md#51-time-quantization prints -3.1 % (R)
        // and -3.0 % (T), 2 digits.
        INFO("d = " << s.d);
        for (double ratio : {slab.total_r / s.r_tot, slab.total_t / s.t_tot}) {
            CHECK(ratio < bias + 1e-3);
            CHECK(ratio > bias - 0.015);
        }
        if (s.d == 0.1) {
            CHECK_THAT(slab.total_r / s.r_tot - 1, WithinAbs(-0.031, 5e-4));
            CHECK_THAT(slab.total_t / s.t_tot - 1, WithinAbs(-0.030, 5e-4));
        }
    }
}

TEST_CASE("QD converges to Rd_ext as s -> 1 (alpha' = 0.99)", "[qd]") {
    // docs/formulas.md#51-time-quantization: profile errors -1.89, -0.93, -0.28, -0.08, -0.02 % for
    // these s.
    const OpticalParams p = FromReduced(0.01, 0.99, 1.3);
    const GrosjeanCoeffs c = DeriveGrosjean(p, MomentMethod::Exact);
    constexpr double kRatios[5] = {kGolden, 1.4, 1.2, 1.1, 1.05};
    constexpr double kErrors[5] = {-0.0189, -0.0093, -0.0028, -0.0008, -0.0002};
    double previous = 1.0;
    for (int k = 0; k < 5; ++k) {
        ModelOptions o;
        o.qd_ratio = kRatios[k];
        const QuantizedDiffusion qd = PrepareQuantizedDiffusion(p, o);
        double worst = 0.0;
        for (double r : {0.3, 1.0, 3.0}) {
            const double error = QdReflectance(qd, r).value / RdExtended(r, c).value - 1.0;
            INFO("s = " << kRatios[k] << " r = " << r);
            // The printed errors have 2 decimals (5e-5 absolute), and over r in [0.3, 3] the
            // schedule's aliasing moves the error by < 3 % of itself (measured 2.7 % at r = 3).
            CHECK_THAT(error, WithinAbs(kErrors[k], 5e-5 + 0.03 * std::abs(kErrors[k])));
            CHECK(error < 0);
            worst = std::max(worst, std::abs(error));
        }
        CHECK(worst < previous);  // monotone trend
        previous = worst;
    }
}

TEST_CASE("QD slab R and T equal the depth-integrated extended-source multipole", "[qd]") {
    // docs/formulas.md#107-checklist item 4, d = 0.05-10 / sigma_t', equal and mismatched bottom
    // indices. With s = 1.05 QD = QuantizationBias(s) x exact up to the aliasing of the schedule,
    // measured below 6e-5 here: tolerance 1e-4. Totals with nu_min = 1e-12 (no near-field loss).
    const OpticalParams base = FromReduced(0.01, 0.99, 1.3);
    for (double eta_below : {1.3, 1.0, 1.5}) {
        for (double d : {0.05, 0.1, 0.3, 1.0, 3.0, 10.0}) {
            const OpticalParams p = Slab(base, d, eta_below);
            const GrosjeanCoeffs c = DeriveGrosjean(p, MomentMethod::Exact);
            ModelOptions o;
            o.qd_ratio = 1.05;
            const QuantizedDiffusion qd = PrepareQuantizedDiffusion(p, o);
            const double bias = QuantizationBias(1.05);
            INFO("eta_below = " << eta_below << " d = " << d);
            for (double r : {0.3, 1.0, 3.0}) {
                INFO("r = " << r);
                CHECK_THAT(QdReflectance(qd, r).value / (bias * RdExtended(r, c).value),
                           WithinAbs(1.0, 1e-4));
                CHECK_THAT(QdTransmittance(qd, r).value / (bias * TtExtended(r, c).value),
                           WithinAbs(1.0, 1e-4));
            }
            o.qd_nu_min = 1e-12;
            const QuantizedDiffusion fine = PrepareQuantizedDiffusion(p, o);
            CHECK_THAT(fine.total_r / (bias * RdExtendedTotal(c).value), WithinAbs(1.0, 1e-4));
            CHECK_THAT(fine.total_t / (bias * TtExtendedTotal(c).value), WithinAbs(1.0, 1e-4));
        }
    }
}

TEST_CASE("Automatic image pairs; n = 10 fixed is wrong at weak absorption", "[qd]") {
    // docs/formulas.md#54-r-and-t-weights: sigma_a = 1e-4 sigma_t' with n = 10 gives +21 % (d = 1)
    // and +31 % (d = 0.1) in R_tot; the automatic count matches the exact multipole (bias and
    // nu_min aside).
    struct Case {
        double d, excess;
    };
    for (const Case& k : {Case{1.0, 0.21}, Case{0.1, 0.31}}) {
        const OpticalParams p = Slab(FromReduced(1e-4, 1.0 - 1e-4, 1.3), k.d, 1.3);
        ModelOptions fixed;
        fixed.poles = 10;
        const QuantizedDiffusion automatic = PrepareQuantizedDiffusion(p, ModelOptions{});
        const QuantizedDiffusion ten = PrepareQuantizedDiffusion(p, fixed);
        INFO("d = " << k.d);
        CHECK_THAT(ten.total_r / automatic.total_r - 1.0, WithinAbs(k.excess, 0.01));  // 2 digits
        CHECK((ten.flags & kNotConverged) != 0);
        CHECK(automatic.flags == kValid);
        const GrosjeanCoeffs c = DeriveGrosjean(p, MomentMethod::Exact);
        // Default nu_min: bias less < 1.5 % near-field shortfall
        // (docs/formulas.md#51-time-quantization), +-1e-3 aliasing.
        const double ratio = automatic.total_r / RdExtendedTotal(c).value;
        CHECK(ratio < QuantizationBias(kGolden) + 1e-3);
        CHECK(ratio > QuantizationBias(kGolden) - 0.015);
    }
}

TEST_CASE("Thesis nu_peak schedule under-predicts the far field", "[qd]") {
    // docs/formulas.md#51-time-quantization: -28 % at r = 10 mm and -91 % at 20 mm for skin1-red;
    // -12 % in Rd_tot at alpha' = 0.67 (against Rd_ext). 2-digit figures: +-1 % (+-1.5 % at 20 mm).
    ModelOptions thesis = FitOptions();
    thesis.qd_schedule = QdSchedule::kThesisPeak;
    const QuantizedDiffusion full = PrepareQuantizedDiffusion(Skin1(0), FitOptions());
    const QuantizedDiffusion peak = PrepareQuantizedDiffusion(Skin1(0), thesis);
    auto error = [&](double r) {
        return QdReflectance(peak, r).value / QdReflectance(full, r).value - 1.0;
    };
    CHECK_THAT(error(10.0), WithinAbs(-0.28, 0.01));
    CHECK_THAT(error(20.0), WithinAbs(-0.91, 0.015));
    CHECK(std::abs(error(0.1)) < 1e-3);  // the near field is covered by both schedules
    CHECK(peak.gaussians.back().nu < full.gaussians.back().nu);

    const OpticalParams p = FromReduced(0.33, 0.67, 1.3);
    const QuantizedDiffusion low = PrepareQuantizedDiffusion(p, thesis);
    const double ext = RdExtendedTotal(DeriveGrosjean(p, MomentMethod::Fit)).value;
    CHECK_THAT(low.total_r / ext - 1.0, WithinAbs(-0.12, 0.01));
    // nu_peak = 2 D_G / sigma_a does not exist without absorption.
    CHECK_THROWS_AS(PrepareQuantizedDiffusion(FromReduced(0.0, 1.0, 1.3), thesis),
                    std::invalid_argument);
}

TEST_CASE("Thesis schedule: 36 Gaussians for skin1-red, as the thesis reports", "[qd]") {
    // Thesis ch. 5: backward from nu_peak = 2 D_G / sigma_a with ratio phi until
    // w_R(i) w_i < 1e-6, w_i = e^{-sigma_a tau_i} - e^{-sigma_a tau_{i+1}} (dimensionless) and
    // w_R in mm^-1. The 36th Gaussian is the first below: w_R w_i = 9.1e-7 there, 1.16e-6 at
    // the 35th (diffusion/README.md). With w_i in mm (docs/formulas.md#51-time-quantization's form)
    // it would be 50.
    ModelOptions thesis;
    thesis.qd_schedule = QdSchedule::kThesisPeak;
    for (MomentMethod m : {MomentMethod::Exact, MomentMethod::Fit}) {
        thesis.moments = m;
        const QuantizedDiffusion qd = PrepareQuantizedDiffusion(Skin1(0), thesis);
        CHECK(qd.gaussians.size() == 36);
        // The largest variance is nu_peak itself: D_G (tau + s tau) with tau = nu / (D_G (1+s)).
        CHECK_THAT(qd.gaussians.back().nu, WithinRel(2.0 * qd.coeffs.d_g / 0.032, 1e-12));
        // The stopping Gaussian is below the threshold, its predecessor above it.
        auto criterion = [&](const QdGaussian& g) {
            return g.weight_r / qd.coeffs.alpha_prime * qd.coeffs.sigma_a;
        };
        CHECK(criterion(qd.gaussians[0]) < 1e-6);
        CHECK(criterion(qd.gaussians[1]) >= 1e-6);
    }
}

TEST_CASE("QD is finite and non-negative at weak or no absorption and with many images", "[qd]") {
    // docs/formulas.md#63-quantized-diffusion: exponents m sigma + sigma^2 nu / 2 reach 1e4 at
    // alpha' = 0.999 and beyond; poles = 200 puts images at m ~ 400 L. Every weight and value must
    // stay finite, >= 0.
    for (double albedo : {0.999, 0.9999, 1.0}) {
        for (double d : {kInfinity, 0.05, 1.0, 10.0}) {
            for (int poles : {-1, 200}) {
                OpticalParams p = FromReduced(1.0 - albedo, albedo, 1.3);
                p.thickness = d;
                ModelOptions o;
                o.poles = poles;
                const QuantizedDiffusion qd = PrepareQuantizedDiffusion(p, o);
                INFO("alpha' = " << albedo << " d = " << d << " poles = " << poles);
                REQUIRE(std::isfinite(qd.total_r));
                REQUIRE(std::isfinite(qd.total_t));
                for (const QdGaussian& g : qd.gaussians) {
                    REQUIRE(std::isfinite(g.weight_r));
                    REQUIRE(std::isfinite(g.weight_t));
                }
                for (double r : {0.0, 1e-3, 0.1, 1.0, 10.0, 100.0, 1e4, kInfinity}) {
                    const Evaluation rd = QdReflectance(qd, r), tt = QdTransmittance(qd, r);
                    CHECK(std::isfinite(rd.value));
                    CHECK(rd.value >= 0.0);
                    CHECK(std::isfinite(tt.value));
                    CHECK(tt.value >= 0.0);
                }
                CHECK(qd.total_r > 0.0);
                if (poles >= 0 && albedo == 1.0 && std::isfinite(d)) {
                    // A truncated image series does not decay without absorption: the values
                    // are finite but wrong, and say so (docs/formulas.md#54-r-and-t-weights).
                    CHECK((qd.flags & kNotConverged) != 0);
                } else {
                    CHECK(qd.flags == kValid);
                    CHECK(qd.total_r + qd.total_t <= 1.0);
                }
            }
        }
    }
}

TEST_CASE("QD totals conserve energy as alpha' -> 1", "[qd]") {
    // At sigma_a = 0 every photon of the extended source leaves: R_tot (+ T_tot) equals the
    // collided fraction (1 for a half-space, 1 - e^{-sigma_t' d} for a slab) because
    // 4 A_G C_phi + 2 C_E = 2 at each face. QD returns that times QuantizationBias(s): the
    // geometric schedule is a Riemann sum in ln(tau) of a smooth integrand, exact up to the
    // constant bias. nu_min = 1e-12 makes the near-field loss negligible
    // (docs/formulas.md#51-time-quantization: 1e-4).
    for (double s : {kGolden, 1.1}) {
        for (double d : {kInfinity, 1.0, 0.05}) {
            for (double eta_below : {1.3, 1.0, 1.6}) {
                OpticalParams p = FromReduced(0.0, 1.0, 1.3);
                p.thickness = d;
                p.eta_below = eta_below;
                ModelOptions o;
                o.qd_ratio = s;
                o.qd_nu_min = 1e-12;
                const QuantizedDiffusion qd = PrepareQuantizedDiffusion(p, o);
                const double collided = std::isinf(d) ? 1.0 : -std::expm1(-d);
                INFO("s = " << s << " d = " << d << " eta_below = " << eta_below);
                // 2e-5: measured near-field and schedule-end residue is < 1e-5.
                CHECK_THAT((qd.total_r + qd.total_t) / collided,
                           WithinAbs(QuantizationBias(s), 2e-5));
            }
        }
    }
    // Approach towards the limit: totals rise monotonically with alpha'.
    double previous = 0.0;
    for (double albedo : {0.9, 0.99, 0.999, 0.9999, 1.0}) {
        ModelOptions o;
        o.qd_nu_min = 1e-12;
        const double total =
            PrepareQuantizedDiffusion(FromReduced(1 - albedo, albedo, 1.3), o).total_r;
        CHECK(total > previous);
        previous = total;
    }
    CHECK_THAT(previous, WithinAbs(QuantizationBias(kGolden), 2e-5));
}

TEST_CASE("QD options and the Profile interface", "[qd]") {
    const OpticalParams p = Skin1(0);
    ModelOptions bad;
    bad.qd_ratio = 1.0;
    CHECK_THROWS_AS(PrepareQuantizedDiffusion(p, bad), std::invalid_argument);
    bad = ModelOptions{};
    bad.qd_nu_min = -1.0;
    CHECK_THROWS_AS(PrepareQuantizedDiffusion(p, bad), std::invalid_argument);
    bad = ModelOptions{};
    bad.poles = -2;
    CHECK_THROWS_AS(PrepareQuantizedDiffusion(p, bad), std::invalid_argument);

    const QuantizedDiffusion qd = PrepareQuantizedDiffusion(p, ModelOptions{});
    CHECK_THROWS_AS(QdReflectance(qd, -1.0), std::invalid_argument);
    CHECK(QdTransmittance(qd, 1.0).flags == kNotDefined);
    // r_min lowers the default nu_min to r_min^2 / 10.
    const QuantizedDiffusion fine = PrepareQuantizedDiffusion(p, ModelOptions{}, 1e-3);
    CHECK_THAT(fine.nu_min, WithinRel(1e-7, 1e-12));
    CHECK(QdReflectance(fine, 1e-3).flags == kValid);

    const auto profile = MakeProfile("qd", p);
    CHECK(profile->Reflectance(1.0).value == QdReflectance(qd, 1.0).value);
    CHECK(profile->TotalReflectance().value == qd.total_r);
    CHECK(profile->TotalTransmittance().flags == kNotDefined);
    const auto slab = MakeProfile("qd", Slab(p, 2.0, 1.0));
    CHECK(slab->Transmittance(1.0).value > 0.0);
    CHECK(slab->TotalTransmittance().flags == kValid);
    // The totals are sums of the weights: each Gaussian integrates to 1 over the plane.
    const QuantizedDiffusion s = PrepareQuantizedDiffusion(Slab(p, 2.0, 1.0), ModelOptions{});
    auto integrand = [&](double r) {
        return 2 * std::numbers::pi * r * QdTransmittance(s, r).value;
    };
    const double numeric = Integrate(integrand, 0.0, 1.0, 1e-12).value +
                           IntegrateToInfinity(integrand, 1.0, 1e-12).value;
    CHECK_THAT(numeric, WithinRel(s.total_t, 1e-9));  // quadrature tolerance 1e-12, summed
}
