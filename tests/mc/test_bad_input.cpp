// Bad input (issue 3, section 6): every Validate() names the offending field.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "mc/results.h"
#include "mc/simulation.h"

using namespace sssval::mc;
using Catch::Matchers::Contains;

namespace {

SimulationConfig Good() {
    SimulationConfig c;
    c.stack.layers = {Layer{0.1, 1.0, 0.0, 1.3, 1.0}, Layer{0.1, 1.0, 0.0, 1.3, sssval::kInfinity}};
    return c;
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

TEST_CASE("A valid configuration passes", "[mc][validation]") {
    CHECK_NOTHROW(Good().Validate());
}

TEST_CASE("Layer stack errors name the field", "[mc][validation]") {
    SimulationConfig c = Good();
    c.stack.layers.clear();
    CHECK_THROWS_WITH(c.Validate(), Contains("stack.layers") && Contains("at least one"));

    auto with = [](auto edit) {
        SimulationConfig c = Good();
        edit(c);
        return c;
    };
    CHECK_THROWS_WITH(with([](auto& c) { c.stack.layers[0].thickness = 0; }).Validate(),
                      Contains("stack.layers[0].thickness = 0"));
    CHECK_THROWS_WITH(with([](auto& c) { c.stack.layers[0].thickness = -1; }).Validate(),
                      Contains("stack.layers[0].thickness = -1"));
    CHECK_THROWS_WITH(
        with([](auto& c) { c.stack.layers[0].thickness = sssval::kInfinity; }).Validate(),
        Contains("stack.layers[0].thickness = inf") && Contains("last layer"));
    CHECK_THROWS_WITH(with([](auto& c) { c.stack.layers[1].n = 0; }).Validate(),
                      Contains("stack.layers[1].n = 0"));
    CHECK_THROWS_WITH(with([](auto& c) { c.stack.layers[1].g = 1.0; }).Validate(),
                      Contains("stack.layers[1].g = 1"));
    CHECK_THROWS_WITH(with([](auto& c) { c.stack.layers[1].g = -1.5; }).Validate(),
                      Contains("stack.layers[1].g = -1.5"));
    CHECK_THROWS_WITH(with([](auto& c) { c.stack.layers[0].sigma_a = kNaN; }).Validate(),
                      Contains("stack.layers[0].sigma_a = nan"));
    CHECK_THROWS_WITH(with([](auto& c) { c.stack.layers[0].sigma_s = -2; }).Validate(),
                      Contains("stack.layers[0].sigma_s = -2"));
    CHECK_THROWS_WITH(with([](auto& c) { c.stack.layers[1].thickness = kNaN; }).Validate(),
                      Contains("stack.layers[1].thickness = nan"));
    CHECK_THROWS_WITH(with([](auto& c) { c.stack.n_above = kNaN; }).Validate(),
                      Contains("stack.n_above = nan"));
    CHECK_THROWS_WITH(with([](auto& c) { c.stack.n_below = -1; }).Validate(),
                      Contains("stack.n_below = -1"));
}

TEST_CASE("Tally, source and roulette errors name the field", "[mc][validation]") {
    auto with = [](auto edit) {
        SimulationConfig c = Good();
        edit(c);
        return c;
    };
    CHECK_THROWS_WITH(with([](auto& c) { c.tallies.radial.bins = 0; }).Validate(),
                      Contains("tallies.radial.bins = 0"));
    CHECK_THROWS_WITH(with([](auto& c) { c.tallies.radial.bins = -3; }).Validate(),
                      Contains("tallies.radial.bins = -3"));
    CHECK_THROWS_WITH(with([](auto& c) { c.tallies.radial.r_max = 0; }).Validate(),
                      Contains("tallies.radial.r_max = 0"));
    CHECK_THROWS_WITH(with([](auto& c) { c.tallies.radial.r_max = kNaN; }).Validate(),
                      Contains("tallies.radial.r_max = nan"));
    CHECK_THROWS_WITH(with([](auto& c) { c.tallies.radial.r_max = sssval::kInfinity; }).Validate(),
                      Contains("tallies.radial.r_max = inf"));
    CHECK_THROWS_WITH(with([](auto& c) {
                          c.tallies.radial.log_spacing = true;
                          c.tallies.radial.r_min = 20;
                      }).Validate(),
                      Contains("tallies.radial.r_min = 20"));
    CHECK_THROWS_WITH(with([](auto& c) { c.tallies.xy_bins = 4; }).Validate(),
                      Contains("tallies.xy_half_width = 0"));
    CHECK_THROWS_WITH(with([](auto& c) { c.tallies.path_bins = -1; }).Validate(),
                      Contains("tallies.path_bins = -1"));
    CHECK_THROWS_WITH(with([](auto& c) { c.source.polar_angle = 2.0; }).Validate(),
                      Contains("source.polar_angle = 2"));
    CHECK_THROWS_WITH(with([](auto& c) { c.source.kind = SourceKind::kGaussianBeam; }).Validate(),
                      Contains("source.radius = 0"));
    CHECK_THROWS_WITH(with([](auto& c) { c.roulette.survival = 0; }).Validate(),
                      Contains("roulette.survival = 0"));
    CHECK_THROWS_WITH(with([](auto& c) { c.roulette.threshold = 2.0; }).Validate(),
                      Contains("roulette.threshold = 2"));
    CHECK_THROWS_WITH(with([](auto& c) { c.max_steps = 0; }).Validate(), Contains("max_steps = 0"));
}

TEST_CASE("Photon counts 0 and 2^63 are rejected", "[mc][validation]") {
    CHECK_THROWS_WITH(ValidatePhotonCount(0), Contains("photons = 0"));
    CHECK_THROWS_WITH(ValidatePhotonCount(kMaxPhotons), Contains("photons = 9223372036854775808"));
    CHECK_NOTHROW(ValidatePhotonCount(kMaxPhotons - 1));
    const SimulationConfig c = Good();
    CHECK_THROWS_AS(Simulate(c, 0, 0, 1), std::invalid_argument);
    CHECK_THROWS_AS(Simulate(c, kMaxPhotons - 1, 2, 1), std::invalid_argument);
    SimulationConfig bad = c;
    bad.stack.layers[0].g = kNaN;
    CHECK_THROWS_WITH(Simulate(bad, 0, 10, 1), Contains("stack.layers[0].g = nan"));
}

TEST_CASE("FromOpticalParams maps eta and eta_below to absolute indices", "[mc][validation]") {
    sssval::OpticalParams p;
    p.sigma_a = 0.1;
    p.sigma_s = 2.0;
    p.g = 0.5;
    p.eta = 1.4;
    p.thickness = 2.0;
    p.eta_below = 1.4 / 1.2;
    const LayerStack s = FromOpticalParams(p);
    CHECK(s.n_above == 1.0);
    CHECK(s.layers.at(0).n == 1.4);
    CHECK(s.n_below == Approx(1.2).epsilon(1e-15));
    CHECK(s.layers[0].thickness == 2.0);
    p.g = 1.0;
    CHECK_THROWS_AS(FromOpticalParams(p), std::invalid_argument);
}

TEST_CASE("Names of modes and sources round-trip", "[mc][validation]") {
    for (Estimator e : {Estimator::kWeighted, Estimator::kAnalog})
        CHECK(ParseEstimator(ToString(e)) == e);
    for (BoundaryMode b : {BoundaryMode::kSplit, BoundaryMode::kRandom})
        CHECK(ParseBoundaryMode(ToString(b)) == b);
    for (SourceKind s : {SourceKind::kPencil, SourceKind::kGaussianBeam, SourceKind::kFlatBeam})
        CHECK(ParseSourceKind(ToString(s)) == s);
    CHECK(!ParseEstimator("implicit"));
    CHECK(!ParseBoundaryMode(""));
    CHECK(!ParseSourceKind("Gaussian"));
}
