// Directional dipole [Frisvad2014], docs/formulas.md#19-directional-dipole.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/fresnel.h"
#include "core/quadrature.h"
#include "diffusion/better_dipole.h"
#include "diffusion/bssrdf.h"
#include "diffusion/chandrasekhar_h.h"
#include "diffusion/dirpole.h"
#include "diffusion/grosjean.h"
#include "diffusion/profile.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kPi = std::numbers::pi;

OpticalParams Skin1Red() {
    return FromReduced(0.032, 0.74, 1.3);  // sigma_t' = 0.772 /mm
}

// Normal incidence on the plane written out as scalars, independently of the vector code:
// the real source term has x.w = 0, w.n = -1, x.n = 0 and d_r^2 = r^2 + D^2 + 2 D d_e r /
// sqrt(r^2 + d_e^2) (mu_0 = 1, cos beta = -r / sqrt(r^2 + d_e^2)); the virtual one sits at
// height z_v = 2 A d_e with w_v = +n, so x.w = x.n = -z_v, w.n = 1 and d_v^2 = r^2 + z_v^2.
double ScalarNormalRd(double r, const DirpoleCoeffs& c) {
    const double D = c.diffusion, s = c.sigma_tr;
    const double dr = std::sqrt(r * r + D * D + 2.0 * D * c.d_e * r / std::hypot(r, c.d_e));
    const double real = std::exp(-s * dr) / (4.0 * kPi * dr * dr * dr) *
                        (c.c_phi * dr * dr / D + c.c_e * 3.0 * D * (1.0 + s * dr));
    const double zv = 2.0 * c.a * c.d_e;
    const double dv = std::hypot(r, zv);
    const double sv1 = 1.0 + s * dv;
    const double fluence = dv * dv / D - 3.0 * sv1 * zv;
    // 3D (1 + s d) w.n - ((1 + s d) + 3D (3 (1 + s d) + (s d)^2) / d^2 x.w) x.n
    const double flux =
        3.0 * D * sv1 + zv * sv1 - 3.0 * D * (3.0 * sv1 + s * s * dv * dv) * zv * zv / (dv * dv);
    const double virt =
        std::exp(-s * dv) / (4.0 * kPi * dv * dv * dv) * (c.c_phi * fluence - c.c_e * flux);
    return real - virt;
}

}  // namespace

TEST_CASE("dirpole coefficients: D = 1/(3 sigma_t'), d_e = 2.131 D / sqrt(alpha'), A = A_G",
          "[dirpole]") {
    const DirpoleCoeffs c = DeriveDirpole(Skin1Red(), MomentMethod::Exact);
    // Hand-evaluated: 1/(3 * 0.772), sqrt(0.032 / D), 2.131 D / sqrt(0.74 / 0.772).
    CHECK_THAT(c.diffusion, WithinRel(0.4317789291882556, 1e-14));
    CHECK_THAT(c.sigma_tr, WithinRel(0.2722352, 1e-6));
    CHECK_THAT(c.d_e, WithinRel(2.131 * 0.4317789291882556 / std::sqrt(0.74 / 0.772), 1e-14));
    CHECK_THAT(c.sigma_t, WithinRel(0.772, 1e-15));  // g = 0: sigma_t = sigma_t'
    // A = (1 - C_E) / (2 C_phi) is the better dipole's A_G = (1 + 3 C2) / (1 - 2 C1).
    const BoundaryCoeffs b = ComputeBoundary(1.3, MomentMethod::Exact);
    CHECK_THAT(c.a, WithinRel(b.a_grosjean, 1e-13));
    CHECK_THAT(c.exit_norm, WithinRel(1.0 - 2.0 * b.c1_external, 1e-15));
    // Index-matched: C_phi = 1/4, C_E = 1/2, A = 1, no outgoing Fresnel loss.
    const DirpoleCoeffs m = DeriveDirpole(FromReduced(0.1, 0.9, 1.0), MomentMethod::Exact);
    CHECK_THAT(m.c_phi, WithinAbs(0.25, 1e-15));
    CHECK_THAT(m.c_e, WithinAbs(0.5, 1e-15));
    CHECK_THAT(m.a, WithinAbs(1.0, 1e-14));
    CHECK_THAT(m.exit_norm, WithinAbs(1.0, 1e-15));
    // alpha' = 0: no scattering, d_e infinite; rejected by name.
    CHECK_THROWS_WITH(DeriveDirpole(FromReduced(1.0, 0.0, 1.3), MomentMethod::Exact),
                      Catch::Contains("sigma_s"));
}

