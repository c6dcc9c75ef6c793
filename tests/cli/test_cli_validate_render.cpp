// `sssval validate-render` and the image gates (`sssval gate IMAGE_SPEC.json`) end to end:
// the outputs of a tiny validation, the cached second run, an image check passing above its
// measured value and failing (exit 1) below it, the JUnit report, calibration, the shipped fast
// image gate, and bad input: exit 2 with one line naming the option or the spec's key and line.
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>

#include "tests/cli/cli_run.h"
#include "tests/support/xml_reader.h"

using sssval::test::LineCount;
using sssval::test::ReadWhole;
using sssval::test::RunSssval;
using sssval::test::ScratchDir;
using sssval::test::XmlReader;

namespace {

const std::vector<std::string> kTiny = {"--width",
                                        "16",
                                        "--height",
                                        "16",
                                        "--spp",
                                        "8",
                                        "--pixel-samples",
                                        "1",
                                        "--sample-spacing",
                                        "1",
                                        "--irradiance-samples",
                                        "8",
                                        "--quiet"};

std::vector<std::string> Tiny(std::vector<std::string> head) {
    head.insert(head.end(), kTiny.begin(), kTiny.end());
    return head;
}

std::string ImageSpec(const std::string& relmse_bound, const std::string& extra_check = "") {
    return R"({
  "name": "unit image gate",
  "image_cases": [{"id": "sphere16", "scene": "skin-sphere", "width": 16, "height": 16,
                   "spp": 8, "pixel_samples": 1, "sample_spacing_mfp": 1,
                   "irradiance_samples": 8}],
  "image_checks": [
    {"case": "sphere16", "model": "bd", "pair": "subsurface=sss+single", "metric": "relmse",
     "bound": )" +
           relmse_bound + R"(})" + extra_check + R"(
  ]
})";
}

void Write(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

double Measured(const std::string& text) {
    std::smatch m;
    REQUIRE(std::regex_search(text, m, std::regex("measured ([0-9.eE+-]+)")));
    return std::stod(m[1]);
}

}  // namespace

TEST_CASE("CLI validate-render: report, strips, and the cached second run") {
    ScratchDir scratch("validate-render");
    const auto first = RunSssval(scratch, Tiny({"validate-render", "skin-sphere", "--models",
                                                "bd,dipole", "--out", "v", "--cache-dir", "c"}));
    INFO(first.err);
    REQUIRE(first.status == 0);
    CHECK(first.out.empty());  // --quiet
    for (const char* f : {"v/report.md", "v/report.json", "v/reference.exr", "v/bd/render.exr",
                          "v/bd/metrics.json", "v/bd/strip_subsurface_vs_sss_single.png",
                          "v/dipole/strip_multiple_front_vs_sss_front.png"})
        CHECK(std::filesystem::exists(scratch / f));
    const auto report = nlohmann::json::parse(ReadWhole(scratch / "v/report.json"));
    CHECK(report["mc"]["cache_hit"] == false);
    REQUIRE(report["models"].size() == 2);
    const double relmse = report["models"][0]["pairs"][0]["relmse"];
    CHECK(relmse > 0.0);
    CHECK_THAT(report["command_line"].get<std::string>(), Catch::Contains("--models bd,dipole"));

    const auto second = RunSssval(scratch, {"validate-render",
                                            "skin-sphere",
                                            "--width",
                                            "16",
                                            "--height",
                                            "16",
                                            "--spp",
                                            "8",
                                            "--pixel-samples",
                                            "1",
                                            "--sample-spacing",
                                            "1",
                                            "--irradiance-samples",
                                            "8",
                                            "--models",
                                            "bd,dipole",
                                            "--out",
                                            "v2",
                                            "--cache-dir",
                                            "c"});
    INFO(second.err);
    REQUIRE(second.status == 0);
    CHECK_THAT(second.out, Catch::Contains("v2/bd/strip_subsurface_vs_sss_single.png"));
    CHECK_THAT(second.err, Catch::Contains("mc: cached"));
    const auto again = nlohmann::json::parse(ReadWhole(scratch / "v2/report.json"));
    CHECK(again["mc"]["cache_hit"] == true);
    CHECK(again["models"][0]["pairs"][0]["relmse"].get<double>() == relmse);
    CHECK(ReadWhole(scratch / "v/bd/metrics.csv") == ReadWhole(scratch / "v2/bd/metrics.csv"));
}

TEST_CASE("CLI validate-render: scenes lit by delta lights (skin-sun45, skin-point, skin-spot)") {
    // The MC reaches delta lights by next-event estimation through the boundary
    // (render/delta_lights.h): each scene is accepted and both renders see the lit block.
    for (const char* scene : {"skin-sun45", "skin-point", "skin-spot"}) {
        INFO(scene);
        ScratchDir scratch(std::string("validate-render-") + scene);
        const auto run = RunSssval(scratch, Tiny({"validate-render", scene, "--models", "bd",
                                                  "--out", "v", "--cache-dir", "c"}));
        INFO(run.err);
        REQUIRE(run.status == 0);
        const auto report = nlohmann::json::parse(ReadWhole(scratch / "v/report.json"));
        REQUIRE(report["models"].size() == 1);
        CHECK(report["models"][0]["pairs"][0]["relmse"].get<double>() > 0.0);
    }
}

