// `sssval mc` stopping and resuming through the built CLI: a run interrupted by real SIGINT and
// SIGTERM signals and resumed twice gives the uninterrupted run's files bit for bit; a resumed
// run can be extended; a target error stops the run at the first check point that meets it,
// and the summary says so; a time limit stops it and says so.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "mc/run/output.h"
#include "mc/run/run_loop.h"
#include "mc/simulation.h"
#include "tests/cli/mc_cli_support.h"

using namespace sssval;
using namespace sssval::test;

namespace {

nlohmann::json ReadJson(const std::string& path) {
    return nlohmann::json::parse(ReadText(path));
}

// Every output that must not depend on how the run was cut into invocations.
void CheckSameOutputs(const std::string& a, const std::string& b, bool slab) {
    CHECK(ReadText(a + "/rd.csv") == ReadText(b + "/rd.csv"));
    if (slab) CHECK(ReadText(a + "/tt.csv") == ReadText(b + "/tt.csv"));
    CHECK(WithoutLinesContaining(ReadText(a + "/summary.json"), "\"wall_seconds\"") ==
          WithoutLinesContaining(ReadText(b + "/summary.json"), "\"wall_seconds\""));
    CHECK(ReadJson(a + "/checkpoint.json")["tally"] == ReadJson(b + "/checkpoint.json")["tally"]);
}

// Waits until DIR/checkpoint.json holds a photon count other than `previous`.
std::uint64_t WaitForCheckpoint(const std::string& dir, std::uint64_t previous) {
    const std::string path = dir + "/checkpoint.json";
    for (int attempt = 0; attempt < 4000; ++attempt) {  // 20 s at most
        if (fs::exists(path)) {
            const std::uint64_t photons = ReadJson(path)["photons"].get<std::uint64_t>();
            if (photons != previous) return photons;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return previous;
}

// Largest relative standard error of rd over the rd.csv bins overlapping (a, b).
double WorstFromCsv(const std::string& dir, double a, double b) {
    double worst = 0;
    for (const McRadialBin& bin : LoadMcResult(dir).rd_bins)
        if (bin.r_lo < b && bin.r_hi > a)
            worst = std::max(worst,
                             bin.total.mean > 0 ? bin.total.std_error / bin.total.mean : INFINITY);
    return worst;
}

}  // namespace

TEST_CASE("sssval mc: SIGINT and SIGTERM, then --resume, give the uninterrupted outputs",
          "[cli][mc]") {
    Scratch scratch;
    // 4M photons of this slab take a few seconds on one thread even on an idle machine, so
    // signals sent right after the first checkpoints (a few hundredths of a second in) arrive
    // long before the end.
    const std::vector<std::string> run = {"--mua",     "0.1",     "--mus",  "0.9",         "--g",
                                          "0.5",       "--eta",   "1.4",    "--thickness", "3",
                                          "--photons", "4000000", "--bins", "30",          "--seed",
                                          "11",        "--quiet"};
    const std::string full = scratch / "full", cut = scratch / "cut";
    std::vector<std::string> args = run;
    args.insert(args.end(), {"--threads", "2", "--out", full});
    const CliResult reference = RunMc(scratch, args);
    REQUIRE(reference.status == 0);

    args = run;
    args.insert(args.end(), {"--threads", "1", "--checkpoint-every", "0.02", "--out", cut});
    pid_t pid = StartMc(scratch, args);
    const std::uint64_t first = WaitForCheckpoint(cut, 0);
    ::kill(pid, SIGINT);
    const CliResult interrupted = WaitMc(scratch, pid);
    INFO(interrupted.err);
    REQUIRE(interrupted.status == 128 + SIGINT);
    CHECK(interrupted.err.find("--resume") != std::string::npos);
    const nlohmann::json partial = ReadJson(cut + "/summary.json");
    CHECK(partial["partial"] == true);
    CHECK(partial["stop"]["reason"] == "interrupted");
    const std::uint64_t done = partial["photons"].get<std::uint64_t>();
    CHECK(done >= first);
    CHECK(done < 4000000);
    CHECK(done % mc::kChunkPhotons == 0);  // runs stop at chunk boundaries
    CHECK(ReadJson(cut + "/checkpoint.json")["photons"] == done);
    CHECK(LoadMcResult(cut).partial);

    // Resume, interrupt again with SIGTERM after the next checkpoint.
    pid = StartMc(scratch,
                  {"--resume", cut, "--threads", "1", "--checkpoint-every", "0.02", "--quiet"});
    WaitForCheckpoint(cut, done);
    ::kill(pid, SIGTERM);
    const CliResult terminated = WaitMc(scratch, pid);
    INFO(terminated.err);
    REQUIRE(terminated.status == 128 + SIGTERM);
    const std::uint64_t done2 = ReadJson(cut + "/summary.json")["photons"].get<std::uint64_t>();
    CHECK(done2 > done);
    CHECK(done2 < 4000000);

    const CliResult resumed = RunMc(scratch, {"--resume", cut, "--threads", "2", "--quiet"});
    INFO(resumed.err);
    REQUIRE(resumed.status == 0);
    const nlohmann::json final_summary = ReadJson(cut + "/summary.json");
    CHECK(final_summary["partial"] == false);
    CHECK(final_summary["photons"] == 4000000);
    CheckSameOutputs(full, cut, true);
    // The wall time adds up over the three invocations (and is the only field that differs).
    CHECK(final_summary["wall_seconds"].get<double>() > 0);
}

TEST_CASE("sssval mc --resume --photons extends a finished run exactly", "[cli][mc]") {
    Scratch scratch;
    const std::vector<std::string> run = {"--mua", "0.2",    "--mus", "0.8",    "--eta",
                                          "1.3",   "--bins", "20",    "--quiet"};
    std::vector<std::string> args = run;
    args.insert(args.end(), {"--photons", "16384", "--out", scratch / "long"});
    REQUIRE(RunMc(scratch, args).status == 0);
    args = run;
    args.insert(args.end(), {"--photons", "8192", "--out", scratch / "short"});
    REQUIRE(RunMc(scratch, args).status == 0);
    const std::string before = ReadText(scratch / "short/rd.csv");
    const CliResult more =
        RunMc(scratch, {"--resume", scratch / "short", "--photons", "16384", "--quiet"});
    INFO(more.err);
    REQUIRE(more.status == 0);
    CHECK(ReadText(scratch / "short/rd.csv") != before);
    CheckSameOutputs(scratch / "long", scratch / "short", false);
    // Fewer photons than the checkpoint holds cannot be resumed to.
    const CliResult fewer =
        RunMc(scratch, {"--resume", scratch / "short", "--photons", "4096", "--quiet"});
    CHECK(fewer.status == 2);
    CHECK(fewer.err.find("--photons") != std::string::npos);
}

TEST_CASE("sssval mc --target-rel-error stops at the first check point meeting it", "[cli][mc]") {
    Scratch scratch;
    const double target = 0.05, a = 0.2, b = 1.0;
    const std::vector<std::string> run = {"--mua",  "0.1", "--mus",   "0.9", "--eta",  "1.3",
                                          "--bins", "20",  "--r-max", "2",   "--quiet"};
    std::vector<std::string> args = run;
    args.insert(args.end(), {"--target-rel-error", "0.05", "--r-range", "0.2,1", "--photons",
                             "100000000", "--out", scratch / "target"});
    const CliResult r = RunMc(scratch, args);
    INFO(r.err);
    REQUIRE(r.status == 0);
    const nlohmann::json summary = ReadJson(scratch / "target/summary.json");
    CHECK(summary["stop"]["reason"] == "target_rel_error");
    CHECK(summary["stop"]["target_rel_error"] == target);
    CHECK(summary["partial"] == false);
    const std::uint64_t photons = summary["photons"].get<std::uint64_t>();
    CHECK(photons < 100000000);
    CHECK(McIsCheckPoint(photons));
    // Independently of the summary: every bin of rd.csv overlapping (a, b) meets the target...
    const double worst = WorstFromCsv(scratch / "target", a, b);
    CHECK(worst <= target);
    CHECK(summary["stop"]["worst_rel_error"].get<double>() == worst);
    // ...and the same run at the previous check point did not (so it did not stop late).
    std::uint64_t previous = 0;
    while (McNextCheck(previous) < photons) previous = McNextCheck(previous);
    if (previous > 0) {
        args = run;
        args.insert(args.end(), {"--photons", std::to_string(previous), "--out", scratch / "prev"});
        REQUIRE(RunMc(scratch, args).status == 0);
        CHECK(WorstFromCsv(scratch / "prev", a, b) > target);
    }
}

TEST_CASE("sssval mc --time-limit stops the run and says so", "[cli][mc]") {
    Scratch scratch;
    const CliResult r =
        RunMc(scratch, {"--mua", "0.01", "--mus", "0.99", "--eta", "1.3", "--photons", "1e12",
                        "--time-limit", "0.3", "--quiet", "--out", scratch / "t"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const nlohmann::json summary = ReadJson(scratch / "t/summary.json");
    CHECK(summary["stop"]["reason"] == "time_limit");
    CHECK(summary["stop"]["time_limit_seconds"] == 0.3);
    CHECK(summary["partial"] == false);
    const std::uint64_t photons = summary["photons"].get<std::uint64_t>();
    CHECK(photons > 0);
    CHECK(photons < 1000000000000ull);
    CHECK(summary["wall_seconds"].get<double>() >= 0.3);
}

TEST_CASE("McNextCheck: fixed check points, chunk multiples, growing by at most 1/8", "[mc_run]") {
    std::uint64_t done = 0;
    for (int k = 0; k < 200; ++k) {
        const std::uint64_t next = McNextCheck(done);
        REQUIRE(next > done);
        CHECK(next % mc::kChunkPhotons == 0);
        CHECK(McIsCheckPoint(next));
        if (done > 0) {
            CHECK_FALSE(McIsCheckPoint(done + 1));
            // Steps of max(8 chunks, 1/8 of the count): a target run overshoots by <= 12.5%.
            CHECK(next - done <= std::max<std::uint64_t>(8 * mc::kChunkPhotons, done / 8));
        }
        CHECK(McNextCheck(next - 1) == next);  // the same points whatever count one starts at
        done = next;
    }
    CHECK(McNextCheck(0) == 8 * mc::kChunkPhotons);
}