TEST_CASE("dirpole at normal incidence: the vector code equals the scalar reduction", "[dirpole]") {
    for (double eta : {1.0, 1.3, 1.5}) {
        for (double alpha : {0.3, 0.9, 0.999}) {
            const DirpoleCoeffs c =
                DeriveDirpole(FromReduced(1.0 - alpha, alpha, eta), MomentMethod::Exact);
            for (double r : {0.0, 1e-6, 0.01, 0.3, 1.0, 4.0, 20.0}) {
                CAPTURE(eta, alpha, r);
                // Only rounding separates the two (the virtual term cancels the real one to
                // ~1e-3 at most in the far field, so 1e-11 relative is ample).
                CHECK_THAT(RdDirpole(r, c), WithinRel(ScalarNormalRd(r, c), 1e-11));
            }
        }
    }
}

TEST_CASE("dirpole: finite and positive at r -> 0, continuous there, decays as e^{-sigma_tr r}",
          "[dirpole]") {
    const DirpoleCoeffs c = DeriveDirpole(Skin1Red(), MomentMethod::Exact);
    const double at0 = RdDirpole(0.0, c);
    CHECK(std::isfinite(at0));
    CHECK(at0 > 0.0);
    // The near-field distance d_r >= D mu_0 keeps the value bounded; the first-order change
    // over 1e-9 mm is of order 1e-9 / D relative.
    CHECK_THAT(RdDirpole(1e-9, c), WithinRel(at0, 1e-7));
    // Far field: Rd e^{sigma_tr r} r^2 tends to a constant (the dipole's asymptotics).
    auto scaled = [&](double r) { return RdDirpole(r, c) * std::exp(c.sigma_tr * r) * r * r; };
    CHECK_THAT(scaled(400.0), WithinRel(scaled(800.0), 0.02));
    CHECK(RdDirpole(kInfinity, c) == 0.0);
    // Oblique incidence: finite, >= 0 and unclamped over a grid on both sides of the beam.
    for (double theta_deg : {0.0, 30.0, 60.0, 75.0, 89.0}) {
        for (double x = -20.0; x <= 20.0; x += 0.5) {
            for (double y : {0.0, 0.25, 3.0, 15.0}) {
                const DirpoleValue v = RdDirpolePlane(x, y, theta_deg * kPi / 180.0, c);
                CAPTURE(theta_deg, x, y);
                CHECK(std::isfinite(v.value));
                CHECK(v.value >= 0.0);
                CHECK_FALSE(v.clamped);
            }
        }
    }
}

TEST_CASE("dirpole: symmetries of Rd(x, y; theta_i)", "[dirpole]") {
    const DirpoleCoeffs c = DeriveDirpole(Skin1Red(), MomentMethod::Exact);
    // Normal incidence: rotationally symmetric.
    for (double r : {0.1, 1.0, 5.0})
        for (double phi : {0.3, 1.7, 4.0}) {
            CAPTURE(r, phi);
            CHECK_THAT(RdDirpolePlane(r * std::cos(phi), r * std::sin(phi), 0.0, c).value,
                       WithinRel(RdDirpole(r, c), 1e-12));
        }
    // Oblique: mirror-symmetric about the plane of incidence, and brighter forward (+x, the
    // direction the refracted ray travels) than backward: the directional part of the model.
    for (double theta_deg : {30.0, 60.0, 75.0}) {
        const double th = theta_deg * kPi / 180.0;
        for (double x : {0.5, 1.0, 3.0}) {
            CAPTURE(theta_deg, x);
            CHECK(RdDirpolePlane(x, 0.7, th, c).value == RdDirpolePlane(x, -0.7, th, c).value);
            CHECK(RdDirpolePlane(x, 0.0, th, c).value > RdDirpolePlane(-x, 0.0, th, c).value);
        }
    }
    // The profile wrapper: Reflectance(r) is the normal-incidence cut, ReflectanceAt the map.
    const auto profile = MakeProfile("dirpole", Skin1Red());
    CHECK(profile->DependsOnIncidence());
    CHECK(profile->Reflectance(2.0).value == RdDirpole(2.0, c));
    CHECK(profile->ReflectanceAt(1.0, 0.5, 1.0).value == RdDirpolePlane(1.0, 0.5, 1.0, c).value);
    CHECK_THROWS_AS(profile->ReflectanceAt(1.0, 0.0, 0.5 * kPi), std::invalid_argument);
    CHECK_THROWS_AS(profile->ReflectanceAt(1.0, 0.0, std::nan("")), std::invalid_argument);
    // A radial model answers the map with its profile at the distance.
    const auto bd = MakeProfile("bd", Skin1Red());
    CHECK_FALSE(bd->DependsOnIncidence());
    CHECK(bd->ReflectanceAt(3.0, 4.0, 1.0).value == bd->Reflectance(5.0).value);
}

