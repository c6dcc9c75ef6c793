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
        CHECK(summary["aovs"][aov]["stderr"].is_null());  // not estimated, not a false 0
    }
    CHECK_THAT(summary["aovs_stderr"].get<std::string>(), Contains("not estimated"));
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
          {"\"model\": \"qd\"", "\"model\": \"quantum\"", "model"},
          {"\"model\": \"qd\"", "\"model\": \"qd\", \"thickness\": \"bogus\"", "thickness"}}) {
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

namespace {

// Two rows compared against the MC's multiply scattered light, at the corners (albedo 0.5, 0.99;
// eta 1.3, 1.5) around skin1's channels (albedo 0.68-0.96) under ior 1.4: a cheap dipole
// (worst l1 0.08) and an expensive qd (worst l1 0.02). Synthetic numbers: the test is about
// the rule and its reporting, not about the models.
std::string AutoTable() {
    std::string cases;
    for (const char* albedo : {"0.5", "0.99"})
        for (const char* eta : {"1.3", "1.5"})
            cases += std::string(cases.empty() ? "" : ",") + R"({"albedo": )" + albedo +
                     R"(, "g": 0, "eta": )" + eta +
                     R"(, "thickness_mfp": "inf", "photons": 1000, "seed": 1, "rows": {
          "dipole": {"tally": "multiple", "ns_per_eval": 10, "precompute_us": 0.1,
                     "metrics": {"l1": )" +
                     (std::string(albedo) == "0.99" ? "0.08" : "0.05") + R"(}},
          "qd": {"tally": "multiple", "ns_per_eval": 100, "precompute_us": 1,
                 "metrics": {"l1": 0.02}}}})";
    return R"({"_provenance": {"generated_by": "hand-written for test_cli_render_diffusion"},
      "range_mfp": [0.1, 20], "cases": [)" +
           cases + "]}";
}

// swiss-sphere with its top layer given as `to` (and no single scattering, for speed).
std::string SwissWithTop(const std::string& to) {
    std::string text =
        test::ReadWhole(std::string(SSSVAL_SOURCE_DIR) + "/data/scenes/swiss-sphere.json");
    const std::string from = R"("top": {"model": "qd", "preset": "skin1", "weight": 0.6})";
    text.replace(text.find(from), from.size(), to);
    const std::string single = R"("single_scattering": true)";
    text.replace(text.find(single), single.size(), R"("single_scattering": false)");
    return text;
}

}  // namespace

