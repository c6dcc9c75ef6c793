// The S(wi)SS material's formulas (render/swiss_material.h): screen and add on their edge
// cases, each Phong lobe's directional albedo <= 1, the layered mode never above 1 for white.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "core/fresnel.h"
#include "render/subsurface_exitance.h"
#include "render/swiss_material.h"

namespace sssval::render {

TEST_CASE("screen and add blends, edge cases", "[swiss]") {
    CHECK(Screen(0.0, 0.0) == 0.0);
    CHECK(Screen(0.5, 0.5) == 0.75);
    CHECK(Screen(0.2, 0.0) == 0.2);
    CHECK(Screen(1.0, 0.3) == 1.0);  // a channel at 1: max
    CHECK(Screen(0.3, 1.0) == 1.0);
    CHECK(Screen(2.0, 0.5) == 2.0);  // a channel above 1 (HDR): max, not a + b - ab = 1.5
    CHECK(Screen(0.5, 3.0) == 3.0);
    CHECK(Screen(0.999, 0.999) < 1.0);
    CHECK(Add(2.0, 0.5) == 2.5);
    CHECK(BlendLayers(Blend::kAdd, 0.5, 0.5) == 1.0);
    CHECK(BlendLayers(Blend::kScreen, 0.5, 0.5) == 0.75);
}

// Directional albedo of f / color = (n + 2) / (2 pi) cos^n(alpha) at view cosine mu_o, by a
// midpoint rule over the hemisphere (1000 x 1000 in (cos theta_i, phi)).
double PhongAlbedo(double n, double mu_o) {
    const int steps = 1000;
    const double sin_o = std::sqrt(1.0 - mu_o * mu_o);
    const Vec3 mirror{-sin_o, 0.0, mu_o};  // view at (sin_o, 0, mu_o)
    double sum = 0.0;
    for (int i = 0; i < steps; ++i) {
        const double mu = (i + 0.5) / steps;
        const double s = std::sqrt(1.0 - mu * mu);
        for (int j = 0; j < steps; ++j) {
            const double phi = 2.0 * std::numbers::pi * (j + 0.5) / steps;
            const Vec3 w{s * std::cos(phi), s * std::sin(phi), mu};
            sum += PhongShape(n, Dot(w, mirror)) * mu;
        }
    }
    return sum * (1.0 / steps) * (2.0 * std::numbers::pi / steps);
}

TEST_CASE("each Phong lobe's directional albedo is at most 1", "[swiss]") {
    for (double n : {0.0, 1.0, 10.0, 100.0}) {
        for (double mu_o : {1.0, 0.7, 0.3, 0.05}) {
            const double a = PhongAlbedo(n, mu_o);
            INFO("n " << n << " mu_o " << mu_o << ": " << a);
            CHECK(a <= 1.0 + 1e-4);  // the midpoint rule's error at n = 100 is ~1e-5
            CHECK(a > 0.0);
        }
        // At normal view the lobe lies wholly above the surface: albedo exactly 1 (the midpoint
        // rule resolves the n = 100 lobe, ~0.005 wide in cos theta, to 5e-4).
        CHECK(PhongAlbedo(n, 1.0) == Approx(1.0).epsilon(1e-3));
    }
}

TEST_CASE("layered mode never exceeds 1 for white inputs; additive may", "[swiss]") {
    // White furnace inputs: each lobe reflects at most w_k F_k (albedo <= 1 times its weight),
    // the base at most 1.
    for (double w1 : {0.0, 0.5, 1.0})
        for (double w2 : {0.0, 0.5, 1.0})
            for (double cos_o : {1.0, 0.5, 0.1}) {
                PhongLobe l1, l2;
                l1.weight = w1;
                l2.weight = w2;
                l2.ior = 2.0;
                const double f1 = w1 * LobeFresnel(l1, cos_o), f2 = w2 * LobeFresnel(l2, cos_o);
                const double beauty = Compose(Layering::kLayered, f1, f1, f2, f2, 1.0);
                CHECK(beauty <= 1.0 + 1e-15);
                CHECK(beauty == Approx(1.0).epsilon(1e-14));  // energy is conserved exactly
            }
    CHECK(Compose(Layering::kAdditive, 0.2, 0.2, 0.2, 0.2, 1.0) > 1.0);
}

TEST_CASE("the exit lobe integrates back to the exitance", "[swiss]") {
    for (double eta : {1.0, 1.3, 1.4, 1.5}) {
        // int L cos dw = 2 pi int factor(mu) mu dmu must be 1 (midpoint rule).
        const int steps = 200000;
        double sum = 0.0;
        for (int i = 0; i < steps; ++i) {
            const double mu = (i + 0.5) / steps;
            sum += ExitantRadianceFactor(mu, eta) * mu;
        }
        CHECK(2.0 * std::numbers::pi * sum / steps == Approx(1.0).epsilon(1e-6));
    }
    // F_dr,ext of docs/rendering.md#3-diffusion-pipeline.
    CHECK(2.0 * FresnelMoment1(1.0 / 1.3) == Approx(0.061132).margin(1e-6));
    CHECK(2.0 * FresnelMoment1(1.0 / 1.5) == Approx(0.091778).margin(1e-6));
}

}  // namespace sssval::render