TEST_CASE("dirpole total: the 1D quadrature against an independent 2D integral of the map",
          "[dirpole]") {
    for (double eta : {1.0, 1.3}) {
        const DirpoleCoeffs c = DeriveDirpole(FromReduced(0.032, 0.74, eta), MomentMethod::Exact);
        const QuadratureResult total = RdDirpoleTotal(c, 1e-10);
        CHECK(total.converged);
        // Polar integral of RdDirpolePlane over the plane (angles by a 32-point trapezoid rule,
        // exact for the rotationally symmetric normal-incidence map; radius adaptive).
        auto ring = [&](double r) {
            double sum = 0.0;
            for (int k = 0; k < 32; ++k) {
                const double phi = 2.0 * kPi * (k + 0.5) / 32;
                sum += RdDirpolePlane(r * std::cos(phi), r * std::sin(phi), 0.0, c).value;
            }
            return r * sum * (2.0 * kPi / 32);
        };
        const QuadratureResult planar = IntegrateToInfinity(ring, 0.0, 1e-9);
        CAPTURE(eta, total.value, planar.value);
        CHECK_THAT(total.value, WithinRel(planar.value, 1e-7));
        const auto profile = MakeProfile("dirpole", FromReduced(0.032, 0.74, eta));
        CHECK_THAT(profile->TotalReflectance().value, WithinRel(total.value, 1e-8));
    }
}

TEST_CASE("dirpole: the full BSSRDF reduces to Rd on the plane", "[dirpole]") {
    const DirpoleCoeffs c = DeriveDirpole(Skin1Red(), MomentMethod::Exact);
    const DirpoleVec n{0.0, 0.0, 1.0};
    const double th = 0.6;
    const DirpoleVec w_i{std::sin(th), 0.0, -std::cos(th)};
    const DirpoleVec x_o{1.2, -0.4, 0.0};
    // int S cos theta_o dw_o over the outgoing hemisphere = T(w_i) Rd(x, y): Gauss-Legendre
    // in cos theta_o (the integrand depends on w_o only through the Fresnel factor).
    auto integrand = [&](double mu) {
        const DirpoleVec w_o{std::sqrt(1.0 - mu * mu), 0.0, mu};
        return 2.0 * kPi * mu * DirpoleBssrdf({0.0, 0.0, 0.0}, n, w_i, x_o, n, w_o, c).value;
    };
    const double exitance = Integrate(integrand, 0.0, 1.0, 1e-12).value;
    const double t_in = FresnelTransmittance(std::cos(th), 1.3);
    CHECK_THAT(exitance, WithinRel(t_in * RdDirpolePlane(1.2, -0.4, th, c).value, 1e-9));
    // Refraction: Snell's law.
    const DirpoleVec w_12 = DirpoleRefract(w_i, n, 1.3);
    CHECK_THAT(w_12.x, WithinRel(std::sin(th) / 1.3, 1e-14));
    CHECK_THAT(w_12.x * w_12.x + w_12.y * w_12.y + w_12.z * w_12.z, WithinRel(1.0, 1e-14));
    CHECK(w_12.z < 0.0);
}

TEST_CASE("dirpole is not reciprocal, but its symmetrised form is", "[dirpole]") {
    // The model treats entry and exit differently (the ray source starts at x_i); swapping
    // (x_i, w_i) with (x_o, w_o) changes the value. Where it holds: at normal incidence and
    // normal exit with the same normal both ways, the plane geometry is symmetric and the value
    // is reciprocal exactly.
    const DirpoleCoeffs c = DeriveDirpole(Skin1Red(), MomentMethod::Exact);
    const DirpoleVec n{0.0, 0.0, 1.0};
    const DirpoleVec down{0.0, 0.0, -1.0}, up{0.0, 0.0, 1.0};
    const DirpoleVec a{0.0, 0.0, 0.0}, b{1.5, 0.5, 0.0};
    CHECK_THAT(DirpoleBssrdf(a, n, down, b, n, up, c).value,
               WithinRel(DirpoleBssrdf(b, n, down, a, n, up, c).value, 1e-13));
    const double th = 1.0;
    // Oblique: light in along w_in at a, out normally at b, against the reversed path (in
    // normally at b, out at a along -w_in reflected to the outside). Fresnel factors are the
    // same both ways, so any difference is the model's.
    const DirpoleVec w_in{std::sin(th), 0.0, -std::cos(th)};
    const DirpoleVec w_out_back{-std::sin(th), 0.0, std::cos(th)};
    const double forward = DirpoleBssrdf(a, n, w_in, b, n, up, c).value;
    const double reverse = DirpoleBssrdf(b, n, down, a, n, w_out_back, c).value;
    CHECK(std::abs(forward - reverse) > 1e-3 * forward);
}

