// Single scattering: the pbrt-v3 BeamDiffusionSS profile against
// docs/formulas.md#105-skin1-profiles, its exact
// quadrature version against closed forms, and the Jensen 2001 S(1) term against the planar
// configuration where its s_o integral is elementary.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/fresnel.h"
#include "core/quadrature.h"
#include "diffusion/profile.h"
#include "diffusion/single_scattering.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kPi = std::numbers::pi;

OpticalParams Skin1(int channel) {  // Jensen 2001 skin1, g = 0, eta = 1.3 (docs/formulas.md §10.3)
    constexpr double kSigmaA[3] = {0.032, 0.17, 0.48};
    constexpr double kSigmaSPrime[3] = {0.74, 0.88, 1.01};
    return FromReduced(kSigmaA[channel], kSigmaSPrime[channel], 1.3);
}

OpticalParams TestMedium(double sigma_a, double sigma_s, double g, double eta) {
    OpticalParams p;
    p.sigma_a = sigma_a;
    p.sigma_s = sigma_s;
    p.g = g;
    p.eta = eta;
    p.Validate();
    return p;
}

// int_0^inf Rd(r) 2 pi r dr of an exact profile, in geometric pieces (Rd ~ 1/r at 0).
template <typename F>
double RadialTotal(const F& rd, double mfp) {
    auto f = [&](double r) { return 2 * kPi * r * rd(r); };
    double total = Integrate(f, 0.0, mfp / 1024, 1e-10).value, a = mfp / 1024;
    for (double b = 2 * a; a < 80 * mfp; b *= 2) {
        total += Integrate(f, a, b, 1e-10).value;
        a = b;
    }
    return total;
}

// A direction at polar angle theta (from +z) and azimuth phi.
Vector3 Direction(double theta, double phi) {
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

constexpr Vector3 kUp{0.0, 0.0, 1.0};

// Plane surface z = 0, medium below: the scattering point at depth z = s_o mu_o' is reached by
// the refracted incident ray after s_i' = z / mu_i', and the unrefracted ray toward the light
// leaves it after s_i = z / mu_i (what a renderer would trace).
SingleScatteringPath PlanarPath(const Vector3& w_i, const Vector3& w_o, double s_o, double eta) {
    const double mu_o_inside = RefractedCosine(w_o.z, 1.0 / eta);
    const double depth = s_o * mu_o_inside;
    SingleScatteringPath path{w_i, kUp, w_o, kUp, 0.0, s_o};
    path.s_i_refracted = RefractedPathEstimate(depth / w_i.z, w_i.z, eta);
    return path;
}

}  // namespace

TEST_CASE("Single scattering reproduces pbrt BeamDiffusionSS, docs/formulas.md §10.5", "[ss]") {
    struct Point {
        int channel;
        double r, ss, rel;
    };
    // 6 significant digits (1e-5 relative); r = 10 mm is printed with 2 (8.5e-12).
    constexpr Point kPoints[] = {{0, 0.01, 3.97260, 1e-5},
                                 {0, 0.1, 2.52992e-1, 1e-5},
                                 {0, 1, 2.00324e-3, 1e-5},
                                 {0, 10, 8.5e-12, 6e-3},
                                 {2, 1, 3.54858e-4, 1e-5}};
    for (const Point& p : kPoints) {
        INFO("channel " << p.channel << " r = " << p.r);
        CHECK_THAT(RdSingleScatteringSampled(Skin1(p.channel), p.r), WithinRel(p.ss, p.rel));
    }
}

