// mc/run/stop_rule: the one stop rule of RunMc and RunMcDistributed. Segment ends at the fixed
// check points, the time limit, and the target decision against a worst error computed here
// from the bins directly.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <limits>

#include "mc/results.h"
#include "mc/run/config.h"
#include "mc/run/stop_rule.h"
#include "mc/simulation.h"

using namespace sssval;
using Clock = McStopCheck::Clock;

namespace {

McConfig SmallConfig() {
    McConfig config;
    OpticalParams medium;
    medium.sigma_a = 0.05;
    medium.sigma_s = 2.0;
    medium.eta = 1.3;
    SetSingleMedium(medium, config.simulation);
    config.simulation.tallies.radial = {2.0, 10, false, 0.0};
    config.simulation.seed = 7;
    return config;
}

}  // namespace

TEST_CASE("stop rule: segments end at the check points or the photon count", "[stop_rule]") {
    McConfig config = SmallConfig();
    config.photons = 100000;
    const McStopCheck plain(config, Clock::now());
    CHECK(plain.Total() == 100000);
    CHECK_FALSE(plain.HasTarget());
    CHECK(plain.SegmentEnd(0) == 100000);
    CHECK(plain.SegmentEnd(99999) == 100000);
    CHECK_FALSE(plain.Done(99999));
    CHECK(plain.Done(100000));

    config.stop.target_rel_error = 0.01;
    const McStopCheck target(config, Clock::now());
    // The first check point is 8 chunks of 4096 photons; the next grow by 8 chunks while
    // chunks / 8 < 8; the last segment ends at the photon count.
    CHECK(target.SegmentEnd(0) == 8 * 4096);
    CHECK(target.SegmentEnd(8 * 4096) == 16 * 4096);
    CHECK(target.SegmentEnd(16 * 4096) == 24 * 4096);
    CHECK(target.SegmentEnd(24 * 4096) == 100000);
    CHECK(McIsCheckPoint(8 * 4096));
    CHECK_FALSE(McIsCheckPoint(8 * 4096 + 1));
}

TEST_CASE("stop rule: the time limit of one invocation", "[stop_rule]") {
    McConfig config = SmallConfig();
    const Clock::time_point start = Clock::now();
    const McStopCheck none(config, start);
    CHECK_FALSE(none.TimeUp(start + std::chrono::hours(1000)));
    CHECK(none.SecondsLeft(start) == std::numeric_limits<double>::infinity());
    config.stop.time_limit_seconds = 2.0;
    const McStopCheck limited(config, start);
    CHECK_FALSE(limited.TimeUp(start + std::chrono::milliseconds(1999)));
    CHECK(limited.TimeUp(start + std::chrono::milliseconds(2000)));
    CHECK(limited.SecondsLeft(start + std::chrono::milliseconds(500)) ==
          Approx(1.5).epsilon(1e-12));
    CHECK(limited.SecondsLeft(start + std::chrono::seconds(3)) < 0.0);
}

TEST_CASE("stop rule: the target is met where the worst bin error is at most it", "[stop_rule]") {
    McConfig config = SmallConfig();
    config.stop.r_range_lo = 0.3;
    config.stop.r_range_hi = 1.1;
    const std::uint64_t check = McNextCheck(0);
    const mc::Tally tally = mc::Simulate(config.simulation, 0, check, 1);
    // The worst relative error over the bins that overlap [0.3, 1.1] mm (bins of 0.2 mm: the
    // bins from [0.2, 0.4] to [1.0, 1.2]), from the summary's bins directly.
    const mc::Results results = mc::Summarize(tally, config.simulation);
    double worst = 0.0;
    for (std::size_t i = 1; i <= 5; ++i)
        worst = std::max(worst, results.rd[i].std_error / results.rd[i].mean);
    REQUIRE(worst > 0.0);
    REQUIRE(std::isfinite(worst));

    config.stop.target_rel_error = worst * (1 + 1e-9);
    const McStopCheck met(config, Clock::now());
    CHECK(*met.WorstError(tally) == worst);
    CHECK(met.MetAtResume(tally));
    CHECK(met.MetAtSegmentEnd(tally, check));
    CHECK_FALSE(met.MetAtSegmentEnd(tally, check + 4096));  // not where the segment was to end

    config.stop.target_rel_error = worst * (1 - 1e-9);
    const McStopCheck missed(config, Clock::now());
    CHECK_FALSE(missed.MetAtResume(tally));
    CHECK_FALSE(missed.MetAtSegmentEnd(tally, check));

    // Off a check point a resumed run does not stop for its target (an uninterrupted run would
    // not have checked there).
    const mc::Tally off = mc::Simulate(config.simulation, 0, check - 4096, 1);
    config.stop.target_rel_error = 1e9;
    const McStopCheck generous(config, Clock::now());
    CHECK_FALSE(generous.MetAtResume(off));
    CHECK(generous.MetAtSegmentEnd(off, check - 4096));
}
