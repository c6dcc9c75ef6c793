// `sssval imgdiff`: the outputs of a passing comparison, gates giving exit 1, and bad input
// giving exit 2 with one line and no output directory.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "render/exr_io.h"
#include "render/png_io.h"
#include "tests/cli/cli_run.h"

using Catch::Contains;
using sssval::test::RunSssval;
using sssval::test::ScratchDir;
namespace render = sssval::render;
namespace fs = std::filesystem;

namespace {

// 16 x 8 reference: beauty 0.5 with stderr 0.01, a mask on the left half; test: beauty =
// 0.5 * scale.
void WriteImages(const ScratchDir& scratch, double scale, bool nan_in_test = false,
                 int test_width = 16) {
    render::AovImage ref(16, 8), test(test_width, 8);
    ref.AddLayer("beauty", true);
    ref.AddLayer("mask", false);  // AddLayer invalidates earlier references: look up below
    auto& rb = ref.Layer("beauty");
    auto& rm = ref.Layer("mask");
    auto& tb = test.AddLayer("beauty", false);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x)
            for (int c = 0; c < 3; ++c) {
                const std::size_t i = ref.Index(x, y, c);
                rb.mean[i] = 0.5f;
                rb.std_error[i] = 0.01f;
                rm.mean[i] = x < 8 ? 1.0f : 0.0f;
                if (x < test_width) tb.mean[test.Index(x, y, c)] = static_cast<float>(0.5 * scale);
            }
    if (nan_in_test) tb.mean[test.Index(5, 3, 2)] = std::nanf("");
    render::WriteExr(scratch / "ref.exr", ref, {});
    render::WriteExr(scratch / "test.exr", test, {});
}

}  // namespace

TEST_CASE("imgdiff writes metrics, error maps and a strip", "[cli][imgdiff]") {
    ScratchDir scratch("imgdiff-ok");
    WriteImages(scratch, 1.004);  // 0.4 % brighter: z = 0.002 / 0.01 = 0.2
    const auto run =
        RunSssval(scratch, {"imgdiff", "ref.exr", "test.exr", "--out", "out", "--mask", "mask",
                            "--max-relmse", "1e-4", "--max-bias", "1", "--max-z3-fraction", "0"});
    INFO(run.err);
    REQUIRE(run.status == 0);
    CHECK(sssval::test::LineCount(run.out) == 1);
    CHECK_THAT(run.out, Contains("beauty: relmse") && Contains("eps 0.01") &&
                            Contains("sidak pass") && Contains("'mask' (64 px)"));
    for (const char* f : {"metrics.json", "metrics.csv", "errors.exr", "strip_beauty.png"})
        CHECK(fs::exists(scratch.dir / "out" / f));
    const auto json =
        nlohmann::json::parse(sssval::test::ReadWhole(scratch.dir / "out/metrics.json"));
    CHECK(json["eps"] == 0.01);
    const auto& rgb = json["pairs"][0]["channels"]["rgb"];
    CHECK(rgb["mask"]["values"] == 192);
    CHECK(rgb["all"]["bias_percent"].get<double>() == Approx(0.4).epsilon(1e-4));
    CHECK(rgb["all"]["z_passed"] == true);
    const std::string csv = sssval::test::ReadWhole(scratch.dir / "out/metrics.csv");
    CHECK_THAT(csv, Contains("layer,channel,region,metric,value,eps\n") &&
                        Contains("beauty,y,mask,relmse,"));
    const render::ExrFile errors = render::ReadExr(scratch / "out/errors.exr");
    for (const char* layer : {"beauty_abs", "beauty_rel", "beauty_signed_rel", "beauty_z"})
        CHECK(errors.image.HasLayer(layer));
    CHECK(errors.image.Mean("beauty_z", 3, 3)[0] == Approx(0.2).epsilon(1e-3));
    const render::Rgba8Image strip = render::ReadPngRgba8(scratch / "out/strip_beauty.png");
    CHECK(strip.width > 4 * 16);
}

