// The heavier image gate (data/gates/images_slow.json): larger renders of both flagship scenes
// and every model.
#include <catch2/catch.hpp>
#include <string>

#include "tests/cli/cli_run.h"
#include "tests/support/xml_reader.h"

using sssval::test::ReadWhole;
using sssval::test::RunSssval;
using sssval::test::ScratchDir;
using sssval::test::XmlReader;

TEST_CASE("the slow image gate passes", "[gate][slow]") {
    ScratchDir scratch("image-gate-slow");
    const std::string junit = scratch / "images_slow.xml";
    const auto r =
        RunSssval(scratch, {"gate", std::string(SSSVAL_SOURCE_DIR) + "/data/gates/images_slow.json",
                            "--junit", junit, "--no-cache", "--quiet"});
    INFO(r.out << r.err);
    CHECK(r.status == 0);
    const auto root = XmlReader::Parse(ReadWhole(junit));
    CHECK(root->Attr("failures") == "0");
    CHECK(root->Attr("errors") == "0");
}
