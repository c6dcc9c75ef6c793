// Your own profile under test (issue 20), end to end: profile tables (--profile) and C plugins
// (--plugin, SSSVAL_PLUGIN_PATH, a gate spec's "profiles" and "plugins") in profile, compare,
// gate, sweep, render --method diffusion and validate-render; the example plugin against the
// built-in dipole; and bad tables and plugins (exit 2, one line naming the file).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "render/exr_io.h"
#include "tests/cli/cli_run.h"

using namespace sssval;
using Catch::Matchers::Contains;

namespace {

const std::string kPlugin =
    std::string(SSSVAL_BINARY_DIR) + "/examples/plugin/libsssval_dipole_plugin.so";

std::string BadPlugin(const std::string& kind) {
    return std::string(SSSVAL_BINARY_DIR) + "/tests/plugins/libbad_plugin_" + kind + ".so";
}

int Lines(const std::string& text) {
    return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// The data rows of an `sssval profile` CSV: cells by column name, one map per row.
std::vector<std::map<std::string, std::string>> CsvRows(const std::string& csv) {
    std::istringstream in(csv);
    std::string line;
    std::vector<std::string> names;
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> cells;
        std::stringstream cells_in(line);
        for (std::string cell; std::getline(cells_in, cell, ',');) cells.push_back(cell);
        if (line.back() == ',') cells.emplace_back();
        if (names.empty()) {
            names = cells;
            continue;
        }
        std::map<std::string, std::string> row;
        for (size_t i = 0; i < names.size() && i < cells.size(); ++i) row[names[i]] = cells[i];
        rows.push_back(row);
    }
    return rows;
}

// The rows of a compare summary.json by id, without their timing.
std::map<std::string, nlohmann::json> CompareRows(const std::string& summary_path) {
    const auto summary = nlohmann::json::parse(test::ReadWhole(summary_path));
    std::map<std::string, nlohmann::json> rows;
    for (nlohmann::json row : summary["media"][0]["rows"]) {
        row.erase("model_seconds");
        rows[row["id"].get<std::string>()] = row;
    }
    return rows;
}

// Every number of a and b agrees to rel (and the strings exactly), walking the JSON.
void CheckJsonClose(const nlohmann::json& a, const nlohmann::json& b, double rel,
                    const std::string& where) {
    INFO(where);
    REQUIRE(a.type() == b.type());
    if (a.is_number_float()) {
        CHECK(a.get<double>() == Approx(b.get<double>()).epsilon(rel).margin(1e-300));
    } else if (a.is_object()) {
        for (const auto& [key, value] : a.items())
            if (key != "id" && key != "models" && key != "pairing")
                CheckJsonClose(value, b.at(key), rel, where + "." + key);
    } else if (a.is_array()) {
        REQUIRE(a.size() == b.size());
        for (size_t i = 0; i < a.size(); ++i)
            CheckJsonClose(a[i], b[i], rel, where + "[" + std::to_string(i) + "]");
    } else {
        CHECK(a == b);
    }
}

const std::vector<std::string> kQuickMc = {"--photons",  "20000",   "--bins",      "30",
                                           "--no-plots", "--quiet", "--cache-dir", "cache"};

std::vector<std::string> With(std::vector<std::string> head, const std::vector<std::string>& tail) {
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
}

}  // namespace

TEST_CASE("user models: a profile file is a table, and the table is the model",
          "[cli][user_models]") {
    test::ScratchDir s("user-table");
    // bd for skin1:R, 50 radii per decade: the documented accuracy of a table (1e-4).
    const auto made = test::RunSssval(
        s, {"profile", "--model", "bd", "--material", "skin1:R", "--r-min", "0.001", "--r-max",
            "100", "--bins", "251", "--log", "--total", "--out", "bd.csv"});
    REQUIRE(made.status == 0);
    const auto run = test::RunSssval(
        s, {"profile", "--model", "bd,mine", "--profile", "mine=bd.csv", "--material", "skin1:R",
            "--r", "0.0005,0.013,0.7,3.3,42,200", "--total"});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto rows = CsvRows(run.out);
    REQUIRE(rows.size() == 7);
    for (size_t i : {1, 2, 3, 4}) {
        INFO("r = " << rows[i].at("r"));
        CHECK(std::stod(rows[i].at("mine")) == Approx(std::stod(rows[i].at("bd"))).epsilon(1e-4));
        CHECK(rows[i].at("mine_flags") == "ok");
    }
    // Beyond the table's radii: not defined (an empty cell), never extrapolated.
    for (size_t i : {0, 5}) {
        CHECK(rows[i].at("mine").empty());
        CHECK(rows[i].at("mine_flags") == "outside-table");
    }
    // The total row of the file is the table's total.
    CHECK(rows[6].at("mine") == rows[6].at("bd"));
    CHECK_THAT(run.out, Contains("# model[mine]: table bd.csv#bd"));
    // `--model all` lists the user's model after the built-in ones.
    const auto all = test::RunSssval(
        s, {"profile", "--profile", "mine=bd.csv", "--material", "skin1:R", "--r", "1"});
    REQUIRE(all.status == 0);
    CHECK_THAT(all.out, Contains(",ext,mine,"));
}

