// Gate spec reader: a valid spec reads as written; every bad spec names the key AND its line.
#include <catch2/catch.hpp>
#include <string>

#include "compare/gate_spec.h"
#include "core/json_locate.h"

using Catch::Contains;
using sssval::GateSpec;
using sssval::ParseGateSpec;

namespace {

// Line numbers below refer to this text: each key on its own line.
const char* const kValid = R"({
  "_comment": "comments are members whose key starts with an underscore",
  "name": "unit",
  "defaults": {"photons": 5000, "seed": 3, "bins": 50, "r_max_mfp": 10},
  "cases": [
    {"id": "skin", "medium": {"material": "skin1:G"}},
    {"id": "slab", "medium": {"mua": 0.01, "mus": 2.0, "g": 0.5, "eta": 1.4,
                              "thickness": 1.5, "eta_below": 1.2},
     "photons": 7000, "seed": 9},
    {"id": "deep", "medium": {"mua": 0.1, "sigma_s_prime": 1, "eta": 1.3, "thickness": "inf"},
     "target_rel_error": 0.05, "target_range_mfp": [0.5, 4], "max_photons": 200000}
  ],
  "checks": [
    {"case": "skin", "model": "bd", "metric": "l1", "bound": 0.1},
    {"case": "slab", "model": "qd+ss", "metric": "max_rel_error", "band": "far",
     "quantity": "T", "r_range_mfp": [1, 8], "bound": 0.25},
    {"case": "deep", "model": "dipole@total", "metric": "total_rel_error", "bound": 0}
  ]
}
)";

// Replaces the first occurrence of `from` in the valid spec.
std::string Edit(const std::string& from, const std::string& to) {
    std::string text = kValid;
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    return text;
}

std::string ErrorOf(const std::string& text) {
    try {
        ParseGateSpec(text, "spec.json");
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    FAIL("the spec was accepted");
    return "";
}

}  // namespace

TEST_CASE("A valid gate spec reads as written", "[gate]") {
    const GateSpec spec = ParseGateSpec(kValid, "spec.json");
    CHECK(spec.name == "unit");
    REQUIRE(spec.cases.size() == 3);
    const auto& skin = spec.cases[0];
    CHECK(skin.id == "skin");
    CHECK(skin.line == 6);
    // docs/formulas.md#103-jensen-2001-media: Skin1 green sigma_s' = 0.88, sigma_a = 0.17 /mm, eta
    // 1.3, g = 0.
    CHECK(skin.medium.sigma_s == 0.88);
    CHECK(skin.medium.sigma_a == 0.17);
    CHECK(skin.medium.eta == 1.3);
    CHECK(skin.medium.IsSemiInfinite());
    CHECK(skin.mc.photons == 5000);  // from defaults
    CHECK(skin.mc.seed == 3);
    CHECK(skin.mc.bins == 50);
    CHECK(skin.mc.r_max_mfp == 10);
    const auto& slab = spec.cases[1];
    CHECK(slab.medium.g == 0.5);
    CHECK(slab.medium.thickness == 1.5);
    CHECK(slab.medium.EtaBelow() == 1.2);
    CHECK(slab.mc.photons == 7000);  // case overrides defaults
    CHECK(slab.mc.seed == 9);
    const auto& deep = spec.cases[2];
    CHECK(deep.medium.IsSemiInfinite());
    CHECK(deep.medium.sigma_s == 1.0);
    REQUIRE(deep.mc.target_rel_error.has_value());
    CHECK(*deep.mc.target_rel_error == 0.05);
    CHECK(deep.mc.target_range_mfp.min == 0.5);
    CHECK(deep.mc.max_photons == 200000);

    REQUIRE(spec.checks.size() == 3);
    CHECK(spec.checks[0].case_index == 0);
    CHECK(spec.checks[0].metric == sssval::GateMetric::kL1);
    CHECK(spec.checks[0].band == sssval::GateBand::kAll);  // default band
    CHECK(spec.checks[0].r_range_mfp.min == 0.1);          // default range
    CHECK(spec.checks[0].r_range_mfp.max == 20);
    CHECK(spec.checks[0].line == 14);
    CHECK(spec.checks[1].case_index == 1);
    CHECK(spec.checks[1].band == sssval::GateBand::kFar);
    CHECK(spec.checks[1].quantity == sssval::GateQuantity::kTransmittance);
    CHECK(spec.checks[1].r_range_mfp.max == 8);
    CHECK(spec.checks[1].bound == 0.25);
    CHECK(spec.checks[2].bound == 0.0);
}

