// `sssval validate-external` and `sssval imgdiff --test-renders` end to end (issue 22 sections
// 2-4, without Blender): two sssval MC renders with other seeds stand in for "their" renderer;
// they agree with the ground truth, the same renders scaled by 1.05 do not, and bad input
// (size mismatch, missing file, NaN pixel, one render without a standard error) exits 2 with
// one line naming the file, writing nothing.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/exr_io.h"
#include "tests/cli/cli_run.h"

using sssval::test::LineCount;
using sssval::test::ReadWhole;
using sssval::test::RunSssval;
using sssval::test::ScratchDir;

namespace {

// skin-sphere at 16 x 16: "their" renders at kTheirSpp each, the ground truth at kMcSpp.
constexpr const char* kTheirSpp = "128";
constexpr const char* kMcSpp = "256";

void RenderMc(const ScratchDir& scratch, const std::string& seed, const std::string& out,
              const char* spp, const char* size = "16") {
    const auto r =
        RunSssval(scratch, {"render", "skin-sphere", "--method", "mc", "--width", size, "--height",
                            size, "--spp", spp, "--seed", seed, "--out", out, "--quiet"});
    INFO(r.err);
    REQUIRE(r.status == 0);
}

// A copy of an EXR with every beauty value (and standard error) multiplied by factor; and
// optionally without its beauty_stderr, or with one NaN.
void Rewrite(const std::string& from, const std::string& to, double factor,
             bool drop_stderr = false, bool nan = false) {
    sssval::render::ExrFile f = sssval::render::ReadExr(from);
    sssval::render::AovImage out(f.image.Width(), f.image.Height());
    const sssval::render::AovLayer& beauty = f.image.Layer("beauty");
    sssval::render::AovLayer& l = out.AddLayer("beauty", !drop_stderr);
    for (std::size_t i = 0; i < beauty.mean.size(); ++i) {
        l.mean[i] = static_cast<float>(beauty.mean[i] * factor);
        if (!drop_stderr) l.std_error[i] = static_cast<float>(beauty.std_error[i] * factor);
    }
    if (nan) l.mean[out.Index(3, 4, 1)] = std::nanf("");
    sssval::render::WriteExr(to, out, {});
}

std::vector<std::string> Validate(const std::vector<std::string>& renders, const std::string& out) {
    std::vector<std::string> args = {"validate-external", "skin-sphere", "--render"};
    args.insert(args.end(), renders.begin(), renders.end());
    for (const std::string& a :
         {std::string("--spp"), std::string(kMcSpp), std::string("--cache-dir"),
          std::string("cache"), std::string("--out"), out})
        args.push_back(a);
    return args;
}

}  // namespace

TEST_CASE("CLI validate-external: two renders with other seeds agree, scaled by 1.05 they do not") {
    // Rates: the agreement is a test at family-wise alpha = 1 % (its false-failure rate when the
    // variance estimates are right; deterministic for these seeds). The object has 141 mask
    // pixels; its bias has se 0.44 % (measured), so 5 % is 11 se against the Sidak threshold
    // k = 3.7: missed with probability < 1e-12 (detectable with 90 %: 2.2 %).
    ScratchDir scratch("validate-external");
    RenderMc(scratch, "2", "a", kTheirSpp);
    RenderMc(scratch, "3", "b", kTheirSpp);
    const auto agree = RunSssval(scratch, Validate({"a/render.exr", "b/render.exr"}, "v"));
    INFO(agree.out << agree.err);
    REQUIRE(agree.status == 0);
    CHECK(agree.out.rfind("AGREE", 0) == 0);
    for (const char* f : {"v/report.md", "v/report.json", "v/reference.exr", "v/theirs.exr",
                          "v/metrics.json", "v/metrics.csv", "v/errors.exr", "v/strip_beauty.png"})
        CHECK(std::filesystem::exists(scratch / f));
    const auto report = nlohmann::json::parse(ReadWhole(scratch / "v/report.json"));
    CHECK(report["agree"] == true);
    CHECK(report["mc"]["spp"] == 256);
    CHECK(report["mc"]["dof"] == 255);
    CHECK(report["theirs"]["dof"] == 1.0);
    CHECK(report["per_value"]["passed"] == true);
    CHECK(report["region_bias"]["passed"] == true);
    const auto& object = report["region_bias"]["regions"][0];
    CHECK(object["region"] == "mask");
    const double se = object["std_error"].get<double>();
    CHECK(se > 0.0);
    CHECK(std::abs(object["bias"].get<double>()) < 4.0 * se);
    const double detectable = report["region_bias"]["smallest_detectable_bias_object"];
    CHECK(detectable < 0.05);  // what makes the 1.05 case below a fair test
    CHECK_THAT(ReadWhole(scratch / "v/report.md"), Catch::Contains("**Verdict: AGREE**") &&
                                                       Catch::Contains("Smallest detectable bias"));

    // The same through imgdiff: the reference's dof from its attributes (spp 256), the test's
    // from the spread of the two renders.
    const auto imgdiff = RunSssval(
        scratch, {"imgdiff", "v/reference.exr", "--test-renders", "a/render.exr", "b/render.exr",
                  "--layers", "beauty", "--mask", "mask", "--require-agreement", "--out", "d"});
    INFO(imgdiff.err);
    CHECK(imgdiff.status == 0);
    const auto metrics = nlohmann::json::parse(ReadWhole(scratch / "d/metrics.json"));
    CHECK(metrics["z_test"]["reference_dof"] == 255.0);
    CHECK(metrics["z_test"]["test_dof"] == 1.0);
    CHECK(metrics["pairs"][0]["region_bias"]["passed"] == true);

    // Scaled by 1.05: disagree, exit 1, the object named with its bias.
    Rewrite(scratch / "a/render.exr", scratch / "a105.exr", 1.05);
    Rewrite(scratch / "b/render.exr", scratch / "b105.exr", 1.05);
    const auto biased = RunSssval(scratch, Validate({"a105.exr", "b105.exr"}, "w"));
    INFO(biased.out << biased.err);
    CHECK(biased.status == 1);
    CHECK(biased.out.rfind("DISAGREE", 0) == 0);
    CHECK_THAT(biased.err, Catch::Contains("region bias rejected") && Catch::Contains("mask +"));
    const auto w = nlohmann::json::parse(ReadWhole(scratch / "w/report.json"));
    CHECK(w["agree"] == false);
    CHECK(w["mc"]["cache_hit"] == true);  // the ground truth came from the cache
    CHECK(w["region_bias"]["regions"][0]["rejected"] == true);
    CHECK(w["region_bias"]["regions"][0]["bias"].get<double>() ==
          Approx(0.05).margin(5 * w["region_bias"]["regions"][0]["std_error"].get<double>()));
    const auto imgdiff_biased = RunSssval(
        scratch, {"imgdiff", "v/reference.exr", "--test-renders", "a105.exr", "b105.exr",
                  "--layers", "beauty", "--mask", "mask", "--require-agreement", "--out", "e"});
    CHECK(imgdiff_biased.status == 1);
    CHECK_THAT(imgdiff_biased.err, Catch::Contains("region bias rejected"));

    // One render with its own beauty_stderr: accepted as their variance (dof from --render-dof).
    const auto single =
        RunSssval(scratch, {"validate-external", "skin-sphere", "--render", "a/render.exr", "--spp",
                            kMcSpp, "--cache-dir", "cache", "--out", "s", "--quiet"});
    INFO(single.err);
    CHECK(single.status == 0);
    CHECK(nlohmann::json::parse(ReadWhole(scratch / "s/report.json"))["theirs"]["dof"] == 127.0);
}

