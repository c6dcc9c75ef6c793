// MpiContext without MPI (SSSVAL_MPI=OFF): always this process alone.
#include "dist/mpi_context.h"

namespace sssval::dist {

MpiContext::MpiContext(int&, char**&) {}
MpiContext::~MpiContext() = default;
void MpiContext::SumExact(std::span<std::uint64_t>) const {}
void MpiContext::Max(std::span<std::uint64_t>) const {}
void MpiContext::Broadcast(std::string&) const {}
std::vector<std::string> MpiContext::GatherToRoot(const std::string& bytes) const {
    return {bytes};
}
std::unique_ptr<SharedCounter> MpiContext::MakeCounter() const {
    return std::make_unique<LocalCounter>();
}
bool MpiContext::Available() {
    return false;
}

}  // namespace sssval::dist