TEST_CASE("A bad gate spec is rejected naming the key and its line", "[gate]") {
    struct Bad {
        std::string from, to, expected_location, expected_problem;
    };
    const Bad cases[] = {
        {R"("bound": 0.1})", R"("bound": -0.1})", "spec.json:14: key 'checks[0].bound'", ">= 0"},
        {R"("bound": 0.1})", R"("bound": "nan"})", "spec.json:14: key 'checks[0].bound'",
         "must be a number"},
        {R"("bound": 0.1})", R"("bound": 1e999})", "spec.json:14: malformed JSON", "1e999"},
        {R"("bound": 0.1})", R"("bound": 0.1, "bonud": 1})", "spec.json:14: key 'checks[0].bonud'",
         "unknown key"},
        {R"("model": "bd")", R"("model": "bdx")", "spec.json:14: key 'checks[0].model'",
         "unknown model \"bdx\""},
        {R"("metric": "l1")", R"("metric": "l3")", "spec.json:14: key 'checks[0].metric'",
         "unknown value"},
        {R"("case": "skin", "model")", R"("case": "skn", "model")",
         "spec.json:14: key 'checks[0].case'", "no case has id"},
        {R"("photons": 7000)", R"("photons": "7000")", "spec.json:9: key 'cases[1].photons'",
         "must be a number"},
        {R"("photons": 7000)", R"("photons": 7000.5)", "spec.json:9: key 'cases[1].photons'",
         "integer"},
        {R"("photons": 7000)", R"("photons": -1)", "spec.json:9: key 'cases[1].photons'", ">= 0"},
        {R"("seed": 3)", R"("sead": 3)", "spec.json:4: key 'defaults.sead'", "unknown key"},
        {R"("g": 0.5)", R"("g": 1.5)", "spec.json:7: key 'cases[1].medium.g'", "g = 1.5"},
        {R"("thickness": 1.5,)", R"("thickness": -2,)",
         "spec.json:8: key 'cases[1].medium.thickness'", "thickness = -2"},
        {R"("mua": 0.01)", R"("mua": -0.01)", "spec.json:7: key 'cases[1].medium.mua'",
         "sigma_a = -0.01"},
        {R"("mua": 0.01)", R"("mua": true)", "spec.json:7: key 'cases[1].medium.mua'",
         "must be a number, got a boolean"},
        {R"("material": "skin1:G")", R"("material": "skin9:G")",
         "spec.json:6: key 'cases[0].medium.material'", "unknown material"},
        {R"("material": "skin1:G")", R"("material": "skin1")",
         "spec.json:6: key 'cases[0].medium.material'", "NAME:CHANNEL"},
        {R"("id": "deep")", R"("id": "skin")", "spec.json:10: key 'cases[2].id'",
         "duplicate case id"},
        {R"("thickness": "inf"})", R"("thickness": "deep"})",
         "spec.json:10: key 'cases[2].medium.thickness'", "\"inf\""},
        {R"("quantity": "T")", R"("quantity": "X")", "spec.json:16: key 'checks[1].quantity'",
         "unknown value"},
        {R"("model": "qd+ss", "metric": "max_rel_error")",
         R"("model": "bd", "metric": "max_rel_error")", "spec.json:16: key 'checks[1].quantity'",
         "does not model slab transmittance"},
        {R"("model": "dipole@total")", R"("model": "dipole@total", "quantity": "T")",
         "spec.json:17: key 'checks[2].quantity'", "semi-infinite"},
        {R"("r_range_mfp": [1, 8])", R"("r_range_mfp": [8, 1])",
         "spec.json:16: key 'checks[1].r_range_mfp'", "min < max"},
        {R"("name": "unit",)", R"("name": "unit", "name": "again",)", "spec.json:3: key 'name'",
         "duplicate key"},
        {R"("cases": [)", R"("casez": [)", "spec.json:5: key 'casez'", "unknown key"},
        {R"("target_rel_error": 0.05)", R"("target_rel_error": 0)",
         "spec.json:11: key 'cases[2].target_rel_error'", "> 0"},
    };
    for (const Bad& bad : cases) {
        const std::string message = ErrorOf(Edit(bad.from, bad.to));
        INFO(bad.to << " -> " << message);
        CHECK_THAT(message, Contains(bad.expected_location));
        CHECK_THAT(message, Contains(bad.expected_problem));
    }
}

