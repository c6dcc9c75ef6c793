// `sssval render --method diffusion` end to end (cli/render_diffusion.cpp): the outputs of a
// built-in scene (render.exr with every AOV, beauty.png, summary.json with the stage times and
// the `aovs` block), the S(wi)SS scene, --model overriding the layers, and bad input: exit 2 with
// one line naming the option, or the file, line and key of a bad material.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>

#include "compare/model_selection.h"
#include "core/format.h"
#include "diffusion/profile.h"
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

namespace {

// A square pyramid (half base 3 mm, apex at 3 sqrt(3)): its four sides face +y at 60 degrees,
// its base faces -y; under a directional light along -y every lit point sees it at 60 degrees
// (a flat box would not do: its lit side sees the same light at 30).
const char* kPyramidObj =
    "v -3 0 -3\nv 3 0 -3\nv 3 0 3\nv -3 0 3\nv 0 5.196152422706632 0\n"
    "f 2 5 3\nf 3 5 4\nf 4 5 1\nf 1 5 2\nf 1 2 3\nf 1 3 4\n";

std::string PyramidScene(const std::string& top, double ior) {
    return R"({"camera": {"type": "orthographic", "position": [0, 50, 0], "look_at": [0, 0, 0],
                "up": [0, 0, -1], "view_width": 8, "width": 8, "height": 8},
     "lights": [{"type": "directional", "direction": [0, -1, 0], "irradiance": 1}],
     "objects": [{"name": "pyramid", "shape": {"type": "mesh", "path": "pyramid.obj"},
       "material": {"type": "swiss", "ior": )" +
           FormatSignificant(ior, 17) + R"(, "top": )" + top +
           R"(, "single_scattering": false}}]})";
}

// The layer's medium at the table's albedo a = sigma_s / sigma_t (sigma_t = 1 / mm), g given.
std::string AutoTop(double a, double g, double max_error) {
    return R"({"model": "auto", "max_error": )" + FormatSignificant(max_error, 17) +
           R"(, "mua": )" + FormatSignificant(1.0 - a, 17) + R"(, "mus": )" +
           FormatSignificant(a, 17) + R"(, "g": )" + FormatSignificant(g, 17) + "}";
}

// The table's own answer at one case: the one cheapest row a layer can render (a registry model
// of the multiply scattered light) with l1 <= e; nullopt when none or a tie.
std::optional<std::string> RenderArgmin(const ErrorTableCase& c, double e) {
    std::optional<std::string> best;
    double cost = 0.0;
    bool tie = false;
    for (const auto& [id, row] : c.rows) {
        const ModelInfo* info = FindModel(id);
        const auto l1 = row.metrics.find("l1");
        if (!info || info->part != LightPart::kMultiple || row.tally != "multiple" ||
            l1 == row.metrics.end() || l1->second > e)
            continue;
        if (!best || row.ns_per_eval < cost) {
            best = id;
            cost = row.ns_per_eval;
            tie = false;
        } else if (row.ns_per_eval == cost) {
            tie = true;
        }
    }
    return tie ? std::nullopt : best;
}

const ErrorTableCase* FindCase(const ErrorTable& t, double deg, double a, double g, double eta) {
    for (const ErrorTableCase& c : t.cases)
        if (c.incidence_deg == deg && c.albedo == a && c.g == g && c.eta == eta &&
            std::isinf(c.thickness_mfp))
            return &c;
    return nullptr;
}

}  // namespace

// Issue 26: a render's auto layer is chosen at its object's typical incidence
// (docs/formulas.md#the-typical-incidence-of-a-rendered-layer), read from the map it renders with.
TEST_CASE("CLI render diffusion: model auto chooses at the light's incidence, 60 degrees",
          "[auto]") {
    test::ScratchDir scratch("render-diffusion-auto-angle");
    std::ofstream(scratch / "pyramid.obj") << kPyramidObj;
    const std::string table_path = std::string(SSSVAL_SOURCE_DIR) + "/data/model_errors.json";
    const ErrorTable table = LoadErrorTable(table_path);
    // A case of the shipped table where the render's pick at 60 degrees differs from the one at
    // normal incidence, for a bound E at one of the two cases' own error values.
    struct Found {
        double albedo, eta, max_error;
        std::string at60, at0;
    };
    std::optional<Found> found;
    for (const ErrorTableCase& o : table.cases) {
        if (found || o.incidence_deg != 60 || o.g != 0 || !std::isinf(o.thickness_mfp)) continue;
        const ErrorTableCase* n = FindCase(table, 0, o.albedo, 0, o.eta);
        if (!n) continue;
        for (const ErrorTableCase* c : {&o, n})
            for (const auto& [id, row] : c->rows) {
                const auto l1 = row.metrics.find("l1");
                if (found || l1 == row.metrics.end()) continue;
                const auto a = RenderArgmin(o, l1->second), b = RenderArgmin(*n, l1->second);
                if (a && b && *a != *b) found = Found{o.albedo, o.eta, l1->second, *a, *b};
            }
    }
    REQUIRE(found.has_value());
    CAPTURE(found->albedo, found->eta, found->max_error, found->at60, found->at0);
    auto render = [&](const std::string& top, const std::string& out) {
        std::ofstream(scratch / "scene.json") << PyramidScene(top, found->eta);
        return test::RunSssval(scratch,
                               Args({"render", scratch / "scene.json", "--method", "diffusion",
                                     "--error-table", table_path, "--out", out}));
    };
    const auto run = render(AutoTop(found->albedo, 0.0, found->max_error), "auto");
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto a = nlohmann::json::parse(test::ReadWhole(scratch / "auto/summary.json"));
    REQUIRE(a["layers"].size() == 1);
    const auto& layer = a["layers"][0];
    CHECK(layer["model"] == found->at60);
    CHECK(layer["typical_incidence_deg"] == nlohmann::json::array({60.0, 60.0, 60.0}));
    CHECK(layer["incidence_deg"] == nlohmann::json::array({60.0, 60.0, 60.0}));
    CHECK_THAT(layer["chosen_by"].get<std::string>(),
               Contains("; incidence: typical incidence 60 deg, chosen there"));

    // The chosen model named in the file renders the same image from the same map, counted once.
    const auto named = render(R"({"model": ")" + found->at60 + R"(", "mua": )" +
                                  FormatSignificant(1.0 - found->albedo, 17) + R"(, "mus": )" +
                                  FormatSignificant(found->albedo, 17) + "}",
                              "named");
    REQUIRE(named.status == 0);
    const auto b = nlohmann::json::parse(test::ReadWhole(scratch / "named/summary.json"));
    CHECK(a["aovs"] == b["aovs"]);
    CHECK(a["points"] == b["points"]);
    CHECK(a["rays"] == b["rays"]);
    CHECK(b["layers"][0].contains("incidence_deg") == false);

    // g = 0.5: the oblique cases (g = 0) do not bracket it; chosen at normal incidence, saying
    // so: the table's cheapest renderable row at that normal-incidence case (E large).
    const ErrorTableCase* g5 = FindCase(table, 0, found->albedo, 0.5, found->eta);
    REQUIRE(g5 != nullptr);
    const auto fallback = render(AutoTop(found->albedo, 0.5, 100.0), "fallback");
    INFO(fallback.err);
    REQUIRE(fallback.status == 0);
    const auto f = nlohmann::json::parse(test::ReadWhole(scratch / "fallback/summary.json"));
    CHECK(f["layers"][0]["model"] == *RenderArgmin(*g5, 100.0));
    CHECK(f["layers"][0]["typical_incidence_deg"] == nlohmann::json::array({60.0, 60.0, 60.0}));
    CHECK(f["layers"][0]["incidence_deg"] == nlohmann::json::array({0.0, 0.0, 0.0}));
    CHECK_THAT(f["layers"][0]["chosen_by"].get<std::string>(),
               Contains("typical incidence 60 deg is not validated by the table (channel R: ") &&
                   Contains("g = 0.5 is outside the sweep grid {0} of the cases at theta_i = 60") &&
                   Contains("): chosen at normal incidence"));
}