TEST_CASE(
    "dirpole's total is not bounded by energy conservation "
    "(docs/formulas.md#19-directional-dipole)",
    "[dirpole]") {
    // The documented hazard, against the exact transport total of the index-matched isotropic
    // half-space (docs/formulas.md#14-h-function): the model exceeds it
    // by over 20 % at every albedo here, and exceeds 1 near alpha' = 1. If a change made the model
    // energy-bounded, this test fails and the documentation must change with it.
    for (double alpha : {0.5, 0.9, 0.99}) {
        const DirpoleCoeffs c =
            DeriveDirpole(FromReduced(1.0 - alpha, alpha, 1.0), MomentMethod::Exact);
        CAPTURE(alpha);
        CHECK(RdDirpoleTotal(c, 1e-10).value > 1.2 * IsotropicHalfSpaceReflectance(1.0, alpha));
    }
    const DirpoleCoeffs c = DeriveDirpole(FromReduced(0.01, 0.99, 1.0), MomentMethod::Exact);
    CHECK(RdDirpoleTotal(c, 1e-10).value > 1.0);
}

TEST_CASE("dirpole without scattering reflects nothing, flagged", "[dirpole]") {
    const auto profile = MakeProfile("dirpole", FromReduced(1.0, 0.0, 1.3));
    CHECK(profile->Reflectance(0.5).value == 0.0);
    CHECK(profile->Reflectance(0.5).flags & kOutsideDomain);
    CHECK(profile->ReflectanceAt(0.5, 0.1, 1.0).value == 0.0);
    CHECK(profile->TotalReflectance().value == 0.0);
}

namespace {

// docs/formulas.md#19-directional-dipole (19.10), derived by hand: the virtual ray source of
// the plane at normal incidence (height h = 2 A d_e, w_v = +n) integrated over the exit plane.
// With d^2 = r^2 + h^2 and 2 pi r dr = 2 pi d dd, the three integrals it needs are
//   int e^{-s d} / (4 pi D d) dA = e^{-s h} / (2 D s),  int h (1 + s d) e^{-s d} / (4 pi d^3) dA
//   = e^{-s h} / 2,  int h^2 (3 (1 + s d) + (s d)^2) e^{-s d} / (4 pi d^5) dA = (1 + s h)
//   e^{-s h} / (2 h)   (the last integrand is -d/dd of (1 + s d) e^{-s d} / d^3, over 2 pi d),
// which give e^{-s h} [C_phi (1/(2 D s) - 3/2) - C_E (1/2 - 3 D s / 2)].
double VirtualTotalClosedForm(const DirpoleCoeffs& c) {
    const double s = c.sigma_tr, D = c.diffusion, h = 2.0 * c.a * c.d_e;
    return std::exp(-s * h) * (c.c_phi * (1.0 / (2.0 * D * s) - 1.5) - c.c_e * (0.5 - 1.5 * D * s));
}

// (19.11): the exact ray source that (19.2) expands to first order, under the same image
// construction: point sources of density alpha' sigma_t' e^{-sigma_t' z} along the refracted
// normal ray, each with its negative image at height z + 2 z_b (z_b = A d_e); a pair at depth z
// sends out C_phi (e^{-s z} - e^{-s (z + 2 z_b)}) / (2 D s) + C_E (e^{-s z} + e^{-s (z + 2 z_b)}) /
// 2 (the first two integrals above), and the depth integral is alpha' sigma_t' / (sigma_t' + s).
double ExactRaySourceTotal(const DirpoleCoeffs& c) {
    const double s = c.sigma_tr, D = c.diffusion, zb = c.a * c.d_e;
    const double image = std::exp(-2.0 * s * zb);
    return c.alpha_prime * c.sigma_t_prime / (c.sigma_t_prime + s) *
           (c.c_phi * (1.0 - image) / (2.0 * D * s) + c.c_e * (1.0 + image) / 2.0);
}

}  // namespace