TEST_CASE("CLI render diffusion: model auto in a layer picks the cheapest qualifying model") {
    test::ScratchDir scratch("render-diffusion-auto");
    std::ofstream(scratch / "errors.json") << AutoTable();
    auto render = [&](const std::string& top, const std::string& out) {
        std::ofstream(scratch / "auto.json") << SwissWithTop(top);
        return test::RunSssval(scratch,
                               Args({"render", scratch / "auto.json", "--method", "diffusion",
                                     "--error-table", scratch / "errors.json", "--out", out}));
    };
    // E = 0.1: both qualify in every channel; the cheaper dipole is chosen.
    const auto cheap = render(
        R"("top": {"model": "auto", "max_error": 0.1, "preset": "skin1", "weight": 0.6})", "cheap");
    INFO(cheap.err);
    REQUIRE(cheap.status == 0);
    const auto a = nlohmann::json::parse(test::ReadWhole(scratch / "cheap/summary.json"));
    REQUIRE(a["layers"].size() == 3);
    CHECK(a["layers"][0]["layer"] == "top");
    CHECK(a["layers"][0]["model"] == "dipole");
    CHECK_THAT(a["layers"][0]["chosen_by"].get<std::string>(),
               Contains("auto (max_error 0.1): dipole, worst l1 0.08"));
    CHECK(a["layers"][1]["chosen_by"] == "scene file");
    // E = 0.05: the dipole's worst (0.08, at albedo 0.99, which brackets the R channel) fails.
    const auto accurate =
        render(R"("top": {"model": "auto", "max_error": 0.05, "preset": "skin1", "weight": 0.6})",
               "accurate");
    INFO(accurate.err);
    REQUIRE(accurate.status == 0);
    const auto b = nlohmann::json::parse(test::ReadWhole(scratch / "accurate/summary.json"));
    CHECK(b["layers"][0]["model"] == "qd");
    CHECK_THAT(b["layers"][0]["chosen_by"].get<std::string>(),
               Contains("qd, worst l1 0.02") && Contains("cheaper, rejected: dipole 0.08"));
    // The same medium with the model named renders the same image.
    const auto named = render(R"("top": {"model": "qd", "preset": "skin1", "weight": 0.6})", "qd");
    REQUIRE(named.status == 0);
    const auto c = nlohmann::json::parse(test::ReadWhole(scratch / "qd/summary.json"));
    CHECK(c["aovs"]["beauty"]["mean"] == b["aovs"]["beauty"]["mean"]);

    // Bad auto cases: exit 2, one line naming the file, the line and the key; nothing written.
    struct Bad {
        std::string top, key, says;
    };
    const Bad bad[] = {
        {R"("top": {"model": "auto", "max_error": 0.01, "preset": "skin1"})",
         "objects[0].material.top.model", "no model has a validated l1 <= 0.01"},
        {R"("top": {"model": "auto", "preset": "skin1"})", "objects[0].material.top.model",
         "needs \"max_error\""},
        {R"("top": {"model": "auto", "max_error": -1, "preset": "skin1"})",
         "objects[0].material.top.max_error", "must be in [0, inf)"},
        {R"("top": {"model": "bd", "max_error": 0.1, "preset": "skin1"})",
         "objects[0].material.top.max_error", "only with \"model\": \"auto\""},
        {R"("top": {"model": "auto", "max_error": 0.1, "scatter_color": 0.5, "scatter_radius": 1})",
         "objects[0].material.top.model", "scatter_color"},
        {R"("top": {"model": "bd", "thickness": 2, "preset": "skin1"})",
         "objects[0].material.top.thickness", "semi-infinite"},
        {R"("top": {"model": "auto", "max_error": 0.1, "thickness": 2, "preset": "skin1"})",
         "objects[0].material.top.model", "no model has a validated l1 <= 0.1"},
    };
    for (const Bad& x : bad) {
        const auto run = render(x.top, "bad");
        INFO(run.err);
        CHECK(run.status == 2);
        CHECK(Lines(run.err) == 1);
        CHECK_THAT(run.err, Contains("auto.json:23: key '" + x.key + "'") && Contains(x.says));
        CHECK_FALSE(std::filesystem::exists(scratch / "bad/summary.json"));
    }
    const auto closest =
        render(R"("top": {"model": "auto", "max_error": 0.01, "preset": "skin1"})", "bad");
    CHECK_THAT(closest.err, Contains("(closest: qd, worst l1 0.02)"));
}

TEST_CASE("CLI render diffusion: a S(wi)SS layer with \"model\": \"dirpole\"") {
    // The directional dipole as a layer (docs/rendering.md#directional-layers-dirpole), from
    // preset coefficients on the top layer and inverted from artist colours on the middle one:
    // accepted from the scene file, rendered, a total-light model (no single scattering term).
    test::ScratchDir scratch("render-diffusion-dirpole");
    std::string text =
        SwissWithTop(R"("top": {"model": "dirpole", "preset": "skin1", "weight": 0.6})");
    const std::string middle = R"("middle": {"model": "dipole")";
    text.replace(text.find(middle), middle.size(), R"("middle": {"model": "dirpole")");
    std::ofstream(scratch / "dirpole.json") << text;
    const auto run = test::RunSssval(
        scratch, Args({"render", scratch / "dirpole.json", "--method", "diffusion", "--out", "d"}));
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto d = nlohmann::json::parse(test::ReadWhole(scratch / "d/summary.json"));
    CHECK(d["layers"][0]["model"] == "dirpole");
    CHECK(d["layers"][1]["model"] == "dirpole");
    for (const char* aov : {"sss_top", "sss_middle", "sss_bottom"})
        CHECK(d["aovs"][aov]["mean"][0].get<double>() > 0.0);
    CHECK(d["aovs"]["single"]["mean"][0].get<double>() == 0.0);
    CHECK(d["directional_evaluations"].get<long>() > 0);
    CHECK(d["directional_clamped"].get<long>() >= 0);
}
