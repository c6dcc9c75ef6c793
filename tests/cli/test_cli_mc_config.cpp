// The `sssval mc` configuration as JSON (mc/run/config.h): the echo written into
// summary.json and checkpoints reads back to the same configuration bit for bit, including the
// incidence angle converted to degrees and back.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "mc/run/config.h"

using namespace sssval;

TEST_CASE("DegreesOf inverts RadiansOf exactly on every radian value it produced", "[mc_config]") {
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> degrees(0.0, 90.0);
    int checked = 0;
    for (int i = 0; i < 100000; ++i) {
        const double d =
            i < 6 ? std::array<double, 6>{0, 1e-300, 0.1, 30, 45, 89.999999}[i] : degrees(rng);
        const double r = RadiansOf(d);
        REQUIRE(RadiansOf(DegreesOf(r)) == r);
        ++checked;
    }
    CHECK(checked == 100000);
    // The plain product is not always invertible; otherwise the search would be pointless.
    int plain_misses = 0;
    for (int i = 0; i < 100000; ++i) {
        const double r = RadiansOf(degrees(rng));
        plain_misses += RadiansOf(r * (180.0 / std::numbers::pi)) != r;
    }
    INFO("plain round trips that miss: " << plain_misses);
    CHECK(plain_misses > 0);
}

TEST_CASE("McConfigToJson then ReadMcConfig reproduces the configuration exactly", "[mc_config]") {
    McConfig config;
    mc::SimulationConfig& sim = config.simulation;
    sim.stack.n_above = 1.0 / 3.0;
    sim.stack.n_below = 1.7;
    sim.stack.layers = {{0.1, 10.0 / 3.0, 0.9, 1.4, 0.123456789012345},
                        {1e-7, 2.5, -0.3, 1.33, kInfinity}};
    sim.source.kind = mc::SourceKind::kGaussianBeam;
    sim.source.radius = 0.7;
    sim.source.polar_angle = RadiansOf(37.3);
    sim.tallies.radial = {7.5, 123, true, 0.0123};
    sim.tallies.angle_bins = 9;
    sim.estimator = mc::Estimator::kAnalog;
    sim.boundary = mc::BoundaryMode::kSplit;
    sim.roulette = {1e-3, 0.25};
    sim.max_steps = 12345;
    sim.seed = 18446744073709551615ull;       // the largest seed
    config.photons = 9223372036854775807ull;  // 2^63 - 1, the largest count
    config.stop.target_rel_error = 0.003;
    config.stop.r_range_lo = 0.25;
    config.stop.r_range_hi = kInfinity;
    config.stop.time_limit_seconds = 12.5;

    const std::string text = McConfigToJson(config).dump(2);
    const JsonDocument doc = JsonDocument::Parse(text, "echo.json");
    McConfig back;
    ReadMcConfig(doc, JsonPointer(""), back);
    CHECK(McConfigToJson(back).dump(2) == text);
    const mc::SimulationConfig& b = back.simulation;
    CHECK(b.stack.n_above == sim.stack.n_above);
    REQUIRE(b.stack.layers.size() == 2);
    CHECK(b.stack.layers[0].sigma_s == sim.stack.layers[0].sigma_s);
    CHECK(b.stack.layers[0].thickness == sim.stack.layers[0].thickness);
    CHECK(std::isinf(b.stack.layers[1].thickness));
    CHECK(b.stack.layers[1].g == -0.3);
    CHECK(b.source.kind == mc::SourceKind::kGaussianBeam);
    CHECK(b.source.polar_angle == sim.source.polar_angle);
    CHECK(b.tallies.radial.log_spacing);
    CHECK(b.tallies.radial.r_min == 0.0123);
    CHECK(b.tallies.angle_bins == 9);
    CHECK(b.estimator == mc::Estimator::kAnalog);
    CHECK(b.boundary == mc::BoundaryMode::kSplit);
    CHECK(b.roulette.survival == 0.25);
    CHECK(b.max_steps == 12345);
    CHECK(b.seed == sim.seed);
    CHECK(back.photons == config.photons);
    CHECK(back.stop.target_rel_error == 0.003);
    CHECK(std::isinf(back.stop.r_range_hi));
    CHECK(back.stop.time_limit_seconds == 12.5);
    CHECK_NOTHROW(ValidateMcConfig(back));
}

TEST_CASE("SingleMediumOf inverts SetSingleMedium", "[mc_config]") {
    OpticalParams p;
    p.sigma_a = 0.02;
    p.sigma_s = 3.1;
    p.g = 0.7;
    p.eta = 1.44;
    p.thickness = 2.5;
    p.eta_below = 1.1;
    mc::SimulationConfig sim;
    SetSingleMedium(p, sim);
    const std::optional<OpticalParams> back = SingleMediumOf(sim.stack);
    REQUIRE(back.has_value());
    CHECK(back->sigma_a == p.sigma_a);
    CHECK(back->sigma_s == p.sigma_s);
    CHECK(back->g == p.g);
    CHECK(back->eta == p.eta);
    CHECK(back->thickness == p.thickness);
    // eta_below goes through n_below = eta / eta_below and back: exact to 1 ulp per division.
    CHECK(back->EtaBelow() == Approx(1.1).epsilon(4e-16));
    sim.stack.layers.push_back(sim.stack.layers.front());
    CHECK_FALSE(SingleMediumOf(sim.stack).has_value());
}
