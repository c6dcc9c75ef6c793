// The tabulated Monte Carlo total reflectance (Burley's A) against the exact transport result
// where one exists: the index-matched isotropic half-space, R = 1 - H(1) sqrt(1 - alpha')
// (diffusion/chandrasekhar_h.h, itself checked against published values), and the table's
// structural guarantees.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "diffusion/chandrasekhar_h.h"
#include "diffusion/reference_total.h"

using namespace sssval;
using G = ReferenceTotalGrid;

TEST_CASE("Tabulated MC total at eta = 1 matches the exact H-function total", "[reference]") {
    // Every simulated node (15) within 4 of its standard errors: the table is fixed, so this
    // either holds or not for the committed table; a fresh table from another seed would fail
    // it with probability ~1e-3 (15 nodes at 6.3e-5 each).
    for (int i = 1; i + 1 < G::kAlbedoPoints; ++i) {
        const double albedo = 1.0 - G::kU[i] * G::kU[i];
        const double exact = IsotropicHalfSpaceReflectance(1.0, albedo);
        INFO("alpha' " << albedo << ": table " << G::kTotal[0][i] << " +- " << G::kStdError[0][i]
                       << ", exact " << exact);
        REQUIRE(G::kStdError[0][i] > 0.0);
        REQUIRE(G::kStdError[0][i] <= 5e-4);
        CHECK(std::abs(G::kTotal[0][i] - exact) <= 4.0 * G::kStdError[0][i]);
    }
    // Between the nodes the monotone cubic adds little: within 2e-3 of the exact total over
    // the whole albedo range (the MC noise of the nodes, <= 4 x 5e-4, included).
    for (double u = 0.0; u <= 1.0; u += 0.0037) {
        const double albedo = 1.0 - u * u;
        const Evaluation e = ReferenceTotalReflectance(albedo, 1.0);
        INFO("alpha' " << albedo);
        CHECK(e.flags == kValid);
        CHECK(std::abs(e.value - IsotropicHalfSpaceReflectance(1.0, albedo)) <= 2e-3);
    }
}

TEST_CASE("Tabulated MC total: exact endpoints, monotone, range flags", "[reference]") {
    for (double eta : {1.0, 1.25, 1.3, 1.5, 2.0}) {
        CHECK(ReferenceTotalReflectance(1.0, eta).value == 1.0);  // no absorption
        CHECK(ReferenceTotalReflectance(0.0, eta).value == 0.0);  // no scattering
        double previous = 0.0;
        for (double albedo = 0.0; albedo <= 1.0; albedo += 0.01) {
            const double r = ReferenceTotalReflectance(albedo, eta).value;
            CHECK(r >= previous);  // more scattering, more light back
            previous = r;
        }
    }
    // A Fresnel boundary traps light inside: less comes out at the same albedo.
    CHECK(ReferenceTotalReflectance(0.9, 1.5).value < ReferenceTotalReflectance(0.9, 1.0).value);
    CHECK(ReferenceTotalReflectance(0.9, 2.5).flags & kFitOutOfRange);
    CHECK(ReferenceTotalReflectance(0.9, 0.8).flags & kFitOutOfRange);
    CHECK(ReferenceTotalReflectance(0.9, 2.5).value == ReferenceTotalReflectance(0.9, 2.0).value);
    CHECK_THROWS_AS(ReferenceTotalReflectance(1.1, 1.3), std::invalid_argument);
    CHECK_THROWS_AS(ReferenceTotalReflectance(std::nan(""), 1.3), std::invalid_argument);
    CHECK_THROWS_AS(ReferenceTotalReflectance(0.5, 0.0), std::invalid_argument);
}