TEST_CASE("user models: bad tables and plugins exit 2 with one line naming the file",
          "[cli][user_models]") {
    test::ScratchDir s("user-bad");
    std::ofstream(s / "skin.csv") << "# light: multiple\n# normalisation: entered\n# units: mm\n"
                                     "# mua: 0.032\n# mus: 0.74\n# eta: 1.3\nr,R\n0.1,2\n1,1\n";
    std::ofstream(s / "broken.csv") << "# light: multiple\n# units: mm\nr,R\n0.1,2\n";
    struct Case {
        std::vector<std::string> args;
        std::string expected;
    };
    const std::vector<std::string> profile = {"profile", "--r", "1"};
    const Case cases[] = {
        // A table of another medium (skin1:G) is refused, naming the key and its line.
        {With(profile, {"--model", "mine", "--profile", "mine=skin.csv", "--material", "skin1:G"}),
         "skin.csv:4: key 'mua': 0.032 but the medium it is used for has 0.17"},
        {With(profile,
              {"--model", "mine", "--profile", "mine=broken.csv", "--mua", "1", "--mus", "1"}),
         "--profile mine=broken.csv: broken.csv: key 'normalization': missing"},
        {With(profile, {"--profile", "mine=missing.csv", "--mua", "1", "--mus", "1"}),
         "missing.csv"},
        {With(profile, {"--profile", "skin.csv", "--mua", "1", "--mus", "1"}),
         "expected NAME=FILE"},
        {With(profile, {"--profile", "bd=skin.csv", "--mua", "1", "--mus", "1"}),
         "is a built-in model's"},
        {With(profile,
              {"--profile", "a=skin.csv", "--profile", "a=broken.csv", "--mua", "1", "--mus", "1"}),
         "broken.csv"},
        {With(profile, {"--plugin", "nowhere.so", "--mua", "1", "--mus", "1"}),
         "--plugin nowhere.so: no such file"},
        {With(profile, {"--plugin", "skin.csv", "--mua", "1", "--mus", "1"}),
         "not a loadable shared library"},
        {With(profile, {"--plugin", BadPlugin("no_entry"), "--mua", "1", "--mus", "1"}),
         "exports no sssval_plugin_entry"},
        {With(profile, {"--plugin", BadPlugin("abi"), "--mua", "1", "--mus", "1"}),
         "built for plugin ABI version 99, this sssval reads 1"},
        {With(profile, {"--plugin", BadPlugin("duplicate"), "--mua", "1", "--mus", "1"}),
         "model name 'badmodel' exported twice"},
        {With(profile, {"--plugin", BadPlugin("builtin_name"), "--mua", "1", "--mus", "1"}),
         "model name 'dipole' is taken (a built-in model)"},
        {With(profile, {"--plugin", BadPlugin("ok"), "--plugin", BadPlugin("duplicate"), "--mua",
                        "1", "--mus", "1"}),
         "exported twice"},
        // Evaluation: a NaN, a status, an exception from the plugin.
        {{"profile", "--plugin", BadPlugin("nan"), "--model", "badmodel", "--r", "0.5,2", "--mua",
          "1", "--mus", "1"},
         "model badmodel for sigma_a=1/mm"},
        {{"profile", "--plugin", BadPlugin("status"), "--model", "badmodel", "--mua", "1", "--mus",
          "1"},
         "R returned status 3"},
        {{"profile", "--plugin", BadPlugin("throws"), "--model", "badmodel", "--mua", "1", "--mus",
          "1"},
         "R threw: the plugin's own error"},
    };
    for (const Case& c : cases) {
        std::string line;
        for (const std::string& a : c.args) line += a + " ";
        INFO(line);
        const auto run = test::RunSssval(s, c.args);
        CHECK(run.status == 2);
        CHECK(Lines(run.err) == 1);
        CHECK_THAT(run.err, Contains(c.expected));
        CHECK(run.out.empty());
    }
    // The NaN's message says where: the radius and the value.
    const auto nan = test::RunSssval(s, {"profile", "--plugin", BadPlugin("nan"), "--model",
                                         "badmodel", "--r", "0.5,2", "--mua", "1", "--mus", "1"});
    CHECK_THAT(nan.err, Contains("R at r = 2 mm is nan"));
    // A negative value is kept and flagged, as sssval flags its own.
    const auto negative =
        test::RunSssval(s, {"profile", "--plugin", BadPlugin("negative"), "--model", "badmodel",
                            "--r", "0.5", "--mua", "1", "--mus", "1"});
    REQUIRE(negative.status == 0);
    CHECK(CsvRows(negative.out).at(0).at("badmodel_flags") == "outside-domain");
}

