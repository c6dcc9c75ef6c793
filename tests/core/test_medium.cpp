// Medium (core/medium.h): the derived quantities against their definitions in
// docs/formulas.md#0-conventions, one set of rejection messages, and the one conversion to the
// models' OpticalParams. Deterministic: no tolerance beyond the exact binary values noted.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/medium.h"
#include "core/optical_params.h"

using namespace sssval;

namespace {

std::string Rejection(const Medium& m, const std::string& prefix = "") {
    try {
        m.Validate(prefix);
    } catch (const BadInput& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("Medium: derived quantities are their definitions") {
    // 0.25, 0.75, 0.5 are exact in binary, so every quantity below is exact.
    const Medium m{0.25, 0.75, 0.5, 1.5};
    REQUIRE_NOTHROW(m.Validate());
    CHECK(m.SigmaT() == 1.0);
    CHECK(m.InvSigmaT() == 1.0);
    CHECK(m.Albedo() == 0.75);
    CHECK(m.SigmaSReduced() == 0.375);          // (1 - g) sigma_s
    CHECK(m.SigmaTReduced() == 0.625);          // sigma_a + sigma_s'
    CHECK(m.AlbedoReduced() == 0.375 / 0.625);  // alpha' = sigma_s' / sigma_t'
    CHECK(m.MeanFreePath() == 1.0 / 0.625);     // 1 / sigma_t' = 1.6 mm
}

TEST_CASE("Medium: a clear medium is valid, its free path infinite and its albedo 0") {
    const Medium clear{0.0, 0.0, 0.0, 1.33};
    CHECK(Rejection(clear).empty());
    CHECK(clear.SigmaT() == 0.0);
    CHECK(clear.InvSigmaT() == kInfinity);
    CHECK(clear.Albedo() == 0.0);
}

TEST_CASE("Medium: one set of messages, each naming the field (with the caller's prefix)") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK(Rejection({-1.0, 1.0, 0.0, 1.3}) == "sigma_a = -1: must be finite and >= 0");
    CHECK(Rejection({nan, 1.0, 0.0, 1.3}) == "sigma_a = nan: must be finite and >= 0");
    CHECK(Rejection({0.1, kInfinity, 0.0, 1.3}) == "sigma_s = inf: must be finite and >= 0");
    CHECK(Rejection({0.1, 1.0, 1.0, 1.3}) == "g = 1: must satisfy |g| < 1");
    CHECK(Rejection({0.1, 1.0, -1.5, 1.3}) == "g = -1.5: must satisfy |g| < 1");
    CHECK(Rejection({0.1, 1.0, 0.0, 0.0}) == "n = 0: must be finite and > 0");
    CHECK(Rejection({0.1, 1.0, 0.0, 2e3}) ==
          "n = 2000: must lie in [1e-3, 1e3] (the documented range)");
    CHECK(Rejection({6e5, 6e5, 0.0, 1.3}) ==
          "sigma_a + sigma_s = 1200000: must be <= 1e+06 mm^-1 (a mean free path of 1 nm; the "
          "documented range)");
    CHECK(Rejection({0.1, -2.0, 0.0, 1.3}, "layers[1].") ==
          "layers[1].sigma_s = -2: must be finite and >= 0");
    CHECK(Rejection({6e5, 6e5, 0.0, 1.3}, "medium.")
              .rfind("medium.sigma_a + medium.sigma_s = 1200000", 0) == 0);
    // The range's edges are inside it.
    CHECK(Rejection({kMaxCoefficient, 0.0, 0.0, kMaxIndex}).empty());
    CHECK(Rejection({0.0, 0.0, 0.0, kMinIndex}).empty());
}

TEST_CASE("Medium: OpticalParams are built from it in one function, and back") {
    const Medium m{0.032, 1.48, 0.5, 1.3};
    const OpticalParams half = ModelParams(m, 1.0);
    CHECK(half.sigma_a == m.sigma_a);
    CHECK(half.sigma_s == m.sigma_s);
    CHECK(half.g == m.g);
    CHECK(half.eta == 1.3);  // n / 1 is exactly n
    CHECK(half.IsSemiInfinite());
    CHECK_FALSE(half.eta_below);
    // The same derived quantities through either type.
    CHECK(half.SigmaTReduced() == m.SigmaTReduced());
    CHECK(half.MeanFreePath() == m.MeanFreePath());
    CHECK(half.Albedo() == m.Albedo());
    // Under water (n = 1.33) over glass (n = 1.5): the relative indices of each interface.
    const OpticalParams slab = ModelParams(m, 1.33, 2.0, 1.5);
    CHECK(slab.eta == 1.3 / 1.33);
    CHECK(slab.thickness == 2.0);
    REQUIRE(slab.eta_below);
    CHECK(*slab.eta_below == 1.3 / 1.5);
    // Back: the Medium in the outside the relative index was taken against.
    const Medium back = half.Coefficients();
    CHECK(back.sigma_a == m.sigma_a);
    CHECK(back.sigma_s == m.sigma_s);
    CHECK(back.g == m.g);
    CHECK(back.n == m.n);
}

TEST_CASE("Medium: OpticalParams' coefficient messages are Medium's, its index is eta") {
    OpticalParams p;
    p.sigma_a = -1.0;
    p.sigma_s = 1.0;
    CHECK_THROWS_WITH(p.Validate(), "sigma_a = -1: must be finite and >= 0");
    p.sigma_a = 0.1;
    p.eta = 0.0;
    CHECK_THROWS_WITH(p.Validate(), "eta = 0: must be finite and > 0");
    p.eta = 1.3;
    p.eta_below = 5e3;
    CHECK_THROWS_WITH(p.Validate(),
                      "eta_below = 5000: must lie in [1e-3, 1e3] (the documented range)");
}