TEST_CASE("CLI validate-render: the directional dipole as a layer model (skin-sun45)") {
    // dirpole evaluated with the incident direction of the illumination map
    // (docs/rendering.md#directional-layers-dirpole) next to a radial model: both reported.
    ScratchDir scratch("validate-render-dirpole");
    const auto run = RunSssval(scratch, Tiny({"validate-render", "skin-sun45", "--models",
                                              "dirpole,bd", "--out", "v", "--cache-dir", "c"}));
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(ReadWhole(scratch / "v/report.json"));
    REQUIRE(report["models"].size() == 2);
    CHECK(report["models"][0]["model"] == "dirpole");
    CHECK(report["models"][0]["pairs"][0]["relmse"].get<double>() > 0.0);
    CHECK(report["models"][0]["pairs"][0]["relmse"] != report["models"][1]["pairs"][0]["relmse"]);
    CHECK(ReadWhole(scratch / "v/report.md").find("| dirpole |") != std::string::npos);
}

TEST_CASE("CLI validate-render: bad input is exit 2 with one line and no output") {
    ScratchDir scratch("validate-render-bad");
    struct Bad {
        std::vector<std::string> args;
        std::string says;
    };
    const std::vector<Bad> bad = {
        {Tiny({"validate-render", "skin-sphere", "--models", "nosuch", "--out", "o"}),
         "--models 'nosuch'"},
        {Tiny({"validate-render", "skin-sphere", "--models", "bd@auto-thickness", "--out", "o"}),
         "--models 'bd@auto-thickness': bd is semi-infinite"},
        {Tiny({"validate-render", "skin-sphere", "--models", "qd@auto-thick", "--out", "o"}),
         "--models 'qd@auto-thick'"},
        {Tiny({"validate-render", "nosuch-scene", "--out", "o"}), "nosuch-scene"},
        {{"validate-render", "skin-sphere", "--width", "0", "--out", "o"}, "--width"},
        {{"validate-render", "skin-sphere", "--spp", "x", "--out", "o"}, "--spp"},
        {{"validate-render", "skin-sphere", "--target-rel-error", "2", "--out", "o"},
         "--target-rel-error"},
        {{"validate-render", "skin-sphere", "--cache-dir", "", "--out", "o"}, "--cache-dir"},
    };
    for (const Bad& b : bad) {
        INFO(b.says);
        const auto r = RunSssval(scratch, b.args);
        CHECK(r.status == 2);
        CHECK(LineCount(r.err) == 1);
        CHECK_THAT(r.err, Catch::Contains(b.says));
        CHECK_FALSE(std::filesystem::exists(scratch / "o"));
    }
}

TEST_CASE("image gate: passes above the measured value, exit 1 below it, JUnit", "[gate]") {
    ScratchDir scratch("image-gate");
    const std::string spec = scratch / "images.json", junit = scratch / "images.xml";
    Write(spec, ImageSpec("1000"));
    const auto pass =
        RunSssval(scratch, {"gate", spec, "--junit", junit, "--quiet", "--cache-dir", "c"});
    INFO(pass.out << pass.err);
    REQUIRE(pass.status == 0);
    const auto root = XmlReader::Parse(ReadWhole(junit));
    CHECK(root->Attr("tests") == "1");
    CHECK(root->Attr("failures") == "0");
    const double measured = Measured(ReadWhole(junit));
    REQUIRE(measured > 0.0);

    Write(spec, ImageSpec(std::to_string(measured * 0.5)));
    const auto fail =
        RunSssval(scratch, {"gate", spec, "--junit", junit, "--quiet", "--cache-dir", "c"});
    INFO(fail.out << fail.err);
    CHECK(fail.status == 1);
    CHECK_THAT(fail.out, Catch::Contains("FAIL"));
    CHECK(XmlReader::Parse(ReadWhole(junit))->Attr("failures") == "1");

    // Calibration: bound >= 1.25 x the largest of the seeds' values.
    const std::string calibrated = scratch / "images.calibrated.json";
    const auto cal = RunSssval(scratch, {"gate", spec, "--calibrate", calibrated, "--seeds", "1,2",
                                         "--quiet", "--cache-dir", "c"});
    INFO(cal.out << cal.err);
    REQUIRE(cal.status == 0);
    const auto j = nlohmann::json::parse(ReadWhole(calibrated));
    const double bound = j["image_checks"][0]["bound"];
    CHECK(bound >= 1.25 * measured);
    CHECK_THAT(j["image_checks"][0]["_calibration"].get<std::string>(),
               Catch::StartsWith("seeds 1,2: "));
    const auto recheck = RunSssval(scratch, {"gate", calibrated, "--quiet", "--cache-dir", "c"});
    CHECK(recheck.status == 0);
}

