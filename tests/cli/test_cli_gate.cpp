// `sssval gate` end to end: a bound below the measured error fails (exit 1) and one above it
// passes (exit 0), the JUnit XML reads back and says so, the MC is reused from the cache, bad
// specs and bad options exit 2 naming the key or option; and the shipped default gate passes.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <regex>
#include <string>

#include "tests/cli/cli_run.h"
#include "tests/support/xml_reader.h"

using sssval::test::LineCount;
using sssval::test::ReadWhole;
using sssval::test::RunSssval;
using sssval::test::ScratchDir;
using sssval::test::XmlElement;
using sssval::test::XmlReader;

namespace {

// One cheap case: skin1 red with 8192 photons in 40 bins (well under a second of MC), so the
// measured errors include MC noise; that does not matter here, where only the comparison of a
// measured value with its bound is tested.
std::string Spec(const std::string& l1_bound, const std::string& total_bound = "10") {
    return R"({
  "name": "unit gate",
  "defaults": {"photons": 8192, "seed": 5, "bins": 40},
  "cases": [{"id": "skin", "medium": {"material": "skin1:R"}}],
  "checks": [
    {"case": "skin", "model": "bd", "metric": "l1", "bound": )" +
           l1_bound + R"(},
    {"case": "skin", "model": "dipole@total", "metric": "total_rel_error", "bound": )" +
           total_bound + R"(}
  ]
}
)";
}

void Write(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

std::unique_ptr<XmlElement> ReadJUnit(const std::string& path) {
    return XmlReader::Parse(ReadWhole(path));
}

std::vector<const XmlElement*> TestCases(const XmlElement& root) {
    REQUIRE(root.Children("testsuite").size() == 1);
    return root.Children("testsuite")[0]->Children("testcase");
}

// The measured value in "measured 0.1234 <= bound ..." (4 significant digits).
double Measured(const std::string& message) {
    std::smatch m;
    REQUIRE(std::regex_search(message, m, std::regex("measured ([0-9.eE+-]+)")));
    return std::stod(m[1]);
}

}  // namespace

TEST_CASE("gate passes with the bound above the measured error and fails below it", "[gate]") {
    ScratchDir scratch("gate");
    const std::string spec = scratch / "spec.json", junit = scratch / "gate.xml";

    // A generous bound: passes, and the report tells the measured value.
    Write(spec, Spec("1000"));
    const auto first = RunSssval(scratch, {"gate", spec, "--junit", junit, "--quiet"});
    INFO(first.out << first.err);
    REQUIRE(first.status == 0);
    auto root = ReadJUnit(junit);
    CHECK(root->Attr("tests") == "2");
    CHECK(root->Attr("failures") == "0");
    auto cases = TestCases(*root);
    REQUIRE(cases.size() == 2);
    REQUIRE(cases[0]->Children("system-out").size() == 1);
    const double measured = Measured(cases[0]->Children("system-out")[0]->text);
    REQUIRE(measured > 0);
    // The first run simulated; the case property says so.
    CHECK_THAT(ReadWhole(junit), Catch::Contains("8192 photons, seed 5, run "));

    // Bound 10% below the measured value (far beyond its 4-digit rounding): exit 1.
    Write(spec, Spec(std::to_string(0.9 * measured)));
    const auto below = RunSssval(scratch, {"gate", spec, "--junit", junit, "--quiet"});
    INFO(below.out << below.err);
    CHECK(below.status == 1);
    CHECK_THAT(below.out, Catch::Contains("FAIL"));
    root = ReadJUnit(junit);
    CHECK(root->Attr("failures") == "1");
    cases = TestCases(*root);
    REQUIRE(cases[0]->Children("failure").size() == 1);
    const std::string message = cases[0]->Children("failure")[0]->Attr("message");
    CHECK(Measured(message) == Approx(measured).epsilon(1e-3));  // 4 digits printed
    CHECK_THAT(message, Catch::Contains("> bound"));
    CHECK(cases[1]->Children("failure").empty());  // the other check still passes
    // Same configuration: the MC came from the cache (the result is bitwise the same).
    CHECK_THAT(ReadWhole(junit), Catch::Contains("from cache"));

    // Bound 10% above: exit 0.
    Write(spec, Spec(std::to_string(1.1 * measured)));
    const auto above = RunSssval(scratch, {"gate", spec, "--junit", junit, "--quiet"});
    INFO(above.out << above.err);
    CHECK(above.status == 0);
    CHECK(ReadJUnit(junit)->Attr("failures") == "0");

    // Bound 0 on both checks: both fail, and the table says 0/2.
    Write(spec, Spec("0", "0"));
    const auto zero = RunSssval(scratch, {"gate", spec, "--quiet"});
    CHECK(zero.status == 1);
    CHECK_THAT(zero.out, Catch::Contains("0/2 checks passed, 2 failed"));
}