TEST_CASE("Sampled single scattering converges to the exact quadrature", "[ss]") {
    for (double eta : {1.3, 1.0, 0.8}) {
        for (double g : {0.0, 0.7}) {
            const OpticalParams p = TestMedium(0.05, 1.0, g, eta);
            for (double r : {0.1, 1.0, 4.0}) {
                const Evaluation exact = RdSingleScatteringExact(p, r);
                REQUIRE(exact.flags == kValid);
                const double e100 =
                    std::abs(RdSingleScatteringSampled(p, r, 100) / exact.value - 1);
                const double e10k =
                    std::abs(RdSingleScatteringSampled(p, r, 10000) / exact.value - 1);
                INFO("eta = " << eta << " g = " << g << " r = " << r);
                CHECK(std::isfinite(e100));  // no NaN for eta < 1 (t_crit = 0 guard)
                CHECK(e100 < 1e-2);          // pbrt's N = 100 is a percent-level estimator
                CHECK(e10k < e100);
                // Midpoint rule in the quantile: O(N^-2), but O(N^-1.5) for eta > 1, where the
                // Fresnel transmission rises like sqrt(t - t_c) at the first sample.
                CHECK(e10k < 3e-5);
            }
        }
    }
}

TEST_CASE("Exact single-scattering total: 1D closed form and radial integral agree", "[ss]") {
    // eta = 1, g = 0: Rss_tot = rho 2 pi int_0^1 (1/4 pi) mu/(1+mu) dmu = rho (1 - ln 2) / 2.
    const OpticalParams matched = TestMedium(0.1, 0.9, 0.0, 1.0);
    CHECK_THAT(RdSingleScatteringTotal(matched), WithinRel(0.9 * (1 - std::log(2.0)) / 2, 1e-12));
    // The radial integral of the exact profile equals the 1D form (independent orders of
    // integration); both quadratures at 1e-10, summed over pieces: 1e-7.
    for (double eta : {1.0, 1.3, 0.8}) {
        for (double g : {0.0, 0.5}) {
            const OpticalParams p = TestMedium(0.1, 0.9, g, eta);
            auto rd = [&](double r) { return RdSingleScatteringExact(p, r).value; };
            INFO("eta = " << eta << " g = " << g);
            CHECK_THAT(RadialTotal(rd, 1.0 / p.SigmaT()),
                       WithinRel(RdSingleScatteringTotal(p), 1e-7));
        }
    }
}

TEST_CASE("Single-scattering profile in the registry", "[ss]") {
    const ModelInfo* info = FindModel("ss");
    REQUIRE(info != nullptr);
    CHECK(info->part == LightPart::kSingle);
    const OpticalParams p = Skin1(0);
    const auto profile = MakeProfile("ss", p);
    CHECK(profile->Reflectance(1.0).value == RdSingleScatteringSampled(p, 1.0, 100));
    // The factory total integrates the 100-sample estimator; it sits within 0.5 % of the exact
    // total (measured -0.3 % for skin1).
    CHECK_THAT(profile->TotalReflectance().value, WithinRel(RdSingleScatteringTotal(p), 5e-3));
    CHECK(profile->Transmittance(1.0).flags == kNotDefined);
    OpticalParams slab = p;
    slab.thickness = 1.0;
    CHECK((MakeProfile("ss", slab)->Reflectance(1.0).flags & kSemiInfiniteOnly) != 0);
    ModelOptions bad;
    bad.pbd_samples = 0;
    CHECK_THROWS_AS(MakeProfile("ss", p, bad), std::invalid_argument);
    CHECK_THROWS_AS(RdSingleScatteringSampled(p, -1.0), std::invalid_argument);
    CHECK(RdSingleScatteringExact(p, 0.0).flags == kNotDefined);
}

