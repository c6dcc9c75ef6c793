// `sssval profile` end to end: the built CLI (SSSVAL_CLI) is run as a user would run it, its
// CSV parsed back and compared with the library called directly (bitwise: the CLI prints
// shortest round-trip numbers) and with published values (docs/formulas.md sections 10.4, 10.6);
// bad input from issue 2 section 6 must exit with status 2, print exactly one line on stderr naming
// the option and the value, and leave no output file behind. `--model auto` is run against a
// hand-written error table (the selection rule) and against the shipped data/model_errors.json.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "diffusion/profile.h"
#include "mc/run/config.h"
#include "tests/cli/cli_run.h"

using namespace sssval;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;

namespace {

namespace fs = std::filesystem;

struct RunResult {
    int status = -1;
    std::string out, err;
};

std::string Quote(const std::string& arg) {
    std::string quoted = "'";
    for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

// A directory for this process's files, removed when the test binary exits.
struct ScratchDirectory {
    fs::path path;
    ~ScratchDirectory() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
};

const fs::path& ScratchDir() {
    static const ScratchDirectory dir = [] {
        ScratchDirectory d{fs::path(SSSVAL_BINARY_DIR) / "tests" /
                           ("cli_profile_scratch_" + std::to_string(::getpid()))};
        fs::create_directories(d.path);
        return d;
    }();
    return dir.path;
}

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// Runs `sssval ARGS...` with stdout captured through popen and stderr into a file.
RunResult Run(const std::vector<std::string>& args) {
    const fs::path err_path = ScratchDir() / "stderr.txt";
    std::string command = Quote(SSSVAL_CLI);
    // Appended piece by piece: "literal" + std::string trips g++ 12's -Wrestrict false positive.
    for (const std::string& a : args) {
        command += ' ';
        command += Quote(a);
    }
    command += " 2>";
    command += Quote(err_path.string());
    RunResult result;
    std::FILE* pipe = popen(command.c_str(), "r");
    REQUIRE(pipe != nullptr);
    char buffer[4096];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
    const int status = pclose(pipe);
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.err = ReadFile(err_path);
    return result;
}

struct Csv {
    std::vector<std::string> comments;  // "# ..." lines
    std::vector<std::string> header;
    std::vector<std::map<std::string, std::string>> rows;
    std::string Provenance(const std::string& key) const {
        for (const std::string& line : comments)
            if (line.rfind("# " + key + ": ", 0) == 0) return line.substr(key.size() + 4);
        return "";
    }
};

std::vector<std::string> SplitCommas(const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

Csv ParseCsv(const std::string& text) {
    Csv csv;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("#", 0) == 0) {
            REQUIRE(csv.header.empty());  // the provenance block comes first
            csv.comments.push_back(line);
        } else if (csv.header.empty()) {
            csv.header = SplitCommas(line);
        } else {
            const std::vector<std::string> cells = SplitCommas(line);
            REQUIRE(cells.size() == csv.header.size());
            std::map<std::string, std::string> row;
            for (size_t i = 0; i < cells.size(); ++i) row[csv.header[i]] = cells[i];
            csv.rows.push_back(row);
        }
    }
    return csv;
}

double Number(const std::string& cell) {
    REQUIRE(!cell.empty());
    size_t used = 0;
    const double v = std::stod(cell, &used);
    REQUIRE(used == cell.size());
    REQUIRE(std::isfinite(v));
    return v;
}

RunResult RunOk(const std::vector<std::string>& args) {
    RunResult r = Run(args);
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    CHECK(r.err.empty());
    return r;
}

}  // namespace

TEST_CASE("CLI profile: CSV equals the library, bitwise, with provenance") {
    const RunResult run = RunOk({"profile", "--model", "dipole,bd,qd", "--material", "skin1:R",
                                 "--r", "0.01,0.1,1,10", "--total"});
    const Csv csv = ParseCsv(run.out);
    CHECK(csv.header == std::vector<std::string>{"r", "dipole", "bd", "qd", "dipole_flags",
                                                 "bd_flags", "qd_flags"});
    CHECK(csv.Provenance("program") == "sssval profile");
    CHECK(!csv.Provenance("version").empty());
    CHECK(!csv.Provenance("git").empty());
    CHECK(csv.Provenance("moments") == "exact");
    CHECK(csv.Provenance("medium[0]") == "skin1:R");
    CHECK_THAT(csv.Provenance("medium[0].params"),
               Contains("sigma_a=0.032 sigma_s=0.74 g=0 eta=1.3 thickness=inf"));
    REQUIRE(csv.rows.size() == 5);  // four radii and the totals

    const OpticalParams skin1_red = FromReduced(0.032, 0.74, 1.3);  // docs/formulas.md §10.3
    for (const char* model : {"dipole", "bd", "qd"}) {
        CAPTURE(model);
        const auto profile = MakeProfile(model, skin1_red);
        for (size_t i = 0; i < 4; ++i) {
            const double r = Number(csv.rows[i].at("r"));
            const Evaluation e = profile->Reflectance(r);
            CHECK(Number(csv.rows[i].at(model)) == e.value);
            CHECK(csv.rows[i].at(std::string(model) + "_flags") ==
                  (e.flags == kValid ? "ok" : DescribeFlags(e.flags)));
        }
        CHECK(csv.rows[4].at("r") == "total");
        CHECK(Number(csv.rows[4].at(model)) == profile->TotalReflectance().value);
    }
    CHECK(Number(csv.rows[0].at("r")) == 0.01);
}

