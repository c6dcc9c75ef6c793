// OpenMPI settings chosen before MPI_Init (mca_defaults.h).
#include "dist/mca_defaults.h"

#include <charconv>
#include <cstring>

namespace sssval::dist {
namespace {

// A positive decimal count, or 0 for anything else (unset, empty, garbage).
unsigned long Count(const char* text) {
    if (text == nullptr) return 0;
    unsigned long value = 0;
    const char* end = text + std::strlen(text);
    const auto [ptr, ec] = std::from_chars(text, end, value);
    return ec == std::errc() && ptr == end ? value : 0;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> OpenMpiDefaults(
    const std::function<const char*(const char*)>& getenv) {
    const unsigned long size = Count(getenv("OMPI_COMM_WORLD_SIZE"));
    const unsigned long local = Count(getenv("OMPI_COMM_WORLD_LOCAL_SIZE"));
    if (size == 0 || local != size) return {};  // not OpenMPI's mpirun, or more than one node
    if (getenv("OMPI_MCA_pml") != nullptr || getenv("OMPI_MCA_mtl") != nullptr) return {};
    return {{"OMPI_MCA_pml", "ob1"}};
}

}  // namespace sssval::dist
