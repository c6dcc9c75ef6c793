// `sssval mc` end to end through the built CLI: bad input (exit 2, one line naming the option
// or the config key and its line, nothing written), the output files (exactly
// docs/design.md#file-contracts' keys and columns, read back by LoadMcResult), thread-count
// independence, and the config file (flags override it; the "config" echo reproduces the run).
#include <pty.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "mc/run/output.h"
#include "tests/cli/mc_cli_support.h"

using namespace sssval;
using namespace sssval::test;

namespace {

// A cheap medium: albedo 0.9, so a photon takes about 10 steps; 20000 photons take a few
// hundredths of a second.
const std::vector<std::string> kMedium = {"--mua", "0.1", "--mus",  "0.9",
                                          "--eta", "1.3", "--quiet"};

std::vector<std::string> With(std::vector<std::string> base, const std::vector<std::string>& more) {
    base.insert(base.end(), more.begin(), more.end());
    return base;
}

// One bad invocation: exit status 2, exactly one line on stderr containing `expected`, and no
// output directory left behind.
void CheckRejected(const std::vector<std::string>& args, const std::string& expected) {
    Scratch scratch;
    const std::string out = scratch / "out";
    std::vector<std::string> full = args;
    full.insert(full.end(), {"--out", out});
    const CliResult r = RunMc(scratch, full);
    std::string command;
    for (const std::string& a : args) command += a + " ";
    INFO("sssval mc " << command);
    INFO("stderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(CountLines(r.err) == 1);
    CHECK(r.err.find(expected) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
}

void CheckConfigRejected(const std::string& config, const std::string& expected) {
    Scratch scratch;
    const std::string path = scratch / "stack.json";
    WriteText(path, config);
    CheckRejected({"--config", path, "--quiet"}, expected);
}

// Runs `sssval mc ARGS...` on a pseudo-terminal and returns all it printed there.
std::string RunOnTerminal(const std::vector<std::string>& args) {
    std::vector<std::string> argv_storage = {SSSVAL_CLI, "mc"};
    argv_storage.insert(argv_storage.end(), args.begin(), args.end());
    int terminal = -1;
    const pid_t pid = ::forkpty(&terminal, nullptr, nullptr, nullptr);
    if (pid == 0) {
        std::vector<char*> argv;
        for (std::string& a : argv_storage) argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    std::string text;
    char buffer[4096];
    for (;;) {
        const ssize_t n = ::read(terminal, buffer, sizeof buffer);
        if (n <= 0) break;  // EIO once the child has closed the terminal
        text.append(buffer, static_cast<std::size_t>(n));
    }
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    ::close(terminal);
    return text;
}

std::set<std::string> Keys(const nlohmann::json& object) {
    std::set<std::string> keys;
    for (const auto& [key, value] : object.items()) keys.insert(key);
    return keys;
}

}  // namespace

TEST_CASE("sssval mc rejects bad options with exit status 2 and one line", "[cli][mc]") {
    CheckRejected(With(kMedium, {"--thickness", "0"}), "--thickness");
    CheckRejected(With(kMedium, {"--thickness", "-1"}), "--thickness");
    CheckRejected({"--mua", "0.1", "--mus", "0.9", "--eta", "0", "--quiet"}, "--eta");
    CheckRejected({"--mua", "0.1", "--mus", "0.9", "--eta", "-1.3", "--quiet"}, "--eta");
    CheckRejected(With(kMedium, {"--g", "1"}), "--g");
    CheckRejected(With(kMedium, {"--g", "-1.5"}), "--g");
    CheckRejected({"--mua", "nan", "--mus", "0.9", "--quiet"}, "--mua");
    CheckRejected({"--mua", "0.1", "--mus", "NaN", "--quiet"}, "--mus");
    CheckRejected(With(kMedium, {"--eta-below", "nan"}), "--eta-below");
    CheckRejected(With(kMedium, {"--photons", "0"}), "--photons");
    CheckRejected(With(kMedium, {"--photons", "9223372036854775808"}), "--photons");  // 2^63
    CheckRejected(With(kMedium, {"--photons", "1e19"}), "--photons");
    CheckRejected(With(kMedium, {"--photons", "-5"}), "--photons");
    CheckRejected(With(kMedium, {"--photons", "1.5"}), "--photons");
    CheckRejected(With(kMedium, {"--bins", "0"}), "--bins");
    CheckRejected(With(kMedium, {"--bins", "-3"}), "--bins");
    CheckRejected(With(kMedium, {"--r-max", "0"}), "--r-max");
    CheckRejected(With(kMedium, {"--r-max", "-2"}), "--r-max");
    CheckRejected(With(kMedium, {"--r-max", "nan"}), "--r-max");
    CheckRejected(With(kMedium, {"--estimator", "magic"}), "--estimator");
    CheckRejected(With(kMedium, {"--source", "gaussian"}), "--beam-radius");
    CheckRejected(With(kMedium, {"--incidence-angle", "90"}), "--incidence-angle");
    CheckRejected(With(kMedium, {"--target-rel-error", "0"}), "--target-rel-error");
    CheckRejected(With(kMedium, {"--target-rel-error", "0.1", "--r-range", "20,30"}), "--r-range");
    // A tally switched on without its extent names the option that is missing.
    CheckRejected(With(kMedium, {"--z-bins", "10"}), "needs --dz");
    CheckRejected(With(kMedium, {"--xy-bins", "10"}), "needs --xy-half-width");
    CheckRejected(With(kMedium, {"--path-bins", "10"}), "needs --path-max");
    CheckRejected({"--quiet"}, "no medium");
    CheckRejected(With(kMedium, {"--resume", "/nonexistent/run"}), "--resume");
    CheckRejected({"--resume", "/nonexistent/run", "--bins", "5", "--quiet"}, "--bins");
    CheckRejected({"--resume", "/nonexistent/run", "--quiet"}, "checkpoint.json");
}

TEST_CASE("sssval mc rejects an unwritable output directory and leaves nothing", "[cli][mc]") {
    Scratch scratch;
    // A regular file as the parent: no directory can be created below it, even by root.
    const std::string file = scratch / "plain-file";
    WriteText(file, "x");
    const CliResult r =
        RunMc(scratch, With(kMedium, {"--photons", "4096", "--out", file + "/run"}));
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(CountLines(r.err) == 1);
    CHECK(r.err.find("--out") != std::string::npos);
    CHECK(ReadText(file) == "x");
}

TEST_CASE("sssval mc names the config key and its line for bad config files", "[cli][mc]") {
    CheckConfigRejected("{\n  \"layers\": []\n}\n", "stack.json:2: key 'layers'");
    CheckConfigRejected(
        "{\n  \"layers\": [\n    {\"mua\": 0.1, \"mus\": 1, \"thickness\": 1},\n"
        "    {\"mua\": 0.1, \"mus\": 1,\n     \"thickness\": -2}\n  ]\n}\n",
        "stack.json:5: key 'layers[1].thickness'");
    CheckConfigRejected("{\"layers\": [{\"mua\": 0.1, \"mus\": 1, \"thickness\": 0}]}",
                        "stack.json:1: key 'layers[0].thickness'");
    CheckConfigRejected("{\n\"layers\": [{\"mua\": 0.1, \"mus\": 1,\n  \"n\": -1.3}]}",
                        "stack.json:3: key 'layers[0].n'");
    CheckConfigRejected("{\"n_above\": 0,\n \"layers\": [{\"mua\": 0.1, \"mus\": 1}]}",
                        "stack.json:1: key 'n_above'");
    CheckConfigRejected("{\"layers\": [\n{\"mua\": 0.1, \"mus\": 1,\n\n \"g\": 1.0}]}",
                        "stack.json:4: key 'layers[0].g'");
    CheckConfigRejected("{\"layers\": [{\"mua\": NaN, \"mus\": 1}]}",
                        "stack.json:1: malformed JSON");
    CheckConfigRejected("{\n  \"layers\": [{\"mua\": 0.1, \"mus\": 1}]\n  \"seed\": 3\n}",
                        "stack.json:3: malformed JSON");
    CheckConfigRejected("{\n  \"layers\": [{\"mua\": 0.1,\n    \"mu_s\": 1}]\n}",
                        "stack.json:3: key 'layers[0].mu_s': unknown key");
    CheckConfigRejected("{\"layers\": [{\"mua\": 0.1, \"mus\": 1}],\n\"tallies\": {\n\"bins\": 0}}",
                        "stack.json:3: key 'tallies.bins'");
    CheckConfigRejected("{\"layers\": [{\"mua\": 0.1, \"mus\": 1}],\n\"tallies\": {\"r_max\": -1}}",
                        "stack.json:2: key 'tallies.r_max'");
    CheckConfigRejected("{\"layers\": [{\"mua\": 0.1, \"mus\": 1}],\n\n\"photons\": 0}",
                        "stack.json:3: key 'photons'");
    CheckConfigRejected(
        "{\"layers\": [{\"mua\": 0.1, \"mus\": 1}],\n\"photons\": 9223372036854775808}",
        "stack.json:2: key 'photons'");
    CheckConfigRejected("{\"layers\": [{\"mua\": 0.1, \"mus\": 1}],\n\"colour\": \"red\"}",
                        "stack.json:2: key 'colour': unknown key");
    CheckConfigRejected(
        "{\"layers\": [{\"mua\": 0.1, \"mus\": 1, \"thickness\": \"inf\"},\n"
        "{\"mua\": 0.1, \"mus\": 1}]}",
        "stack.json:1: key 'layers[0].thickness'");
    CheckConfigRejected("{\"layers\": [{\"mua\": 0.1, \"mus\": 1}], \"seed\": 1,\n \"seed\": 2}",
                        "stack.json:2");  // duplicate key
    CheckConfigRejected("{\"layers\": [\n  {\"mua\": 0, \"mus\": 0}]}",
                        "stack.json:2: key 'layers[0]': mua + mus = 0");  // never ends
    CheckConfigRejected("{\"layers\": [{\"mua\": 0.1, \"mus\": 1}],\n\"estimator\": \"fast\"}",
                        "stack.json:2: key 'estimator'");
    CheckConfigRejected("{\"layers\": [{\"mua\": 0.1, \"mus\": 1}],\n\"source\": {\"type\": 3}}",
                        "stack.json:2: key 'source.type'");
    CheckRejected({"--config", "/nonexistent/stack.json", "--quiet"}, "/nonexistent/stack.json");
}

TEST_CASE("sssval mc writes exactly docs/design.md's keys and columns, and they read back",
          "[cli][mc]") {
    Scratch scratch;
    const std::string out = scratch / "run";
    const CliResult r =
        RunMc(scratch, With(kMedium, {"--photons", "20000", "--bins", "40", "--r-max", "4",
                                      "--thickness", "2", "--eta-below", "1.1", "--out", out}));
    INFO(r.err);
    REQUIRE(r.status == 0);
    const nlohmann::json summary = nlohmann::json::parse(ReadText(out + "/summary.json"));
    const std::set<std::string> keys = Keys(summary);
    for (const char* key :
         {"config", "photons", "seed", "wall_seconds", "events", "Rd", "Rd_single", "Rd_multiple",
          "R_specular", "Tt", "A", "version", "git", "partial", "specular_included", "stop"})
        CHECK(keys.count(key) == 1);
    for (const char* key : {"Rd", "Rd_single", "Rd_multiple", "R_specular", "Tt", "A"})
        CHECK(Keys(summary[key]) == std::set<std::string>{"mean", "stderr"});
    CHECK(summary["photons"] == 20000);
    CHECK(summary["seed"] == 1);
    CHECK(summary["partial"] == false);
    CHECK(summary["specular_included"] == false);
    CHECK(summary["stop"]["reason"] == "photons");

    const std::string rd = ReadText(out + "/rd.csv");
    CHECK(rd.find("\nr_lo,r_hi,r,rd,rd_stderr,rd_single,rd_single_stderr,rd_multiple,"
                  "rd_multiple_stderr\n") != std::string::npos);
    for (const char* line : {"# config: {", "# seed: 1\n", "# photons: 20000\n",
                             "# version: ", "# git: ", "# specular: excluded"})
        CHECK(rd.find(line) != std::string::npos);
    const std::string tt = ReadText(out + "/tt.csv");
    CHECK(tt.find("\nr_lo,r_hi,r,tt,tt_stderr,tt_single,tt_single_stderr,tt_multiple,"
                  "tt_multiple_stderr\n") != std::string::npos);

    const McResultFile result = LoadMcResult(out);
    REQUIRE(result.rd_bins.size() == 40);
    REQUIRE(result.tt_bins.size() == 40);
    REQUIRE(result.medium.has_value());
    // The medium reads back exactly as given (shortest round-trip numbers everywhere).
    CHECK(result.medium->sigma_a == 0.1);
    CHECK(result.medium->sigma_s == 0.9);
    CHECK(result.medium->eta == 1.3);
    CHECK(result.medium->thickness == 2.0);
    CHECK(result.medium->EtaBelow() == 1.1);
    CHECK(result.rd.mean == summary["Rd"]["mean"].get<double>());
    CHECK(result.tt.std_error == summary["Tt"]["stderr"].get<double>());
    CHECK(result.photons == 20000);
    CHECK_FALSE(result.partial);
    // Linear edges i * r_max / bins; the binned Rd(r) times the annulus areas plus the overflow
    // beyond r_max is the total Rd. Tolerance 1e-12: a sum of 41 rounded products, no statistics.
    double rd_sum = result.rd_overflow.mean, tt_sum = result.tt_overflow.mean;
    for (std::size_t i = 0; i < 40; ++i) {
        CHECK(result.rd_bins[i].r_lo == Approx(0.1 * static_cast<double>(i)).margin(1e-15));
        CHECK(result.rd_bins[i].r_hi == Approx(0.1 * static_cast<double>(i + 1)).margin(1e-15));
        const double area = std::numbers::pi * (std::pow(result.rd_bins[i].r_hi, 2) -
                                                std::pow(result.rd_bins[i].r_lo, 2));
        rd_sum += result.rd_bins[i].total.mean * area;
        tt_sum += result.tt_bins[i].total.mean * area;
        CHECK(std::isfinite(result.rd_bins[i].total.std_error));
    }
    CHECK(rd_sum == Approx(result.rd.mean).epsilon(1e-12));
    CHECK(tt_sum == Approx(result.tt.mean).epsilon(1e-12));
    // Energy closure per photon: Rd + Tt + A + R_specular = 1 + roulette gain (exact sums);
    // 1e-12 allows the fixed-point rounding of the tallies (2^-60 per addition).
    CHECK(summary["energy_sum"].get<double>() ==
          Approx(1.0 + summary["roulette_gain"]["mean"].get<double>()).margin(1e-12));
}

TEST_CASE("sssval mc: a semi-infinite medium writes no tt.csv", "[cli][mc]") {
    Scratch scratch;
    const std::string out = scratch / "run";
    const CliResult r = RunMc(scratch, With(kMedium, {"--photons", "8192", "--out", out}));
    REQUIRE(r.status == 0);
    CHECK(fs::exists(out + "/rd.csv"));
    CHECK_FALSE(fs::exists(out + "/tt.csv"));
    CHECK(LoadMcResult(out).tt_bins.empty());
}

TEST_CASE("sssval mc gives byte-identical outputs on 1 and 2 threads", "[cli][mc]") {
    Scratch scratch;
    const std::vector<std::string> args =
        With(kMedium, {"--photons", "30000", "--thickness", "1.5", "--bins", "50", "--log-bins",
                       "--r-min", "0.01"});
    const CliResult one =
        RunMc(scratch, With(args, {"--threads", "1", "--seed", "42", "--out", scratch / "t1"}));
    const CliResult two =
        RunMc(scratch, With(args, {"--threads", "2", "--seed", "42", "--out", scratch / "t2"}));
    REQUIRE(one.status == 0);
    REQUIRE(two.status == 0);
    for (const char* file : {"rd.csv", "tt.csv"})
        CHECK(ReadText(scratch / ("t1/" + std::string(file))) ==
              ReadText(scratch / ("t2/" + std::string(file))));
    const std::string s1 = ReadText(scratch / "t1/summary.json");
    CHECK(s1.find("\"wall_seconds\"") != std::string::npos);
    CHECK(WithoutLinesContaining(s1, "\"wall_seconds\"") ==
          WithoutLinesContaining(ReadText(scratch / "t2/summary.json"), "\"wall_seconds\""));
    // A different seed gives a different result (the comparison above can fail).
    const CliResult other =
        RunMc(scratch, With(args, {"--threads", "2", "--seed", "43", "--out", scratch / "t3"}));
    REQUIRE(other.status == 0);
    CHECK(ReadText(scratch / "t3/rd.csv") != ReadText(scratch / "t1/rd.csv"));
}

TEST_CASE("sssval mc: flags override the config file and the echo reproduces the run",
          "[cli][mc]") {
    Scratch scratch;
    const std::string config = scratch / "stack.json";
    WriteText(config, R"({
  "_comment": "two layers over a semi-infinite one, oblique flat beam",
  "layers": [
    {"mua": 0.2, "mus": 2.0, "g": 0.8, "n": 1.4, "thickness": 0.3},
    {"mua": 0.05, "mus": 1.0, "g": 0.0, "n": 1.33, "thickness": 1.0},
    {"mua": 0.1, "mus": 0.5, "n": 1.5}
  ],
  "n_above": 1.0,
  "source": {"type": "flat", "radius": 0.2, "incidence_angle_deg": 30},
  "tallies": {"r_max": 5, "bins": 50},
  "seed": 5,
  "photons": 8192
})");
    const CliResult r = RunMc(scratch, {"--config", config, "--bins", "20", "--seed", "7",
                                        "--quiet", "--out", scratch / "a"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const McResultFile a = LoadMcResult(scratch / "a");
    CHECK(a.seed == 7);                 // --seed overrides "seed": 5
    CHECK(a.rd_bins.size() == 20);      // --bins overrides "bins": 50
    CHECK(a.rd_bins.back().r_hi == 5);  // "r_max" from the file
    CHECK(a.photons == 8192);
    CHECK_FALSE(a.medium.has_value());  // three layers
    CHECK(a.absorbed_per_layer.size() == 3);
    CHECK(a.config.simulation.source.kind == mc::SourceKind::kFlatBeam);
    CHECK(a.config.simulation.source.polar_angle == 30 * (std::numbers::pi / 180));
    CHECK_FALSE(fs::exists(scratch / "a/tt.csv"));  // the last layer is semi-infinite

    // The summary's "config" object is itself a valid config file for the same run.
    const nlohmann::json summary = nlohmann::json::parse(ReadText(scratch / "a/summary.json"));
    WriteText(scratch / "echo.json", summary["config"].dump(2));
    const CliResult b =
        RunMc(scratch, {"--config", scratch / "echo.json", "--quiet", "--out", scratch / "b"});
    REQUIRE(b.status == 0);
    CHECK(ReadText(scratch / "b/rd.csv") == ReadText(scratch / "a/rd.csv"));
}

TEST_CASE("sssval mc shows progress only on a terminal, and --quiet silences it", "[cli][mc]") {
    Scratch scratch;
    const std::vector<std::string> run = {"--mua",     "0.1",   "--mus",     "0.9",
                                          "--photons", "20000", "--r-range", "0,1"};
    const std::string shown = RunOnTerminal(With(run, {"--out", scratch / "a"}));
    INFO(shown);
    CHECK(shown.find("photons of 20k") != std::string::npos);
    CHECK(shown.find("/s, ETA") != std::string::npos);
    CHECK(shown.find("worst rel. error in [0, 1] mm") != std::string::npos);
    CHECK(shown.find("Rd = ") != std::string::npos);  // the result lines
    const std::string quiet = RunOnTerminal(With(run, {"--quiet", "--out", scratch / "b"}));
    CHECK(quiet.empty());
    // Not a terminal: no progress on stderr, the result lines on stdout.
    const CliResult piped = RunMc(scratch, With(run, {"--out", scratch / "c"}));
    REQUIRE(piped.status == 0);
    CHECK(piped.err.empty());
    CHECK(piped.out.find("Rd = ") != std::string::npos);
}

TEST_CASE("sssval mc --help lists every option with its default", "[cli][mc]") {
    Scratch scratch;
    const CliResult r = RunMc(scratch, {"--help"});
    REQUIRE(r.status == 0);
    for (const char* option : {"--mua",
                               "--mus",
                               "--g",
                               "--eta",
                               "--thickness",
                               "--eta-below",
                               "--config",
                               "--photons N=1000000",
                               "--seed S=1",
                               "--threads T=0",
                               "--r-max MM=10",
                               "--bins N=200",
                               "--log-bins",
                               "--out DIR=mc_out",
                               "--target-rel-error",
                               "--r-range",
                               "--time-limit",
                               "--estimator weighted|analog=",
                               "--boundary split|random=",
                               "--source pencil|gaussian|flat=pencil",
                               "--beam-radius MM=0",
                               "--incidence-angle DEG=0",
                               "--quiet",
                               "--checkpoint-every",
                               "--resume DIR=none"})
        CHECK(r.out.find(option) != std::string::npos);
}
