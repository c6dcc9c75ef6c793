// `mpirun -np 2 sssval gate SPEC` (cli/gate.cpp; each case's MC spread over the processes as
// `sssval mc` is, compare/mc_reference.h): the table on stdout, the exit status and the JUnit
// XML are those of one process, but for the times (and the cache directory's name).
#include <catch2/catch.hpp>
#include <regex>

#include "tests/mpi/mpi_run.h"

using namespace sssval::test;

namespace {

// Two cases (a half-space and a slab), a passing and a failing check: exit status 1 both ways.
const char* const kSpec = R"({
  "name": "mpi gate",
  "defaults": {"photons": 20000, "seed": 5, "bins": 40},
  "cases": [{"id": "skin", "medium": {"material": "skin1:R"}},
            {"id": "slab", "medium": {"mua": 0.05, "mus": 2, "g": 0.5, "eta": 1.4,
                                      "thickness": 2}}],
  "checks": [
    {"case": "skin", "model": "bd", "metric": "l1", "bound": 1000},
    {"case": "skin", "model": "dipole@total", "metric": "total_rel_error", "bound": 10},
    {"case": "slab", "model": "dipole@total", "metric": "total_rel_error", "bound": 0.001}
  ]
}
)";

// The text without its times (time="...", timestamp="...", "(0.13 s)") and with the run's
// cache directory named CACHE.
std::string WithoutTimes(std::string text, const std::string& cache) {
    text = std::regex_replace(text, std::regex(R"( time(stamp)?="[^"]*")"), "");
    text = std::regex_replace(text, std::regex(R"(\([0-9.e+-]+ s\))"), "(T s)");
    for (std::size_t at; (at = text.find(cache)) != std::string::npos;)
        text.replace(at, cache.size(), "CACHE");
    return text;
}

}  // namespace

TEST_CASE("mpirun gate: 1 process = 2 ranks = 2 ranks x 2 threads (table, JUnit, status)",
          "[mpi]") {
    Scratch scratch;
    WriteText(scratch / "spec.json", kSpec);
    struct Run {
        int processes;
        std::string threads, name;
    };
    std::string table, junit;
    for (const Run& run : {Run{0, "1", "one"}, Run{2, "1", "two"}, Run{2, "2", "twobytwo"}}) {
        INFO(run.name);
        const std::string cache = scratch / (run.name + "_cache");
        const CliResult r = WaitWithin(
            scratch,
            Start(scratch, run.processes,
                  {"gate", scratch / "spec.json", "--junit", scratch / (run.name + ".xml"),
                   "--threads", run.threads, "--quiet", "--cache-dir", cache}),
            std::chrono::seconds(120));
        INFO(r.err);
        CHECK(r.status == 1);  // the slab check fails on purpose
        CHECK(r.err.empty());
        const std::string t = WithoutTimes(r.out, cache);
        const std::string x = WithoutTimes(ReadText(scratch / (run.name + ".xml")), cache);
        CHECK(t.find("2/3 checks passed, 1 failed") != std::string::npos);
        if (table.empty()) {
            table = t;
            junit = x;
        } else {
            CHECK(t == table);
            CHECK(x == junit);
        }
    }
}
