// The Jensen 2001 measured table (core/materials.h) against docs/formulas.md#103-jensen-2001-media.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/fresnel.h"
#include "core/materials.h"

using namespace sssval;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {
// Classical-dipole total, docs/formulas.md#2-classical-dipole, with the 4-digit Fdr fit as
// docs/formulas.md sections 10.3/10.4 use it:
// Rd_tot = (alpha'/2) (1 + e^{-(4/3) A sqrt(3(1-alpha'))}) e^{-sqrt(3(1-alpha'))}.
double ClassicalTotal(const OpticalParams& p) {
    const double alpha = p.AlbedoReduced();
    const double fdr = FdrTwoBranch(p.eta);
    const double a = (1.0 + fdr) / (1.0 - fdr);
    const double root = std::sqrt(3.0 * (1.0 - alpha));
    return 0.5 * alpha * (1.0 + std::exp(-4.0 / 3.0 * a * root)) * std::exp(-root);
}
}  // namespace

TEST_CASE("Materials: lookup is case-insensitive and complete") {
    CHECK(MeasuredMaterials().size() == 12);  // the twelve rows of docs/formulas.md §10.3
    CHECK(FindMaterial("skin1").name == "Skin1");
    CHECK(FindMaterial("SKIN1").name == "Skin1");
    CHECK(FindMaterial("wholeMilk").name == "Wholemilk");
    for (const MeasuredMaterial& m : MeasuredMaterials()) {
        CAPTURE(m.name);
        CHECK(&FindMaterial(m.name) == &m);
        for (Channel c : {Channel::kRed, Channel::kGreen, Channel::kBlue}) {
            const OpticalParams p = m.Params(c);
            CHECK(p.g == 0.0);
            CHECK(p.IsSemiInfinite());
            CHECK(p.sigma_s == m.sigma_s_prime[static_cast<size_t>(c)]);
            CHECK(p.sigma_a == m.sigma_a[static_cast<size_t>(c)]);
        }
    }
}

TEST_CASE("Materials: unknown name lists the valid ones") {
    try {
        FindMaterial("skin3");
        FAIL("no exception");
    } catch (const std::invalid_argument& e) {
        CHECK_THAT(e.what(), Contains("skin3") && Contains("Skin1") && Contains("Marble") &&
                                 Contains("Wholemilk"));
    }
    CHECK_THROWS_AS(FindMaterial(""), std::invalid_argument);
    CHECK_THROWS_AS(FindMaterial("skin1:R"), std::invalid_argument);  // channels are the CLI's
}

TEST_CASE("Materials: spot values of docs/formulas.md §10.3") {
    const MeasuredMaterial& skin1 = FindMaterial("skin1");
    CHECK(skin1.sigma_s_prime == std::array<double, 3>{0.74, 0.88, 1.01});
    CHECK(skin1.sigma_a == std::array<double, 3>{0.032, 0.17, 0.48});
    CHECK(skin1.eta == 1.3);
    const MeasuredMaterial& marble = FindMaterial("marble");
    CHECK(marble.sigma_s_prime == std::array<double, 3>{2.19, 2.62, 3.00});
    CHECK(marble.sigma_a == std::array<double, 3>{0.0021, 0.0041, 0.0071});
    CHECK(marble.eta == 1.5);
    // pbrt-v3's Chicken sigma_a, not Mitsuba's (see core/materials.cpp).
    CHECK(FindMaterial("chicken1").sigma_a[0] == 0.015);
    CHECK(FindMaterial("chicken2").sigma_a[0] == 0.018);
    CHECK(FindMaterial("spectralon").sigma_a == std::array<double, 3>{0.0, 0.0, 0.0});
}

TEST_CASE("Materials: classical totals match docs/formulas.md §10.3 (Mitsuba's eta)") {
    // docs/formulas.md#103-jensen-2001-media prints 4 decimals: half a unit in the last place.
    constexpr double kHalfUlp4 = 5.01e-5;
    const double skin1[3] = {0.4359, 0.2273, 0.1310};
    const double marble[3] = {0.8302, 0.7909, 0.7526};
    for (int c = 0; c < 3; ++c) {
        CAPTURE(c);
        CHECK_THAT(ClassicalTotal(FindMaterial("skin1").Params(static_cast<Channel>(c))),
                   WithinAbs(skin1[c], kHalfUlp4));
        CHECK_THAT(ClassicalTotal(FindMaterial("marble").Params(static_cast<Channel>(c))),
                   WithinAbs(marble[c], kHalfUlp4));
    }
    CHECK(std::string(ToString(Channel::kGreen)) == "G");
}
