// `sssval render --method diffusion` end to end (cli/render_diffusion.cpp): the outputs of a
// built-in scene (render.exr with every AOV, beauty.png, summary.json with the stage times and
// the `aovs` block), the S(wi)SS scene, --model overriding the layers, and bad input: exit 2 with
// one line naming the option, or the file, line and key of a bad material.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/cli_run.h"

using namespace sssval;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

const std::vector<std::string> kQuick = {
    "--width", "8",      "--height", "8", "--sample-spacing", "1.5", "--irradiance-samples",
    "4",       "--quiet"};

std::vector<std::string> Args(std::vector<std::string> head) {
    head.insert(head.end(), kQuick.begin(), kQuick.end());
    return head;
}

int Lines(const std::string& text) {
    return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace

TEST_CASE("CLI render diffusion: outputs and the aovs block") {
    test::ScratchDir scratch("render-diffusion");
    const auto run = test::RunSssval(
        scratch, Args({"render", "backlit-disc", "--method", "diffusion", "--out", "out"}));
    INFO(run.err);
    REQUIRE(run.status == 0);
    CHECK(std::filesystem::exists(scratch / "out/render.exr"));
    CHECK(std::filesystem::exists(scratch / "out/beauty.png"));
    const auto summary = nlohmann::json::parse(test::ReadWhole(scratch / "out/summary.json"));
    CHECK(summary["method"] == "diffusion");
    for (const char* stage : {"illumination_map", "tree", "shading"})
        CHECK(summary["stages_seconds"][stage].get<double>() >= 0.0);
    CHECK(summary["points"].get<long>() > 100);
    CHECK(summary["nodes_visited_per_pixel"].get<double>() > 0.0);
    CHECK(summary["profile_evaluations"].get<long>() > 0);
    for (const char* aov : {"beauty", "sss", "sss_front", "sss_back", "sss_top", "sss_middle",
                            "sss_bottom", "single", "diffuse", "spec1", "spec2", "irradiance"}) {
        INFO(aov);
        REQUIRE(summary["aovs"].contains(aov));
        CHECK(summary["aovs"][aov]["mean"].size() == 3);
    }
    const double front = summary["aovs"]["sss_front"]["mean"][0];
    const double back = summary["aovs"]["sss_back"]["mean"][0];
    CHECK(front > 0.0);
    CHECK(back > 0.0);  // the disc is lit from behind
    CHECK(front + back == Approx(summary["aovs"]["sss"]["mean"][0].get<double>()).epsilon(1e-12));
}

TEST_CASE("CLI render diffusion: the S(wi)SS scene, and --model for every layer") {
    test::ScratchDir scratch("render-diffusion-swiss");
    const auto swiss = test::RunSssval(
        scratch, Args({"render", "swiss-sphere", "--method", "diffusion", "--out", "a"}));
    INFO(swiss.err);
    REQUIRE(swiss.status == 0);
    const auto a = nlohmann::json::parse(test::ReadWhole(scratch / "a/summary.json"));
    CHECK(a["configuration"]["model"] == "per layer");
    for (const char* aov : {"sss_top", "sss_middle", "sss_bottom", "diffuse", "spec1", "spec2"})
        CHECK(a["aovs"][aov]["mean"][0].get<double>() > 0.0);
    const auto dipole =
        test::RunSssval(scratch, Args({"render", "swiss-sphere", "--method", "diffusion", "--model",
                                       "dipole", "--out", "b"}));
    REQUIRE(dipole.status == 0);
    const auto b = nlohmann::json::parse(test::ReadWhole(scratch / "b/summary.json"));
    CHECK(b["configuration"]["model"] == "dipole");
    CHECK(b["aovs"]["sss_top"]["mean"][0] != a["aovs"]["sss_top"]["mean"][0]);
    CHECK(b["aovs"]["sss_middle"]["mean"][0] == a["aovs"]["sss_middle"]["mean"][0]);
}

TEST_CASE("CLI render diffusion: bad input exits 2 with one line") {
    test::ScratchDir scratch("render-diffusion-bad");
    struct Case {
        std::vector<std::string> args;
        std::string starts;
    };
    const Case cases[] = {
        {{"--model", "ss"}, "sssval: --model 'ss'"},
        {{"--max-solid-angle", "-0.1"}, "sssval: --max-solid-angle '-0.1'"},
        {{"--sample-spacing", "0"}, "sssval: --sample-spacing '0'"},
        {{"--profile-eval", "cubic"}, "sssval: --profile-eval 'cubic'"},
        {{"--irradiance-samples", "0"}, "sssval: --irradiance-samples '0'"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args = {"render",    "skin-sphere", "--method",
                                         "diffusion", "--out",       "out"};
        args.insert(args.end(), c.args.begin(), c.args.end());
        const auto run = test::RunSssval(scratch, args);
        INFO(run.err);
        CHECK(run.status == 2);
        CHECK_THAT(run.err, StartsWith(c.starts));
        CHECK(Lines(run.err) == 1);
    }
    // A bad layer key: the file, the line and the key.
    const std::string text =
        test::ReadWhole(std::string(SSSVAL_SOURCE_DIR) + "/data/scenes/swiss-sphere.json");
    for (const auto& [from, to, key] :
         {std::tuple<std::string, std::string, std::string>{"\"weight\": 0.6", "\"wieght\": 0.6",
                                                            "wieght"},
          {"\"blend\": \"screen\"", "\"blend\": \"multiply\"", "blend"},
          {"\"exponent\": 80", "\"exponent\": -1", "exponent"},
          {"\"model\": \"qd\"", "\"model\": \"quantum\"", "model"}}) {
        std::string bad = text;
        bad.replace(bad.find(from), from.size(), to);
        std::ofstream(scratch / "bad.json") << bad;
        const auto run = test::RunSssval(
            scratch, Args({"render", scratch / "bad.json", "--method", "diffusion", "--out", "o"}));
        INFO(run.err);
        CHECK(run.status == 2);
        CHECK_THAT(run.err, Contains("bad.json:") && Contains(key));
        CHECK(Lines(run.err) == 1);
        CHECK_FALSE(std::filesystem::exists(scratch / "o/summary.json"));
    }
}