TEST_CASE("gate rejects a bad spec with exit status 2 naming the key and line", "[gate]") {
    ScratchDir scratch("gate-bad");
    const std::string spec = scratch / "spec.json";
    struct Bad {
        std::string from, to, expected;
    };
    // Line 6 of Spec() holds the first check; line 3 the defaults.
    const Bad cases[] = {
        {"\"bound\": 1000}", "\"bound\": -1}", "spec.json:6: key 'checks[0].bound': must be >= 0"},
        {"\"bound\": 1000}", "\"bound\": \"NaN\"}", "spec.json:6: key 'checks[0].bound'"},
        {"\"model\": \"bd\"", "\"model\": \"bdd\"",
         "spec.json:6: key 'checks[0].model': unknown model"},
        {"\"seed\": 5", "\"seed\": 5, \"threads\": 2",
         "spec.json:3: key 'defaults.threads': unknown key"},
        {"\"photons\": 8192", "\"photons\": [8192]",
         "spec.json:3: key 'defaults.photons': must be a number"},
    };
    for (const Bad& bad : cases) {
        std::string text = Spec("1000");
        text.replace(text.find(bad.from), bad.from.size(), bad.to);
        Write(spec, text);
        const auto r = RunSssval(scratch, {"gate", spec, "--junit", scratch / "x.xml"});
        INFO(bad.to << " -> " << r.err);
        CHECK(r.status == 2);
        CHECK_THAT(r.err, Catch::Contains(bad.expected));
        CHECK(LineCount(r.err) == 1);
        CHECK(!std::filesystem::exists(scratch / "x.xml"));  // nothing written
    }
    const auto missing = RunSssval(scratch, {"gate", scratch / "nope.json"});
    CHECK(missing.status == 2);
    CHECK_THAT(missing.err, Catch::Contains("nope.json: cannot read"));
}

TEST_CASE("gate rejects bad options with exit status 2 naming the option", "[gate]") {
    ScratchDir scratch("gate-opts");
    const std::string spec = scratch / "spec.json";
    Write(spec, Spec("1000"));
    const auto junit = RunSssval(scratch, {"gate", spec, "--junit", scratch / "no/such/dir/g.xml"});
    CHECK(junit.status == 2);
    CHECK_THAT(junit.err, Catch::Contains("--junit"));
    const auto threads = RunSssval(scratch, {"gate", spec, "--threads", "two"});
    CHECK(threads.status == 2);
    CHECK_THAT(threads.err, Catch::Contains("--threads 'two'"));
    const auto none = RunSssval(scratch, {"gate"});
    CHECK(none.status == 2);
    CHECK_THAT(none.err, Catch::Contains("spec"));
    const auto unknown = RunSssval(scratch, {"gate", spec, "--bound", "1"});
    CHECK(unknown.status == 2);
    CHECK_THAT(unknown.err, Catch::Contains("--bound"));
    CHECK(!std::filesystem::exists(scratch / "results"));  // no MC was run for any of them
}

// The shipped default gate (data/gates/default.json) must pass on this build: it is what CI
// and `make test` run. It never uses the cache, so it measures the code as built.
TEST_CASE("the default gate passes", "[gate]") {
    ScratchDir scratch("gate-default");
    const std::string junit = scratch / "default.xml";
    const auto r =
        RunSssval(scratch, {"gate", std::string(SSSVAL_SOURCE_DIR) + "/data/gates/default.json",
                            "--junit", junit, "--no-cache", "--quiet"});
    INFO(r.out << r.err);
    CHECK(r.status == 0);
    const auto root = ReadJUnit(junit);
    CHECK(root->Attr("failures") == "0");
    CHECK(root->Attr("errors") == "0");
    CHECK(std::stoi(root->Attr("tests")) >= 20);  // the Jensen materials per channel + slabs
}
