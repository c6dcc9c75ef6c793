// Hostile input through the built CLI (issue 14): bounded readers (point 2), values read back
// are checked (point 3), checkpoint integrity (point 4). Each case is a defect the issue found;
// every bad input must give exit status 2 and one line naming the file (and line or key).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "core/results_version.h"
#include "tests/cli/mc_cli_support.h"

using namespace sssval::test;

namespace {

// A small finished run in DIR (semi-infinite, 20 bins) to tamper with.
void MakeRun(const Scratch& scratch, const std::string& dir) {
    const CliResult r =
        RunMc(scratch, {"--mua", "0.01", "--mus", "1", "--eta", "1.4", "--bins", "20", "--r-max",
                        "5", "--photons", "8192", "--quiet", "--out", dir});
    INFO(r.err);
    REQUIRE(r.status == 0);
}

CliResult Sssval(const Scratch& scratch, const std::vector<std::string>& args) {
    // `sssval ARGS...`; args[0] is the subcommand.
    std::vector<std::string> rest(args.begin() + 1, args.end());
    if (args[0] == "mc") return RunMc(scratch, rest);
    const std::string out = scratch / "stdout.txt", err = scratch / "stderr.txt";
    std::vector<std::string> storage = {SSSVAL_CLI};
    storage.insert(storage.end(), args.begin(), args.end());
    return WaitMc(scratch, StartProcess(storage, out, err));
}

// Exit 2 with one line containing every piece.
void CheckRefused(const CliResult& r, const std::vector<std::string>& pieces) {
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(CountLines(r.err) == 1);
    for (const std::string& p : pieces) CHECK(r.err.find(p) != std::string::npos);
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("hostile: unbounded and non-regular config files are refused up front",
          "[cli][hostile]") {
    Scratch scratch;
    CheckRefused(Sssval(scratch, {"mc", "--config", "/dev/zero", "--out", scratch / "o"}),
                 {"/dev/zero: not a regular file", "MC config"});
    CheckRefused(Sssval(scratch, {"mc", "--config", scratch.dir.string(), "--out", scratch / "o"}),
                 {"is a directory, not a MC config file"});
    const std::string deep = scratch / "deep.json";
    WriteText(deep, std::string(10000, '[') + std::string(10000, ']'));
    CheckRefused(Sssval(scratch, {"mc", "--config", deep, "--out", scratch / "o"}),
                 {"deep.json:1:", "nesting-depth limit"});
    CHECK_FALSE(fs::exists(scratch / "o"));
}

TEST_CASE("hostile: a summary.json nested 10^4 deep is refused, not a stack overflow",
          "[cli][hostile]") {
    Scratch scratch;
    MakeRun(scratch, scratch / "run");
    const std::string summary = ReadText(scratch / "run/summary.json");
    WriteText(scratch / "run/summary.json", Replace(summary, "\"units\"",
                                                    "\"_deep\": " + std::string(10000, '[') +
                                                        std::string(10000, ']') + ", \"units\""));
    CheckRefused(Sssval(scratch, {"compare", "--mc", scratch / "run", "--out", scratch / "cmp"}),
                 {"summary.json:", "nesting-depth limit"});
}

TEST_CASE("hostile: 10^5 layers are read and traced in linear time; more are refused",
          "[cli][hostile]") {
    Scratch scratch;
    auto stack = [](std::size_t layers) {
        std::string text = "{\"layers\": [";
        for (std::size_t i = 0; i < layers; ++i)
            text += std::string(i ? "," : "") +
                    "{\"mua\": 0.1, \"mus\": 1, \"n\": 1.4, \"thickness\": 0.001}";
        return text + "], \"photons\": 1, \"tallies\": {\"bins\": 4}}";
    };
    WriteText(scratch / "many.json", stack(100000));
    // Not a timed assertion: the ctest timeout catches a quadratic cost (it took minutes).
    const CliResult ok = Sssval(
        scratch, {"mc", "--config", scratch / "many.json", "--out", scratch / "o", "--quiet"});
    INFO(ok.err);
    CHECK(ok.status == 0);
    WriteText(scratch / "too_many.json", stack(100001));
    CheckRefused(
        Sssval(scratch, {"mc", "--config", scratch / "too_many.json", "--out", scratch / "o2"}),
        {"too_many.json:1: key 'layers'", "layer-count limit of 100000"});
}

TEST_CASE("hostile: NaN, inf and negative cells read back are exit 2 naming file, line, column",
          "[cli][hostile]") {
    Scratch scratch;
    MakeRun(scratch, scratch / "run");
    const std::string rd = ReadText(scratch / "run/rd.csv");
    // Line of the first data row: provenance lines, then the header.
    int header_line = 0;
    {
        std::istringstream in(rd);
        std::string line;
        while (std::getline(in, line)) {
            ++header_line;
            if (line.rfind("r_lo,", 0) == 0) break;
        }
    }
    const std::string first_row_line = std::to_string(header_line + 1);
    std::istringstream in(rd);
    std::string line, before;
    for (int i = 0; i < header_line; ++i) {
        std::getline(in, line);
        before += line + "\n";
    }
    std::getline(in, line);
    std::string after((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Column 4 is rd.
    auto with_rd = [&](const std::string& value) {
        std::vector<std::string> cells;
        std::stringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
        cells[3] = value;
        std::string joined;
        for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
        return before + joined + "\n" + after;
    };
    for (const std::string bad : {"nan", "inf", "-0.5", "-inf"}) {
        WriteText(scratch / "run/rd.csv", with_rd(bad));
        CheckRefused(
            Sssval(scratch, {"compare", "--mc", scratch / "run", "--out", scratch / "cmp"}),
            {"rd.csv:" + first_row_line + ": column 4 (rd): must be finite and >= 0"});
    }
    WriteText(scratch / "run/rd.csv", rd);
    const std::string summary = ReadText(scratch / "run/summary.json");
    const nlohmann::json parsed = nlohmann::json::parse(summary);
    const std::string mean = parsed["Rd"]["mean"].dump();
    WriteText(scratch / "run/summary.json",
              Replace(summary, "\"mean\": " + mean, "\"mean\": -" + mean));
    CheckRefused(Sssval(scratch, {"compare", "--mc", scratch / "run", "--out", scratch / "cmp"}),
                 {"summary.json:", "key 'Rd.mean': must be >= 0"});
    WriteText(scratch / "run/summary.json",
              Replace(summary, "\"mean\": " + mean, "\"mean\": 1e999"));
    CheckRefused(Sssval(scratch, {"compare", "--mc", scratch / "run", "--out", scratch / "cmp"}),
                 {"summary.json:", "not a finite double"});
}

TEST_CASE("hostile: a tampered or foreign checkpoint is refused; a stale temporary is removed",
          "[cli][hostile]") {
    Scratch scratch;
    MakeRun(scratch, scratch / "run");
    const std::string checkpoint = ReadText(scratch / "run/checkpoint.json");
    auto resume_refused = [&](const std::string& text, const std::string& piece) {
        WriteText(scratch / "run/checkpoint.json", text);
        CheckRefused(
            Sssval(scratch, {"mc", "--resume", scratch / "run", "--photons", "16384", "--quiet"}),
            {"checkpoint.json:", piece});
    };
    // The example: mua 0.01 -> 0.5 was resumed under the altered label.
    resume_refused(Replace(checkpoint, "\"mua\":0.01", "\"mua\":0.5"), "integrity digest");
    resume_refused(Replace(checkpoint, "\"seed\":1", "\"seed\":2"), "integrity digest");
    resume_refused(Replace(checkpoint, "\"wall_seconds\":", "\"wall_seconds\":1"),
                   "integrity digest");
    // A tally cell: the first hex digit of the first sum.
    const std::size_t sum = checkpoint.find("\"sum\":[\"");
    REQUIRE(sum != std::string::npos);
    std::string cell = checkpoint;
    char& digit = cell[sum + 8];
    digit = digit == '0' ? '1' : '0';
    resume_refused(cell, "integrity digest");
    resume_refused(Replace(checkpoint, "\"sha256\":\"", "\"sha256\":\"0"), "integrity digest");
    // Written by a build whose tallies are another estimator's: summing the two is refused
    // before the digest is looked at (which the edit breaks too).
    const std::string results_version =
        "\"mc_results_version\":" + std::to_string(sssval::kMcResultsVersion);
    REQUIRE(checkpoint.find(results_version) != std::string::npos);
    resume_refused(
        Replace(checkpoint, results_version,
                "\"mc_results_version\":" + std::to_string(sssval::kMcResultsVersion + 1)),
        "the tally is of MC results version " + std::to_string(sssval::kMcResultsVersion + 1));
    resume_refused(Replace(checkpoint, "\"format_version\":3", "\"format_version\":2"),
                   "unsupported version");
    resume_refused(Replace(checkpoint, "\"format\":\"sssval-mc-checkpoint\"", "\"format\":\"x\""),
                   "not an sssval mc checkpoint");
    resume_refused("[1, 2, 3]", "not an sssval mc checkpoint");
    // A directory where the checkpoint should be.
    fs::remove(scratch / "run/checkpoint.json");
    fs::create_directories(scratch / "run/checkpoint.json");
    CheckRefused(
        Sssval(scratch, {"mc", "--resume", scratch / "run", "--photons", "16384", "--quiet"}),
        {"is a directory, not a checkpoint file"});
    fs::remove(scratch / "run/checkpoint.json");

    // The untouched checkpoint resumes; a temporary left by a killed writer (a pid that no
    // longer runs) is removed, one of a live process is kept.
    WriteText(scratch / "run/checkpoint.json", checkpoint);
    const pid_t dead = ::fork();
    if (dead == 0) ::_exit(0);
    ::waitpid(dead, nullptr, 0);
    const std::string stale = scratch / ("run/checkpoint.json.tmp." + std::to_string(dead) + ".0");
    const std::string live =
        scratch / ("run/checkpoint.json.tmp." + std::to_string(::getpid()) + ".0");
    WriteText(stale, "{\"half\": ");
    WriteText(live, "{\"half\": ");
    const CliResult resumed =
        Sssval(scratch, {"mc", "--resume", scratch / "run", "--photons", "16384", "--quiet"});
    INFO(resumed.err);
    CHECK(resumed.status == 0);
    CHECK_FALSE(fs::exists(stale));
    CHECK(fs::exists(live));
}

TEST_CASE("hostile: absurd media are refused with the documented range", "[cli][hostile]") {
    Scratch scratch;
    // mua = mus = 1e308 overflowed to mu_t = inf and gave Rd 0 with exit 0.
    CheckRefused(
        Sssval(scratch, {"mc", "--mua", "1e308", "--mus", "1e308", "--out", scratch / "o"}),
        {"sigma_a + sigma_s = inf", "documented range"});
    CheckRefused(Sssval(scratch, {"profile", "--mua", "1e308", "--mus", "1e308"}),
                 {"documented range"});
    // sigma_s' = 1e300 with g = 0.999999 ran for ever.
    WriteText(scratch / "forever.json",
              "{\"layers\": [{\"mua\": 0.1, \"mus\": 1e306, \"g\": 0.999999}]}");
    CheckRefused(
        Sssval(scratch, {"mc", "--config", scratch / "forever.json", "--out", scratch / "o"}),
        {"forever.json:1: key 'layers[0]'", "documented range"});
    CHECK_FALSE(fs::exists(scratch / "o"));
}

TEST_CASE("hostile: a signal stops a run inside one endless photon; a second one exits at once",
          "[cli][hostile]") {
    Scratch scratch;
    // A conservative thick slab at the top of the range: a photon that goes deep takes ~10^12
    // steps, so every chunk holds photons that would not end for hours.
    WriteText(scratch / "endless.json",
              "{\"layers\": [{\"mua\": 0, \"mus\": 1e6, \"thickness\": 1e3}],"
              " \"max_steps\": 1000000000000000, \"photons\": 4096}");
    auto run_and_signal = [&](int signals) {
        const pid_t pid = StartMc(scratch, {"--config", scratch / "endless.json", "--out",
                                            scratch / "o", "--quiet", "--threads", "1"});
        std::this_thread::sleep_for(std::chrono::milliseconds(1500));
        // Two different signals: two of one kind sent at once may merge into one pending.
        if (signals == 2) ::kill(pid, SIGINT);
        ::kill(pid, SIGTERM);
        // Bounded: the photons in flight end within 4096 steps of the request. The test does
        // not time it; a regression would hang here until ctest's timeout.
        return WaitMc(scratch, pid);
    };
    const CliResult once = run_and_signal(1);
    INFO(once.err);
    CHECK(once.status == 128 + SIGTERM);
    CHECK(once.err.find("interrupted") != std::string::npos);
    CHECK_FALSE(fs::exists(scratch / "o/summary.json"));  // no tally of cut photons is written
    const CliResult twice = run_and_signal(2);
    INFO(twice.err);
    // 128 + whichever signal was handled second (the kernel picks the delivery order).
    CHECK((twice.status == 128 + SIGTERM || twice.status == 128 + SIGINT));
    CHECK(twice.err.find("second signal") != std::string::npos);
}

TEST_CASE("hostile: output locations are checked before the work, exit 2, nothing left behind",
          "[cli][hostile]") {
    Scratch scratch;
    WriteText(scratch / "file", "not a directory");
    const std::vector<std::string> medium = {
        "--mua", "0.05",   "--mus", "2",        "--eta",  "1.3",        "--photons",
        "4096",  "--bins", "20",    "--models", "dipole", "--no-plots", "--quiet"};
    auto compare = [&](const std::string& cache, const std::string& out) {
        std::vector<std::string> args = {"compare"};
        args.insert(args.end(), medium.begin(), medium.end());
        args.insert(args.end(), {"--cache-dir", cache, "--out", out});
        return Sssval(scratch, args);
    };
    // An unwritable cache directory was exit 1 after the work.
    CheckRefused(compare(scratch / "file/cache", scratch / "new/report"),
                 {"--cache-dir", "cannot create the directory"});
    CHECK_FALSE(fs::exists(scratch / "new"));  // the --out created for it is gone again
    CheckRefused(compare(scratch / "cache", scratch / "file/report"),
                 {"--out", "cannot create the directory"});
    CHECK_FALSE(fs::exists(scratch / "cache"));
    // gate --junit in a directory that cannot hold it: refused before any MC.
    WriteText(scratch / "spec.json",
              "{\"cases\": [{\"id\": \"a\", \"medium\": {\"material\": \"skin1:R\"}, "
              "\"photons\": 4096, \"bins\": 20}], \"checks\": [{\"case\": \"a\", \"model\": "
              "\"dipole\", \"metric\": \"l1\", \"bound\": 1}]}");
    CheckRefused(Sssval(scratch, {"gate", scratch / "spec.json", "--cache-dir", scratch / "gc",
                                  "--junit", scratch / "file/junit.xml"}),
                 {"--junit", "its directory does not exist"});
    CHECK_FALSE(fs::exists(scratch / "gc"));
}

TEST_CASE("hostile: messages name the right word, option and file, and never echo raw bytes",
          "[cli][hostile]") {
    Scratch scratch;
    CheckRefused(Sssval(scratch, {"mcc"}), {"unknown subcommand 'mcc'", "did you mean 'mc'?"});
    CheckRefused(Sssval(scratch, {"profile", "--mua", "0.1", "--mus", "1", "--r-max", "0"}),
                 {"--r-max '0'"});
    const CliResult raw =
        Sssval(scratch, {"mc", "--config", "\xff\x1b[31m.json", "--out", scratch / "o"});
    CheckRefused(raw, {"\\xff\\x1b[31m.json"});
    CHECK(raw.err.find('\x1b') == std::string::npos);
    CHECK(raw.err.find('\xff') == std::string::npos);
    // --photons reads "4.096e3" in compare as in mc.
    const CliResult photons =
        Sssval(scratch, {"compare", "--mua", "0.05", "--mus", "2", "--eta", "1.3", "--photons",
                         "4.096e3", "--bins", "20", "--models", "dipole", "--no-plots", "--quiet",
                         "--cache-dir", scratch / "cache", "--out", scratch / "report"});
    INFO(photons.err);
    CHECK(photons.status == 0);
}
