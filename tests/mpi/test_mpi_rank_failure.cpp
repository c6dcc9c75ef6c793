// An error on one process only (a file missing on one node, a different command line) under
// mpirun (cli/processes.h AgreeOnSetup, core/process_group.h): every process agrees on the
// outcome, one line is printed once, and every process exits 2 for bad input, instead of the
// others waiting forever in a collective. mpirun's MPMD syntax gives each rank its own
// arguments; a run that hangs is killed after a timeout and fails the test.
#include <catch2/catch.hpp>

#include "tests/mpi/mpi_run.h"

using namespace sssval::test;

namespace {

// Generous: the runs below take well under a second when they do not hang.
constexpr std::chrono::seconds kHang{60};

CliResult RunPerRank(const Scratch& scratch, const std::vector<std::vector<std::string>>& args) {
    return WaitWithin(scratch, StartMpmd(scratch, args), kHang);
}

std::vector<std::string> McWithConfig(const Scratch& scratch, const std::string& config) {
    return {"mc",     "--config", scratch / config, "--photons",
            "100000", "--quiet",  "--out",          scratch / "out"};
}

}  // namespace

TEST_CASE("mpirun: an input file missing on one rank only stops every rank with one line",
          "[mpi]") {
    Scratch scratch;
    WriteText(scratch / "ok.json", R"({"layers": [{"mua": 0.1, "mus": 1, "g": 0, "n": 1.4}]})");
    SECTION("missing on rank 1") {
        const CliResult r = RunPerRank(
            scratch, {McWithConfig(scratch, "ok.json"), McWithConfig(scratch, "missing.json")});
        INFO(r.err);
        CHECK(r.status == 2);  // not -1: no hang
        CHECK(CountLines(r.err) == 1);
        CHECK(r.err.find("rank 1: ") != std::string::npos);
        CHECK(r.err.find("missing.json") != std::string::npos);
        CHECK_FALSE(fs::exists(scratch / "out"));
    }
    SECTION("missing on rank 0") {
        const CliResult r = RunPerRank(
            scratch, {McWithConfig(scratch, "missing.json"), McWithConfig(scratch, "ok.json")});
        INFO(r.err);
        CHECK(r.status == 2);
        CHECK(CountLines(r.err) == 1);
        CHECK(r.err.find("missing.json") != std::string::npos);
        CHECK_FALSE(fs::exists(scratch / "out"));
    }
}

TEST_CASE("mpirun: a command line that fails to parse on one rank only stops every rank", "[mpi]") {
    Scratch scratch;
    const std::vector<std::string> ok = {"mc", "--mua",   "0.1",   "--mus",
                                         "1",  "--quiet", "--out", scratch / "out"};
    std::vector<std::string> bad = ok;
    bad.push_back("--no-such-option");
    const CliResult r = RunPerRank(scratch, {ok, bad});
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(CountLines(r.err) == 1);
    CHECK(r.err.find("rank 1: ") != std::string::npos);
    CHECK(r.err.find("--no-such-option") != std::string::npos);
    CHECK_FALSE(fs::exists(scratch / "out"));
}

TEST_CASE("mpirun: a gate spec missing on one rank only stops every rank with one line", "[mpi]") {
    Scratch scratch;
    WriteText(scratch / "spec.json", R"({"name": "g", "defaults": {"photons": 8192, "bins": 20},
  "cases": [{"id": "skin", "medium": {"material": "skin1:R"}}],
  "checks": [{"case": "skin", "model": "bd", "metric": "l1", "bound": 1000}]})");
    const std::vector<std::string> common = {"--quiet", "--cache-dir", scratch / "cache"};
    std::vector<std::string> ok = {"gate", scratch / "spec.json"};
    std::vector<std::string> missing = {"gate", scratch / "missing.json"};
    ok.insert(ok.end(), common.begin(), common.end());
    missing.insert(missing.end(), common.begin(), common.end());
    const CliResult r = RunPerRank(scratch, {ok, missing});
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(CountLines(r.err) == 1);
    CHECK(r.err.find("rank 1: ") != std::string::npos);
    CHECK(r.err.find("missing.json") != std::string::npos);
}
