// MpiContext with MPI (mpi_context.h).
#include "dist/mpi_context.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <thread>

#include "dist/mca_defaults.h"
#include "dist/tcp_no_delay.h"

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

// Completes a nonblocking collective without spinning on a core: a process that reaches the
// collective first (the others still on their last piece, or descheduled on a loaded machine)
// would otherwise poll at full speed and take CPU from the very processes it waits for. So it
// polls briefly, then sleeps between polls (50 us, the latency this adds at most).
void WaitSleeping(MPI_Request& request, const char* what) {
    for (int polls = 0;; ++polls) {
        int done = 0;
        Check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), what);
        if (done != 0) return;
        if (polls >= 100) std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
}

// The counter of MakeCounter: rank 0 holds the word, every process reaches it through a
// window it keeps locked (passive target, shared lock) until the counter is destroyed.
class MpiCounter final : public SharedCounter {
  public:
    explicit MpiCounter(int rank) {
        void* base = nullptr;
        const MPI_Aint bytes = rank == 0 ? sizeof(std::uint64_t) : 0;
        Check(MPI_Win_allocate(bytes, sizeof(std::uint64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &base,
                               &window_),
              "MPI_Win_allocate");
        Check(MPI_Win_lock_all(MPI_MODE_NOCHECK, window_), "MPI_Win_lock_all");
        if (rank == 0) {
            // Zeroed through the window (a plain store needs the unified memory model).
            const std::uint64_t zero = 0;
            Check(
                MPI_Accumulate(&zero, 1, MPI_UINT64_T, 0, 0, 1, MPI_UINT64_T, MPI_REPLACE, window_),
                "MPI_Accumulate");
            Check(MPI_Win_flush(0, window_), "MPI_Win_flush");
        }
        // Nobody claims before rank 0 zeroed the word.
        Check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
        uncaught_ = std::uncaught_exceptions();
    }
    ~MpiCounter() override {
        // Freeing is collective: while an exception unwinds on this process alone the others
        // may never get here, so the window is then left to MPI_Finalize instead of a hang.
        if (std::uncaught_exceptions() > uncaught_) return;
        MPI_Win_unlock_all(window_);
        MPI_Win_free(&window_);
    }
    MpiCounter(const MpiCounter&) = delete;
    MpiCounter& operator=(const MpiCounter&) = delete;

    std::uint64_t FetchAdd(std::uint64_t n) override {
        std::uint64_t old = 0;
        Check(MPI_Fetch_and_op(&n, &old, MPI_UINT64_T, 0, 0, MPI_SUM, window_), "MPI_Fetch_and_op");
        Check(MPI_Win_flush(0, window_), "MPI_Win_flush");  // completed at rank 0: old is valid
        return old;
    }
    void Progress() override {
        int flag = 0;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
    }

  private:
    int uncaught_ = 0;
    MPI_Win window_ = MPI_WIN_NULL;
};

}  // namespace

MpiContext::MpiContext(int& argc, char**& argv) {
    if (!StartedByLauncher()) return;
    // Read by MPI_Init (mca_defaults.h); setenv does not replace a variable already set.
    for (const auto& [name, value] : OpenMpiDefaults([](const char* n) { return std::getenv(n); }))
        ::setenv(name.c_str(), value.c_str(), 0);
    int provided = 0;
    Check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    initialized_ = true;
    Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

MpiContext::~MpiContext() {
    if (!initialized_) return;
    SetTcpNoDelayOnAllSockets();  // PMIx's connection to mpirun: no Nagle delay (tcp_no_delay.h)
    MPI_Finalize();
}

void MpiContext::SumExact(std::span<std::uint64_t> values) const {
    if (size_ == 1) return;
    InPieces(values, [](std::uint64_t* data, int count) {
        MPI_Request request = MPI_REQUEST_NULL;
        Check(MPI_Iallreduce(MPI_IN_PLACE, data, count, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD,
                             &request),
              "MPI_Iallreduce (sum)");
        WaitSleeping(request, "MPI_Iallreduce (sum)");
    });
}

void MpiContext::Max(std::span<std::uint64_t> values) const {
    if (size_ == 1) return;
    InPieces(values, [](std::uint64_t* data, int count) {
        MPI_Request request = MPI_REQUEST_NULL;
        Check(MPI_Iallreduce(MPI_IN_PLACE, data, count, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD,
                             &request),
              "MPI_Iallreduce (max)");
        WaitSleeping(request, "MPI_Iallreduce (max)");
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

std::unique_ptr<SharedCounter> MpiContext::MakeCounter() const {
    if (size_ == 1) return std::make_unique<LocalCounter>();
    return std::make_unique<MpiCounter>(rank_);
}

bool MpiContext::Available() {
    return true;
}

}  // namespace sssval::dist
