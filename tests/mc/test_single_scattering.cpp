// The MC's singly-scattered reflectance of a half-space with a Fresnel boundary against the
// exact first-order transport result. For a normally incident pencil beam on an isotropically
// scattering half-space (mu_t = 1) of relative index eta, the light that enters, 1 - F(1),
// is scattered at depth z with density e^-z, and leaves at internal cosine mu with
// probability e^(-z/mu) (1 - F(mu)):
//   R_single = (albedo / 2) (1 - F_r(1)) int_0^1 mu / (1 + mu) (1 - F_r(mu; eta)) dmu,
// (albedo / 2)(1 - ln 2) when index-matched. The integral is done here by adaptive quadrature
// of the exact Fresnel formula, independently of both the MC and the diffusion library.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/fresnel.h"
#include "core/quadrature.h"
#include "mc/results.h"
#include "mc/simulation.h"
#include "tests/support/tolerances.h"

using namespace sssval::mc;

namespace {

double ExactSingleScattering(double albedo, double eta) {
    // From inside (index eta) to outside (index 1): n_ratio = eta; normal entry: 1 / eta.
    const double entering = 1.0 - sssval::FresnelReflectance(1.0, 1.0 / eta);
    auto integrand = [eta](double mu) {
        return mu / (1.0 + mu) * (1.0 - sssval::FresnelReflectance(mu, eta));
    };
    // The exit transmission switches on at the critical cosine sqrt(1 - 1/eta^2).
    const double critical = eta > 1.0 ? std::sqrt(1.0 - 1.0 / (eta * eta)) : 0.0;
    const double integral = sssval::Integrate(integrand, 0.0, critical, 1e-13).value +
                            sssval::Integrate(integrand, critical, 1.0, 1e-13).value;
    return 0.5 * albedo * entering * integral;
}

}  // namespace

TEST_CASE("Singly scattered Rd of a half-space matches first-order transport theory",
          "[mc][single]") {
    CHECK(ExactSingleScattering(0.99, 1.0) ==
          Approx(0.5 * 0.99 * (1.0 - std::log(2.0))).epsilon(1e-12));
    // 2 x 2 comparisons at 3.2 sigma: family-wise false-failure rate ~0.55 %.
    const double k = sssval::test::SidakSigmaBound(0.005, 4);
    std::uint64_t seed = 31;
    for (double eta : {1.0, 1.3}) {
        for (double albedo : {0.6, 0.99}) {
            SimulationConfig c;
            c.stack.layers = {Layer{1.0 - albedo, albedo, 0.0, eta, sssval::kInfinity}};
            c.tallies.radial = {10.0, 10};
            c.seed = seed++;
            const Results r = Summarize(Simulate(c, 0, 1'000'000, 0), c);
            const double exact = ExactSingleScattering(albedo, eta);
            INFO("eta " << eta << " albedo " << albedo << ": MC " << r.rd_single.mean << " +- "
                        << r.rd_single.std_error << ", exact " << exact);
            REQUIRE(r.rd_single.std_error < 5e-4);
            CHECK(std::abs(r.rd_single.mean - exact) <= k * r.rd_single.std_error);
        }
    }
}
