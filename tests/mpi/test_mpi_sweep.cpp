// `mpirun -np 2 sssval sweep ...` (compare/mc_reference.h: each case's MC spread over the
// processes, the cache read and written by rank 0): sweep.csv is that of one process, a
// second run under 2 ranks reads rank 0's cache entries (and gives the same file again).
#include <catch2/catch.hpp>

#include "tests/mpi/mpi_run.h"

using namespace sssval::test;

namespace {

// sweep.csv without its provenance lines ("# command: ..." names the directories).
std::string Rows(const std::string& path) {
    std::string rows;
    std::istringstream in(ReadText(path));
    for (std::string line; std::getline(in, line);)
        if (line.rfind("#", 0) != 0) rows += line + "\n";
    return rows;
}

CliResult Sweep(const Scratch& scratch, int processes, const std::string& name) {
    return WaitMc(
        scratch, Start(scratch, processes,
                       {"sweep", "--albedo", "0.8,0.95", "--models", "dipole,bd", "--photons",
                        "20000", "--bins", "30", "--no-cost", "--no-plots", "--quiet", "--threads",
                        "1", "--out", scratch / name, "--cache-dir", scratch / (name + "_cache")}));
}

}  // namespace

TEST_CASE("mpirun sweep: 1 process = 2 ranks, and 2 ranks read rank 0's cache", "[mpi]") {
    Scratch scratch;
    CliResult r = Sweep(scratch, 0, "one");
    INFO(r.err);
    REQUIRE(r.status == 0);
    r = Sweep(scratch, 2, "two");
    INFO(r.err);
    REQUIRE(r.status == 0);
    const std::string rows = Rows(scratch / "one/sweep.csv");
    CHECK(rows.find("dipole") != std::string::npos);
    CHECK(Rows(scratch / "two/sweep.csv") == rows);
    // Again under 2 ranks: every reference from the cache (rank 0 sends it to rank 1).
    fs::remove(scratch / "two/sweep.csv");
    r = Sweep(scratch, 2, "two");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(Rows(scratch / "two/sweep.csv") == rows);
}
