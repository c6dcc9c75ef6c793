// `sssval bench speed-error` end to end on one cheap medium: the JSON has every row with a
// cost and an error, and the Monte Carlo convergence runs follow 1/sqrt(N); bad options exit 2.
// (Timings are recorded, never asserted: speed goals live in benchmarks, not tests.)
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "compare/pairing.h"
#include "compare/speed_error.h"
#include "tests/cli/cli_run.h"

using sssval::test::ReadWhole;
using sssval::test::RunSssval;
using sssval::test::ScratchDir;

TEST_CASE("bench speed-error reports cost, error and the MC convergence", "[bench]") {
    ScratchDir scratch("bench");
    const auto r = RunSssval(scratch, {"bench", "speed-error", "--material", "skin1:R", "--models",
                                       "dipole,bd", "--photons", "32768", "--mc-min-photons",
                                       "4096", "--mc-steps", "3", "--out", "out", "--quiet"});
    INFO(r.out << r.err);
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(ReadWhole(scratch / "out/speed_error.json"));
    const std::vector<const sssval::ModelInfo*> models = {sssval::FindModel("dipole"),
                                                          sssval::FindModel("bd")};
    REQUIRE(j["rows"].size() == sssval::MakePairings(models).size());  // every report row
    for (const auto& row : j["rows"]) {
        CHECK(row["mean_ns_per_eval"].get<double>() > 0);
        CHECK(row["worst_error"].is_number());
    }
    const auto& points = j["mc"]["points"];
    REQUIRE(points.size() == 3);
    CHECK(points[0]["photons"] == 4096);
    CHECK(points[2]["photons"] == 16384);
    // Seeded, hence deterministic; the relative standard error of a total over N photons goes
    // as N^-1/2, and its own estimate is good to a few percent at N >= 4096, so the fitted
    // exponent lies well within 0.5 +- 0.1.
    CHECK(j["mc"]["total_fit"]["free_exponent"].get<double>() == Approx(0.5).margin(0.1));
    CHECK(j["mc"]["photons_for_target_total"].get<double>() > 0);
    for (const char* png : {"pareto.png", "mc_error_vs_photons.png", "mc_error_vs_time.png"})
        CHECK(std::filesystem::exists(scratch.dir / "out" / png));
    CHECK_THAT(r.out, Catch::Contains("Pareto front"));
}

TEST_CASE("FitPowerLaw recovers an exact power law", "[bench]") {
    const std::vector<double> n = {1e3, 4e3, 1.6e4};
    std::vector<double> err;
    for (double x : n) err.push_back(2.0 * std::pow(x, -0.5));
    const auto free = sssval::FitPowerLaw(n, err, false);
    CHECK(free.p == Approx(0.5).epsilon(1e-12));  // exact data: rounding only
    CHECK(free.c == Approx(2.0).epsilon(1e-12));
    CHECK(sssval::FitPowerLaw(n, err, true).c == Approx(2.0).epsilon(1e-12));
}

TEST_CASE("bench rejects bad options with exit status 2", "[bench]") {
    ScratchDir scratch("bench-bad");
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--metric", "l3"}, "--metric 'l3'"},
        {{"--mc-steps", "1"}, "--mc-steps"},
        {{"--target-error", "2"}, "--target-error"},
        {{"--material", "skin9"}, "skin9"},
    };
    for (const auto& [extra, expected] : cases) {
        std::vector<std::string> args = {"bench", "speed-error", "--out", "out", "--quiet"};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = RunSssval(scratch, args);
        INFO(r.err);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Catch::Contains(expected));
    }
    const auto none = RunSssval(scratch, {"bench"});
    CHECK(none.status == 2);
}