TEST_CASE("imgdiff gates exit 1 naming the metric", "[cli][imgdiff]") {
    ScratchDir scratch("imgdiff-gate");
    WriteImages(scratch, 1.1);  // 10 % bias, z = 5
    auto run = RunSssval(scratch, {"imgdiff", "ref.exr", "test.exr", "--out", "out", "--max-bias",
                                   "5", "--max-p95", "0.5"});
    CHECK(run.status == 1);
    CHECK(sssval::test::LineCount(run.err) == 1);
    CHECK_THAT(run.err, Contains("|bias| 10") && Contains("--max-bias 5"));
    CHECK(fs::exists(scratch.dir / "out/metrics.json"));  // the outputs are still written
    run = RunSssval(scratch, {"imgdiff", "ref.exr", "test.exr", "--out", "out2", "--max-relmse",
                              "1e-3", "--max-z3-fraction", "0.5"});
    CHECK(run.status == 1);
    CHECK(sssval::test::LineCount(run.err) == 2);
    CHECK_THAT(run.err, Contains("relmse") && Contains("fraction |z| > 3 1"));
}

TEST_CASE("imgdiff bad input exits 2 with one line and writes nothing", "[cli][imgdiff]") {
    ScratchDir scratch("imgdiff-bad");
    WriteImages(scratch, 1.0);
    struct Case {
        std::vector<std::string> args;
        const char* message;
    };
    const std::vector<Case> cases = {
        {{"missing.exr", "test.exr"}, "missing.exr"},
        {{"ref.exr", "test.exr", "--layers", "nope"}, "no layer 'nope'"},
        {{"ref.exr", "test.exr", "--layers", "Beauty"}, "--layers"},
        {{"ref.exr", "test.exr", "--mask", "alpha"}, "--mask 'alpha'"},
        {{"ref.exr", "test.exr", "--crop", "0,0,17,8"}, "outside the 16x8 image"},
        {{"ref.exr", "test.exr", "--crop", "0,0,x,8"}, "--crop"},
        {{"ref.exr", "test.exr", "--eps", "0"}, "--eps"},
        {{"ref.exr", "test.exr", "--eps", "nan"}, "--eps"},
        {{"ref.exr", "test.exr", "--max-relmse", "-1"}, "--max-relmse"},
        {{"ref.exr", "test.exr", "--rel-range", "abc"}, "--rel-range"},
        {{"ref.exr", "test.exr", "--alpha", "1"}, "--alpha"},
        {{"ref.exr", "test.exr", "--metric", "ssim"}, "--metric 'ssim'"},
        {{"ref.exr", "test.exr", "--metric", "flip", "--ppd", "0"}, "--ppd"},
        {{"ref.exr", "test.exr", "--ppd", "30"}, "--ppd '30': only with --metric flip"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args = {"imgdiff"};
        args.insert(args.end(), c.args.begin(), c.args.end());
        args.insert(args.end(), {"--out", "out"});
        const auto run = RunSssval(scratch, args);
        INFO(args[1] << " " << run.err);
        CHECK(run.status == 2);
        CHECK(sssval::test::LineCount(run.err) == 1);
        CHECK_THAT(run.err, Contains(c.message));
        CHECK_FALSE(fs::exists(scratch.dir / "out"));
    }
    WriteImages(scratch, 1.0, true);
    auto run = RunSssval(scratch, {"imgdiff", "ref.exr", "test.exr", "--out", "out"});
    CHECK(run.status == 2);
    CHECK_THAT(run.err, Contains("test: layer 'beauty' pixel (5, 3) channel B is not finite"));
    CHECK_FALSE(fs::exists(scratch.dir / "out"));
    WriteImages(scratch, 1.0, false, 15);
    run = RunSssval(scratch, {"imgdiff", "ref.exr", "test.exr", "--out", "out"});
    CHECK(run.status == 2);
    CHECK_THAT(run.err, Contains("differ in size (16x8 and 15x8)"));
    CHECK_FALSE(fs::exists(scratch.dir / "out"));
}

TEST_CASE("imgdiff --reference-halves reports the reference's noise floor", "[cli][imgdiff]") {
    ScratchDir scratch("imgdiff-halves");
    WriteImages(scratch, 1.0);
    for (const auto& [file, value] :
         {std::pair<const char*, float>{"a.exr", 0.49f}, {"b.exr", 0.51f}}) {
        render::AovImage half(16, 8);
        auto& layer = half.AddLayer("beauty", true);
        std::fill(layer.mean.begin(), layer.mean.end(), value);
        std::fill(layer.std_error.begin(), layer.std_error.end(), 0.014f);
        render::WriteExr(scratch / file, half, {});
    }
    auto run = RunSssval(scratch, {"imgdiff", "ref.exr", "test.exr", "--out", "out",
                                   "--reference-halves", "a.exr", "b.exr"});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto json =
        nlohmann::json::parse(sssval::test::ReadWhole(scratch.dir / "out/metrics.json"));
    const auto& floor = json["pairs"][0]["channels"]["r"]["noise_floor_all"];
    CHECK(floor["mae"].get<double>() == Approx(0.02).epsilon(1e-5));
    CHECK(json["pairs"][0]["has_noise_floor"] == true);
    run = RunSssval(scratch, {"imgdiff", "ref.exr", "test.exr", "--out", "out3",
                              "--reference-halves", "a.exr", "missing.exr"});
    CHECK(run.status == 2);
    CHECK_THAT(run.err, Contains("missing.exr"));
}

TEST_CASE("imgdiff over an empty mask fails its gates and writes no metric", "[cli][imgdiff]") {
    ScratchDir scratch("imgdiff-empty-mask");
    WriteImages(scratch, 10.0);
    // The crop keeps the right half only, where the mask is 0: no pixel is in it.
    const auto run = RunSssval(scratch, {"imgdiff", "ref.exr", "test.exr", "--out", "out", "--mask",
                                         "mask", "--crop", "8,0,16,8", "--max-relmse", "1e-6"});
    CHECK(run.status == 1);
    CHECK_THAT(run.err, Contains("0 pixels (empty mask)") && Contains("--max-relmse"));
    CHECK_THAT(run.out, Contains("(0 px)") && !Contains("pass"));
    const auto json =
        nlohmann::json::parse(sssval::test::ReadWhole(scratch.dir / "out/metrics.json"));
    const auto& mask = json["pairs"][0]["channels"]["rgb"]["mask"];
    CHECK(mask["values"] == 0);
    CHECK(mask["relmse"].is_null());
    CHECK(mask["z_passed"].is_null());
    CHECK(json["pairs"][0]["channels"]["rgb"]["all"]["relmse"].get<double>() > 1);
    const std::string csv = sssval::test::ReadWhole(scratch.dir / "out/metrics.csv");
    CHECK_THAT(csv, Contains("beauty,rgb,mask,values,0,") && !Contains("beauty,rgb,mask,relmse"));
}

TEST_CASE("imgdiff --metric flip adds HDR-FLIP to the files, the strip and the summary",
          "[cli][imgdiff][flip]") {
    ScratchDir scratch("imgdiff-flip");
    WriteImages(scratch, 2.0);  // uniform grey 0.5 against 1.0
    const auto plain = RunSssval(scratch, {"imgdiff", "ref.exr", "test.exr", "--out", "plain"});
    REQUIRE(plain.status == 0);
    const auto run = RunSssval(scratch, {"imgdiff", "ref.exr", "test.exr", "--out", "out", "--mask",
                                         "mask", "--metric", "flip"});
    INFO(run.err);
    REQUIRE(run.status == 0);
    CHECK_THAT(run.out, Contains("HDR-FLIP mean 0.1448"));
    // The uniform pair of tests/compare/test_flip.cpp: 0.1447526 at every pixel, derived there
    // by hand from the exposures, the tone curve and the colour pipeline.
    const auto json =
        nlohmann::json::parse(sssval::test::ReadWhole(scratch.dir / "out/metrics.json"));
    const auto& flip = json["pairs"][0]["flip"];
    CHECK(flip["variant"] == "HDR-FLIP");
    CHECK(flip["exposures"] == 2);
    CHECK(flip["all"]["mean"].get<double>() == Approx(0.1447526).margin(2e-6));
    CHECK(flip["mask"]["values"] == 64);
    CHECK(flip["mask"]["max"].get<double>() == Approx(0.1447526).margin(2e-6));
    const auto plain_json =
        nlohmann::json::parse(sssval::test::ReadWhole(scratch.dir / "plain/metrics.json"));
    CHECK(plain_json["pairs"][0]["flip"].is_null());
    CHECK_THAT(sssval::test::ReadWhole(scratch.dir / "out/metrics.csv"),
               Contains("beauty,flip,mask,flip_mean,"));
    const render::ExrFile errors = render::ReadExr(scratch / "out/errors.exr");
    REQUIRE(errors.image.HasLayer("beauty_flip"));
    CHECK(errors.image.Mean("beauty_flip", 3, 3)[1] == Approx(0.1447526).margin(2e-6));
    CHECK(errors.image.HasLayer("beauty_flip_exposure"));
    // One panel more than without FLIP.
    const int with = render::ReadPngRgba8(scratch / "out/strip_beauty.png").width;
    const int without = render::ReadPngRgba8(scratch / "plain/strip_beauty.png").width;
    CHECK(with > without);
}
