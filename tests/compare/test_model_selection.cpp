// --model auto: the cheapest row whose validated (bracketing worst-case) error is <= E.
#include <catch2/catch.hpp>
#include <string>

#include "compare/model_selection.h"
#include "compare/pairing.h"

using sssval::ErrorTable;
using sssval::ModelNames;
using sssval::OpticalParams;
using sssval::SelectionRequest;

namespace {

// Two rows compared against the MC total: a cheap one with errors 0.08 / 0.12 and an
// expensive one with 0.01 / 0.03 at albedo 0.9 / 0.99 (synthetic numbers: the test is about
// the selection rule, not about the models).
const char* const kTable = R"({
  "_provenance": {"generated_by": "hand-written for the test"},
  "range_mfp": [0.1, 20],
  "cases": [
    {"albedo": 0.9, "g": 0, "eta": 1.3, "thickness_mfp": "inf", "photons": 1000, "seed": 1,
     "rows": {
       "dipole@total": {"tally": "total", "ns_per_eval": 10, "precompute_us": 0.1,
                        "metrics": {"l1": 0.08, "far_l1": 0.5}},
       "bd+ss": {"tally": "total", "ns_per_eval": 100, "precompute_us": 1,
                 "metrics": {"l1": 0.01, "far_l1": 0.02}},
       "bd": {"tally": "multiple", "ns_per_eval": 40, "precompute_us": 1,
              "metrics": {"l1": 0.001}}}},
    {"albedo": 0.99, "g": 0, "eta": 1.3, "thickness_mfp": "inf", "photons": 1000, "seed": 1,
     "rows": {
       "dipole@total": {"tally": "total", "ns_per_eval": 12, "precompute_us": 0.1,
                        "metrics": {"l1": 0.12, "far_l1": 0.6}},
       "bd+ss": {"tally": "total", "ns_per_eval": 90, "precompute_us": 1,
                 "metrics": {"l1": 0.03, "far_l1": 0.04}},
       "bd": {"tally": "multiple", "ns_per_eval": 40, "precompute_us": 1,
              "metrics": {"l1": 0.002}}}}
  ]
})";

// albedo 0.95, between the two grid points; g = 0, eta = 1.3, semi-infinite.
OpticalParams Medium(double albedo = 0.95) {
    OpticalParams p;
    p.sigma_s = albedo * 2.0;
    p.sigma_a = (1 - albedo) * 2.0;  // sigma_t = 2 / mm: the table is in mfp units
    p.eta = 1.3;
    return p;
}

SelectionRequest Request(double max_error) {
    SelectionRequest r;
    r.max_error = max_error;
    return r;
}

}  // namespace

TEST_CASE("model auto picks the cheaper row when both qualify", "[auto]") {
    const ErrorTable table = sssval::ParseErrorTable(kTable, "table.json");
    const auto s = sssval::SelectModel(table, Medium(), Request(0.2));
    REQUIRE(s.validated_region);
    REQUIRE(s.chosen.has_value());
    CHECK(s.chosen->row == "dipole@total");
    CHECK(*s.chosen->worst_error == 0.12);  // worst of the two bracketing cases
    CHECK(s.chosen->ns_per_eval == 12);     // worst cost of the two
    CHECK(s.evidence.size() == 2);
    CHECK(ModelNames(s.ChosenModels()) == std::vector<std::string>{"dipole"});
}

