// Estimator and boundary modes agree (issue 3, test f); results are bitwise identical for 1, 2
// and 3 threads, for any split of the photon range merged back, through a JSON checkpoint
// round trip, and after an early stop resumed where it stopped.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "mc/results.h"
#include "mc/simulation.h"
#include "tests/support/tolerances.h"

using namespace sssval::mc;

namespace {

SimulationConfig TurbidSlab() {
    SimulationConfig c;
    c.stack.layers = {Layer{0.1, 4.0, 0.5, 1.4, 1.0}};
    c.stack.n_below = 1.2;
    c.tallies.radial = {3.0, 12};
    c.tallies.angle_bins = 3;
    c.seed = 2718;
    return c;
}

}  // namespace

TEST_CASE("All estimator and boundary modes agree within statistics", "[mc][modes]") {
    std::vector<Results> runs;
    for (Estimator e : {Estimator::kWeighted, Estimator::kAnalog})
        for (BoundaryMode b : {BoundaryMode::kSplit, BoundaryMode::kRandom}) {
            SimulationConfig c = TurbidSlab();
            c.estimator = e;
            c.boundary = b;
            runs.push_back(Summarize(Simulate(c, 0, 60000, 0), c));
        }
    // Comparisons: 6 pairs x (3 totals + 12 Rd bins + 12 T bins); Sidak, family-wise 1e-3.
    const int comparisons = 6 * (3 + 24);
    const double k = sssval::test::SidakSigmaBound(1e-3, comparisons);
    auto agree = [&](const Estimate& a, const Estimate& b) {
        return std::abs(a.mean - b.mean) <= k * std::hypot(a.std_error, b.std_error);
    };
    for (std::size_t i = 0; i < runs.size(); ++i)
        for (std::size_t j = i + 1; j < runs.size(); ++j) {
            INFO("modes " << i << " vs " << j);
            CHECK(agree(runs[i].rd_total, runs[j].rd_total));
            CHECK(agree(runs[i].tt_total, runs[j].tt_total));
            CHECK(agree(runs[i].absorbed, runs[j].absorbed));
            for (std::size_t b = 0; b < runs[i].rd.size(); ++b) {
                CHECK(agree(runs[i].rd[b], runs[j].rd[b]));
                CHECK(agree(runs[i].tt[b], runs[j].tt[b]));
            }
        }
}

TEST_CASE("Tallies are bitwise identical for 1, 2 and 3 threads", "[mc][determinism]") {
    for (BoundaryMode b : {BoundaryMode::kSplit, BoundaryMode::kRandom}) {
        SimulationConfig c = TurbidSlab();
        c.boundary = b;
        const std::uint64_t n = 3 * kChunkPhotons + 17;  // a partial last chunk
        const Tally one = Simulate(c, 0, n, 1);
        CHECK(one.photons() == n);
        CHECK(Simulate(c, 0, n, 2) == one);
        CHECK(Simulate(c, 0, n, 3) == one);
    }
}

TEST_CASE("Split-and-merge and JSON round trips are bitwise identical", "[mc][determinism]") {
    const SimulationConfig c = TurbidSlab();
    const std::uint64_t n = 2 * kChunkPhotons + 1000;
    const Tally whole = Simulate(c, 0, n, 2);
    for (std::uint64_t k : {std::uint64_t{1}, kChunkPhotons, std::uint64_t{5000}}) {
        Tally merged = Simulate(c, 0, k, 1);
        // Through the checkpoint format, as a resumed run would do.
        merged = Tally::FromJson(nlohmann::json::parse(merged.ToJson().dump()));
        merged.Merge(Simulate(c, k, n - k, 2));
        CHECK(merged == whole);
        // The other merge order gives the same bits: integer sums commute.
        Tally reversed = Simulate(c, k, n - k, 1);
        reversed.Merge(Simulate(c, 0, k, 1));
        CHECK(reversed == whole);
    }
    CHECK(Tally::FromJson(whole.ToJson()) == whole);
    // Summaries of identical tallies are identical, so outputs are too.
    CHECK(Summarize(whole, c).rd_total.mean ==
          Summarize(Tally::FromJson(whole.ToJson()), c).rd_total.mean);
}

TEST_CASE("An early stop returns a chunk-aligned prefix that resumes exactly",
          "[mc][determinism]") {
    SimulationConfig c = TurbidSlab();
    c.stack.layers[0].sigma_a = 0.001;  // long photon paths: the run lasts well beyond 0.1 s
    const std::uint64_t n = 4'000'000;
    std::vector<std::uint64_t> reports;
    const Tally partial = Simulate(c, 0, n, 2, [&](std::uint64_t done) {
        reports.push_back(done);
        return false;  // stop at the first report
    });
    REQUIRE(partial.photons() < n);
    CHECK(partial.photons() % kChunkPhotons == 0);
    CHECK(!reports.empty());
    CHECK(reports.back() == partial.photons());  // the final call reports the prefix
    CHECK(partial == Simulate(c, 0, partial.photons(), 1));
    // Resuming the rest would reproduce the uninterrupted run: checked on a short range.
    Tally resumed = partial;
    resumed.Merge(Simulate(c, partial.photons(), 1000, 1));
    Tally direct = Simulate(c, 0, partial.photons() + 1000, 2);
    CHECK(resumed == direct);
}
