// `sssval sweep` end to end: the CSV has one row per case and report row, the results do not
// depend on the number of comparison threads, the plots and the --model auto error table are
// written and read back, and bad grids exit 2 naming the option.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "compare/model_selection.h"
#include "compare/pairing.h"
#include "tests/cli/cli_run.h"

using sssval::test::LineCount;
using sssval::test::ReadWhole;
using sssval::test::RunSssval;
using sssval::test::ScratchDir;

namespace {

// Data lines of a CSV (no "#" provenance), without the cost columns, which are timings.
std::vector<std::string> DataRowsWithoutCost(const std::string& csv) {
    std::vector<std::string> rows;
    std::istringstream in(csv);
    std::string line;
    std::vector<std::size_t> drop;
    bool header = true;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> cells;
        std::stringstream cells_in(line);
        std::string cell;
        while (std::getline(cells_in, cell, ',')) cells.push_back(cell);
        if (header) {
            for (std::size_t i = 0; i < cells.size(); ++i)
                if (cells[i] == "ns_per_eval" || cells[i] == "precompute_us") drop.push_back(i);
            header = false;
        }
        std::string kept;
        for (std::size_t i = 0; i < cells.size(); ++i)
            if (std::find(drop.begin(), drop.end(), i) == drop.end()) kept += cells[i] + ",";
        rows.push_back(kept);
    }
    return rows;
}

const std::vector<std::string> kSmallSweep = {"sweep",     "--albedo",    "0.9,0.99", "--models",
                                              "dipole,bd", "--photons",   "4096",     "--bins",
                                              "30",        "--cache-dir", "cache",    "--quiet"};

}  // namespace

TEST_CASE("sweep writes one CSV row per case and row, independent of --jobs", "[sweep]") {
    ScratchDir scratch("sweep");
    std::vector<std::string> args = kSmallSweep;
    args.insert(args.end(), {"--out", "two", "--jobs", "2", "--error-table", "two/errors.json"});
    const auto r2 = RunSssval(scratch, args);
    INFO(r2.out << r2.err);
    REQUIRE(r2.status == 0);
    const auto rows = DataRowsWithoutCost(ReadWhole(scratch / "two/sweep.csv"));
    // Header + 2 albedos x the report rows of dipole and bd (compare/pairing.h), R only.
    const std::vector<const sssval::ModelInfo*> models = {sssval::FindModel("dipole"),
                                                          sssval::FindModel("bd")};
    REQUIRE(rows.size() == 1 + 2 * sssval::MakePairings(models).size());
    CHECK_THAT(rows[0], Catch::StartsWith("case,albedo,g,eta,thickness_mm"));
    CHECK_THAT(ReadWhole(scratch / "two/sweep.csv"), Catch::Contains("# command: sssval sweep"));
    // The recorded command runs as written: a flag appears by its name alone.
    CHECK_THAT(ReadWhole(scratch / "two/sweep.csv"), Catch::Contains(" --quiet"));
    CHECK_THAT(ReadWhole(scratch / "two/sweep.csv"), !Catch::Contains("--quiet true"));

    // Plots: albedo varies, so 4 metrics x 2 MC tallies, for the one combination of the rest.
    int pngs = 0;
    for (const auto& entry : std::filesystem::directory_iterator(scratch.dir / "two"))
        pngs += entry.path().extension() == ".png";
    CHECK(pngs == 8);

    args = kSmallSweep;
    args.insert(args.end(), {"--out", "one", "--jobs", "1", "--no-plots"});
    const auto r1 = RunSssval(scratch, args);
    REQUIRE(r1.status == 0);
    // Same MC (cache hit, bitwise identical) and deterministic models: identical rows.
    CHECK(DataRowsWithoutCost(ReadWhole(scratch / "one/sweep.csv")) == rows);

    // The error table reads back and drives --model auto between its two albedos.
    const sssval::ErrorTable table = sssval::LoadErrorTable(scratch / "two/errors.json");
    REQUIRE(table.cases.size() == 2);
    CHECK(table.cases[0].rows.count("bd+ss") == 1);
    CHECK(table.cases[0].rows.at("bd+ss").ns_per_eval > 0);
    sssval::OpticalParams medium;
    medium.sigma_s = 0.95;
    medium.sigma_a = 0.05;
    medium.eta = 1.3;
    sssval::SelectionRequest loose;
    loose.max_error = 100;  // everything qualifies: the cheapest total-light row is chosen
    const auto s = sssval::SelectModel(table, medium, loose);
    REQUIRE(s.chosen.has_value());
    CHECK(s.evidence.size() == 2);
    for (const auto& c : s.candidates)  // rows not in this sweep have no evidence
        if (c.worst_error) CHECK(c.ns_per_eval >= s.chosen->ns_per_eval);
}

TEST_CASE("sweep rejects bad grids and options with exit status 2", "[sweep]") {
    ScratchDir scratch("sweep-bad");
    struct Bad {
        std::vector<std::string> args;
        std::string expected;
    };
    const Bad cases[] = {
        {{"--albedo", "1.5"}, "--albedo '1.5'"},
        {{"--albedo", "0.5:0.9"}, "FROM:TO:COUNT"},
        {{"--albedo", "0.5:0.9:1"}, "--albedo '1'"},
        {{"--albedo", "0.5,0.5"}, "listed twice"},
        {{"--thickness", "-1"}, "--thickness"},
        {{"--g", "1"}, "--g"},
        {{"--models", "dipol"}, "--models"},
        {{"--photons", "0"}, "--photons"},
        {{"--r-range", "5,1"}, "--r-range"},
        {{"--incidence-angle", "90"}, "--incidence-angle '90'"},
        {{"--incidence-angle", "0,-10"}, "--incidence-angle"},
        {{"--xy-bins", "1"}, "--xy-bins"},
        {{"--xy-half-width-mfp", "0"}, "--xy-half-width-mfp"},
    };
    for (const Bad& bad : cases) {
        std::vector<std::string> args = {"sweep", "--out", "out", "--quiet"};
        args.insert(args.end(), bad.args.begin(), bad.args.end());
        const auto r = RunSssval(scratch, args);
        INFO(bad.args.back() << " -> " << r.err);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Catch::Contains(bad.expected));
        CHECK(LineCount(r.err) == 1);
    }
    CHECK(!std::filesystem::exists(scratch / "results"));  // no MC ran
}

