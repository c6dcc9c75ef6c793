// `sssval validate-render --oracle` (issue 21, part 1): the oracle (the MC's own profile of the
// flat medium) rendered by the diffusion pipeline splits each model's error into the profile's
// and the method's. On a flat block, 30 mean free paths in every direction from the view, the
// pipeline's method error must vanish within noise: the oracle render equals the MC render.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli/cli_run.h"

using namespace sssval;

namespace {

// mfp 1/sigma_t' = 1.96 mm; the block's faces other than the top are 30 mfp from the view.
const char* const kFlatBlock = R"({
  "camera": {"type": "orthographic", "position": [0, 60, 0], "look_at": [0, 0, 0],
             "up": [0, 0, -1], "view_width": 10, "width": 16, "height": 16},
  "environment": {"type": "constant", "radiance": 1},
  "objects": [{"name": "block", "shape": {"type": "box", "size": [120, 80, 120]},
               "material": {"type": "translucent", "mua": 0.01, "mus": 0.5, "g": 0,
                            "eta": 1.3}}]
})";

// A wide, thin slab (docs/rendering.md#like-for-like-pairs): 2 transport mfp thick (1/sigma_t'
// = 1 mm), 24 mm = 24 mfp wide (the diffusion length 1/sigma_tr is 1.8 mm, so the sides are 6
// of them from the view), lit on both faces by a constant environment and seen from above at
// its middle: there a laterally infinite slab is exact, so the MC's own slab R and T rendered
// by the pipeline (oracle@auto-thickness) must give the MC render's multiply scattered light on
// both sides, and the semi-infinite oracle must not.
const char* const kThinSlab = R"({
  "camera": {"type": "orthographic", "position": [0, 60, 0], "look_at": [0, 0, 0],
             "up": [0, 0, -1], "view_width": 4, "width": 12, "height": 12},
  "environment": {"type": "constant", "radiance": 1},
  "objects": [{"name": "slab", "shape": {"type": "box", "size": [24, 2, 24]},
               "material": {"type": "translucent", "mua": 0.1, "mus": 0.9, "g": 0,
                            "eta": 1.3}}]
})";

const nlohmann::json* Row(const nlohmann::json& report, const std::string& model) {
    for (const auto& m : report["models"])
        if (m["model"] == model) return &m;
    return nullptr;
}

const nlohmann::json* Pair(const nlohmann::json& row, const std::string& pair) {
    for (const auto& p : row["pairs"])
        if (p["pair"] == pair) return &p;
    return nullptr;
}

}  // namespace

TEST_CASE("validate-render --oracle: no method error on a flat block; the split adds up",
          "[cli][oracle]") {
    test::ScratchDir s("validate-oracle");
    std::ofstream(s / "block.json") << kFlatBlock;
    const std::vector<std::string> args = {"validate-render",
                                           "block.json",
                                           "--models",
                                           "bd",
                                           "--oracle",
                                           "--oracle-photons",
                                           "200000",
                                           "--spp",
                                           "256",
                                           "--pixel-samples",
                                           "1",
                                           "--sample-spacing",
                                           "0.5",
                                           "--irradiance-samples",
                                           "64",
                                           "--out",
                                           "v",
                                           "--cache-dir",
                                           "c",
                                           "--quiet"};
    const auto run = test::RunSssval(s, args);
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(test::ReadWhole(s / "v/report.json"));
    const nlohmann::json* oracle = Row(report, "oracle");
    const nlohmann::json* bd = Row(report, "bd");
    REQUIRE(oracle != nullptr);
    REQUIRE(bd != nullptr);
    // The method error over the block: within 3 of its standard errors (the oracle's splits
    // and the MC render's noise; a two-sided 3-sigma bound fails 0.3 % of seeds for an exact
    // method) plus 0.5 %, the quadrature error the pipeline is allowed at a map spacing of
    // 0.5 mfp (measured: -0.06 +- 0.10 % at 1024 spp, -0.26 +- 0.10 % at 0.25 mfp).
    const auto& pair = (*oracle)["pairs"][0];
    REQUIRE(pair["pair"] == "subsurface=sss+single");
    const double method = pair["bias_percent"], noise = pair["oracle_noise"]["bias_percent"];
    INFO("method error " << method << " +- " << noise << " %");
    CHECK(noise > 0.0);
    CHECK(std::abs(method) <= 3.0 * noise + 0.5);
    // The same for the multiply scattered light alone (the front-lit part: the pair the
    // profiles model, docs/rendering.md#like-for-like-pairs).
    const nlohmann::json* front = Pair(*oracle, "multiple_front=sss_front");
    REQUIRE(front != nullptr);
    const double front_method = (*front)["bias_percent"],
                 front_noise = (*front)["oracle_noise"]["bias_percent"];
    INFO("multiple_front method error " << front_method << " +- " << front_noise << " %");
    CHECK(std::abs(front_method) <= 3.0 * front_noise + 0.5);
    // bd's error on this flat medium is the profile's: the split says so, and its parts
    // compose to the total ((1 + total) = (1 + profile)(1 + method), in ratios).
    const auto& split = (*bd)["error_split"][0];
    REQUIRE(split["region"] == "all");
    const double total = split["total_bias_percent"], profile = split["profile_bias_percent"];
    CHECK(split["method_bias_percent"].get<double>() == method);
    CHECK(1.0 + total / 100.0 ==
          Approx((1.0 + profile / 100.0) * (1.0 + method / 100.0)).epsilon(1e-3));
    CHECK(std::abs(profile) > 3.0);  // bd is several per cent off here (about +9 %)
    CHECK_THAT(split["dominant"].get<std::string>(), Catch::StartsWith("profile"));
    const std::string md = test::ReadWhole(s / "v/report.md");
    CHECK_THAT(md, Catch::Contains("Where the error comes from"));

    // The second run takes everything from the caches (renders and MC references).
    const auto again = test::RunSssval(s, args);
    REQUIRE(again.status == 0);
    const auto report2 = nlohmann::json::parse(test::ReadWhole(s / "v/report.json"));
    CHECK((*Row(report2, "oracle"))["cache_hit"] == true);
    CHECK((*Row(report2, "oracle"))["pairs"] == (*oracle)["pairs"]);
}

