// --model auto: the cheapest row whose validated (bracketing worst-case) error is <= E.
#include <catch2/catch.hpp>
#include <cstdio>
#include <optional>
#include <set>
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
OpticalParams TestMedium(double albedo = 0.95) {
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
    const auto s = sssval::SelectModel(table, TestMedium(), Request(0.2));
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
    const auto s = sssval::SelectModel(table, TestMedium(), Request(0.05));
    REQUIRE(s.chosen.has_value());
    CHECK(s.chosen->row == "bd+ss");
    CHECK(*s.chosen->worst_error == 0.03);
    CHECK(ModelNames(s.ChosenModels()) == std::vector<std::string>{"bd", "ss-exact"});
    const std::string text = s.Describe();
    CHECK_THAT(text, Catch::Contains("chosen: bd+ss"));
    CHECK_THAT(text, Catch::Contains("rejected: dipole@total (l1 0.12 > 0.05"));
    CHECK_THAT(text, Catch::Contains("albedo=0.99"));

    // A bound between the two corner errors of the cheap row: the worse corner decides.
    CHECK(sssval::SelectModel(table, TestMedium(), Request(0.1)).chosen->row == "bd+ss");
    // At a grid point only that case counts: albedo 0.9 has dipole@total l1 = 0.08 <= 0.1.
    CHECK(sssval::SelectModel(table, TestMedium(0.9), Request(0.1)).chosen->row == "dipole@total");
}

TEST_CASE("model auto says when nothing qualifies and names the closest", "[auto]") {
    const ErrorTable table = sssval::ParseErrorTable(kTable, "table.json");
    const auto s = sssval::SelectModel(table, TestMedium(), Request(0.001));
    CHECK_FALSE(s.chosen.has_value());
    REQUIRE(s.closest.has_value());
    CHECK(s.closest->row == "bd+ss");
    CHECK_THAT(s.Describe(), Catch::Contains("no model qualifies; closest: bd+ss"));

    // Another metric and the multiple-scattering rows change the answer.
    SelectionRequest far = Request(0.05);
    far.metric = "far_l1";
    CHECK(sssval::SelectModel(table, TestMedium(), far).chosen->row == "bd+ss");
    SelectionRequest multiple = Request(0.005);
    multiple.light = "multiple";
    CHECK(sssval::SelectModel(table, TestMedium(), multiple).chosen->row == "bd");
}

TEST_CASE("model auto does not extrapolate outside the sweep grid", "[auto]") {
    const ErrorTable table = sssval::ParseErrorTable(kTable, "table.json");
    const auto low = sssval::SelectModel(table, TestMedium(0.5), Request(1.0));
    CHECK_FALSE(low.validated_region);
    CHECK_FALSE(low.chosen.has_value());
    CHECK_THAT(low.Describe(), Catch::Contains("albedo = 0.5 is outside the sweep grid"));
    OpticalParams slab = TestMedium();
    slab.thickness = 3.0;
    CHECK_FALSE(sssval::SelectModel(table, slab, Request(1.0)).validated_region);
    OpticalParams other_eta = TestMedium();
    other_eta.eta = 1.4;
    CHECK_FALSE(sssval::SelectModel(table, other_eta, Request(1.0)).chosen.has_value());
    CHECK_THROWS_WITH(sssval::SelectModel(table, TestMedium(),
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

namespace {

// Slab cases at 1 and 2 mfp (and the half-space) for albedo 0.9 and 0.99: the semi-infinite
// better dipole measures best on the thin slab (synthetic numbers, chosen so that a selection
// by error alone would take it), qd and the multipole handle a slab. Multiple-scattering rows.
std::string SlabCase(double albedo, const char* thickness, double bd, double qd, double mp) {
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  R"({"albedo": %g, "g": 0, "eta": 1.3, "thickness_mfp": %s, "photons": 1000,
      "seed": 1, "rows": {
       "bd": {"tally": "multiple", "ns_per_eval": 40, "precompute_us": 1, "metrics": {"l1": %g}},
       "qd": {"tally": "multiple", "ns_per_eval": 900, "precompute_us": 50, "metrics": {"l1": %g}},
       "multipole": {"tally": "multiple", "ns_per_eval": 300, "precompute_us": 5,
                     "metrics": {"l1": %g}}}})",
                  albedo, thickness, bd, qd, mp);
    return buf;
}

std::string SlabTable() {
    std::string cases;
    for (double a : {0.9, 0.99}) {
        for (const char* d : {"1", "2", "\"inf\""}) {
            const bool inf = d[0] == '"';
            // bd: 0.01 everywhere; qd: 0.04 on slabs; multipole: 0.2 on the 1-mfp slab, 0.03 on
            // the 2-mfp one; on the half-space all three are good.
            const double mp = inf ? 0.02 : (d[0] == '1' ? 0.2 : 0.03);
            cases += (cases.empty() ? "" : ",\n") + SlabCase(a, d, 0.01, inf ? 0.02 : 0.04, mp);
        }
    }
    return R"({"_provenance": {"generated_by": "hand-written for the test"},
  "range_mfp": [0.1, 20], "cases": [)" +
           cases + "]}";
}

}  // namespace