TEST_CASE("CLI profile: docs/formulas.md sections 10.4 and 10.6 values through the CLI") {
    // 10.4 is printed to 7 significant digits: relative bound 5e-7.
    const Csv fit = ParseCsv(RunOk({"profile", "--model", "dipole,bd", "--material", "skin1:R",
                                    "--moments", "fit", "--r", "0.01,1,10"})
                                 .out);
    const double dipole[] = {4.442650e-02, 2.201851e-02, 7.425514e-05};
    const double better[] = {2.643710e-02, 1.549942e-02, 8.419031e-05};
    for (size_t i = 0; i < 3; ++i) {
        CHECK_THAT(Number(fit.rows[i].at("dipole")), WithinRel(dipole[i], 5e-7));
        CHECK_THAT(Number(fit.rows[i].at("bd")), WithinRel(better[i], 5e-7));
    }
    // 10.6, the canonical QD medium: Rd_ext semi-infinite (7 digits), and the d = 1 slab with
    // exactly 10 image pairs, R and T (7 digits) and totals (6 decimals). Like the "ext (fits)"
    // column of 10.2, these were evaluated with the moment fits.
    const std::vector<std::string> medium = {"--mua", "0.01", "--mus",     "1",
                                             "--eta", "1.3",  "--moments", "fit"};
    std::vector<std::string> args = {"profile", "--model", "ext", "--r", "0.1,1,3,10", "--total"};
    args.insert(args.end(), medium.begin(), medium.end());
    const Csv semi = ParseCsv(RunOk(args).out);
    const double ext[] = {2.806833e-1, 2.358269e-2, 4.280284e-3, 1.499185e-4};
    for (size_t i = 0; i < 4; ++i)
        CHECK_THAT(Number(semi.rows[i].at("ext")), WithinRel(ext[i], 5e-7));
    CHECK_THAT(Number(semi.rows[4].at("ext")), WithinRel(0.6520305, 1e-7));

    args = {"profile",     "--model", "ext",     "--r", "0.1,1,3",        "--total",
            "--thickness", "1",       "--poles", "10",  "--transmittance"};
    args.insert(args.end(), medium.begin(), medium.end());
    const Csv slab = ParseCsv(RunOk(args).out);
    const double r_slab[] = {2.704539e-1, 1.646713e-2, 1.721496e-3};
    const double t_slab[] = {1.594642e-1, 1.626601e-2, 1.727709e-3};
    for (size_t i = 0; i < 3; ++i) {
        CHECK_THAT(Number(slab.rows[i].at("ext")), WithinRel(r_slab[i], 5e-7));
        CHECK_THAT(Number(slab.rows[i].at("t_ext")), WithinRel(t_slab[i], 5e-7));
    }
    CHECK_THAT(Number(slab.rows[3].at("ext")), WithinRel(0.311810, 5e-7 / 0.31181));
    CHECK_THAT(Number(slab.rows[3].at("t_ext")), WithinRel(0.286752, 5e-7 / 0.286752));
}