TEST_CASE(
    "dirpole normalisation: the virtual source's plane integral equals its closed form "
    "(docs/formulas.md#19-directional-dipole)",
    "[dirpole]") {
    // Pins every factor of (19.2) and (19.8) the published code uses: 1/(4 pi^2), 1/(1 -
    // 2 C1(1/eta)) against the pi (1 - 2 C1(1/eta)) of the exit hemisphere, the fluence
    // r^2/D + 3 (1 + s r) x.w and the flux terms with their signs, against an integral done by
    // hand. A wrong factor of pi, 4 or D fails by far more than the tolerance.
    for (double eta : {1.0, 1.3, 1.5}) {
        for (const auto& [mua, musp] : {std::pair{0.032, 0.74}, std::pair{0.2, 0.8}}) {
            const DirpoleCoeffs c = DeriveDirpole(FromReduced(mua, musp, eta), MomentMethod::Exact);
            const DirpoleVec n{0.0, 0.0, 1.0}, up{0.0, 0.0, 1.0};
            const double h = 2.0 * c.a * c.d_e;
            auto integrand = [&](double r) {
                const DirpoleVec x{r, 0.0, -h};  // x_o - x_v
                return 2.0 * kPi * r * kPi * c.exit_norm *
                       DirpoleRaySource(x, up, std::hypot(r, h), n, c);
            };
            const QuadratureResult q =
                IntegratePiecewise(integrand, {0.0, h, 10.0 * h, 100.0 * h}, true, 1e-12);
            CAPTURE(eta, mua, musp);
            REQUIRE(q.converged);
            CHECK_THAT(q.value, WithinRel(VirtualTotalClosedForm(c), 1e-9));
        }
    }
}

TEST_CASE(
    "dirpole's excess is its near field: the exact ray source under the same images is 40 % "
    "lower (docs/formulas.md#19-directional-dipole)",
    "[dirpole]") {
    // The finding of issue 26, pinned so that a change to the model or to its coefficients shows
    // here: (a) the first-order ray source of the paper, integrated over the plane, splits into
    // the virtual part (closed form above) and the real part, and the real part is where the
    // light comes from (its flux term uses the ray's first moment 3D at the near-field distance
    // d_r, whose depth is D mu_0 = 1/(3 sigma_t'), a third of that moment); (b) the exact ray
    // source that (19.2) approximates, under the same boundary images, gives 0.4537 for skin1
    // red, 3 % above the MC's 0.4396 (docs/formulas.md#13-reference-totals; checked against a
    // fresh MC in tests/mc/test_dirpole_against_mc.cpp), while the model gives 0.6359.
    const DirpoleCoeffs c = DeriveDirpole(Skin1Red(), MomentMethod::Exact);
    const double model = RdDirpoleTotal(c, 1e-10).value;
    const double exact_ray = ExactRaySourceTotal(c);
    CHECK_THAT(exact_ray, WithinRel(0.45365, 1e-4));  // hand-evaluated from (19.11)
    CHECK_THAT(model, WithinRel(0.63589, 1e-4));
    CHECK(model > 1.35 * exact_ray);
    // Split into the real source and its image: the images agree within 10 % (0.0813 against
    // 0.0890), the real sources do not (0.717 against 0.543).
    const double s = c.sigma_tr,
                 depth_factor = c.alpha_prime * c.sigma_t_prime / (c.sigma_t_prime + s);
    const double exact_real = depth_factor * (c.c_phi / (2.0 * c.diffusion * s) + c.c_e / 2.0);
    const double exact_virtual = exact_real - exact_ray;
    const double model_virtual = VirtualTotalClosedForm(c);
    const double model_real = model + model_virtual;
    CAPTURE(model_real, exact_real, model_virtual, exact_virtual);
    CHECK(std::abs(model_virtual / exact_virtual - 1.0) < 0.1);
    CHECK(model_real > 1.25 * exact_real);
    // Index-matched, the exact ray source is within 8 % of the exact transport total at every
    // albedo (docs/formulas.md#14-h-function), the model 30-200 % above it.
    for (double alpha : {0.5, 0.9, 0.99}) {
        const DirpoleCoeffs m =
            DeriveDirpole(FromReduced(1.0 - alpha, alpha, 1.0), MomentMethod::Exact);
        const double transport = IsotropicHalfSpaceReflectance(1.0, alpha);
        CAPTURE(alpha, transport, ExactRaySourceTotal(m), RdDirpoleTotal(m, 1e-10).value);
        CHECK(std::abs(ExactRaySourceTotal(m) / transport - 1.0) < 0.08);
        CHECK(RdDirpoleTotal(m, 1e-10).value > 1.3 * transport);
    }
}
