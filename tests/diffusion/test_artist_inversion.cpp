// Artist parameterization (diffusion/artist_inversion.h): the monotonicity the bracketed root
// find relies on, round trips, published totals inverted, and the no-solution cases.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "diffusion/artist_inversion.h"

using namespace sssval;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {
double Total(std::string_view model, double alpha, double mfp, const ArtistSurface& surface,
             const ModelOptions& options = {}) {
    return MakeProfile(model, ArtistMedium(alpha, mfp, surface), options)->TotalReflectance().value;
}
}  // namespace

TEST_CASE("Artist inversion: every model's total increases with alpha' at fixed eta") {
    // The bracket [0, 1] holds one root only if Rd_tot(alpha') is monotone; check it on a grid
    // that is dense near 1, where the totals rise steeply, for every registered model.
    const double alphas[] = {0.0, 0.01, 0.05, 0.1,  0.2,  0.3,   0.4,   0.5,    0.6,        0.7,
                             0.8, 0.9,  0.95, 0.98, 0.99, 0.995, 0.999, 0.9999, 1.0 - 1e-6, 1.0};
    for (const ModelInfo& model : AllModels())
        for (double eta : {1.0, 1.3, 1.5}) {
            CAPTURE(model.name, eta);
            ArtistSurface surface;
            surface.eta = eta;
            double previous = -1.0;
            for (double alpha : alphas) {
                CAPTURE(alpha);
                const double total = Total(model.name, alpha, 1.0, surface);
                CHECK(total > previous);
                if (alpha == 0.0) CHECK(total == 0.0);  // no scattering, no diffuse light
                previous = total;
            }
        }
}

TEST_CASE("Artist inversion: round trip recovers alpha' to 1e-10") {
    for (const char* model : {"dipole", "bd", "qd", "ext"})
        for (double eta : {1.0, 1.3, 1.5})
            for (double alpha : {0.02, 0.3, 0.8, 0.95, 0.99, 0.999})
                for (double mfp : {0.1, 1.0, 7.0}) {
                    CAPTURE(model, eta, alpha, mfp);
                    ArtistSurface surface;
                    surface.eta = eta;
                    const double albedo = Total(model, alpha, mfp, surface);
                    const ArtistSolution s = InvertArtistTarget(model, {albedo, mfp}, surface);
                    REQUIRE(s.params.has_value());
                    CHECK(s.flags == kValid);
                    CHECK(s.reason.empty());
                    // The bound; Brent stops within 1e-14 of a root of a smooth total.
                    CHECK_THAT(s.alpha_prime, WithinAbs(alpha, 1e-10));
                    CHECK_THAT(s.total, WithinRel(albedo, 1e-12));
                    // sigma_t' = 1/l and sigma_s' = alpha'/l, to rounding.
                    CHECK_THAT(s.params->SigmaTReduced(), WithinRel(1.0 / mfp, 1e-14));
                    CHECK_THAT(s.params->SigmaSReduced(), WithinRel(s.alpha_prime / mfp, 1e-14));
                    CHECK(s.evaluations < 60);  // Brent, not bisection to 1e-14 (~50 steps)
                }
}

TEST_CASE("Artist inversion: published totals invert to their albedo (docs/formulas.md §10.2)") {
    // docs/formulas.md#102-totals with the moment fits at eta = 1.3: classical 0.299114 at alpha' =
    // 0.9 and better dipole 0.642056 at alpha' = 0.99. The totals are printed to 6 decimals, so
    // alpha' is known to 5e-7 / (dRd_tot / dalpha'), below 1e-6 here (slopes > 0.5).
    ModelOptions fit;
    fit.moments = MomentMethod::Fit;
    ArtistSurface surface;
    surface.eta = 1.3;
    const ArtistSolution classical = InvertArtistTarget("dipole", {0.299114, 2.0}, surface, fit);
    REQUIRE(classical.params);
    CHECK_THAT(classical.alpha_prime, WithinAbs(0.9, 1e-6));
    const ArtistSolution better = InvertArtistTarget("bd", {0.642056, 2.0}, surface, fit);
    REQUIRE(better.params);
    CHECK_THAT(better.alpha_prime, WithinAbs(0.99, 1e-6));
}

TEST_CASE("Artist inversion: anisotropy and slabs keep sigma_s' and the thickness") {
    ArtistSurface surface;
    surface.eta = 1.4;
    surface.g = 0.8;
    surface.thickness = 3.0;
    surface.eta_below = 1.2;
    const double albedo = Total("qd", 0.97, 0.5, surface);
    const ArtistSolution s = InvertArtistTarget("qd", {albedo, 0.5}, surface);
    REQUIRE(s.params);
    CHECK_THAT(s.alpha_prime, WithinAbs(0.97, 1e-10));
    CHECK(s.params->g == 0.8);
    CHECK_THAT(s.params->sigma_s, WithinRel(0.97 / 0.5 / (1.0 - 0.8), 1e-12));
    CHECK(s.params->thickness == 3.0);
    CHECK(s.params->EtaBelow() == 1.2);
}

TEST_CASE("Artist inversion: no solution is reported with a reason") {
    ArtistSurface surface;
    surface.eta = 1.3;
    for (double albedo : {0.0, -0.1, 1.0, 1.5}) {
        CAPTURE(albedo);
        const ArtistSolution s = InvertArtistTarget("bd", {albedo, 1.0}, surface);
        CHECK(!s.params);
        CHECK(s.flags == kNoSolution);
        CHECK_THAT(s.reason, Contains("albedo"));
        CHECK(s.alpha_prime == 0.0);
    }
    // QD at s = phi loses ~1.9 % to quantization (docs/formulas.md#51-time-quantization), so its
    // total at alpha' = 1 stays below 1 and a near-white albedo is out of its reach.
    const double qd_max = Total("qd", 1.0, 1.0, surface);
    CHECK(qd_max < 0.99);
    const ArtistSolution s = InvertArtistTarget("qd", {0.995, 1.0}, surface);
    CHECK(!s.params);
    CHECK(s.flags == kNoSolution);
    CHECK_THAT(s.reason, Contains("exceeds") && Contains("alpha' = 1"));
    // The dipoles reach 1 at alpha' = 1 (docs/formulas.md#102-totals), so the same albedo has a
    // solution.
    CHECK(InvertArtistTarget("bd", {0.995, 1.0}, surface).params.has_value());
}

TEST_CASE("Artist inversion: invalid input throws naming the parameter") {
    ArtistSurface surface;
    CHECK_THROWS_WITH(InvertArtistTarget("bd", {0.5, 0.0}, surface), Contains("mean free path"));
    CHECK_THROWS_WITH(InvertArtistTarget("bd", {0.5, -1.0}, surface), Contains("mean free path"));
    CHECK_THROWS_WITH(InvertArtistTarget("bd", {0.5, std::nan("")}, surface),
                      Contains("mean free path"));
    CHECK_THROWS_WITH(InvertArtistTarget("bd", {std::nan(""), 1.0}, surface), Contains("albedo"));
    CHECK_THROWS_WITH(InvertArtistTarget("nope", {0.5, 1.0}, surface), Contains("nope"));
    surface.g = 1.0;
    CHECK_THROWS_WITH(InvertArtistTarget("bd", {0.5, 1.0}, surface), Contains("g"));
}
