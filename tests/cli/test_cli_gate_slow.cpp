// The heavier shipped gate, data/gates/slow.json (ctest label slow): every Jensen 2001
// material per channel at 8x the default gate's photons, slabs of 0.5-10 transport mean free
// paths and g = 0.9 media, 366 checks with bounds calibrated from four MC seeds. It never uses
// the cache, so it measures the code as built: about 30 s of CPU (one core; measured 27 s).
// The MC is bitwise reproducible for its seed, so the gate cannot fail by chance; a failure
// means the models or the MC changed (then recalibrate deliberately: data/gates/README.md).
#include <catch2/catch.hpp>
#include <string>

#include "tests/cli/cli_run.h"
#include "tests/support/xml_reader.h"

using sssval::test::ReadWhole;
using sssval::test::RunSssval;
using sssval::test::ScratchDir;
using sssval::test::XmlReader;

TEST_CASE("the slow gate passes", "[gate][slow]") {
    ScratchDir scratch("gate-slow");
    const std::string junit = scratch / "slow.xml";
    const auto r =
        RunSssval(scratch, {"gate", std::string(SSSVAL_SOURCE_DIR) + "/data/gates/slow.json",
                            "--junit", junit, "--no-cache", "--quiet"});
    INFO(r.out << r.err);
    CHECK(r.status == 0);
    const auto root = XmlReader::Parse(ReadWhole(junit));
    CHECK(root->Attr("failures") == "0");
    CHECK(root->Attr("errors") == "0");
    // 33 Jensen cases x 9 checks, the g = 0.9 half-space, 7 slabs x 9: catches a truncated spec.
    CHECK(std::stoi(root->Attr("tests")) == 366);
}