TEST_CASE("CLI validate-external: bad input exits 2 with one line naming the file") {
    ScratchDir scratch("validate-external-bad");
    RenderMc(scratch, "2", "a", "4");
    RenderMc(scratch, "3", "b", "4");
    RenderMc(scratch, "4", "small", "4", "8");
    Rewrite(scratch / "a/render.exr", scratch / "nan.exr", 1.0, false, true);
    Rewrite(scratch / "a/render.exr", scratch / "plain.exr", 1.0, true);
    struct Case {
        std::vector<std::string> renders;
        std::vector<std::string> extra;
        std::string message;
    };
    const std::vector<Case> cases = {
        {{"a/render.exr", "small/render.exr"},
         {},
         "small/render.exr: 8x8, not the size of a/render.exr (16x16)"},
        {{"a/render.exr"},
         {"--width", "8"},
         "a/render.exr: 16x16, not the size of the ground truth"},
        {{"missing.exr", "b/render.exr"}, {}, "missing.exr"},
        {{"nan.exr", "b/render.exr"},
         {},
         "nan.exr: layer 'beauty' pixel (3, 4) channel G is not finite (nan)"},
        {{"plain.exr"}, {}, "plain.exr: layer 'beauty' has no standard error"},
        {{"a/render.exr", "b/render.exr"}, {"--alpha", "1"}, "--alpha"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args = {"validate-external", "skin-sphere", "--render"};
        args.insert(args.end(), c.renders.begin(), c.renders.end());
        args.insert(args.end(), c.extra.begin(), c.extra.end());
        for (const char* a : {"--spp", "4", "--cache-dir", "cache", "--out", "out"})
            args.emplace_back(a);
        const auto r = RunSssval(scratch, args);
        INFO(c.message << "\n" << r.err);
        CHECK(r.status == 2);
        CHECK(LineCount(r.err) == 1);
        CHECK_THAT(r.err, Catch::Contains(c.message));
        CHECK_FALSE(std::filesystem::exists(scratch / "out"));
        CHECK_FALSE(std::filesystem::exists(scratch / "cache"));
    }
    // imgdiff: TEST.exr and --test-renders together, a NaN in one of the renders.
    for (const auto& [args, message] :
         {std::pair<std::vector<std::string>, std::string>{
              {"imgdiff", "a/render.exr", "b/render.exr", "--test-renders", "a/render.exr",
               "b/render.exr", "--out", "out"},
              "not both"},
          {{"imgdiff", "a/render.exr", "--test-renders", "b/render.exr", "nan.exr", "--out", "out"},
           "nan.exr: layer 'beauty' pixel (3, 4) channel G is not finite (nan)"}}) {
        const auto r = RunSssval(scratch, args);
        INFO(r.err);
        CHECK(r.status == 2);
        CHECK(LineCount(r.err) == 1);
        CHECK_THAT(r.err, Catch::Contains(message));
        CHECK_FALSE(std::filesystem::exists(scratch / "out"));
    }
}