TEST_CASE("CLI profile: several media, a slab with transmittance, and flags") {
    const Csv rgb =
        ParseCsv(RunOk({"profile", "--model", "bd", "--material", "marble", "--r", "1"}).out);
    CHECK(rgb.header == std::vector<std::string>{"r", "medium", "bd", "bd_flags"});
    REQUIRE(rgb.rows.size() == 3);
    const char* const labels[] = {"marble:R", "marble:G", "marble:B"};
    for (size_t i = 0; i < 3; ++i) CHECK(rgb.rows[i].at("medium") == labels[i]);
    // Marble green (docs/formulas.md#103-jensen-2001-media): the CLI's medium is the table's.
    CHECK(Number(rgb.rows[1].at("bd")) ==
          MakeProfile("bd", FromReduced(0.0041, 2.62, 1.5))->Reflectance(1.0).value);

    const Csv slab =
        ParseCsv(RunOk({"profile", "--model", "qd,dipole", "--mua", "0.01", "--sigma-s-prime", "1",
                        "--g", "0.5", "--eta", "1.3", "--thickness", "0.5", "--eta-below", "1.1",
                        "--transmittance", "--total", "--r", "0.2,2"})
                     .out);
    CHECK(slab.header == std::vector<std::string>{"r", "qd", "dipole", "t_qd", "t_dipole",
                                                  "qd_flags", "dipole_flags", "t_qd_flags",
                                                  "t_dipole_flags"});
    OpticalParams p;
    p.sigma_a = 0.01;
    p.sigma_s = 1.0 / (1.0 - 0.5);  // --sigma-s-prime keeps sigma_s' = 1
    p.g = 0.5;
    p.eta = 1.3;
    p.thickness = 0.5;
    p.eta_below = 1.1;
    const auto qd = MakeProfile("qd", p);
    for (size_t i = 0; i < 2; ++i) {
        const double r = Number(slab.rows[i].at("r"));
        CHECK(Number(slab.rows[i].at("qd")) == qd->Reflectance(r).value);
        CHECK(Number(slab.rows[i].at("t_qd")) == qd->Transmittance(r).value);
        // The dipole does not model slabs: its values say so, and it has no T.
        CHECK_THAT(slab.rows[i].at("dipole_flags"), Contains("semi-infinite-only"));
        CHECK(slab.rows[i].at("t_dipole").empty());
        CHECK_THAT(slab.rows[i].at("t_dipole_flags"), Contains("not-defined"));
    }
    CHECK(Number(slab.rows[2].at("t_qd")) == qd->TotalTransmittance().value);
}

TEST_CASE("CLI profile: radius ranges, --out and --help") {
    const Csv range = ParseCsv(RunOk({"profile", "--model", "dipole", "--mua", "0.1", "--mus", "1",
                                      "--r-min", "0.1", "--r-max", "10", "--bins", "5", "--log"})
                                   .out);
    REQUIRE(range.rows.size() == 5);
    const double expected[] = {0.1, std::sqrt(0.1), 1.0, std::sqrt(10.0), 10.0};
    for (size_t i = 0; i < 5; ++i)
        CHECK_THAT(Number(range.rows[i].at("r")), WithinRel(expected[i], 1e-14));
    CHECK(Number(range.rows[4].at("r")) == 10.0);  // the end point is exact

    const fs::path out = ScratchDir() / "profile.csv";
    fs::remove(out);
    const std::vector<std::string> args = {"profile", "--model", "bd,ext", "--material",
                                           "skin2:G", "--r",     "0.5,2",  "--total"};
    std::vector<std::string> with_out = args;
    with_out.insert(with_out.end(), {"--out", out.string()});
    const RunResult written = RunOk(with_out);
    CHECK(written.out.empty());
    CHECK(ReadFile(out) == RunOk(args).out);
    for (const auto& entry : fs::directory_iterator(ScratchDir()))  // no temporary left over
        CHECK(entry.path().filename().string().find(".tmp") == std::string::npos);

    const RunResult help = RunOk({"profile", "--help"});
    // CLI11 prints one block per option: a line "  --name TYPE=default  description", maybe
    // continued on more indented lines.
    std::map<std::string, std::string> blocks;
    std::string current;
    std::istringstream lines(help.out);
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("  -", 0) == 0) {
            std::istringstream words(line);
            words >> current;
            if (current.find(',') != std::string::npos)
                current = current.substr(current.find(',') + 1);
            blocks[current] = line;
        } else if (!current.empty() && line.rfind("      ", 0) == 0) {
            blocks[current] += line;
        } else {
            current.clear();
        }
    }
    for (const char* option : {"--model",         "--r",           "--r-min",         "--r-max",
                               "--bins",          "--log",         "--mua",           "--mus",
                               "--sigma-s-prime", "--g",           "--eta",           "--material",
                               "--thickness",     "--eta-below",   "--transmittance", "--total",
                               "--moments",       "--qd-ratio",    "--qd-schedule",   "--qd-nu-min",
                               "--poles",         "--pbd-samples", "--no-pbd-kappa",  "--quad-tol",
                               "--out",           "--max-error",   "--error-metric",  "--light",
                               "--error-table"}) {
        CAPTURE(option);
        REQUIRE(blocks.count(option) == 1);
        const std::string& block = blocks.at(option);
        CAPTURE(block);
        // Every option shows its default: CLI11's "NAME TYPE=value" or the word in the text.
        const std::string head = block.substr(0, block.find("  ", 2 + std::string(option).size()));
        CHECK((head.find('=') != std::string::npos || block.find("default") != std::string::npos));
    }
}

