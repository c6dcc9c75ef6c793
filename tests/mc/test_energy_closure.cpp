// Energy closure (issue 3, test b): every photon's energy is accounted for, so over a run
// Rd + Tt + A + R_specular + lost = 1 + (roulette gain) to rounding, in every mode and geometry;
// and the roulette gain, the one term that is zero only on average, is 0 within statistics.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "mc/results.h"
#include "mc/simulation.h"
#include "tests/support/tolerances.h"

using namespace sssval::mc;

namespace {

struct Scene {
    std::string name;
    SimulationConfig config;
};

std::vector<Scene> Scenes() {
    std::vector<Scene> scenes;
    SimulationConfig half;
    half.stack.layers = {Layer{0.05, 2.0, 0.8, 1.4, sssval::kInfinity}};
    half.tallies.radial = {5.0, 50};
    scenes.push_back({"half-space g=0.8 n=1.4", half});

    SimulationConfig slab;
    slab.stack.layers = {Layer{0.5, 5.0, -0.3, 1.33, 0.7}};
    slab.stack.n_below = 1.6;
    slab.source = {SourceKind::kGaussianBeam, 0.4, 0.3};
    slab.tallies.radial = {3.0, 30, true, 0.01};
    slab.tallies.angle_bins = 9;
    slab.tallies.xy_bins = 8;
    slab.tallies.xy_half_width = 2.0;
    slab.tallies.path_bins = 10;
    slab.tallies.path_max = 20.0;
    scenes.push_back({"oblique Gaussian beam on a slab", slab});

    SimulationConfig stack;  // clear layer over two turbid ones, different indices
    stack.stack.n_above = 1.0;
    stack.stack.n_below = 1.45;
    stack.stack.layers = {Layer{0.0, 0.0, 0.0, 1.5, 0.1}, Layer{0.2, 10.0, 0.9, 1.37, 0.3},
                          Layer{0.1, 3.0, 0.0, 1.45, 2.0}};
    stack.source = {SourceKind::kFlatBeam, 0.0, 0.5};
    stack.tallies.radial = {4.0, 40};
    scenes.push_back({"three-layer stack with a flat beam", stack});

    // Hard case: strongly forward scattering (g = 0.99, ~100 collisions per transport mean free
    // path) in a medium of lower index than the ambient above it (eta = 0.7), oblique entry
    // refracted away from the normal, over a denser substrate.
    SimulationConfig forward;
    forward.stack.n_above = 1.43;
    forward.stack.n_below = 1.5;
    forward.stack.layers = {Layer{0.05, 10.0, 0.99, 1.0, 1.5}};
    forward.source = {SourceKind::kPencil, 0.3, 0.0};
    forward.tallies.radial = {5.0, 25};
    scenes.push_back({"g = 0.99 slab, eta = 0.7, oblique entry", forward});
    return scenes;
}

}  // namespace

TEST_CASE("Energy closure Rd + Tt + A + Rsp = 1 in every mode", "[mc][energy]") {
    const std::vector<Scene> scenes = Scenes();
    const int runs = static_cast<int>(scenes.size()) * 4;
    // The roulette gain is tested against 0 once per run: Sidak bound, family-wise 1e-3.
    const double k = sssval::test::SidakSigmaBound(1e-3, runs);
    for (const Scene& scene : scenes) {
        for (Estimator estimator : {Estimator::kWeighted, Estimator::kAnalog}) {
            for (BoundaryMode boundary : {BoundaryMode::kSplit, BoundaryMode::kRandom}) {
                SimulationConfig c = scene.config;
                c.estimator = estimator;
                c.boundary = boundary;
                c.seed = 11;
                const Results r = Summarize(Simulate(c, 0, 20000, 1), c);
                INFO(scene.name << ", " << ToString(estimator) << ", " << ToString(boundary));
                const double balance = r.rd_total.mean + r.tt_total.mean + r.absorbed.mean +
                                       r.r_specular.mean + r.lost.mean;
                // Per photon the identity holds to rounding (~1e-16 per operation); the
                // fixed-point tally adds 2^-60 per cell and photon.
                CHECK(std::abs(balance - 1.0 - r.roulette_gain.mean) < 1e-12);
                CHECK(std::abs(r.roulette_gain.mean) <= k * r.roulette_gain.std_error + 1e-15);
                CHECK(r.lost.mean == 0.0);
                double layers = 0.0;
                for (const Estimate& a : r.absorbed_per_layer) layers += a.mean;
                CHECK(layers == Approx(r.absorbed.mean).margin(1e-14));
                CHECK(r.rd_total.mean ==
                      Approx(r.rd_unscattered.mean + r.rd_single.mean + r.rd_multiple.mean)
                          .margin(1e-14));
                CHECK(r.tt_total.mean ==
                      Approx(r.tt_unscattered.mean + r.tt_single.mean + r.tt_multiple.mean)
                          .margin(1e-14));
                // The binned profile integrates back to the total minus the overflow.
                double binned = 0.0;
                for (std::size_t b = 0; b < r.rd.size(); ++b)
                    binned += r.rd[b].mean * std::numbers::pi *
                              (r.r_hi[b] * r.r_hi[b] - r.r_lo[b] * r.r_lo[b]);
                CHECK(binned + r.rd_overflow.mean == Approx(r.rd_total.mean).margin(1e-12));
            }
        }
    }
}
