#pragma once
// This program's processes under an MPI launcher (`mpirun -np N sssval ...`, `srun --mpi=pmix
// sssval ...`): MPI is initialized for the lifetime of one MpiContext, made first in main, and
// the context is the ProcessGroup (core/process_group.h) that the runs spread over.
//
// Started without a launcher (no OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_RANK or PMI_SIZE in the
// environment) MPI is not initialized at all: one process, no MPI start-up cost, and a binary
// that behaves exactly as a build without MPI. A build without MPI (SSSVAL_MPI=OFF) has this
// same interface (mpi_context_stub.cpp), always one process.
//
// Only the thread that made the context calls MPI (MPI_THREAD_FUNNELED): the worker threads of
// a run never do.

#include "core/process_group.h"

namespace sssval::dist {

class MpiContext final : public ProcessGroup {
  public:
    /// \brief Initializes MPI when started by an MPI launcher.
    MpiContext(int& argc, char**& argv);
    /// \brief Finalizes MPI (every process must get here: mpirun reports a process that
    ///        exits without it).
    ~MpiContext() override;
    MpiContext(const MpiContext&) = delete;
    MpiContext& operator=(const MpiContext&) = delete;

    int Rank() const override { return rank_; }
    int Size() const override { return size_; }
    void SumExact(std::span<std::uint64_t> values) const override;
    void Max(std::span<std::uint64_t> values) const override;
    void Broadcast(std::string& bytes) const override;
    std::vector<std::string> GatherToRoot(const std::string& bytes) const override;
    /// One 64-bit word in rank 0's memory, advanced with MPI one-sided atomics (a window
    /// locked by every process for the counter's life, MPI_Fetch_and_op; not
    /// MPI_Compare_and_swap, which crashes in OpenMPI 4.1's osc/rdma over shared memory). Within a
    /// node that is a shared-memory atomic (OpenMPI's osc/sm); between nodes RDMA atomics where the
    /// network has them, else messages that rank 0 serves whenever it calls MPI (Progress).
    std::unique_ptr<SharedCounter> MakeCounter() const override;

    /// \brief Whether this build has MPI (SSSVAL_MPI).
    static bool Available();

  private:
    bool initialized_ = false;
    int rank_ = 0;
    int size_ = 1;
};

}  // namespace sssval::dist