TEST_CASE("user models: the example plugin is the built-in dipole in compare",
          "[cli][user_models]") {
    test::ScratchDir s("user-plugin-compare");
    const auto run = test::RunSssval(s, With({"compare", "--mua", "0.05", "--mus", "1", "--eta",
                                              "1.3", "--models", "dipole,cdipole,mine", "--plugin",
                                              kPlugin, "--profile", "mine=dip.csv", "--out", "out"},
                                             kQuickMc));
    // The table does not exist yet: nothing runs.
    CHECK(run.status == 2);
    CHECK(!std::filesystem::exists(s / "out"));
    const auto table =
        test::RunSssval(s, {"profile", "--model", "dipole", "--mua", "0.05", "--mus", "1", "--eta",
                            "1.3", "--r-min", "0.0001", "--r-max", "200", "--bins", "301", "--log",
                            "--total", "--out", "dip.csv"});
    REQUIRE(table.status == 0);
    const auto compared =
        test::RunSssval(s, With({"compare", "--mua", "0.05", "--mus", "1", "--eta", "1.3",
                                 "--models", "dipole,cdipole,mine", "--plugin", kPlugin,
                                 "--profile", "mine=dip.csv", "--out", "out"},
                                kQuickMc));
    INFO(compared.err);
    REQUIRE(compared.status == 0);
    // The user's rows are in the printed table and the reports, as built-in rows are.
    for (const char* id : {"cdipole", "cdipole+ss", "cdipole@total", "mine", "mine+ss"})
        CHECK_THAT(compared.out, Contains(id));
    const auto rows = CompareRows(s / "out/summary.json");
    // The plugin written in C against include/sssval/plugin.h: every number of its rows
    // equals the built-in dipole's to 1e-12 relative (issue 20).
    for (const std::string suffix : {"", "+ss", "@total"})
        CheckJsonClose(rows.at("cdipole" + suffix), rows.at("dipole" + suffix), 1e-12,
                       "cdipole" + suffix);
    // The table of the dipole at 60 radii per decade: within the interpolation error.
    CHECK(rows.at("mine")["R"]["all"]["l1"].get<double>() ==
          Approx(rows.at("dipole")["R"]["all"]["l1"].get<double>()).epsilon(1e-3));
    const std::string errors = test::ReadWhole(s / "out/errors.csv");
    CHECK_THAT(errors, Contains("cdipole"));
}

TEST_CASE("user models: a gate spec names its tables and plugins", "[cli][user_models]") {
    test::ScratchDir s("user-gate");
    std::filesystem::create_directories(s / "ci");
    const auto table = test::RunSssval(
        s, {"profile", "--model", "bd", "--mua", "0.05", "--mus", "1", "--eta", "1.3", "--r-min",
            "0.0001", "--r-max", "200", "--bins", "301", "--log", "--total", "--out", "ci/bd.csv"});
    REQUIRE(table.status == 0);
    // Paths relative to the spec's folder; the checks name the user's rows.
    std::ofstream(s / "ci/gate.json")
        << R"({"profiles": {"mine": "bd.csv"}, "plugins": [")" << kPlugin << R"("],
  "defaults": {"photons": 20000, "bins": 30},
  "cases": [{"id": "c", "medium": {"mua": 0.05, "mus": 1, "g": 0, "eta": 1.3}}],
  "checks": [
    {"case": "c", "model": "mine+ss", "metric": "l1", "bound": 0.5},
    {"case": "c", "model": "cdipole", "metric": "total_rel_error", "bound": 10},
    {"case": "c", "model": "cdipole@total", "metric": "l1", "bound": 1e-9}]})";
    const auto run = test::RunSssval(
        s, {"gate", "ci/gate.json", "--cache-dir", "cache", "--junit", "junit.xml", "--quiet"});
    INFO(run.out << run.err);
    CHECK(run.status == 1);  // the last bound is impossible: the check ran and failed
    CHECK_THAT(run.out, Contains("2/3 checks passed"));
    CHECK_THAT(test::ReadWhole(s / "junit.xml"), Contains("mine+ss"));
    // A table the spec names that does not exist: the spec's key and line.
    std::ofstream(s / "ci/bad.json") << R"({"profiles": {"mine": "none.csv"},
  "cases": [{"id": "c", "medium": {"mua": 0.05, "mus": 1, "g": 0, "eta": 1}}],
  "checks": [{"case": "c", "model": "mine", "metric": "l1", "bound": 1}]})";
    const auto bad = test::RunSssval(s, {"gate", "ci/bad.json", "--quiet"});
    CHECK(bad.status == 2);
    CHECK(Lines(bad.err) == 1);
    CHECK_THAT(bad.err, Contains("bad.json:1: key 'profiles.mine'"));
}

