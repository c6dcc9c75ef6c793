// MCML interop (issue 11 section 2): the .mci reader (template format, unit conversion,
// malformed lines), `sssval mc --mci` end to end (the .mco read back equals the run's own
// results to the printed precision; published slab and half-space totals within their
// standard errors) and `sssval compare --mco`.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "mc/run/mcml_input.h"
#include "mc/run/mcml_output.h"
#include "tests/cli/cli_run.h"
#include "tests/support/tolerances.h"

using namespace sssval;
using namespace sssval::test;

namespace {

// MCML's template layout: comment lines, blank lines, trailing comments; two runs, A and B.
// Run 1: van de Hulst's matched slab (mua 10, mus 90 /cm, g 0.75, d 0.02 cm); run 2:
// Giovanelli's half-space (n 1.5, g 0; d = 1e8 cm stands for infinity, as MCML users do).
const char* kTwoRuns = R"(####
# Template of input files for Monte Carlo simulation (mcml).
# Anything in a line after "#" is ignored as comments.
# Space lines are also ignored.
# Lengths are in cm, mua and mus are in 1/cm.
####

1.0                      # file version
2                        # number of runs

### Specify data for run 1
slab.mco  A              # output filename, ASCII/Binary
20000                    # No. of photons
0.002  0.01              # dz, dr
10  40  6                # No. of dz, dr & da.

1                        # No. of layers
# n   mua   mus   g   d  # One line for each layer
1                        # n for medium above.
1.0 10 90 0.75 0.02      # layer 1
1                        # n for medium below.

### Specify data for run 2
half.mco  B
20000
0.01	0.01
20	50	5

1
1
1.5	10	90	0.0	1e8
1
)";

void Write(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

nlohmann::json Summary(const std::string& path) {
    return nlohmann::json::parse(ReadWhole(path));
}

// |a - b| within the rounding of a value printed with `digits` significant digits.
void CheckPrinted(double printed, double exact, int digits) {
    const double tolerance =
        0.5 * std::pow(10.0, 1 - digits) * std::abs(exact) * 1.0000001 + 1e-300;
    CHECK(std::abs(printed - exact) <= tolerance);
}

}  // namespace

TEST_CASE("An .mci file in MCML's template format is read and converted to mm", "[cli][mcml]") {
    const std::vector<MciRun> runs = ParseMci(kTwoRuns, "two.mci");
    REQUIRE(runs.size() == 2);
    const MciRun& slab = runs[0];
    CHECK(slab.output_name == "slab.mco");
    CHECK(slab.format == 'A');
    CHECK(slab.line == 12);
    CHECK(runs[1].format == 'B');
    CHECK(slab.photons == 20000);
    CHECK(slab.nz == 10);
    CHECK(slab.nr == 40);
    CHECK(slab.na == 6);
    const mc::SimulationConfig& sim = slab.config.simulation;
    REQUIRE(sim.stack.layers.size() == 1);
    // cm -> mm: coefficients / 10, lengths x 10.
    CHECK(sim.stack.layers[0].sigma_a == 1.0);
    CHECK(sim.stack.layers[0].sigma_s == 9.0);
    CHECK(sim.stack.layers[0].g == 0.75);
    CHECK(sim.stack.layers[0].thickness == Approx(0.2).epsilon(1e-15));
    CHECK(sim.tallies.radial.r_max == Approx(40 * 0.1).epsilon(1e-15));
    CHECK(sim.tallies.radial.bins == 40);
    CHECK_FALSE(sim.tallies.radial.log_spacing);
    CHECK(sim.tallies.dz == Approx(0.02).epsilon(1e-15));
    CHECK(sim.tallies.z_bins == 10);
    CHECK(sim.tallies.alpha_bins == 6);
    CHECK(*slab.config.photons == 20000);
    CHECK(runs[1].config.simulation.stack.layers[0].n == 1.5);
    CHECK(runs[1].config.simulation.stack.layers[0].thickness == 1e9);
}