TEST_CASE("Exact single-scattering profile in the registry (ss-exact)", "[ss]") {
    const ModelInfo* info = FindModel("ss-exact");
    REQUIRE(info != nullptr);
    CHECK(info->part == LightPart::kSingle);
    for (int channel : {0, 2}) {
        const OpticalParams p = Skin1(channel);
        const auto profile = MakeProfile("ss-exact", p);
        for (double r : {0.01, 0.3, 1.0, 10.0}) {
            const Evaluation e = profile->Reflectance(r);
            CHECK(e.value == RdSingleScatteringExact(p, r).value);
            CHECK(e.flags == kValid);
        }
        // The total is the exact 1D closed form, and the profile integrates to it: two
        // independent quadratures of the same first-order transport (the MC's single tally is
        // tested against this total in tests/mc/test_single_scattering.cpp).
        CHECK(profile->TotalReflectance().value == RdSingleScatteringTotal(p));
        auto rd = [&](double r) { return profile->Reflectance(r).value; };
        CHECK_THAT(RadialTotal(rd, 1.0 / p.SigmaT()), WithinRel(RdSingleScatteringTotal(p), 1e-7));
        // pbrt's 100-sample estimator ("ss") is NOT the cause of the ss row's far-band error
        // against the MC (docs/guide/models.md: that is the MC's own noise): it is within 1e-3 of
        // the exact profile from 1 to 20 mfp (measured +3e-4 ... +8e-4) and 0.5 % at 0.1 mfp (+0.46
        // %).
        for (double x : {1.0, 3.0, 5.0, 8.0, 12.0, 20.0}) {
            const double r = x / p.SigmaT();
            CHECK_THAT(RdSingleScatteringSampled(p, r, 100), WithinRel(rd(r), 1e-3));
        }
        CHECK_THAT(RdSingleScatteringSampled(p, 0.1 / p.SigmaT(), 100),
                   WithinRel(rd(0.1 / p.SigmaT()), 5e-3));
    }
    CHECK(MakeProfile("ss-exact", Skin1(0))->Reflectance(0.0).flags & kNotDefined);
    OpticalParams slab = Skin1(0);
    slab.thickness = 1.0;
    CHECK((MakeProfile("ss-exact", slab)->Reflectance(1.0).flags & kSemiInfiniteOnly) != 0);
    ModelOptions bad;
    bad.quadrature_rel_tol = 0.0;
    CHECK_THROWS_AS(MakeProfile("ss-exact", Skin1(0), bad), std::invalid_argument);
}

TEST_CASE("Jensen S(1): zero at grazing angles and symmetric under path reversal", "[ss]") {
    const OpticalParams p = TestMedium(0.05, 2.0, 0.6, 1.4);
    SingleScatteringPath path{Direction(0.4, 0.3), kUp, Direction(0.9, 2.0), kUp, 0.7, 0.4};
    CHECK(JensenSingleScattering(p, path) > 0.0);
    SingleScatteringPath grazing = path;
    grazing.omega_i = Vector3{1.0, 0.0, 0.0};
    CHECK(JensenSingleScattering(p, grazing) == 0.0);  // F_t(eta, grazing) = 0
    grazing.omega_i = Direction(kPi / 2 - 1e-6, 0.3);  // and it vanishes continuously
    CHECK(JensenSingleScattering(p, grazing) < 1e-5 * JensenSingleScattering(p, path));
    grazing = path;
    grazing.omega_o = Direction(kPi / 2 + 0.1, 1.0);  // below the horizon
    CHECK(JensenSingleScattering(p, grazing) == 0.0);

    // Reversal on a curved (non-planar) geometry: tilted normals, different path lengths.
    SingleScatteringPath curved{Direction(0.5, 0.1),
                                Direction(0.2, 1.0),
                                Direction(1.1, 2.5),
                                Direction(0.3, 4.0),
                                0.35,
                                1.2};
    SingleScatteringPath reversed{curved.omega_o,  curved.normal_o, curved.omega_i,
                                  curved.normal_i, curved.s_o,      curved.s_i_refracted};
    CHECK_THAT(JensenSingleScattering(p, reversed),
               WithinRel(JensenSingleScattering(p, curved), 1e-14));

    // Normal incidence and exit: backscatter p(-1), F = (1 - F_r(1))^2.
    const SingleScatteringPath normal{kUp, kUp, kUp, kUp, 0.2, 0.3};
    const double f = 1 - FresnelReflectance(1.0, 1 / 1.4);
    const double expected = 2.0 * f * f * HenyeyGreenstein(-1.0, 0.6) * std::exp(-2.05 * 0.5);
    CHECK_THAT(JensenSingleScattering(p, normal), WithinRel(expected, 1e-14));
    CHECK_THAT(JensenSigmaTc(p, normal), WithinRel(2 * p.SigmaT(), 1e-15));
}