TEST_CASE("model auto picks the more accurate row when only it qualifies", "[auto]") {
    const ErrorTable table = sssval::ParseErrorTable(kTable, "table.json");
    const auto s = sssval::SelectModel(table, Medium(), Request(0.05));
    REQUIRE(s.chosen.has_value());
    CHECK(s.chosen->row == "bd+ss");
    CHECK(*s.chosen->worst_error == 0.03);
    CHECK(ModelNames(s.ChosenModels()) == std::vector<std::string>{"bd", "ss-exact"});
    const std::string text = s.Describe();
    CHECK_THAT(text, Catch::Contains("chosen: bd+ss"));
    CHECK_THAT(text, Catch::Contains("rejected: dipole@total (l1 0.12 > 0.05"));
    CHECK_THAT(text, Catch::Contains("albedo=0.99"));

    // A bound between the two corner errors of the cheap row: the worse corner decides.
    CHECK(sssval::SelectModel(table, Medium(), Request(0.1)).chosen->row == "bd+ss");
    // At a grid point only that case counts: albedo 0.9 has dipole@total l1 = 0.08 <= 0.1.
    CHECK(sssval::SelectModel(table, Medium(0.9), Request(0.1)).chosen->row == "dipole@total");
}

TEST_CASE("model auto says when nothing qualifies and names the closest", "[auto]") {
    const ErrorTable table = sssval::ParseErrorTable(kTable, "table.json");
    const auto s = sssval::SelectModel(table, Medium(), Request(0.001));
    CHECK_FALSE(s.chosen.has_value());
    REQUIRE(s.closest.has_value());
    CHECK(s.closest->row == "bd+ss");
    CHECK_THAT(s.Describe(), Catch::Contains("no model qualifies; closest: bd+ss"));

    // Another metric and the multiple-scattering rows change the answer.
    SelectionRequest far = Request(0.05);
    far.metric = "far_l1";
    CHECK(sssval::SelectModel(table, Medium(), far).chosen->row == "bd+ss");
    SelectionRequest multiple = Request(0.005);
    multiple.light = "multiple";
    CHECK(sssval::SelectModel(table, Medium(), multiple).chosen->row == "bd");
}

TEST_CASE("model auto does not extrapolate outside the sweep grid", "[auto]") {
    const ErrorTable table = sssval::ParseErrorTable(kTable, "table.json");
    const auto low = sssval::SelectModel(table, Medium(0.5), Request(1.0));
    CHECK_FALSE(low.validated_region);
    CHECK_FALSE(low.chosen.has_value());
    CHECK_THAT(low.Describe(), Catch::Contains("albedo = 0.5 is outside the sweep grid"));
    OpticalParams slab = Medium();
    slab.thickness = 3.0;
    CHECK_FALSE(sssval::SelectModel(table, slab, Request(1.0)).validated_region);
    OpticalParams other_eta = Medium();
    other_eta.eta = 1.4;
    CHECK_FALSE(sssval::SelectModel(table, other_eta, Request(1.0)).chosen.has_value());
    CHECK_THROWS_WITH(sssval::SelectModel(table, Medium(),
                                          [] {
                                              SelectionRequest r;
                                              r.metric = "l7";
                                              return r;
                                          }()),
                      Catch::Contains("l7"));
}

TEST_CASE("An error table round-trips through JSON and bad tables name key and line", "[auto]") {
    const ErrorTable table = sssval::ParseErrorTable(kTable, "table.json");
    const ErrorTable again =
        sssval::ParseErrorTable(sssval::ErrorTableToJson(table).dump(2), "again.json");
    REQUIRE(again.cases.size() == 2);
    CHECK(again.cases[1].rows.at("bd+ss").metrics.at("far_l1") == 0.04);
    CHECK(again.cases[1].rows.at("dipole@total").ns_per_eval == 12);
    CHECK(std::isinf(again.cases[0].thickness_mfp));

    std::string bad = kTable;
    bad.replace(bad.find("\"l1\": 0.01"), 10, "\"l1\": -0.01");
    CHECK_THROWS_WITH(sssval::ParseErrorTable(bad, "t.json"),
                      Catch::Contains("t.json:10: key 'cases[0].rows.bd+ss.metrics.l1'"));
    bad = kTable;
    bad.replace(bad.find("\"bd\": {"), 7, "\"bdz\": {");
    CHECK_THROWS_WITH(sssval::ParseErrorTable(bad, "t.json"),
                      Catch::Contains("t.json:11: key 'cases[0].rows.bdz'") &&
                          Catch::Contains("unknown model row"));
}
