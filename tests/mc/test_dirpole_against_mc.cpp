// The directional dipole [Frisvad2014] against a fresh, seeded MC at normal incidence (issue 26,
// docs/formulas.md#19-directional-dipole): how much light it sends out per unit power that
// entered, compared with the MC and with the exact ray source that the model's first-order
// formula approximates under the same boundary images ((19.11)).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/fresnel.h"
#include "diffusion/better_dipole.h"
#include "diffusion/dirpole.h"
#include "diffusion/profile.h"
#include "mc/layer_stack.h"
#include "mc/results.h"
#include "mc/simulation.h"

using namespace sssval;

namespace {

// (19.11), as in tests/diffusion/test_dirpole.cpp: alpha' sigma_t' / (sigma_t' + s) [C_phi (1 -
// e^{-2 s z_b}) / (2 D s) + C_E (1 + e^{-2 s z_b}) / 2], z_b = A d_e.
double ExactRaySourceTotal(const DirpoleCoeffs& c) {
    const double s = c.sigma_tr, zb = c.a * c.d_e;
    const double image = std::exp(-2.0 * s * zb);
    return c.alpha_prime * c.sigma_t_prime / (c.sigma_t_prime + s) *
           (c.c_phi * (1.0 - image) / (2.0 * c.diffusion * s) + c.c_e * (1.0 + image) / 2.0);
}

}  // namespace

TEST_CASE("dirpole at normal incidence against the MC: 40 % too much light, from its near field",
          "[mc][dirpole]") {
    // skin1 red in mean free paths (sigma_t = 1 /mm; the comparison is scale-free), eta = 1.3.
    const double albedo = 0.74 / 0.772;
    const OpticalParams p = FromReduced(1.0 - albedo, albedo, 1.3);
    mc::SimulationConfig config;
    config.stack = mc::FromOpticalParams(p);
    config.tallies.radial = {30.0, 30};
    config.seed = 2626;
    const mc::Results r = mc::Summarize(mc::Simulate(config, 0, 200'000, 0), config);
    // Per photon that entered: the specular part left at the surface.
    const double entered = 1.0 - r.r_specular.mean;
    const double mc_total = r.rd_total.mean / entered;
    const double mc_sigma = r.rd_total.std_error / entered;
    REQUIRE(mc_sigma < 2e-3);  // about 1.1e-3 at 2e5 photons

    const DirpoleCoeffs c = DeriveDirpole(p, MomentMethod::Exact);
    const double model = RdDirpoleTotal(c, 1e-10).value;
    const double exact_ray = ExactRaySourceTotal(c);
    INFO("MC " << mc_total << " +- " << mc_sigma << ", dirpole " << model << ", exact ray source "
               << exact_ray);
    // The construction is right: the exact ray source under the model's images is a diffusion
    // result and not exact, so it gets a model band of 6 % (it is +3.2 % here, against a
    // 2*10^7-photon MC) plus 4 MC standard errors; false-failure rate from the MC alone
    // < 1e-4 (4 sigma, two-sided).
    CHECK(std::abs(exact_ray - mc_total) <= 0.06 * mc_total + 4.0 * mc_sigma);
    // The published first-order formula is not: +45 % (0.636 against 0.440). The bound leaves
    // 25 standard errors of room, so MC noise cannot fail it; a normalisation change that
    // brought the model within 30 % of the MC would, and the documentation would change too.
    CHECK(model > 1.3 * (mc_total + 4.0 * mc_sigma));
    // The better dipole's total (multiple scattering, plus the MC's own single-scattering
    // share, the light a renderer adds exactly) is within 15 % of the MC here; the dirpole is not
    // within that error of it (the brief's expectation "within the better dipole's error" fails).
    const auto bd = MakeProfile("bd", p);
    const double single = r.rd_single.mean / entered;
    const double bd_total = bd->TotalReflectance().value + single;
    CHECK(std::abs(bd_total - mc_total) < 0.15 * mc_total);
    CHECK(std::abs(model - mc_total) > 3.0 * std::abs(bd_total - mc_total));
}