TEST_CASE("validate-render --oracle: no method error inside a wide thin slab with auto thickness",
          "[cli][oracle]") {
    test::ScratchDir s("validate-oracle-slab");
    std::ofstream(s / "slab.json") << kThinSlab;
    const auto run = test::RunSssval(s, {"validate-render",
                                         "slab.json",
                                         "--models",
                                         "qd@auto-thickness",
                                         "--oracle",
                                         "--oracle-photons",
                                         "100000",
                                         "--spp",
                                         "256",
                                         "--pixel-samples",
                                         "1",
                                         "--sample-spacing",
                                         "0.5",
                                         "--irradiance-samples",
                                         "64",
                                         "--out",
                                         "v",
                                         "--cache-dir",
                                         "c",
                                         "--quiet"});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(test::ReadWhole(s / "v/report.json"));
    const nlohmann::json* slab = Row(report, "oracle@auto-thickness");
    const nlohmann::json* semi = Row(report, "oracle");
    REQUIRE(slab != nullptr);
    REQUIRE(semi != nullptr);
    for (const char* name : {"multiple_front=sss_front", "multiple_back=sss_back"}) {
        INFO(name);
        const nlohmann::json* pair = Pair(*slab, name);
        REQUIRE(pair != nullptr);
        // Within 3 standard errors (the MC render's, about 0.8 %, dominates the oracle splits'
        // spread) plus the 0.5 % the pipeline's quadrature is allowed at a map spacing of 0.5
        // mfp, as on the flat block: a two-sided 3-sigma bound fails about 0.3 % of seeds per
        // pair for an exact method, 0.5 % for the two. Measured: +0.34 +- 0.8 % (front), -0.01
        // +- 0.9 % (back).
        const double method = (*pair)["bias_percent"];
        const double noise = (*pair)["oracle_noise"]["bias_percent"];
        INFO("method error " << method << " +- " << noise << " %");
        CHECK(noise > 0.0);
        CHECK(std::abs(method) <= 3.0 * noise + 0.5);
    }
    // The test can tell: the semi-infinite profiles put the back-lit light along the surface
    // and reflect what the slab transmits (measured +12 % front, -48 % back).
    CHECK((*Pair(*semi, "multiple_front=sss_front"))["bias_percent"].get<double>() > 6.0);
    CHECK((*Pair(*semi, "multiple_back=sss_back"))["bias_percent"].get<double>() < -30.0);
}

TEST_CASE("validate-render --oracle: bad options exit 2", "[cli][oracle]") {
    test::ScratchDir s("validate-oracle-bad");
    for (const auto& [option, value] :
         {std::pair{"--oracle-splits", "1"}, {"--oracle-photons", "10"}}) {
        const auto run = test::RunSssval(
            s, {"validate-render", "skin-sphere", "--oracle", option, value, "--out", "v"});
        CHECK(run.status == 2);
        CHECK_THAT(run.err, Catch::Contains(option));
    }
}