TEST_CASE("CLI profile: bad input exits 2 with one line naming the option and value") {
    struct Bad {
        std::vector<std::string> args;   // appended to a valid command
        std::vector<std::string> named;  // what the message must contain
    };
    const std::vector<Bad> cases = {
        // Negative or NaN coefficients.
        {{"--mua", "-1", "--mus", "1"}, {"--mua", "-1"}},
        {{"--mua", "nan", "--mus", "1"}, {"--mua", "nan"}},
        {{"--mua", "0.1", "--mus", "-0.5"}, {"--mus", "-0.5"}},
        {{"--mua", "0.1", "--mus", "NaN"}, {"--mus", "NaN"}},
        {{"--mua", "0.1", "--sigma-s-prime", "-2"}, {"--sigma-s-prime", "-2"}},
        {{"--mua", "0", "--mus", "0"}, {"--mua", "0"}},
        // |g| >= 1.
        {{"--mua", "0.1", "--mus", "1", "--g", "1"}, {"--g", "'1'"}},
        {{"--mua", "0.1", "--mus", "1", "--g", "-1"}, {"--g", "-1"}},
        {{"--material", "skin1", "--g", "1.5"}, {"--g", "1.5"}},
        {{"--mua", "0.1", "--mus", "1", "--g", "nan"}, {"--g", "nan"}},
        // eta <= 0 or NaN.
        {{"--mua", "0.1", "--mus", "1", "--eta", "0"}, {"--eta", "'0'"}},
        {{"--mua", "0.1", "--mus", "1", "--eta", "-1.3"}, {"--eta", "-1.3"}},
        {{"--material", "marble", "--eta", "nan"}, {"--eta", "nan"}},
        {{"--mua", "0.1", "--mus", "1", "--thickness", "1", "--eta-below", "0"},
         {"--eta-below", "'0'"}},
        // Thickness <= 0.
        {{"--mua", "0.1", "--mus", "1", "--thickness", "0"}, {"--thickness", "'0'"}},
        {{"--mua", "0.1", "--mus", "1", "--thickness", "-1"}, {"--thickness", "-1"}},
        {{"--mua", "0.1", "--mus", "1", "--thickness", "nan"}, {"--thickness", "nan"}},
        // r < 0.
        {{"--material", "skin1:R", "--r", "-1"}, {"--r", "-1"}},
        {{"--material", "skin1:R", "--r", "0.1,-0.5,2"}, {"--r", "-0.5"}},
        {{"--material", "skin1:R", "--r-min", "-1"}, {"--r-min", "-1"}},
        // Unknown model or material.
        {{"--material", "skin1:R", "--model", "dipol"}, {"--model", "dipol", "bd"}},
        {{"--material", "skin1:R", "--model", "bd,foo"}, {"--model", "foo"}},
        {{"--material", "skin3"}, {"--material", "skin3", "Skin1"}},
        {{"--material", "skin1:X"}, {"--material", "skin1:X"}},
        // Malformed numbers.
        {{"--mua", "1.2.3", "--mus", "1"}, {"--mua", "1.2.3"}},
        {{"--mua", "", "--mus", "1"}, {"--mua", "''"}},
        {{"--mua", "inf", "--mus", "1"}, {"--mua", "inf"}},
        {{"--mua", "0.1", "--mus", "1e5x"}, {"--mus", "1e5x"}},
        {{"--mua", "0.1", "--mus", " 1"}, {"--mus", " 1"}},
        {{"--material", "skin1:R", "--r", "1,,2"}, {"--r", "1,,2"}},
        {{"--material", "skin1:R", "--r", "inf"}, {"--r", "inf"}},
        {{"--material", "skin1:R", "--r", ""}, {"--r", "''"}},
        {{"--material", "skin1:R", "--r-max", "1e400"}, {"--r-max", "1e400"}},
        {{"--material", "skin1:R", "--bins", "0"}, {"--bins", "'0'"}},
        {{"--material", "skin1:R", "--bins", "2.5"}, {"--bins", "2.5"}},
        {{"--material", "skin1:R", "--qd-ratio", "1"}, {"--qd-ratio", "'1'"}},
        {{"--material", "skin1:R", "--qd-ratio", "inf"}, {"--qd-ratio", "inf"}},
        {{"--material", "skin1:R", "--poles", "-2"}, {"--poles", "-2"}},
        {{"--material", "skin1:R", "--pbd-samples", "0"}, {"--pbd-samples", "'0'"}},
        {{"--material", "skin1:R", "--moments", "approx"}, {"--moments", "approx"}},
        {{"--material", "skin1:R", "--qd-schedule", "peak"}, {"--qd-schedule", "peak"}},
        // Missing or conflicting options, options needing a slab.
        {{"--mus", "1"}, {"--mua"}},
        {{"--mua", "0.1"}, {"--mus"}},
        {{"--material", "skin1", "--mua", "0.1"}, {"--material", "--mua"}},
        {{"--material", "skin1:R", "--transmittance"}, {"--transmittance"}},
        {{"--material", "skin1:R", "--eta-below", "1.2"}, {"--eta-below", "1.2"}},
        {{"--material", "skin1:R", "--log"}, {"--r-min"}},
        {{"--material", "skin1:R", "--bogus"}, {"--bogus"}},
    };
    const fs::path out = ScratchDir() / "must_not_exist.csv";
    for (const Bad& bad : cases) {
        std::vector<std::string> args = {"profile"};
        if (std::find(bad.args.begin(), bad.args.end(), "--model") == bad.args.end())
            args.insert(args.end(), {"--model", "bd"});  // an option may be given only once
        args.insert(args.end(), bad.args.begin(), bad.args.end());
        args.insert(args.end(), {"--out", out.string()});
        std::string shown;
        for (const std::string& a : args) shown += "[" + a + "] ";
        CAPTURE(shown);
        fs::remove(out);
        const RunResult r = Run(args);
        CAPTURE(r.err);
        CHECK(r.status == 2);
        CHECK(r.out.empty());
        // Exactly one line on stderr.
        CHECK(!r.err.empty());
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
        CHECK((!r.err.empty() && r.err.back() == '\n'));
        for (const std::string& word : bad.named) CHECK_THAT(r.err, Contains(word));
        CHECK(!fs::exists(out));  // nothing written
    }
    for (const auto& entry : fs::directory_iterator(ScratchDir()))
        CHECK(entry.path().filename().string().find("must_not_exist") == std::string::npos);

    // An output that cannot be written is bad input too, named by --out.
    const fs::path unwritable = ScratchDir() / "no_such_dir" / "x.csv";
    const RunResult r = Run({"profile", "--material", "skin1:R", "--out", unwritable.string()});
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_THAT(r.err, Contains("--out") && Contains("no_such_dir"));
}