TEST_CASE("image gate: a bad spec is exit 2 naming the key and its line", "[gate]") {
    ScratchDir scratch("image-gate-bad");
    const std::string spec = scratch / "bad.json";
    struct Bad {
        std::string text, says;
    };
    const std::vector<Bad> bad = {
        {ImageSpec("-1"), "key 'image_checks[0].bound'"},
        {ImageSpec("1", R"(,
    {"case": "sphere16", "model": "bd", "pair": "subsurface", "metric": "nosuch", "bound": 1})"),
         "bad.json:9: key 'image_checks[1].metric'"},
        {ImageSpec("1", R"(,
    {"case": "nosuch", "model": "bd", "pair": "front", "metric": "p95", "bound": 1})"),
         "key 'image_checks[1].case'"},
        {ImageSpec("1", R"(,
    {"case": "sphere16", "model": "bd", "pair": "beauty", "metric": "p95", "bound": 1})"),
         "key 'image_checks[1].pair'"},
    };
    for (const Bad& b : bad) {
        INFO(b.says);
        Write(spec, b.text);
        const auto r = RunSssval(scratch, {"gate", spec, "--quiet", "--cache-dir", "c"});
        CHECK(r.status == 2);
        CHECK(LineCount(r.err) == 1);
        CHECK_THAT(r.err, Catch::Contains(b.says));
    }
}

// Issue 23, item 12: the gate's MC render stopped by SIGINT exited 1 (the interruption reached
// main as a plain error); it exits 128 + the signal as validate-render, render and mc do, and
// keeps the render's checkpoint in the cache for the same command to resume.
TEST_CASE("image gate: SIGINT during the MC render exits 130 and keeps the checkpoint", "[gate]") {
    ScratchDir scratch("image-gate-sigint");
    const std::string spec = scratch / "long.json", cache = scratch / "c";
    // 10^6 spp of a 32 x 32 sphere on one thread: hours, so the signal always arrives mid-run
    // (and after the first pass of 1 spp, so that there is a checkpoint to keep).
    Write(spec, R"({
  "name": "long image gate",
  "image_cases": [{"id": "sphere32", "scene": "skin-sphere", "width": 32, "height": 32,
                   "spp": 1000000, "pixel_samples": 1, "sample_spacing_mfp": 1,
                   "irradiance_samples": 8}],
  "image_checks": [{"case": "sphere32", "model": "bd", "pair": "subsurface=sss+single",
                    "metric": "relmse", "bound": 1}]
})");
    const std::string out = scratch / "stdout.txt", err = scratch / "stderr.txt";
    const pid_t pid = sssval::test::StartProcess(
        {SSSVAL_CLI, "gate", spec, "--cache-dir", cache, "--threads", "1"}, out, err,
        scratch.dir.string());
    // The render cache creates ENTRY.partial/ just before the MC render starts (after building
    // the walk geometry; the render then installs its signal handlers): wait for it, then give
    // the render a moment to be under way.
    namespace fs = std::filesystem;
    auto partial_dir = [&]() -> std::string {
        std::error_code ec;
        if (!fs::exists(cache, ec)) return "";
        for (const auto& e : fs::recursive_directory_iterator(cache, ec))
            if (e.is_directory() && e.path().extension() == ".partial") return e.path().string();
        return "";
    };
    std::string partial;
    for (int attempt = 0; attempt < 1200 && partial.empty(); ++attempt) {  // 60 s at most
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        partial = partial_dir();
    }
    REQUIRE_FALSE(partial.empty());
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    ::kill(pid, SIGINT);
    const int status = sssval::test::WaitProcess(pid);
    const std::string text = ReadWhole(err);
    INFO(text);
    CHECK(status == 128 + SIGINT);
    CHECK_THAT(text, Catch::Contains("interrupted at"));
    CHECK_THAT(text, Catch::Contains("resumes it from"));
    CHECK(fs::exists(partial + "/checkpoint.bin"));
    CHECK(ReadWhole(out).empty());  // no table of checks that were never evaluated
}

TEST_CASE("the fast image gate passes", "[gate]") {
    ScratchDir scratch("image-gate-fast");
    const std::string junit = scratch / "images.xml";
    const auto r =
        RunSssval(scratch, {"gate", std::string(SSSVAL_SOURCE_DIR) + "/data/gates/images.json",
                            "--junit", junit, "--no-cache", "--quiet"});
    INFO(r.out << r.err);
    CHECK(r.status == 0);
    const auto root = XmlReader::Parse(ReadWhole(junit));
    CHECK(root->Attr("failures") == "0");
    CHECK(root->Attr("errors") == "0");
}
