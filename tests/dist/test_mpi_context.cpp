// dist/mpi_context.h without an MPI launcher, in both builds: with MPI (SSSVAL_MPI=ON) a binary
// started without mpirun/srun is one process and never initializes MPI; without MPI
// (SSSVAL_MPI=OFF) the stub (dist/mpi_context_stub.cpp) is always one process. Either way the
// collectives are the identity, so that the stub path is built and run by ctest and cannot rot.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <vector>

#include "dist/mpi_context.h"

using sssval::dist::MpiContext;

TEST_CASE("MpiContext without a launcher: one process, identity collectives", "[dist]") {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
        REQUIRE(std::getenv(name) == nullptr);  // ctest runs this without a launcher
    int argc = 1;
    char name[] = "tests_dist";
    char* args[] = {name, nullptr};
    char** argv = args;
    const MpiContext context(argc, argv);
    CHECK(context.Rank() == 0);
    CHECK(context.Size() == 1);
    CHECK(context.IsRoot());
    CHECK(MpiContext::Available() == (SSSVAL_EXPECT_MPI != 0));
    std::vector<std::uint64_t> values = {1, 2, 0xffffffffffffffffu};
    context.SumExact(values);
    CHECK(values == std::vector<std::uint64_t>{1, 2, 0xffffffffffffffffu});
    context.Max(values);
    CHECK(values == std::vector<std::uint64_t>{1, 2, 0xffffffffffffffffu});
    std::string bytes = "rank 0's";
    context.Broadcast(bytes);
    CHECK(bytes == "rank 0's");
    CHECK(context.GatherToRoot("mine") == std::vector<std::string>{"mine"});
    // AgreeOnFailure on one process: the error itself, unchanged.
    CHECK_THROWS_AS(
        sssval::AgreeOnFailure(context, std::make_exception_ptr(std::invalid_argument("x")), 2),
        std::invalid_argument);
    CHECK_NOTHROW(sssval::AgreeOnFailure(context, nullptr, 2));
}