namespace {

namespace cli_run = sssval::test;

// Two rows compared against the MC total at albedo 0.9 and 0.99 (g = 0, eta = 1.3,
// semi-infinite): a cheap one (dipole@total, l1 0.08 / 0.12) and an expensive one (bd+ss,
// l1 0.01 / 0.03). Synthetic numbers: these tests are about the CLI's use of the rule.
const char* const kAutoTable = R"({
  "_provenance": {"generated_by": "hand-written for test_cli_profile"},
  "range_mfp": [0.1, 20],
  "cases": [
    {"albedo": 0.9, "g": 0, "eta": 1.3, "thickness_mfp": "inf", "photons": 1000, "seed": 1,
     "rows": {
       "dipole@total": {"tally": "total", "ns_per_eval": 10, "precompute_us": 0.1,
                        "metrics": {"l1": 0.08}},
       "bd+ss": {"tally": "total", "ns_per_eval": 100, "precompute_us": 1,
                 "metrics": {"l1": 0.01}}}},
    {"albedo": 0.99, "g": 0, "eta": 1.3, "thickness_mfp": "inf", "photons": 1000, "seed": 1,
     "rows": {
       "dipole@total": {"tally": "total", "ns_per_eval": 12, "precompute_us": 0.1,
                        "metrics": {"l1": 0.12}},
       "bd+ss": {"tally": "total", "ns_per_eval": 90, "precompute_us": 1,
                 "metrics": {"l1": 0.03}}}}
  ]
})";

// A medium with albedo 0.95 (between the table's grid points), eta 1.3, semi-infinite.
std::vector<std::string> AutoArgs(const std::string& table, const std::string& max_error) {
    return {"profile",       "--model", "auto",  "--max-error", max_error,
            "--error-table", table,     "--mua", "0.05",        "--mus",
            "0.95",          "--eta",   "1.3",   "--r",         "0.5,2"};
}

std::string WriteAutoTable(const cli_run::ScratchDir& scratch) {
    const std::string path = scratch / "errors.json";
    std::ofstream(path) << kAutoTable;
    return path;
}

}  // namespace

