// The heavier shipped gates (ctest label slow), run without the cache so that they measure
// the code as built. The MC is bitwise reproducible for its seed, so a gate cannot fail by
// chance; a failure means the models, the renderers or the MC changed (then recalibrate
// deliberately: data/gates/README.md).
//
// - data/gates/slow.json: every Jensen 2001 material per channel at 8x the default gate's
//   photons, slabs of 0.5-10 transport mean free paths and g = 0.9 media, 366 checks with
//   bounds calibrated from four MC seeds; about 30 s of CPU (one core; measured 27 s).
// - data/gates/images_slow.json: larger renders of both flagship scenes and every model.
#include <catch2/catch.hpp>
#include <memory>
#include <string>

#include "tests/cli/cli_run.h"
#include "tests/support/xml_reader.h"

using sssval::test::ReadWhole;
using sssval::test::RunSssval;
using sssval::test::ScratchDir;
using sssval::test::XmlReader;

namespace {

// Runs `sssval gate data/gates/NAME.json` and checks that it passed with no failed and no
// unevaluated check; returns the JUnit report's root for the caller's own checks.
auto RunShippedGate(const std::string& name) {
    ScratchDir scratch("gate-" + name);
    const std::string junit = scratch / (name + ".xml");
    const auto r = RunSssval(
        scratch, {"gate", std::string(SSSVAL_SOURCE_DIR) + "/data/gates/" + name + ".json",
                  "--junit", junit, "--no-cache", "--quiet"});
    INFO(r.out << r.err);
    CHECK(r.status == 0);
    auto root = XmlReader::Parse(ReadWhole(junit));
    CHECK(root->Attr("failures") == "0");
    CHECK(root->Attr("errors") == "0");
    return root;
}

}  // namespace

TEST_CASE("the slow gate passes", "[gate][slow]") {
    const auto root = RunShippedGate("slow");
    // 33 Jensen cases x 9 checks, the g = 0.9 half-space, 7 slabs x 9: catches a truncated spec.
    CHECK(std::stoi(root->Attr("tests")) == 366);
}

TEST_CASE("the slow image gate passes", "[gate][slow]") {
    const auto root = RunShippedGate("images_slow");
    CHECK(std::stoi(root->Attr("tests")) > 0);
}