TEST_CASE("model auto on a slab takes a slab model, by thickness, and explains a refusal",
          "[auto]") {
    const ErrorTable table = sssval::ParseErrorTable(SlabTable(), "slabs.json");
    SelectionRequest request = Request(0.05);
    request.light = "multiple";
    OpticalParams slab = TestMedium();  // albedo 0.95, sigma_t = 2 /mm
    slab.thickness = 0.75;              // 1.5 mfp: between the 1- and 2-mfp cases
    auto s = sssval::SelectModel(table, slab, request);
    REQUIRE(s.validated_region);
    CHECK(s.evidence.size() == 4);
    REQUIRE(s.chosen.has_value());
    // bd has the smallest error (0.01) and is the cheapest, but is semi-infinite only; the
    // multipole's 0.2 at 1 mfp rules it out; qd is the cheapest slab row that qualifies.
    CHECK(s.chosen->row == "qd");
    CHECK(*s.chosen->worst_error == 0.04);
    CHECK_THAT(s.Describe(),
               Catch::Contains("not for a slab (semi-infinite models): dipole, bd, pbd"));
    CHECK_THAT(s.Describe(), Catch::Contains("rejected: multipole (l1 0.2 > 0.05"));
    CHECK_THAT(s.Describe(), Catch::Contains("d=1.5 mfp"));

    // At 2 mfp only that case counts: the multipole (0.03, cheaper than qd) qualifies.
    slab.thickness = 1.0;
    CHECK(sssval::SelectModel(table, slab, request).chosen->row == "multipole");

    // The half-space at the same albedo: bd, the cheapest, is allowed again.
    CHECK(sssval::SelectModel(table, TestMedium(), request).chosen->row == "bd");

    // A bound no slab row meets: refused, with the closest slab row named.
    slab.thickness = 0.75;
    request.max_error = 0.035;
    s = sssval::SelectModel(table, slab, request);
    CHECK_FALSE(s.chosen.has_value());
    REQUIRE(s.closest.has_value());
    CHECK(s.closest->row == "qd");
    CHECK_THAT(s.Describe(),
               Catch::Contains("no model qualifies; closest: qd (worst l1 0.04 > 0.035"));

    // Thicker than the thickest slab: bracketed by 2 mfp and the half-space, the worse decides.
    slab.thickness = 5.0;  // 10 mfp
    request.max_error = 0.05;
    s = sssval::SelectModel(table, slab, request);
    REQUIRE(s.chosen.has_value());
    CHECK(s.chosen->row == "multipole");
    CHECK(*s.chosen->worst_error == 0.03);
}

// ---- Oblique incidence (issue 26) ----------------------------------------------------------

namespace {

// Two semi-infinite cases of one medium (albedo 0.9, g 0, eta 1.3), at 0 and 60 degrees: the
// cheap dipole row is good at normal incidence and bad at 60 degrees, the expensive dirpole the
// other way round (synthetic numbers: the test is about the bracketing by angle).
std::string AngleCase(double albedo, double deg, double dipole, double dirpole) {
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  R"({"albedo": %g, "g": 0, "eta": 1.3, "thickness_mfp": "inf", %s"photons": 1000,
      "seed": 1, "rows": {
       "dipole@total": {"tally": "total", "ns_per_eval": 10, "precompute_us": 1,
                        "metrics": {"l1": %g}},
       "dirpole": {"tally": "total", "ns_per_eval": 500, "precompute_us": 1,
                   "metrics": {"l1": %g}}}})",
                  albedo,
                  deg == 0 ? "" : ("\"incidence_deg\": " + std::to_string(deg) + ", ").c_str(),
                  dipole, dirpole);
    return buf;
}

std::string AngleTable() {
    std::string cases;
    for (double a : {0.9, 0.99}) {
        cases += (cases.empty() ? "" : ",\n") + AngleCase(a, 0, 0.05, 0.4);
        cases += ",\n" + AngleCase(a, 60, 0.5, 0.1);
    }
    return R"({"_provenance": {"generated_by": "hand-written for the test"},
  "range_mfp": [0.1, 20], "cases": [)" +
           cases + "]}";
}

SelectionRequest AtAngle(double max_error, double deg) {
    SelectionRequest r = Request(max_error);
    r.incidence_deg = deg;
    return r;
}

}  // namespace