TEST_CASE("Malformed .mci lines are rejected naming the file and line", "[cli][mcml]") {
    struct Case {
        std::string from, to;
        int line;
        std::string says;
    };
    const std::vector<Case> cases = {
        {"20000                    # No. of photons", "2e4", 13, "not a whole number"},
        {"0.002  0.01              # dz, dr", "0.002", 14, "expected 2 values"},
        {"1.0 10 90 0.75 0.02", "1.0 10 90 1.5 0.02", 20, "g = 1.5"},
        {"1.0 10 90 0.75 0.02", "1.0 -10 90 0.75 0.02", 20, "mua"},
        {"half.mco  B", "half.mco  C", 24, "A (ASCII) or B"},
        {"half.mco  B", "slab.mco  A", 24, "used by an earlier run"},
        {"half.mco  B", "../victim.txt  A", 24, "'../victim.txt': must be a file name"},
        {"half.mco  B", "/tmp/victim.txt  A", 24, "without a directory part"},
        {"half.mco  B", "sub/half.mco  A", 24, "without a directory part"},
        {"half.mco  B", "..  A", 24, "without a directory part"},
        {"20	50	5", "20	50	0", 27, "na = 0"},
        {"1.5	10	90	0.0	1e8", "1.5	10	ninety	0.0	1e8", 31,
         "'ninety'"},
    };
    for (const Case& c : cases) {
        std::string text = kTwoRuns;
        const std::size_t at = text.find(c.from);
        REQUIRE(at != std::string::npos);
        text.replace(at, c.from.size(), c.to);
        INFO(c.to);
        CHECK_THROWS_WITH(ParseMci(text, "bad.mci"),
                          Catch::StartsWith("bad.mci:" + std::to_string(c.line) + ": ") &&
                              Catch::Contains(c.says));
    }
    // A file that stops early names its last line.
    const std::string cut = std::string(kTwoRuns).substr(0, std::string(kTwoRuns).find("half.mco"));
    CHECK_THROWS_WITH(ParseMci(cut, "cut.mci"), Catch::Contains("incomplete file"));

    // Through the CLI: exit 2, one line, nothing written.
    ScratchDir scratch("mci-bad");
    std::string text = kTwoRuns;
    text.replace(text.find("0.002  0.01"), 11, "0.002  -1");
    Write(scratch / "bad.mci", text);
    const SssvalRun r = RunSssval(scratch, {"mc", "--mci", "bad.mci", "--out", "out"});
    CHECK(r.status == 2);
    CHECK(LineCount(r.err) == 1);
    CHECK(r.err.find("bad.mci:14: dr = -1: must be > 0") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(scratch / "out"));

    // A run named outside --out is refused before anything runs: the file it names is kept.
    Write(scratch / "victim.txt", "keep me\n");
    text = kTwoRuns;
    text.replace(text.find("half.mco  B"), 11, "../victim.txt A");
    Write(scratch / "escape.mci", text);
    const SssvalRun escape =
        RunSssval(scratch, {"mc", "--mci", "escape.mci", "--out", "out", "--quiet"});
    CHECK(escape.status == 2);
    CHECK(LineCount(escape.err) == 1);
    CHECK_THAT(escape.err, Catch::Contains("escape.mci:24: output file name '../victim.txt'"));
    CHECK(ReadWhole(scratch / "victim.txt") == "keep me\n");
    CHECK_FALSE(std::filesystem::exists(scratch / "out"));
}