namespace {

// The error table without what a regeneration may change: the timings and the date.
nlohmann::json WithoutTimings(nlohmann::json table) {
    for (auto& c : table["cases"])
        for (auto& [id, row] : c["rows"].items()) {
            row.erase("ns_per_eval");
            row.erase("precompute_us");
        }
    table["_provenance"].erase("date");
    return table;
}

}  // namespace

// Oblique cases (issue 26): the sweep compares each row over the MC's Rd(x, y) map, the rows
// against the multiple light with the multiply scattered map, and leaves out the M+ss rows;
// the table carries the angle; the same seed gives the same table but for the timings; and
// the dipole@total row's L1 is the one `sssval compare` computes from the same MC run.
TEST_CASE("sweep at oblique incidence: like-for-like rows over the Rd(x, y) map, deterministic",
          "[sweep]") {
    ScratchDir scratch("sweep-oblique");
    auto args = [](const std::string& out) {
        return std::vector<std::string>{"sweep",
                                        "--albedo",
                                        "0.9",
                                        "--incidence-angle",
                                        "60",
                                        "--models",
                                        "dipole,burley",
                                        "--photons",
                                        "20000",
                                        "--bins",
                                        "30",
                                        "--xy-bins",
                                        "12",
                                        "--no-cache",
                                        "--no-plots",
                                        "--quiet",
                                        "--out",
                                        out,
                                        "--error-table",
                                        out + "/errors.json"};
    };
    const auto a = RunSssval(scratch, args("a"));
    INFO(a.out << a.err);
    REQUIRE(a.status == 0);
    const sssval::ErrorTable table = sssval::LoadErrorTable(scratch / "a/errors.json");
    REQUIRE(table.cases.size() == 1);
    const sssval::ErrorTableCase& c = table.cases[0];
    CHECK(c.incidence_deg == 60);
    // dipole against the multiply scattered map, dipole@total and burley against the whole
    // map; no M+ss row (no oblique single-scattering model).
    std::vector<std::string> ids;
    for (const auto& [id, row] : c.rows) ids.push_back(id);
    CHECK(ids == std::vector<std::string>{"burley", "dipole", "dipole@total"});
    CHECK(c.rows.at("dipole").tally == "multiple");
    CHECK(c.rows.at("dipole@total").tally == "total");
    for (const auto& [id, row] : c.rows) {
        CAPTURE(id);
        for (const char* key : {"l1", "near_l1", "mid_l1", "far_l1", "total_rel_error"})
            CHECK(row.metrics.count(key) == 1);
        CHECK(row.metrics.count("l2") == 0);  // not defined over the map
    }
    // The same model's cells against less light (the multiple part): a larger total error.
    CHECK(c.rows.at("dipole").metrics.at("total_rel_error") !=
          c.rows.at("dipole@total").metrics.at("total_rel_error"));
    const std::string csv = ReadWhole(scratch / "a/sweep.csv");
    CHECK_THAT(csv, Catch::Contains(",incidence_deg,") && Catch::Contains(",Rxy,"));

    // Same seed, a fresh MC: the same table but for the timings and the date.
    const auto b = RunSssval(scratch, args("b"));
    REQUIRE(b.status == 0);
    const auto read = [&](const std::string& path) {
        return WithoutTimings(nlohmann::json::parse(ReadWhole(scratch / path)));
    };
    CHECK(read("a/errors.json")["cases"] == read("b/errors.json")["cases"]);

    // The MC run the sweep kept (--no-cache: under a/mc) through `sssval compare`: like for
    // like as the sweep pairs them, its oblique rows dipole (against the multiply scattered
    // map) and dipole@total (against the whole map) have the table's l1 of the same rows.
    std::string run;
    for (const auto& entry : std::filesystem::directory_iterator(scratch.dir / "a/mc"))
        run = entry.path().string();
    REQUIRE(!run.empty());
    const auto cmp = RunSssval(scratch, {"compare", "--mc", run, "--models", "dipole", "--out",
                                         "cmp", "--no-plots", "--quiet"});
    INFO(cmp.err);
    REQUIRE(cmp.status == 0);
    const std::string md = ReadWhole(scratch / "cmp/oblique.md");
    for (const char* row : {"dipole", "dipole@total"}) {
        char l1[64];
        std::snprintf(l1, sizeof l1, "%.3g%%", 100 * c.rows.at(row).metrics.at("l1"));
        const std::string light = std::string(row) == "dipole" ? "multiple" : "total";
        CAPTURE(md, row, l1);
        // | row | MC light | dir | total err | L1 |
        const std::size_t at = md.find(std::string("| ") + row + " | " + light + " | no | ");
        REQUIRE(at != std::string::npos);
        const std::string line = md.substr(at, md.find('\n', at) - at);
        CHECK_THAT(line, Catch::Contains(std::string("% | ") + l1 + " |"));
    }
}