TEST_CASE("CLI profile --model auto: cheaper row when both qualify, accurate one otherwise",
          "[auto]") {
    cli_run::ScratchDir scratch("profile-auto");
    const std::string table = WriteAutoTable(scratch);

    // E = 0.2: both rows qualify (worst l1 0.12 and 0.03); the cheap dipole@total wins.
    const auto cheap = cli_run::RunSssval(scratch, AutoArgs(table, "0.2"));
    INFO(cheap.err);
    REQUIRE(cheap.status == 0);
    CHECK_THAT(cheap.err, Contains("chosen: dipole@total"));
    CHECK_THAT(cheap.err, Contains("evidence: ") && Contains("albedo=0.99"));
    const Csv cheap_csv = ParseCsv(cheap.out);
    CHECK(cheap_csv.header == std::vector<std::string>{"r", "dipole", "dipole_flags"});
    CHECK(cheap_csv.Provenance("models") == "dipole");
    CHECK_THAT(cheap_csv.Provenance("model_auto[0]"),
               Contains("custom -> dipole@total") && Contains("0.12 <= 0.2") && Contains(table));
    REQUIRE(cheap_csv.rows.size() == 2);
    CHECK(Number(cheap_csv.rows[0].at("dipole")) > 0);

    // E = 0.05: only bd+ss qualifies; its columns are bd and ss-exact, and the rejection is shown.
    const auto accurate = cli_run::RunSssval(scratch, AutoArgs(table, "0.05"));
    INFO(accurate.err);
    REQUIRE(accurate.status == 0);
    CHECK_THAT(accurate.err, Contains("chosen: bd+ss"));
    CHECK_THAT(accurate.err, Contains("rejected: dipole@total (l1 0.12 > 0.05"));
    const Csv accurate_csv = ParseCsv(accurate.out);
    CHECK(accurate_csv.header ==
          std::vector<std::string>{"r", "bd", "ss-exact", "bd_flags", "ss-exact_flags"});
    CHECK_THAT(accurate_csv.Provenance("model_auto[0]"),
               Contains("custom -> bd+ss") && Contains("0.03 <= 0.05"));
    CHECK(!accurate_csv.Provenance("model_auto.use").empty());
    for (const auto& row : accurate_csv.rows) CHECK(Number(row.at("bd")) > 0);

    // E = 0.01: nothing qualifies: exit 1, the closest row named, nothing written.
    const std::string out = scratch / "none.csv";
    std::vector<std::string> none = AutoArgs(table, "0.01");
    none.insert(none.end(), {"--out", out});
    const auto failed = cli_run::RunSssval(scratch, none);
    CHECK(failed.status == 1);
    CHECK(failed.out.empty());
    CHECK_THAT(failed.err, Contains("no model qualifies; closest: bd+ss"));
    CHECK_THAT(failed.err, Contains("error: custom: no model has a validated l1 <= 0.01") &&
                               Contains("(closest: bd+ss, 0.03)"));
    CHECK(!fs::exists(out));

    // A medium off the table's grid (eta 1.5, the table has 1.3 only) is not validated: exit 1,
    // saying why.
    std::vector<std::string> off_grid = AutoArgs(table, "0.2");
    off_grid[off_grid.size() - 3] = "1.5";  // the --eta value
    const auto outside = cli_run::RunSssval(scratch, off_grid);
    CHECK(outside.status == 1);
    CHECK(outside.out.empty());
    CHECK_THAT(outside.err, Contains("not validated here: eta = 1.5 is outside the sweep grid"));
}