TEST_CASE("sssval mc --mci writes .mco files that read back as the run's results", "[cli][mcml]") {
    ScratchDir scratch("mci-run");
    Write(scratch / "two.mci", kTwoRuns);
    const SssvalRun r =
        RunSssval(scratch, {"mc", "--mci", "two.mci", "--out", "out", "--quiet", "--seed", "3"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const McoData slab = LoadMco(scratch / "out/slab.mco");
    const nlohmann::json s = Summary(scratch / "out/slab.mco.sssval/summary.json");
    CHECK(slab.version == "A1");
    CHECK(slab.input.output_name == "slab.mco");
    CHECK(slab.input.photons == 20000);
    CHECK(slab.input.nr == 40);
    CHECK(slab.input.layers.size() == 1);
    CHECK(slab.input.layers[0].mus == 90);
    // RAT is printed with 6 significant digits (%-14.6G), A_l with 4, the arrays with 5.
    CheckPrinted(slab.rd, s["Rd"]["mean"].get<double>(), 6);
    CheckPrinted(slab.tt, s["Tt"]["mean"].get<double>(), 6);
    CheckPrinted(slab.a, s["A"]["mean"].get<double>(), 6);
    CheckPrinted(slab.rsp, s["R_specular"]["mean"].get<double>(), 6);
    CheckPrinted(slab.a_l[0], s["A_layers"][0]["mean"].get<double>(), 4);
    // Rd_r against rd.csv: per cm^2 = 100 x per mm^2 (the last bin also holds MCML's
    // overflow, so it is skipped here).
    const std::string rd_csv = ReadWhole(scratch / "out/slab.mco.sssval/rd.csv");
    std::istringstream lines(rd_csv);
    std::string line;
    int bin = 0;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#' || line[0] == 'r') continue;
        double values[4];
        std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &values[0], &values[1], &values[2],
                    &values[3]);
        if (bin < 39) CheckPrinted(slab.rd_r[bin], 100.0 * values[3], 5);
        ++bin;
    }
    CHECK(bin == 40);
    // A_z against a_z.csv's first bin (per cm = 10 x per mm).
    const std::string az = ReadWhole(scratch / "out/slab.mco.sssval/a_z.csv");
    const std::size_t first = az.find("\n0,");
    REQUIRE(first != std::string::npos);
    double z_lo, z_hi, a_z0;
    std::sscanf(az.c_str() + first + 1, "%lf,%lf,%lf", &z_lo, &z_hi, &a_z0);
    CheckPrinted(slab.a_z[0], 10.0 * a_z0, 5);
    // MCML's sums: A_z dz is A, Rd_a over its solid angles is Rd (to the printed digits).
    double a = 0.0, rd = 0.0;
    for (double x : slab.a_z) a += x * slab.input.dz_cm;
    const double da = 0.5 * std::numbers::pi / slab.input.na;
    for (int ia = 0; ia < slab.input.na; ++ia)
        rd += slab.rd_a[ia] * 2.0 * std::numbers::pi * std::sin((ia + 0.5) * da) * da;
    CHECK(a == Approx(slab.a).epsilon(1e-4));
    CHECK(rd == Approx(slab.rd).epsilon(0.02));  // MCML's sin(a) da is a midpoint rule
    // Written in ASCII whatever the flag (MCML 1.2's "binary" is the same text with B1).
    const McoData half = LoadMco(scratch / "out/half.mco");
    CHECK(half.input.nr == 50);

    // Published values [Wang1995, Table 2]: van de Hulst's slab Rd = 0.09739, Tt = 0.66096;
    // Giovanelli's half-space Rsp + Rd = 0.2600 with Rsp = 0.04. Standard errors from the
    // sssval outputs beside the .mco; 3.5 sigma + the published rounding for 3 comparisons:
    // family-wise false-failure rate 1.4e-3.
    const double k = 3.5;
    CHECK(std::abs(slab.rd - 0.09739) <= k * s["Rd"]["stderr"].get<double>() + 0.5e-5 + 0.5e-6);
    CHECK(std::abs(slab.tt - 0.66096) <= k * s["Tt"]["stderr"].get<double>() + 0.5e-5 + 0.5e-5);
    const nlohmann::json h = Summary(scratch / "out/half.mco.sssval/summary.json");
    CHECK(half.rsp == Approx(0.04).epsilon(1e-5));
    CHECK(std::abs(half.rsp + half.rd - 0.2600) <=
          k * h["Rd"]["stderr"].get<double>() + 0.5e-4 + 0.5e-6);
    // Energy balance of the .mco: Rsp + Rd + A + Tt = 1 within the roulette's error.
    CHECK(std::abs(slab.rsp + slab.rd + slab.a + slab.tt - 1.0) <=
          4.0 * s["roulette_gain"]["stderr"].get<double>() + 2e-6);
}

