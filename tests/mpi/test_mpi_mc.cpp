// `mpirun -np N sssval mc ...` (dist/, mc/run/distributed_run.h) through the built binary: the
// outputs are bitwise those of one process for any rank and thread count (1, 2, 3 ranks); a
// target-error stop happens at the same photon count; a run cut under 2 ranks resumes under 1 (and
// the reverse) to the uninterrupted result; bad input gives exit status 2 and one line, not one per
// rank; SIGINT to mpirun checkpoints; a rank stalled mid-run does not stop the periodic
// checkpoints.
//
// ctest runs this with OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM) set (CI runs as root) and skips it
// (status 77) where mpirun is missing (tests/CMakeLists.txt).
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/mpi/mpi_run.h"

using namespace sssval::test;

namespace {

pid_t StartMpi(const Scratch& scratch, int processes, std::vector<std::string> args) {
    args.insert(args.begin(), "mc");
    return Start(scratch, processes, args);
}

CliResult RunMpi(const Scratch& scratch, int processes, const std::vector<std::string>& args) {
    return WaitMc(scratch, StartMpi(scratch, processes, args));
}

std::vector<std::string> With(std::vector<std::string> args, const std::vector<std::string>& more) {
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

nlohmann::json ReadJson(const std::string& path) {
    return nlohmann::json::parse(ReadText(path));
}

// Every output file of run a equals b's byte for byte, but for the wall time (summary.json)
// and the checkpoint, whose tally (the exact sums) must be equal.
void CheckSameOutputs(const std::string& a, const std::string& b) {
    int files = 0;
    for (const fs::directory_entry& entry : fs::directory_iterator(a)) {
        const std::string name = entry.path().filename().string();
        INFO(name);
        REQUIRE(fs::exists(b + "/" + name));
        if (name == "checkpoint.json") {
            CHECK(ReadJson(a + "/" + name)["tally"] == ReadJson(b + "/" + name)["tally"]);
        } else {
            CHECK(WithoutLinesContaining(ReadText(entry.path()), "\"wall_seconds\"") ==
                  WithoutLinesContaining(ReadText(b + "/" + name), "\"wall_seconds\""));
        }
        ++files;
    }
    CHECK(files >= 3);  // summary, rd, checkpoint at least
}

// A slab with every optional tally, so that every cell kind is summed over ranks; 100000
// photons end in a short chunk.
const std::vector<std::string> kSlab = {
    "--mua",           "0.1", "--mus",       "0.9", "--g",          "0.5", "--eta",     "1.4",
    "--thickness",     "3",   "--bins",      "30",  "--angle-bins", "4",   "--xy-bins", "8",
    "--xy-half-width", "2",   "--path-bins", "10",  "--path-max",   "20",  "--seed",    "5",
    "--quiet"};

}  // namespace

TEST_CASE("mpirun: 1 process = 2 ranks = 2 ranks x 2 threads = 3 ranks, bitwise", "[mpi]") {
    Scratch scratch;
    const CliResult one = RunMc(
        scratch, With(kSlab, {"--photons", "100000", "--threads", "1", "--out", scratch / "one"}));
    INFO(one.err);
    REQUIRE(one.status == 0);
    const CliResult two =
        RunMpi(scratch, 2,
               With(kSlab, {"--photons", "100000", "--threads", "1", "--out", scratch / "two"}));
    INFO(two.err);
    REQUIRE(two.status == 0);
    CHECK(two.err.empty());
    CheckSameOutputs(scratch / "one", scratch / "two");
    const CliResult two_by_two = RunMpi(
        scratch, 2,
        With(kSlab, {"--photons", "100000", "--threads", "2", "--out", scratch / "twobytwo"}));
    INFO(two_by_two.err);
    REQUIRE(two_by_two.status == 0);
    CheckSameOutputs(scratch / "one", scratch / "twobytwo");
    // Three ranks on two cores: the pieces land on the ranks in another order on every run.
    const CliResult three =
        RunMpi(scratch, 3,
               With(kSlab, {"--photons", "100000", "--threads", "1", "--out", scratch / "three"}));
    INFO(three.err);
    REQUIRE(three.status == 0);
    CheckSameOutputs(scratch / "one", scratch / "three");
    CHECK(ReadJson(scratch / "two/summary.json")["photons"] == 100000);
}

TEST_CASE("mpirun: a target error stops at the photon count of one process", "[mpi]") {
    Scratch scratch;
    const std::vector<std::string> run = {"--mua",
                                          "0.1",
                                          "--mus",
                                          "0.9",
                                          "--eta",
                                          "1.3",
                                          "--bins",
                                          "20",
                                          "--r-max",
                                          "2",
                                          "--target-rel-error",
                                          "0.05",
                                          "--r-range",
                                          "0.2,1",
                                          "--photons",
                                          "100000000",
                                          "--quiet"};
    REQUIRE(RunMc(scratch, With(run, {"--out", scratch / "one"})).status == 0);
    const CliResult two = RunMpi(scratch, 2, With(run, {"--out", scratch / "two"}));
    INFO(two.err);
    REQUIRE(two.status == 0);
    const nlohmann::json summary = ReadJson(scratch / "two/summary.json");
    CHECK(summary["stop"]["reason"] == "target_rel_error");
    CHECK(summary["photons"] == ReadJson(scratch / "one/summary.json")["photons"]);
    CheckSameOutputs(scratch / "one", scratch / "two");
}

TEST_CASE("mpirun: a run cut under 2 ranks resumes under 1, and the reverse, bitwise", "[mpi]") {
    Scratch scratch;
    REQUIRE(
        RunMc(scratch, With(kSlab, {"--photons", "100000", "--out", scratch / "full"})).status ==
        0);
    // A photon budget cut: 40960 photons under 2 ranks, continued to 100000 by one process.
    CliResult r = RunMpi(scratch, 2, With(kSlab, {"--photons", "40960", "--out", scratch / "a"}));
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(ReadJson(scratch / "a/checkpoint.json")["photons"] == 40960);
    r = RunMc(scratch, {"--resume", scratch / "a", "--photons", "100000", "--quiet"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CheckSameOutputs(scratch / "full", scratch / "a");
    // One process first, 2 ranks after.
    REQUIRE(RunMc(scratch, With(kSlab, {"--photons", "12345", "--out", scratch / "b"})).status ==
            0);
    r = RunMpi(scratch, 2, {"--resume", scratch / "b", "--photons", "100000", "--quiet"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CheckSameOutputs(scratch / "full", scratch / "b");
}

TEST_CASE("mpirun: bad input exits 2 with one line, not one per rank, and writes nothing",
          "[mpi]") {
    Scratch scratch;
    CliResult r = RunMpi(scratch, 2, {"--mua", "-1", "--mus", "1", "--out", scratch / "bad"});
    CHECK(r.status == 2);
    CHECK(CountLines(r.err) == 1);
    CHECK(r.err.find("--mua") != std::string::npos);
    CHECK_FALSE(fs::exists(scratch / "bad"));
    // Found by rank 0 alone (it alone creates the output directory): still one line, exit 2.
    WriteText(scratch / "file", "not a directory");
    r = RunMpi(scratch, 2, {"--mua", "0.1", "--mus", "1", "--out", scratch / "file"});
    CHECK(r.status == 2);
    CHECK(CountLines(r.err) == 1);
    CHECK(r.err.find("--out") != std::string::npos);
}

namespace {

// The processes whose parent is `parent` (mpirun's ranks), from /proc/PID/stat.
std::vector<pid_t> ChildrenOf(pid_t parent) {
    std::vector<pid_t> children;
    for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
        const std::string name = entry.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        std::ifstream stat(entry.path() / "stat");
        std::string text((std::istreambuf_iterator<char>(stat)), {});
        const std::size_t close = text.rfind(')');  // the command name may hold spaces
        if (close == std::string::npos) continue;
        std::istringstream rest(text.substr(close + 1));
        char state = 0;
        pid_t ppid = 0;
        rest >> state >> ppid;
        if (ppid == parent) children.push_back(static_cast<pid_t>(std::stoi(name)));
    }
    return children;
}

enum class SignalTo { kMpirun, kRanks };

// Photons of the interrupted case: several seconds on two processes of one thread, so that
// the signal lands long before the end (the first checkpoint appeared after 0.84 s at a load
// of 5). The runs that ended first (in CI and in full suites) wrote no periodic checkpoint at
// all: a rank slow in the first batch got a small share, rank 0 sized the next batch from its
// own short time, i.e. the rest of the run (fixed: NextBatchPhotons).
constexpr std::uint64_t kPhotons = 6000000;

// Runs a long case (albedo 0.99, g 0.8) on one process to the end, then under `mpirun -np 2`
// with periodic checkpoints, and sends SIGINT once the first checkpoint exists: to mpirun, as
// a terminal's Ctrl-C does, or to the ranks themselves, as `kill` or `scancel --signal=INT`
// does (mpirun puts each rank in its own process group). The checkpoint must hold part of the
// run, and one process resuming it must write the uninterrupted outputs. Returns the
// interrupted run for the caller's checks.
CliResult InterruptAndResume(std::uint64_t seed, const std::string& checkpoint_every,
                             SignalTo target) {
    Scratch scratch;
    const std::vector<std::string> run = {"--mua",   "0.01",      "--mus",
                                          "0.99",    "--g",       "0.8",
                                          "--eta",   "1.4",       "--bins",
                                          "30",      "--seed",    std::to_string(seed),
                                          "--quiet", "--photons", std::to_string(kPhotons)};
    REQUIRE(RunMc(scratch, With(run, {"--out", scratch / "full"})).status == 0);
    const std::string cut = scratch / "cut";
    const auto started = std::chrono::steady_clock::now();
    const pid_t pid = StartMpi(
        scratch, 2,
        With(run, {"--threads", "1", "--checkpoint-every", checkpoint_every, "--out", cut}));
    REQUIRE(WaitForFile(cut + "/checkpoint.json", std::chrono::seconds(60)));
    const double seen_after =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (target == SignalTo::kMpirun) {
        ::kill(pid, SIGINT);
    } else {
        const std::vector<pid_t> ranks = ChildrenOf(pid);
        REQUIRE(ranks.size() == 2);
        for (pid_t rank : ranks) ::kill(rank, SIGINT);
    }
    const CliResult interrupted = WaitWithin(scratch, pid, std::chrono::seconds(60));
    const auto done = ReadJson(cut + "/checkpoint.json")["photons"].get<std::uint64_t>();
    INFO("first checkpoint seen after " << seen_after << " s; " << done
                                        << " photons when stopped; status " << interrupted.status
                                        << "; stderr: " << interrupted.err);
    CHECK(done > 0);
    CHECK(done < kPhotons);
    const CliResult resumed = RunMc(scratch, {"--resume", cut, "--quiet"});
    INFO(resumed.err);
    REQUIRE(resumed.status == 0);
    CheckSameOutputs(scratch / "full", cut);
    return interrupted;
}

}  // namespace

TEST_CASE("mpirun: SIGINT to mpirun checkpoints; resumed by one process, bitwise", "[mpi][slow]") {
    const CliResult interrupted = InterruptAndResume(11, "0.05", SignalTo::kMpirun);
    INFO(interrupted.err);
    CHECK(interrupted.status != 0);
}

TEST_CASE("mpirun: SIGINT to the ranks themselves (not mpirun) checkpoints; resumed bitwise",
          "[mpi][slow]") {
    const CliResult interrupted = InterruptAndResume(12, "0.2", SignalTo::kRanks);
    INFO(interrupted.err);
    CHECK(interrupted.status == 130);
    CHECK(CountLines(interrupted.err) == 1);
    CHECK(interrupted.err.find("interrupted by SIGINT") != std::string::npos);
}

namespace {

// The MPI rank of a child of mpirun, from its environment (OMPI_COMM_WORLD_RANK); -1 when it
// has none (not yet exec'd, or not a rank).
int RankOf(pid_t pid) {
    std::ifstream environ("/proc/" + std::to_string(pid) + "/environ");
    const std::string key = "OMPI_COMM_WORLD_RANK=";
    for (std::string entry; std::getline(environ, entry, '\0');)
        if (entry.rfind(key, 0) == 0) return std::stoi(entry.substr(key.size()));
    return -1;
}

}  // namespace

// Rank 0 stopped (SIGSTOP) for 0.4 s mid-run measures a low rate, so it gets a small share of
// the next batch, which it does in a moment: sized from that moment, the batch after was the
// rest of the run and no periodic checkpoint followed (what made the SIGINT tests fail). The
// checkpoints must go on to the end: the last one before the final one past half the run.
TEST_CASE("mpirun: rank 0 stalled mid-run, periodic checkpoints go on to the end", "[mpi][slow]") {
    Scratch scratch;
    const std::uint64_t total = 3000000;
    const std::string out = scratch / "out";
    const pid_t pid = StartMpi(scratch, 2, {"--mua",     "0.01",      "--mus",
                                            "0.99",      "--g",       "0.8",
                                            "--eta",     "1.4",       "--bins",
                                            "30",        "--seed",    "13",
                                            "--quiet",   "--photons", std::to_string(total),
                                            "--threads", "1",         "--checkpoint-every",
                                            "0.05",      "--out",     out});
    const std::string checkpoint = out + "/checkpoint.json";
    REQUIRE(WaitForFile(checkpoint, std::chrono::seconds(60)));
    pid_t rank0 = -1;
    for (pid_t child : ChildrenOf(pid))
        if (RankOf(child) == 0) rank0 = child;
    REQUIRE(rank0 > 0);
    ::kill(rank0, SIGSTOP);
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    ::kill(rank0, SIGCONT);
    const auto stalled_at = ReadJson(checkpoint)["photons"].get<std::uint64_t>();
    // The periodic checkpoints seen until the run ends (the final one holds all photons).
    std::uint64_t last_periodic = stalled_at;
    int raw = 0;
    while (::waitpid(pid, &raw, WNOHANG) == 0) {
        const auto photons = ReadJson(checkpoint)["photons"].get<std::uint64_t>();
        if (photons < total) last_periodic = std::max(last_periodic, photons);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    INFO("checkpoint at the stall " << stalled_at << " photons, last periodic one " << last_periodic
                                    << " of " << total);
    CHECK(DecodeWaitStatus(raw) == 0);
    CHECK(stalled_at < total / 4);
    CHECK(last_periodic > total / 2);
}