TEST_CASE("CLI profile --model auto: bad options exit 2 naming the option", "[auto]") {
    cli_run::ScratchDir scratch("profile-auto-bad");
    const std::string table = WriteAutoTable(scratch);
    const std::string medium_and_out[] = {"--material", "skin1:R", "--out", scratch / "x.csv"};
    struct Bad {
        std::vector<std::string> args;
        std::vector<std::string> named;
    };
    const std::vector<Bad> cases = {
        {{"--model", "auto"}, {"--max-error", "required"}},
        {{"--model", "auto", "--max-error", "nan"}, {"--max-error", "nan"}},
        {{"--model", "auto", "--max-error", "-0.1"}, {"--max-error", "-0.1"}},
        {{"--model", "auto", "--max-error", ""}, {"--max-error", "''"}},
        {{"--model", "bd", "--max-error", "0.1"}, {"--max-error", "only with --model auto"}},
        {{"--max-error", "0.1"}, {"--max-error", "only with --model auto"}},  // --model all
        {{"--model", "bd", "--error-table", table}, {"--error-table", "only with --model auto"}},
        {{"--model", "auto", "--max-error", "0.1", "--error-metric", "l7"},
         {"--error-metric", "l7"}},
        {{"--model", "auto", "--max-error", "0.1", "--light", "some"}, {"--light", "some"}},
        {{"--model", "auto", "--max-error", "0.1", "--error-table", scratch / "missing.json"},
         {"missing.json"}},
    };
    for (const Bad& bad : cases) {
        std::vector<std::string> args = {"profile"};
        args.insert(args.end(), bad.args.begin(), bad.args.end());
        args.insert(args.end(), std::begin(medium_and_out), std::end(medium_and_out));
        std::string shown;
        for (const std::string& a : args) shown += "[" + a + "] ";
        CAPTURE(shown);
        const auto r = cli_run::RunSssval(scratch, args);
        CAPTURE(r.err);
        CHECK(r.status == 2);
        CHECK(r.out.empty());
        CHECK(cli_run::LineCount(r.err) == 1);
        for (const std::string& word : bad.named) CHECK_THAT(r.err, Contains(word));
        CHECK(!fs::exists(scratch / "x.csv"));
    }
}

// The shipped table (data/model_errors.json, made by scripts/model_errors.sh): skin1 in all
// three channels with a generous bound gets a model each, with finite values. It runs from a
// scratch directory, so the table is found by the rule for a build directory inside the source
// tree (model_auto.h); for a build directory elsewhere the table is passed explicitly.
TEST_CASE("CLI profile --model auto with the shipped error table", "[auto]") {
    cli_run::ScratchDir scratch("profile-auto-shipped");
    const fs::path source = fs::weakly_canonical(SSSVAL_SOURCE_DIR);
    const fs::path binary = fs::weakly_canonical(SSSVAL_BINARY_DIR);
    const bool inside =
        std::mismatch(source.begin(), source.end(), binary.begin(), binary.end()).first ==
        source.end();
    std::vector<std::string> args = {"profile",    "--model", "auto", "--max-error", "0.5",
                                     "--material", "skin1",   "--r",  "0.1,1,3",     "--total"};
    if (!inside) args.insert(args.end(), {"--error-table", (source / "data/model_errors.json")});
    const auto r = cli_run::RunSssval(scratch, args);
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.err, Contains("model_errors.json"));
    const Csv csv = ParseCsv(r.out);
    REQUIRE(csv.header.size() >= 3);
    REQUIRE(csv.rows.size() == 3 * 4);  // three channels, three radii and the totals
    for (int channel = 0; channel < 3; ++channel)
        CHECK_THAT(csv.Provenance("model_auto[" + std::to_string(channel) + "]"),
                   Contains("skin1:") && Contains("->") && Contains("model_errors.json"));
    for (const auto& row : csv.rows)
        for (const auto& [column, cell] : row)
            if (column != "r" && column != "medium" && column.find("_flags") == std::string::npos)
                CHECK(Number(cell) >= 0);  // Number() requires a finite value
}

// The shipped table's slab part (issue 26): skin1 as a 2 mm slab (1.5 mfp in red, between the
// 1- and 2-mfp cases) with a generous bound gets a slab model in every channel, never a
// semi-infinite one, and says which rows a slab excludes.
TEST_CASE("CLI profile --model auto on a slab with the shipped error table", "[auto]") {
    cli_run::ScratchDir scratch("profile-auto-shipped-slab");
    const fs::path source = fs::weakly_canonical(SSSVAL_SOURCE_DIR);
    const auto r = cli_run::RunSssval(
        scratch, {"profile", "--model", "auto", "--max-error", "0.5", "--material", "skin1",
                  "--thickness", "2", "--r", "0.1,1,3", "--total", "--error-table",
                  (source / "data/model_errors.json").string()});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.err, Contains("not for a slab (semi-infinite models)"));
    const Csv csv = ParseCsv(r.out);
    for (int channel = 0; channel < 3; ++channel) {
        const std::string line = csv.Provenance("model_auto[" + std::to_string(channel) + "]");
        INFO(line);
        CHECK((line.find("-> qd@total ") != std::string::npos ||
               line.find("-> multipole@total ") != std::string::npos));
    }
}