TEST_CASE("user models: SSSVAL_PLUGIN_PATH, sweep and a diffusion render", "[cli][user_models]") {
    test::ScratchDir s("user-render");
    // A plugin model renders bitwise as the built-in dipole (the same numbers reach the
    // renderer's profile tables).
    const std::vector<std::string> quick = {
        "--width", "8",      "--height", "8", "--sample-spacing", "1.5", "--irradiance-samples",
        "4",       "--quiet"};
    const auto dipole = test::RunSssval(s, With({"render", "skin-sphere", "--method", "diffusion",
                                                 "--model", "dipole", "--out", "a"},
                                                quick));
    REQUIRE(dipole.status == 0);
    const auto plugin =
        test::RunSssval(s, With({"render", "skin-sphere", "--method", "diffusion", "--model",
                                 "cdipole", "--plugin", kPlugin, "--out", "b"},
                                quick));
    INFO(plugin.err);
    REQUIRE(plugin.status == 0);
    const render::ExrFile a = render::ReadExr(s / "a/render.exr");
    const render::ExrFile b = render::ReadExr(s / "b/render.exr");
    const auto& beauty_a = a.image.Layer("beauty").mean;
    const auto& beauty_b = b.image.Layer("beauty").mean;
    REQUIRE(beauty_a.size() == beauty_b.size());
    double largest = 0.0;
    for (float v : beauty_a) largest = std::max(largest, static_cast<double>(v));
    CHECK(largest > 0.0);
    for (size_t i = 0; i < beauty_a.size(); ++i)
        CHECK(beauty_b[i] == Approx(beauty_a[i]).epsilon(1e-6).margin(1e-12));

    // The same plugin from SSSVAL_PLUGIN_PATH (a folder): sweep takes its model by name.
    std::filesystem::create_directories(s / "plugins");
    std::filesystem::copy_file(kPlugin, s / "plugins/dipole.so");
    setenv("SSSVAL_PLUGIN_PATH", (s / "plugins").c_str(), 1);
    const auto listed = test::RunSssval(
        s, {"profile", "--model", "cdipole", "--mua", "0.05", "--mus", "1", "--r", "1"});
    const auto swept = test::RunSssval(
        s, {"sweep", "--albedo", "0.9,0.99", "--models", "dipole,cdipole", "--photons", "4096",
            "--bins", "30", "--cache-dir", "cache", "--quiet", "--out", "sweep"});
    const auto timed = test::RunSssval(
        s, {"bench", "speed-error", "--material", "skin1:R", "--models", "cdipole", "--photons",
            "8192", "--mc-min-photons", "4096", "--mc-steps", "2", "--out", "bench", "--quiet"});
    unsetenv("SSSVAL_PLUGIN_PATH");
    INFO(listed.err);
    REQUIRE(listed.status == 0);
    CHECK_THAT(listed.out, Contains("plugins/dipole.so"));
    INFO(swept.err);
    REQUIRE(swept.status == 0);
    CHECK_THAT(test::ReadWhole(s / "sweep/sweep.csv"), Contains("cdipole+ss"));
    INFO(timed.err);
    REQUIRE(timed.status == 0);
    CHECK_THAT(test::ReadWhole(s / "bench/speed_error.json"), Contains("cdipole@total"));
}

TEST_CASE("user models: validate-render takes a plugin model", "[cli][user_models]") {
    test::ScratchDir s("user-validate");
    const auto run = test::RunSssval(s, {"validate-render",
                                         "skin-sphere",
                                         "--models",
                                         "dipole,cdipole",
                                         "--plugin",
                                         kPlugin,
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
                                         "--out",
                                         "v",
                                         "--cache-dir",
                                         "c",
                                         "--quiet"});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto report = nlohmann::json::parse(test::ReadWhole(s / "v/report.json"));
    REQUIRE(report["models"].size() == 2);
    // The same numbers give the same render, hence the same error against the MC.
    const double dipole = report["models"][0]["pairs"][0]["relmse"];
    const double plugin = report["models"][1]["pairs"][0]["relmse"];
    CHECK(plugin == Approx(dipole).epsilon(1e-6));
    CHECK(std::filesystem::exists(s / "v/cdipole/render.exr"));
}