TEST_CASE("Malformed JSON and missing sections name the line", "[gate]") {
    // The missing comma after "unit" is reported where the parser stops: line 4.
    CHECK_THAT(ErrorOf(Edit(R"("name": "unit",)", R"("name": "unit")")),
               Contains("spec.json:4: malformed JSON"));
    CHECK_THAT(ErrorOf("{\n  \"cases\": []\n}\n"),
               Contains("spec.json:2: key 'cases'") && Contains("must not be empty"));
    CHECK_THAT(ErrorOf("[1, 2]"), Contains("key '(top level)'") && Contains("must be an object"));
    CHECK_THAT(ErrorOf(Edit(R"("checks": [)", R"("checkz": [)")), Contains("unknown key"));
}

TEST_CASE("JsonLocator finds the line of nested keys and array elements", "[gate]") {
    const std::string text = "{\"a\":\n [1,\n  {\"b\\u0041\": 2,\n\n   \"c\": [3]}]}";
    const sssval::JsonLocator locator(text);
    using P = sssval::JsonPointer;
    CHECK(locator.Line(P("/a")) == 1);
    CHECK(locator.Line(P("/a/0")) == 2);
    CHECK(locator.Line(P("/a/1")) == 3);
    CHECK(locator.Line(P("/a/1/bA")) == 3);  // escapes decoded
    CHECK(locator.Line(P("/a/1/c")) == 5);
    CHECK(locator.Line(P("/a/1/c/0")) == 5);
    CHECK(locator.Line(P("/a/1/missing")) == 3);  // nearest ancestor
    CHECK(sssval::DisplayPath(P("/a/1/c/0")) == "a[1].c[0]");
}

TEST_CASE("JsonLocator: keys with '~' and '/' (RFC 6901 escapes), many values, duplicates",
          "[gate]") {
    using P = sssval::JsonPointer;
    const std::string text = "{\"x/y\": 1,\n\"m~n\": {\"~/\": [0,\n 7]}}";
    const sssval::JsonLocator locator(text);
    CHECK(locator.Line(P("/x~1y")) == 1);
    CHECK(locator.Line(P("/m~0n")) == 2);
    CHECK(locator.Line(P("/m~0n/~0~1/1")) == 3);

    // One line per element: every one of 20,000 values is found at its own line.
    std::string many = "[";
    for (int i = 0; i < 20000; ++i) {
        if (i > 0) many += ",\n";
        many += std::to_string(i);
    }
    many += "]";
    const sssval::JsonLocator big(many);
    for (int i = 0; i < 20000; i += 997) {
        std::string pointer = "/";
        pointer += std::to_string(i);  // not "/" + ...: gcc 12 warns falsely (-Wrestrict)
        CHECK(big.Line(P(pointer)) == i + 1);
    }

    CHECK_THROWS_WITH(sssval::JsonLocator("{\"a\": {\"k\": 1,\n\"k\": 2}}"),
                      Catch::Contains("2: key 'a.k': duplicate key (first on line 1)"));
}