// --incidence-angle (issue 26): Rd at (r, 0) downstream of a beam at theta_i, bitwise the
// library's ReflectanceAt: the directional dipole's depends on the angle, a radial model's is
// its R(r) at the distance.
TEST_CASE("CLI profile --incidence-angle: Rd(r, 0; theta) equals the library, bitwise") {
    const RunResult run = RunOk({"profile", "--model", "bd,dirpole", "--material", "skin1:R", "--r",
                                 "0.5,2", "--incidence-angle", "60"});
    const Csv csv = ParseCsv(run.out);
    CHECK_THAT(csv.Provenance("incidence"), Contains("60 deg") && Contains("(r, 0)"));
    REQUIRE(csv.rows.size() == 2);
    const OpticalParams skin1_red = FromReduced(0.032, 0.74, 1.3);  // docs/formulas.md §10.3
    const double theta = sssval::RadiansOf(60.0);                   // as the CLI converts it
    const auto bd = MakeProfile("bd", skin1_red);
    const auto dirpole = MakeProfile("dirpole", skin1_red);
    for (const auto& row : csv.rows) {
        const double r = Number(row.at("r"));
        CHECK(Number(row.at("bd")) == bd->Reflectance(r).value);
        const double at = dirpole->ReflectanceAt(r, 0.0, theta).value;
        CHECK(Number(row.at("dirpole")) == at);  // shortest round-trip text: bitwise
        CHECK(Number(row.at("dirpole")) != dirpole->Reflectance(r).value);
    }
    // Bad angles and the combinations without an oblique form exit 2 naming the option.
    for (const std::vector<std::string>& extra :
         {std::vector<std::string>{"--incidence-angle", "90"},
          {"--incidence-angle", "-1"},
          {"--incidence-angle", "x"},
          {"--incidence-angle", "30", "--total"},
          {"--incidence-angle", "30", "--transmittance", "--thickness", "2"}}) {
        std::vector<std::string> args = {"profile", "--model", "bd", "--material", "skin1:R"};
        args.insert(args.end(), extra.begin(), extra.end());
        const RunResult bad = Run(args);
        CAPTURE(bad.err);
        CHECK(bad.status == 2);
        CHECK(bad.out.empty());
        CHECK_THAT(bad.err, Contains("--incidence-angle"));
        CHECK(std::count(bad.err.begin(), bad.err.end(), '\n') == 1);
    }
}

// The shipped table's oblique cases: skin1 red at 60 degrees gets a row validated there (the
// evidence names theta_i = 60), and E = 0 is refused with exit 1, naming the closest row.
TEST_CASE("CLI profile --model auto --incidence-angle with the shipped error table", "[auto]") {
    cli_run::ScratchDir scratch("profile-auto-oblique");
    const fs::path source = fs::weakly_canonical(SSSVAL_SOURCE_DIR);
    const std::string table = (source / "data/model_errors.json").string();
    const std::vector<std::string> args = {"profile", "--model",       "auto",  "--material",
                                           "skin1:R", "--r",           "0.5,2", "--incidence-angle",
                                           "60",      "--error-table", table};
    std::vector<std::string> loose = args;
    loose.insert(loose.end(), {"--max-error", "10"});
    const auto ok = cli_run::RunSssval(scratch, loose);
    INFO(ok.err);
    REQUIRE(ok.status == 0);
    CHECK_THAT(ok.err, Contains("theta_i=60 deg") && Contains("chosen: "));
    const Csv csv = ParseCsv(ok.out);
    CHECK_THAT(csv.Provenance("model_auto[0]"), Contains("skin1:R -> "));
    CHECK_THAT(csv.Provenance("incidence"), Contains("60 deg"));

    std::vector<std::string> strict = args;
    strict.insert(strict.end(), {"--max-error", "0"});
    const auto none = cli_run::RunSssval(scratch, strict);
    CHECK(none.status == 1);
    CHECK(none.out.empty());
    CHECK_THAT(none.err, Contains("no model qualifies; closest: ") &&
                             Contains("no model has a validated l1 <= 0"));
}

// A table whose incidence angle is malformed: exit 2, one line naming the file and the key.
TEST_CASE("CLI profile --model auto: a malformed incidence angle in the table exits 2", "[auto]") {
    cli_run::ScratchDir scratch("profile-auto-bad-angle");
    std::string text = kAutoTable;
    const std::string first_case = "\"thickness_mfp\": \"inf\",";
    REQUIRE(text.find(first_case) != std::string::npos);
    text.replace(text.find(first_case), first_case.size(), first_case + " \"incidence_deg\": 120,");
    const std::string path = scratch / "bad.json";
    std::ofstream(path) << text;
    const auto r = cli_run::RunSssval(scratch, AutoArgs(path, "0.2"));
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(cli_run::LineCount(r.err) == 1);
    CHECK_THAT(r.err,
               Contains(path) && Contains("key 'cases[0].incidence_deg'") && Contains("[0, 90)"));
}