TEST_CASE("sssval mc --mci checks every run's outputs before the first run", "[cli][mcml]") {
    // Run 2's NAME.mco.sssval location is a file: nothing may run, so run 1 writes nothing.
    ScratchDir scratch("mci-outputs");
    Write(scratch / "two.mci", kTwoRuns);
    std::filesystem::create_directories(scratch / "out");
    Write(scratch / "out/half.mco.sssval", "in the way\n");
    const SssvalRun r = RunSssval(scratch, {"mc", "--mci", "two.mci", "--out", "out", "--quiet"});
    CHECK(r.status == 2);
    CHECK(LineCount(r.err) == 1);
    CHECK_THAT(r.err, Catch::Contains("out/half.mco.sssval") &&
                          Catch::Contains("cannot create the directory"));
    CHECK_FALSE(std::filesystem::exists(scratch / "out/slab.mco"));
    CHECK_FALSE(std::filesystem::exists(scratch / "out/slab.mco.sssval"));
    CHECK(ReadWhole(scratch / "out/half.mco.sssval") == "in the way\n");
}

TEST_CASE("Malformed .mco lines are rejected naming the file and line", "[cli][mcml]") {
    ScratchDir scratch("mco-bad");
    std::string one = kTwoRuns;
    one = one.substr(0, one.find("### Specify data for run 2"));  // the first run only
    one[one.find("2                        # number of runs")] = '1';
    Write(scratch / "one.mci", one);
    REQUIRE(RunSssval(scratch, {"mc", "--mci", "one.mci", "--quiet"}).status == 0);
    std::string text = ReadWhole(scratch / "slab.mco");
    const std::size_t rd_r = text.find("Rd_r #");
    REQUIRE(rd_r != std::string::npos);
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + rd_r, '\n'));
    const std::size_t value = text.find('\n', rd_r) + 1;
    const std::string garbage = "  garbage   ";
    text.replace(value, garbage.size(), garbage);
    CHECK_THROWS_WITH(ParseMco(text, "bad.mco"),
                      Catch::StartsWith("bad.mco:" + std::to_string(line + 1) + ": ") &&
                          Catch::Contains("garbage"));
    CHECK_THROWS_WITH(ParseMco(text.substr(0, rd_r), "cut.mco"), Catch::Contains("missing"));

    // Values of power are >= 0 in every reader of results, as rd.csv's are: a negative Rd_r,
    // Rd or A_z is refused like NaN is, naming the line.
    const std::string good = ReadWhole(scratch / "slab.mco");
    CHECK_NOTHROW(ParseMco(good, "good.mco"));
    for (const char* section : {"Rd_r #", "A_z #", "Rd_a #"}) {
        INFO(section);
        std::string negative = good;
        const std::size_t at = negative.find(section);
        REQUIRE(at != std::string::npos);
        const std::size_t first = negative.find_first_not_of(" \t\n", negative.find('\n', at));
        negative.insert(first, "-");
        const int first_line =
            1 + static_cast<int>(std::count(negative.begin(), negative.begin() + first, '\n'));
        CHECK_THROWS_WITH(ParseMco(negative, "neg.mco"),
                          Catch::StartsWith("neg.mco:" + std::to_string(first_line) + ": ") &&
                              Catch::Contains("[0] = -") && Catch::Contains("must be >= 0"));
    }
    std::string negative_rd = good;
    const std::size_t rat = negative_rd.find("RAT #");
    REQUIRE(rat != std::string::npos);
    const std::size_t rd_line = negative_rd.find('\n', negative_rd.find('\n', rat) + 1) + 1;
    negative_rd.insert(rd_line, "-");  // the second RAT line: Rd
    CHECK_THROWS_WITH(ParseMco(negative_rd, "neg.mco"),
                      Catch::Contains("Diffuse reflectance = -") && Catch::Contains(">= 0"));
}
