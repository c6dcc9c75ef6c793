// MpiContext with MPI (mpi_context.h).
#include "dist/mpi_context.h"

#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <stdexcept>

namespace sssval::dist {
namespace {

// The variables the launchers set in every process they start: OpenMPI's mpirun, PMIx (OpenMPI
// 4 mpirun, srun --mpi=pmix) and PMI (MPICH's hydra, srun --mpi=pmi2).
bool StartedByLauncher() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
        if (std::getenv(name) != nullptr) return true;
    return false;
}

void Check(int code, const char* what) {
    if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// MPI counts are int: long arrays go in pieces.
template <class F>
void InPieces(std::span<std::uint64_t> values, F&& f) {
    constexpr std::size_t kPiece = std::size_t{1} << 26;  // 512 MiB of uint64
    for (std::size_t begin = 0; begin < values.size(); begin += kPiece)
        f(values.data() + begin, static_cast<int>(std::min(kPiece, values.size() - begin)));
}

}  // namespace

MpiContext::MpiContext(int& argc, char**& argv) {
    if (!StartedByLauncher()) return;
    int provided = 0;
    Check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    initialized_ = true;
    Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

MpiContext::~MpiContext() {
    if (initialized_) MPI_Finalize();
}

void MpiContext::SumExact(std::span<std::uint64_t> values) const {
    if (size_ == 1) return;
    InPieces(values, [](std::uint64_t* data, int count) {
        Check(MPI_Allreduce(MPI_IN_PLACE, data, count, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD),
              "MPI_Allreduce (sum)");
    });
}

void MpiContext::Max(std::span<std::uint64_t> values) const {
    if (size_ == 1) return;
    InPieces(values, [](std::uint64_t* data, int count) {
        Check(MPI_Allreduce(MPI_IN_PLACE, data, count, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD),
              "MPI_Allreduce (max)");
    });
}

void MpiContext::Broadcast(std::string& bytes) const {
    if (size_ == 1) return;
    unsigned long long length = bytes.size();
    Check(MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
    if (length > static_cast<unsigned long long>(INT_MAX))
        throw std::runtime_error("MPI: broadcast of more than 2 GiB");
    bytes.resize(length);
    Check(MPI_Bcast(bytes.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD),
          "MPI_Bcast");
}

std::vector<std::string> MpiContext::GatherToRoot(const std::string& bytes) const {
    if (size_ == 1) return {bytes};
    if (bytes.size() > static_cast<std::size_t>(INT_MAX))
        throw std::runtime_error("MPI: gather of more than 2 GiB from one process");
    int length = static_cast<int>(bytes.size());
    std::vector<int> lengths(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
    Check(MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD),
          "MPI_Gather");
    std::vector<int> offsets(lengths.size());
    long long total = 0;
    for (std::size_t i = 0; i < lengths.size(); ++i) {
        offsets[i] = static_cast<int>(total);
        total += lengths[i];
        if (total > INT_MAX) throw std::runtime_error("MPI: gather of more than 2 GiB");
    }
    std::string all(static_cast<std::size_t>(total), '\0');
    Check(MPI_Gatherv(bytes.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(),
                      MPI_CHAR, 0, MPI_COMM_WORLD),
          "MPI_Gatherv");
    std::vector<std::string> parts;
    for (std::size_t i = 0; i < lengths.size(); ++i)
        parts.push_back(
            all.substr(static_cast<std::size_t>(offsets[i]), static_cast<std::size_t>(lengths[i])));
    return parts;
}

bool MpiContext::Available() {
    return true;
}

}  // namespace sssval::dist