TEST_CASE("model auto chooses by the incidence angle, bracketing it like the other coordinates",
          "[auto]") {
    const ErrorTable table = sssval::ParseErrorTable(AngleTable(), "angles.json");
    // Normal incidence: the cheap row qualifies (l1 0.05 at both albedos).
    const auto normal = sssval::SelectModel(table, TestMedium(), AtAngle(0.2, 0));
    REQUIRE(normal.chosen.has_value());
    CHECK(normal.chosen->row == "dipole@total");
    CHECK(normal.evidence.size() == 2);
    // 60 degrees: only dirpole qualifies; the evidence names the oblique cases.
    const auto oblique = sssval::SelectModel(table, TestMedium(), AtAngle(0.2, 60));
    REQUIRE(oblique.chosen.has_value());
    CHECK(oblique.chosen->row == "dirpole");
    CHECK(*oblique.chosen->worst_error == 0.1);
    REQUIRE(oblique.evidence.size() == 2);
    CHECK_THAT(oblique.evidence[0], Catch::Contains("theta_i=60 deg"));
    CHECK_THAT(oblique.Describe(), Catch::Contains("theta_i=60 deg") &&
                                       Catch::Contains("rejected: dipole@total (l1 0.5 > 0.2"));
    // 30 degrees lies between: the worst of both angles, so neither row qualifies at 0.2, and
    // the refusal names the closest row with its worst error.
    const auto between = sssval::SelectModel(table, TestMedium(), AtAngle(0.2, 30));
    CHECK(between.validated_region);
    CHECK(between.evidence.size() == 4);
    CHECK_FALSE(between.chosen.has_value());
    REQUIRE(between.closest.has_value());
    CHECK(between.closest->row == "dirpole");
    CHECK(*between.closest->worst_error == 0.4);
    CHECK_THAT(between.Describe(), Catch::Contains("no model qualifies; closest: dirpole"));
    // Beyond the table's largest angle: not validated, saying so.
    const auto grazing = sssval::SelectModel(table, TestMedium(), AtAngle(1.0, 75));
    CHECK_FALSE(grazing.validated_region);
    CHECK_FALSE(grazing.chosen.has_value());
    CHECK_THAT(grazing.region_note, Catch::Contains("incidence angle (deg) = 75 is outside"));
    // An angle outside [0, 90) is refused as a bad parameter.
    CHECK_THROWS_AS(sssval::SelectModel(table, TestMedium(), AtAngle(0.2, 90)), sssval::BadInput);
    CHECK_THROWS_AS(sssval::SelectModel(table, TestMedium(), AtAngle(0.2, -1)), sssval::BadInput);
}

TEST_CASE("model auto: an oblique part on a coarser grid brackets on its own cases", "[auto]") {
    // Normal incidence at albedo 0.9 and 0.99, 60 degrees at 0.9 only: a medium at 0.95 is
    // validated at 0 degrees and not at 60 (no oblique case brackets it).
    std::string cases = AngleCase(0.9, 0, 0.05, 0.4) + ",\n" + AngleCase(0.99, 0, 0.05, 0.4) +
                        ",\n" + AngleCase(0.9, 60, 0.5, 0.1);
    const ErrorTable table = sssval::ParseErrorTable(
        R"({"range_mfp": [0.1, 20], "cases": [)" + cases + "]}", "coarse.json");
    CHECK(sssval::SelectModel(table, TestMedium(), AtAngle(0.2, 0)).validated_region);
    const auto oblique = sssval::SelectModel(table, TestMedium(), AtAngle(0.2, 60));
    CHECK_FALSE(oblique.validated_region);
    CHECK_THAT(oblique.region_note, Catch::Contains("albedo = 0.95 is outside") &&
                                        Catch::Contains("of the cases at theta_i = 60 deg"));
    // At albedo 0.9 itself it is.
    const auto at_grid = sssval::SelectModel(table, TestMedium(0.9), AtAngle(0.2, 60));
    REQUIRE(at_grid.chosen.has_value());
    CHECK(at_grid.chosen->row == "dirpole");
}

TEST_CASE("the error table reader refuses a malformed incidence angle, naming file and key",
          "[auto]") {
    const std::string good = AngleTable();
    // Round trip: the angle is kept, and written only for oblique cases.
    const ErrorTable table = sssval::ParseErrorTable(good, "angles.json");
    REQUIRE(table.cases.size() == 4);
    CHECK(table.cases[0].incidence_deg == 0);
    CHECK(table.cases[1].incidence_deg == 60);
    const nlohmann::json json = sssval::ErrorTableToJson(table);
    CHECK_FALSE(json["cases"][0].contains("incidence_deg"));
    CHECK(json["cases"][1]["incidence_deg"] == 60);
    CHECK(sssval::ParseErrorTable(json.dump(1), "again.json").cases[1].incidence_deg == 60);

    const std::string at = "\"incidence_deg\": " + std::to_string(60.0);
    for (const std::string value : {"90", "-5", "\"sixty\"", "null"}) {
        std::string bad = good;
        bad.replace(bad.find(at), at.size(), "\"incidence_deg\": " + value);
        CAPTURE(value);
        CHECK_THROWS_AS(sssval::ParseErrorTable(bad, "t.json"), sssval::BadInput);
        CHECK_THROWS_WITH(
            sssval::ParseErrorTable(bad, "t.json"),
            Catch::Contains("t.json:") && Catch::Contains("key 'cases[1].incidence_deg'"));
    }
}