TEST_CASE("Jensen S(1) integrates to the planar single-scattering result", "[ss]") {
    // Plane surface: int_0^inf S1 ds_o = sigma_s F p / sigma_tc, because s_i' = G s_o and
    // sigma_tc = sigma_t (1 + G) (docs/formulas.md#9-jensen-s1). Checked by quadrature over s_o at
    // eta = 1.3.
    const OpticalParams p = TestMedium(0.05, 2.0, 0.3, 1.3);
    for (double theta_i : {0.0, 0.6, 1.2}) {
        for (double theta_o : {0.1, 0.8, 1.4}) {
            const Vector3 w_i = Direction(theta_i, 0.0), w_o = Direction(theta_o, 2.2);
            auto integrand = [&](double s_o) {
                return JensenSingleScattering(p, PlanarPath(w_i, w_o, s_o, p.eta));
            };
            const double numeric = IntegrateToInfinity(integrand, 0.0, 1e-12).value;
            const double at_zero = JensenSingleScattering(p, PlanarPath(w_i, w_o, 0.0, p.eta));
            INFO("theta_i = " << theta_i << " theta_o = " << theta_o);
            CHECK_THAT(
                numeric,
                WithinRel(at_zero / JensenSigmaTc(p, PlanarPath(w_i, w_o, 1.0, p.eta)), 1e-9));
        }
    }
    // Index-matched: L_o / (L_i mu_i domega_i) = rho p / (mu_i + mu_o), the Hanrahan-Krueger
    // single-scattering BRDF, which is reciprocal.
    const OpticalParams matched = TestMedium(0.05, 2.0, 0.3, 1.0);
    const Vector3 w_a = Direction(0.3, 0.0), w_b = Direction(1.0, 1.9);
    auto brdf = [&](const Vector3& w_i, const Vector3& w_o) {
        auto integrand = [&](double s_o) {
            return JensenSingleScattering(matched, PlanarPath(w_i, w_o, s_o, 1.0));
        };
        return IntegrateToInfinity(integrand, 0.0, 1e-12).value / w_i.z;
    };
    // Down along -w_a, out along w_b: scattering cosine -w_a . w_b.
    const double cos_scatter = -(w_a.x * w_b.x + w_a.y * w_b.y + w_a.z * w_b.z);
    const double hk = matched.Albedo() * HenyeyGreenstein(cos_scatter, 0.3) / (w_a.z + w_b.z);
    CHECK_THAT(brdf(w_a, w_b), WithinRel(hk, 1e-9));
    CHECK_THAT(brdf(w_b, w_a), WithinRel(hk, 1e-9));
    // Normal incidence, index-matched: the exitance int L_o mu_o domega_o per unit irradiance
    // is the total single-scattering reflectance of the profile (g = 0.3, exact 1D form).
    auto exit_integrand = [&](double mu) {
        const Vector3 w_o{std::sqrt(1 - mu * mu), 0.0, mu};
        auto along = [&](double s_o) {
            return JensenSingleScattering(matched, PlanarPath(kUp, w_o, s_o, 1.0));
        };
        return 2 * kPi * mu * IntegrateToInfinity(along, 0.0, 1e-12).value;
    };
    CHECK_THAT(Integrate(exit_integrand, 0.0, 1.0, 1e-10).value,
               WithinRel(RdSingleScatteringTotal(matched), 1e-8));
}

TEST_CASE("Refracted path estimate", "[ss]") {
    CHECK(RefractedPathEstimate(2.0, 1.0, 1.3) == 2.0);  // normal incidence: no bend
    // Plane surface: depth s_i mu_i over the refracted cosine from Snell's law.
    const double mu = std::cos(0.9), mu_t = RefractedCosine(mu, 1 / 1.3);
    CHECK_THAT(RefractedPathEstimate(1.5, mu, 1.3), WithinRel(1.5 * mu / mu_t, 1e-15));
    // eta < 1: beyond the critical angle nothing refracts in.
    CHECK(RefractedPathEstimate(1.0, 0.1, 0.8) == kInfinity);
    const OpticalParams rare = TestMedium(0.05, 2.0, 0.0, 0.8);
    CHECK(JensenSingleScattering(
              rare, SingleScatteringPath{Direction(1.5, 0), kUp, kUp, kUp, kInfinity, 0.1}) == 0.0);
}
