// The MC's singly-scattered reflectance of a half-space with a Fresnel boundary against the
// exact first-order transport result. For a normally incident pencil beam on a half-space
// (mu_t = 1) of relative index eta with phase function p (per steradian), the light that
// enters, 1 - F(1), is scattered at depth z with density albedo e^-z into the upward direction
// of internal cosine mu (scattering cosine -mu), and leaves with probability
// e^(-z/mu) (1 - F(mu)); over z and the azimuth:
//   R_single = albedo (1 - F_r(1)) int_0^1 2 pi p(-mu) mu / (1 + mu) (1 - F_r(mu; eta)) dmu,
// (albedo / 2)(1 - ln 2) when isotropic and index-matched. The integral is done here by
// adaptive quadrature of the exact Fresnel formula and the textbook HG density, independently
// of both the MC and the diffusion library. The cases include the hard ones: eta < 1 (no
// critical angle inside), strongly forward (g = 0.9) and backward (g = -0.5) scattering.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/fresnel.h"
#include "core/quadrature.h"
#include "mc/results.h"
#include "mc/simulation.h"
#include "tests/support/tolerances.h"

using namespace sssval::mc;

namespace {

double ExactSingleScattering(double albedo, double eta, double g) {
    // From inside (index eta) to outside (index 1): n_ratio = eta; normal entry: 1 / eta.
    const double entering = 1.0 - sssval::FresnelReflectance(1.0, 1.0 / eta);
    auto integrand = [eta, g](double mu) {
        // 2 pi x the HG density per steradian at scattering cosine -mu.
        const double hg = 0.5 * (1 - g * g) / std::pow(1 + g * g + 2 * g * mu, 1.5);
        return hg * mu / (1.0 + mu) * (1.0 - sssval::FresnelReflectance(mu, eta));
    };
    // The exit transmission switches on at the critical cosine sqrt(1 - 1/eta^2).
    const double critical = eta > 1.0 ? std::sqrt(1.0 - 1.0 / (eta * eta)) : 0.0;
    const double integral = sssval::Integrate(integrand, 0.0, critical, 1e-13).value +
                            sssval::Integrate(integrand, critical, 1.0, 1e-13).value;
    return albedo * entering * integral;
}

}  // namespace

TEST_CASE("Singly scattered Rd of a half-space matches first-order transport theory",
          "[mc][single]") {
    CHECK(ExactSingleScattering(0.99, 1.0, 0.0) ==
          Approx(0.5 * 0.99 * (1.0 - std::log(2.0))).epsilon(1e-12));
    struct Case {
        double eta, albedo, g;
    };
    const Case cases[] = {{1.0, 0.6, 0.0},  {1.0, 0.99, 0.0}, {1.3, 0.6, 0.0}, {1.3, 0.99, 0.0},
                          {0.75, 0.9, 0.0}, {1.4, 0.6, 0.9},  {1.4, 0.6, -0.5}};
    // 7 comparisons: family-wise false-failure rate 0.5 % (Sidak).
    const double k = sssval::test::SidakSigmaBound(0.005, 7);
    std::uint64_t seed = 31;
    for (const Case& x : cases) {
        SimulationConfig c;
        c.stack.layers = {Layer{1.0 - x.albedo, x.albedo, x.g, x.eta, sssval::kInfinity}};
        c.tallies.radial = {10.0, 10};
        c.seed = seed++;
        const Results r = Summarize(Simulate(c, 0, 1'000'000, 0), c);
        const double exact = ExactSingleScattering(x.albedo, x.eta, x.g);
        INFO("eta " << x.eta << " albedo " << x.albedo << " g " << x.g << ": MC "
                    << r.rd_single.mean << " +- " << r.rd_single.std_error << ", exact " << exact);
        REQUIRE(r.rd_single.std_error < 5e-4);
        CHECK(std::abs(r.rd_single.mean - exact) <= k * r.rd_single.std_error);
    }
}