// The shipped table (data/model_errors.json): a medium whose cheapest qualifying row at 60
// degrees differs from the one at normal incidence, found in the table itself (not named
// here), and auto's choice at each angle equals the table's own argmin: the cheapest row of
// the requested light whose l1 at that grid point is <= E.
TEST_CASE("model auto with the shipped table picks by angle the table's argmin", "[auto]") {
    const ErrorTable table =
        sssval::LoadErrorTable(std::string(SSSVAL_SOURCE_DIR) + "/data/model_errors.json");
    // The table's own answer at one grid case: the cheapest rows (all of them, should two
    // cost the same) of the requested light with l1 <= E; empty when none qualifies.
    auto argmin = [](const sssval::ErrorTableCase& c, const std::string& light, double e) {
        std::set<std::string> best;
        double cost = 0.0;
        for (const auto& [id, row] : c.rows) {
            const auto l1 = row.metrics.find("l1");
            if (row.tally != light || l1 == row.metrics.end() || l1->second > e) continue;
            if (best.empty() || row.ns_per_eval < cost) {
                best = {id};
                cost = row.ns_per_eval;
            } else if (row.ns_per_eval == cost) {
                best.insert(id);
            }
        }
        return best;
    };
    struct Found {
        const sssval::ErrorTableCase* normal = nullptr;
        const sssval::ErrorTableCase* oblique = nullptr;
        std::string light;
        double max_error = 0.0;
    };
    std::optional<Found> found;
    for (const sssval::ErrorTableCase& o : table.cases) {
        if (o.incidence_deg != 60 || found) continue;
        for (const sssval::ErrorTableCase& n : table.cases) {
            if (n.incidence_deg != 0 || n.albedo != o.albedo || n.g != o.g || n.eta != o.eta ||
                n.thickness_mfp != o.thickness_mfp)
                continue;
            // Every error value of either case is a threshold at which a choice can change.
            for (const std::string light : {"total", "multiple"})
                for (const sssval::ErrorTableCase* c : {&n, &o})
                    for (const auto& [id, row] : c->rows) {
                        const auto l1 = row.metrics.find("l1");
                        if (found || l1 == row.metrics.end()) continue;
                        const std::set<std::string> a = argmin(n, light, l1->second);
                        const std::set<std::string> b = argmin(o, light, l1->second);
                        if (a.size() == 1 && b.size() == 1 && a != b)
                            found = Found{&n, &o, light, l1->second};
                    }
        }
    }
    REQUIRE(found.has_value());  // the table has oblique cases where the best row changes
    OpticalParams medium;
    medium.sigma_s = found->oblique->albedo * 3.0;  // sigma_t = 3 / mm: the table is in mfp
    medium.sigma_a = (1 - found->oblique->albedo) * 3.0;
    medium.g = found->oblique->g;
    medium.eta = found->oblique->eta;
    SelectionRequest request = Request(found->max_error);
    request.light = found->light;
    CAPTURE(found->oblique->albedo, found->oblique->g, found->oblique->eta, found->light,
            found->max_error);
    const auto normal = sssval::SelectModel(table, medium, request);
    request.incidence_deg = 60;
    const auto oblique = sssval::SelectModel(table, medium, request);
    REQUIRE(normal.chosen.has_value());
    REQUIRE(oblique.chosen.has_value());
    CHECK(argmin(*found->normal, found->light, found->max_error).count(normal.chosen->row) == 1);
    CHECK(argmin(*found->oblique, found->light, found->max_error).count(oblique.chosen->row) == 1);
    CHECK(normal.chosen->row != oblique.chosen->row);
    // One evidence case each (the medium is on the grid), the right one.
    REQUIRE(oblique.evidence.size() == 1);
    CHECK_THAT(oblique.evidence[0], Catch::Contains("theta_i=60 deg"));
    // No row meets E = 0 at 60 degrees: nothing is chosen, and the closest row is named.
    request.max_error = 0.0;
    const auto none = sssval::SelectModel(table, medium, request);
    CHECK_FALSE(none.chosen.has_value());
    REQUIRE(none.closest.has_value());
    CHECK_THAT(none.Describe(),
               Catch::Contains("no model qualifies; closest: " + none.closest->row));
}
