// dist/mca_defaults.h: which OpenMPI settings sssval chooses before MPI_Init, from a made-up
// environment (the rule, in both builds; the MPI tests run the binary under mpirun with it).
#include <catch2/catch.hpp>
#include <map>
#include <string>

#include "dist/mca_defaults.h"

using sssval::dist::OpenMpiDefaults;
using Settings = std::vector<std::pair<std::string, std::string>>;

namespace {

Settings For(const std::map<std::string, std::string>& env) {
    return OpenMpiDefaults([&](const char* name) -> const char* {
        const auto it = env.find(name);
        return it == env.end() ? nullptr : it->second.c_str();
    });
}

}  // namespace

TEST_CASE("OpenMpiDefaults: ob1 on one node, unless the user chose", "[dist]") {
    const Settings ob1 = {{"OMPI_MCA_pml", "ob1"}};
    // mpirun -np 2 on this node.
    CHECK(For({{"OMPI_COMM_WORLD_SIZE", "2"}, {"OMPI_COMM_WORLD_LOCAL_SIZE", "2"}}) == ob1);
    CHECK(For({{"OMPI_COMM_WORLD_SIZE", "1"}, {"OMPI_COMM_WORLD_LOCAL_SIZE", "1"}}) == ob1);
    // Two nodes: the network's layer is OpenMPI's choice.
    CHECK(For({{"OMPI_COMM_WORLD_SIZE", "4"}, {"OMPI_COMM_WORLD_LOCAL_SIZE", "2"}}).empty());
    // The user's choice stands, of the layer or of an MTL (which needs the cm layer).
    CHECK(For({{"OMPI_COMM_WORLD_SIZE", "2"},
               {"OMPI_COMM_WORLD_LOCAL_SIZE", "2"},
               {"OMPI_MCA_pml", "ucx"}})
              .empty());
    CHECK(For({{"OMPI_COMM_WORLD_SIZE", "2"},
               {"OMPI_COMM_WORLD_LOCAL_SIZE", "2"},
               {"OMPI_MCA_mtl", "psm2"}})
              .empty());
    // Not OpenMPI's mpirun (srun, MPICH's hydra), or an environment that is not a count.
    CHECK(For({}).empty());
    CHECK(For({{"PMIX_RANK", "0"}, {"PMI_SIZE", "2"}}).empty());
    CHECK(For({{"OMPI_COMM_WORLD_SIZE", "2"}}).empty());
    CHECK(For({{"OMPI_COMM_WORLD_SIZE", "2x"}, {"OMPI_COMM_WORLD_LOCAL_SIZE", "2x"}}).empty());
    CHECK(For({{"OMPI_COMM_WORLD_SIZE", ""}, {"OMPI_COMM_WORLD_LOCAL_SIZE", ""}}).empty());
}
