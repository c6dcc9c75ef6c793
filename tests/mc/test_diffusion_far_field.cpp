// Sanity check against diffusion theory (issue 3, test g; not an accuracy claim): the MC
// Rd(r) of a high-albedo half-space (the rendering case: albedo 0.99, g = 0, eta = 1.3,
// mu_t = 1 / mm) follows the extended-source profile of diffusion/extended_source.h in the far
// field, several transport mean free paths from the source, where diffusion holds.
// The MC counts the light per incident photon, the model per photon entering the medium, so
// the model is multiplied by the normal-incidence Fresnel transmittance
// (docs/formulas.md#82-reference-sampling).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/fresnel.h"
#include "core/optical_params.h"
#include "diffusion/extended_source.h"
#include "diffusion/grosjean.h"
#include "mc/results.h"
#include "mc/simulation.h"

using namespace sssval::mc;

TEST_CASE("High-albedo half-space Rd(r) follows the extended-source diffusion far field",
          "[mc][diffusion]") {
    sssval::OpticalParams params;
    params.sigma_a = 0.01;
    params.sigma_s = 0.99;
    params.g = 0.0;
    params.eta = 1.3;
    SimulationConfig c;
    c.stack = FromOpticalParams(params);
    c.tallies.radial = {8.0, 16};  // 0.5 mm bins
    c.seed = 5;
    const Results r = Summarize(Simulate(c, 0, 300'000, 0), c);

    const sssval::GrosjeanCoeffs coeffs =
        sssval::DeriveGrosjean(params, sssval::MomentMethod::Exact);
    const double entering = 1.0 - sssval::FresnelReflectance(1.0, 1.0 / params.eta);
    int compared = 0;
    for (std::size_t b = 0; b < r.rd.size(); ++b) {
        if (r.r_lo[b] < 3.0) continue;  // far field: r >= 3 mean free paths
        // The bin mean of the model over the annulus, by the midpoint rule at 5 points
        // (the profile is smooth and nearly exponential here: error well below 1e-3).
        double model = 0.0, area = 0.0;
        for (int i = 0; i < 5; ++i) {
            const double rr = r.r_lo[b] + (i + 0.5) * (r.r_hi[b] - r.r_lo[b]) / 5;
            model += sssval::RdExtended(rr, coeffs).value * rr;
            area += rr;
        }
        model = entering * model / area;
        const double relative = (r.rd[b].mean - model) / model;
        INFO("r " << r.r_mid[b] << " MC " << r.rd[b].mean << " +- " << r.rd[b].std_error
                  << " diffusion " << model << " rel " << relative);
        // Diffusion's far-field error at albedo 0.99 is a few percent; 10 % plus 3 sigma is a
        // sanity bound that still catches a wrong normalization, area or unit.
        CHECK(std::abs(r.rd[b].mean - model) <= 0.10 * model + 3.0 * r.rd[b].std_error);
        ++compared;
    }
    CHECK(compared == 10);
}
