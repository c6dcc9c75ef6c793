// An MCML output as the Monte Carlo reference of `sssval compare --mco` and of a gate case
// ("mco", compare/gate_spec.h): a stack of identical layers is one homogeneous layer, a stack
// of different layers exits 2 with one line naming the layer (no model is of a layered medium),
// and a gate case with an .mco is evaluated against it without an MC run. The .mco files are
// written by `sssval mc --mci` from .mci files the test writes.
#include <catch2/catch.hpp>
#include <fstream>

#include "tests/cli/cli_run.h"

using namespace sssval::test;

namespace {

// Run 1: a half-space given as two identical layers (0.05 cm over 1e8 cm: one layer, as
// index-matched interfaces reflect nothing). Run 2: skin-like dermis under a different
// epidermis.
const char* kMci = R"(1.0
2

same.mco A
20000
0.01 0.01
10 40 4
2
1
1.4 1 100 0.8 0.05
1.4 1 100 0.8 1e8
1

layered.mco A
5000
0.01 0.01
10 40 4
2
1
1.4 4 200 0.8 0.01
1.4 1 100 0.8 1e8
1
)";

int CountLines(const std::string& text) {
    int lines = 0;
    for (char c : text) lines += c == '\n';
    return lines;
}

void Write(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

}  // namespace

TEST_CASE("compare --mco and gate cases with an .mco: identical layers merge, layered exit 2",
          "[cli][mcml]") {
    ScratchDir scratch("mco-reference");
    Write(scratch / "runs.mci", kMci);
    REQUIRE(
        RunSssval(scratch, {"mc", "--mci", "runs.mci", "--out", "mco", "--quiet", "--seed", "2"})
            .status == 0);

    SssvalRun r = RunSssval(
        scratch, {"compare", "--mco", "mco/same.mco", "--out", "cmp", "--quiet", "--no-plots"});
    INFO(r.err);
    CHECK(r.status == 0);
    r = RunSssval(scratch, {"compare", "--mco", "mco/layered.mco", "--out", "cmp2", "--quiet"});
    CHECK(r.status == 2);
    CHECK(CountLines(r.err) == 1);
    CHECK(r.err.find("layered.mco") != std::string::npos);
    CHECK(r.err.find("layer 2 of 2") != std::string::npos);

    // A gate case with the .mco as its reference (relative to the spec's directory): the
    // dipole's total against MCML's Rd, within a generous bound; no MC run, no cache written.
    Write(scratch / "gate.json", R"({
  "name": "mco gate",
  "cases": [{"id": "mcml", "mco": "mco/same.mco"}],
  "checks": [{"case": "mcml", "model": "dipole@total", "metric": "total_rel_error",
              "bound": 10}]
}
)");
    r = RunSssval(scratch,
                  {"gate", "gate.json", "--junit", "gate.xml", "--quiet", "--cache-dir", "cache"});
    INFO(r.out << r.err);
    CHECK(r.status == 0);
    CHECK(r.out.find("1/1 checks passed") != std::string::npos);
    const std::string junit = ReadWhole(scratch / "gate.xml");
    CHECK(junit.find("MCML same.mco: mua=0.1 mus=10 g=0.8 eta=1.4") != std::string::npos);
    CHECK(junit.find("20000 photons") != std::string::npos);
    CHECK((!std::filesystem::exists(scratch / "cache") ||
           std::filesystem::is_empty(scratch / "cache")));

    // Bad cases: medium and mco together; a layered .mco; a missing one. One line, exit 2.
    const std::pair<const char*, const char*> bad[] = {
        {R"({"id": "x", "mco": "mco/same.mco", "medium": {"material": "skin1:R"}})", "medium"},
        {R"({"id": "x", "mco": "mco/layered.mco"})", "layer 2 of 2"},
        {R"({"id": "x", "mco": "mco/none.mco"})", "none.mco"},
    };
    for (const auto& [text, what] : bad) {
        INFO(text);
        Write(scratch / "bad.json", std::string(R"({"name": "b", "cases": [)") + text +
                                        R"(], "checks": [{"case": "x", "model": "dipole@total",
  "metric": "total_rel_error", "bound": 1}]})");
        r = RunSssval(scratch, {"gate", "bad.json", "--quiet", "--cache-dir", "cache"});
        CHECK(r.status == 2);
        CHECK(CountLines(r.err) == 1);
        CHECK(r.err.find("bad.json:1: key 'cases[0].") != std::string::npos);
        CHECK(r.err.find(what) != std::string::npos);
    }
}
