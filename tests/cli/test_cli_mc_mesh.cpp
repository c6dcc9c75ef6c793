// `sssval mc` in a mesh geometry (--mesh, or "geometry" in --config): the same run as the
// layers for a wide box, bitwise resume, and bad geometry refused with exit 2.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"

using sssval::test::RunSssval;
using sssval::test::ScratchDir;

namespace {

void WriteText(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

nlohmann::json Summary(const ScratchDir& scratch, const std::string& dir) {
    return nlohmann::json::parse(sssval::test::ReadWhole(scratch / (dir + "/summary.json")));
}

// A slab 3 mm thick (mu_t' = 1.1 / mm) as a box 400 mm wide, entered at the top centre.
const char* kBoxConfig = R"({"layers": [{"mua": 0.1, "mus": 2.0, "g": 0.5, "n": 1.4}],
  "geometry": {"shape": {"type": "box", "size": [400, 3, 400]},
               "entry": [0, 1.5, 0], "direction": [0, -1, 0]},
  "tallies": {"r_max": 5, "bins": 10}, "photons": 40000, "seed": 3})";

}  // namespace

TEST_CASE("mc in a wide box mesh gives the slab's totals", "[cli][mc][mesh]") {
    // Independent seeds: |difference| <= 4 combined sigma (6e-5 false failures per total).
    ScratchDir scratch("mc-mesh-box");
    WriteText(scratch / "box.json", kBoxConfig);
    REQUIRE(RunSssval(scratch, {"mc", "--config", "box.json", "--out", "mesh", "--quiet"}).status ==
            0);
    REQUIRE(RunSssval(scratch, {"mc",  "--mua",  "0.1",    "--mus",       "2",     "--g",
                                "0.5", "--eta",  "1.4",    "--thickness", "3",     "--r-max",
                                "5",   "--bins", "10",     "--photons",   "40000", "--seed",
                                "4",   "--out",  "layers", "--quiet"})
                .status == 0);
    const auto mesh = Summary(scratch, "mesh"), layers = Summary(scratch, "layers");
    for (const char* total : {"Rd", "Tt", "A"}) {
        const double a = mesh[total]["mean"], b = layers[total]["mean"];
        const double sa = mesh[total]["stderr"], sb = layers[total]["stderr"];
        INFO(total << ": mesh " << a << " +- " << sa << ", layers " << b << " +- " << sb);
        CHECK(std::abs(a - b) <= 4.0 * std::hypot(sa, sb));
    }
    CHECK(mesh["config"]["geometry"]["shape"]["type"] == "box");
}

TEST_CASE("mc in a mesh resumes bitwise", "[cli][mc][mesh]") {
    ScratchDir scratch("mc-mesh-resume");
    WriteText(scratch / "box.json", kBoxConfig);
    REQUIRE(RunSssval(scratch, {"mc", "--config", "box.json", "--photons", "20000", "--out",
                                "whole", "--quiet"})
                .status == 0);
    REQUIRE(RunSssval(scratch, {"mc", "--config", "box.json", "--photons", "8192", "--out", "part",
                                "--quiet"})
                .status == 0);
    REQUIRE(
        RunSssval(scratch, {"mc", "--resume", "part", "--photons", "20000", "--quiet"}).status ==
        0);
    const std::string a = sssval::test::ReadWhole(scratch / "whole/rd.csv");
    const std::string b = sssval::test::ReadWhole(scratch / "part/rd.csv");
    // The CSVs carry the wall time in their provenance block; the numbers must match exactly.
    auto numbers = [](const std::string& csv) { return csv.substr(csv.find("\nr_lo")); };
    CHECK(numbers(a) == numbers(b));
}

TEST_CASE("mc refuses bad mesh geometry with exit 2 and one line", "[cli][mc][mesh]") {
    ScratchDir scratch("mc-mesh-bad");
    WriteText(scratch / "open.obj",
              "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");  // no 4th face
    WriteText(scratch / "off.json", R"({"layers": [{"mua": 0.1, "mus": 1}],
      "geometry": {"shape": {"type": "sphere", "radius": 2}, "entry": [0, 3, 0],
                   "direction": [0, -1, 0]}})");
    WriteText(scratch / "key.json", R"({"layers": [{"mua": 0.1, "mus": 1}],
      "geometry": {"shape": {"type": "sphere", "radius": 2}, "entry": [0, 2, 0],
                   "direction": [0, -1, 0], "colour": 1}})");
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"mc", "--mua", "0.1", "--mus", "1", "--mesh", "open.obj", "--entry", "0.2,0.2,0",
          "--entry-direction", "0,0,1"},
         "edge"},
        {{"mc", "--mua", "0.1", "--mus", "1", "--mesh", "open.obj"}, "--entry"},
        {{"mc", "--mua", "0.1", "--mus", "1", "--entry", "0,0,0"}, "--mesh"},
        {{"mc", "--config", "off.json"}, "not on the mesh surface"},
        {{"mc", "--config", "key.json"}, "colour"},
    };
    for (const auto& [args, message] : cases) {
        std::vector<std::string> a = args;
        a.insert(a.end(), {"--out", "out", "--quiet"});
        const auto run = RunSssval(scratch, a);
        INFO(run.err);
        CHECK(run.status == 2);
        CHECK(run.err.find(message) != std::string::npos);
        CHECK(sssval::test::LineCount(run.err) == 1);
        CHECK(!std::filesystem::exists(scratch / "out"));
    }
}
