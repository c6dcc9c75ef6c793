// `mpirun -np 2 sssval mc --mci FILE.mci` (cli/mc_mci.cpp): each run spread over the processes
// as `sssval mc` is, rank 0 alone writing: the .mco files and the sssval outputs beside them are
// those of one process (but for the wall time), and nothing is printed twice.
#include <catch2/catch.hpp>

#include "tests/mpi/mpi_run.h"

using namespace sssval::test;

namespace {

// Two runs: a slab and a two-layer half-space.
const char* kMci = R"(1.0
2
slab.mco A
30000
0.002 0.01
10 40 6
1
1
1.0 10 90 0.75 0.02
1

layers.mco A
20000
0.01 0.01
10 30 4
2
1
1.4 4 200 0.8 0.01
1.4 1 100 0.8 1e8
1
)";

// A file without its lines that hold the wall time.
std::string WithoutTimes(const fs::path& path) {
    return WithoutLinesContaining(WithoutLinesContaining(ReadText(path), "wall_seconds"),
                                  "User time");
}

}  // namespace

TEST_CASE("mpirun mc --mci: the .mco files of one process, written once", "[mpi]") {
    Scratch scratch;
    WriteText(scratch / "runs.mci", kMci);
    CliResult one = WaitWithin(scratch,
                               Start(scratch, 0,
                                     {"mc", "--mci", scratch / "runs.mci", "--out", scratch / "one",
                                      "--seed", "4", "--threads", "1"}),
                               std::chrono::seconds(120));
    INFO(one.err);
    REQUIRE(one.status == 0);
    const CliResult two = WaitWithin(scratch,
                                     Start(scratch, 2,
                                           {"mc", "--mci", scratch / "runs.mci", "--out",
                                            scratch / "two", "--seed", "4", "--threads", "1"}),
                                     std::chrono::seconds(120));
    INFO(two.err);
    REQUIRE(two.status == 0);
    CHECK(CountLines(two.err) == CountLines(one.err));  // rank 0 alone prints
    CHECK(CountLines(two.out) == 2);
    for (const char* file : {"slab.mco", "layers.mco", "slab.mco.sssval/rd.csv",
                             "layers.mco.sssval/a_z.csv", "layers.mco.sssval/summary.json"}) {
        INFO(file);
        REQUIRE(fs::exists(fs::path(scratch / "two") / file));
        CHECK(WithoutTimes(fs::path(scratch / "two") / file) ==
              WithoutTimes(fs::path(scratch / "one") / file));
    }
}
