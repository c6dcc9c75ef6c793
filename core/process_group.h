#pragma once
// The processes one run is spread over (MPI ranks under mpirun or srun), as the libraries see
// them. An interface, so that mc/run, render and compare never include mpi.h: dist/ implements
// it with MPI (dist/mpi_context.h); SingleProcess() is the trivial group of this process alone.
//
// Determinism: only exact integer sums, maxima and copies cross processes, so whatever is
// reduced (fixed-point tallies, mc/tally.h) is bitwise the same for any number of processes.

#include <array>
#include <cstdint>
#include <exception>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace sssval {

/// A counter that every process of a group advances atomically (made by
/// ProcessGroup::MakeCounter), for handing out work on demand: whoever asks next gets the next
/// ticket, so a slower process simply takes fewer pieces. Only the thread that made the group
/// calls it.
class SharedCounter {
  public:
    virtual ~SharedCounter() = default;
    /// \brief Atomically over every process: returns the value and adds n to it.
    virtual std::uint64_t FetchAdd(std::uint64_t n) = 0;
    /// \brief Lets the counter serve the other processes' claims where the transport needs
    ///        the owning process to (MPI one-sided operations over TCP); called about every
    ///        0.1 s while this process computes. Free elsewhere.
    virtual void Progress() {}
};

class ProcessGroup {
  public:
    virtual ~ProcessGroup() = default;
    virtual int Rank() const = 0;  ///< 0 .. Size() - 1; rank 0 writes outputs
    virtual int Size() const = 0;
    bool IsRoot() const { return Rank() == 0; }

    /// \brief Element-wise integer sum over every process, the result on every process. Exact
    ///        modulo 2^64: callers keep the sums below 2^64 (mc/tally_reduce.h splits limbs).
    virtual void SumExact(std::span<std::uint64_t> values) const = 0;
    /// \brief Element-wise maximum over every process, the result on every process.
    virtual void Max(std::span<std::uint64_t> values) const = 0;
    /// \brief Rank 0's `bytes` to every process.
    virtual void Broadcast(std::string& bytes) const = 0;
    /// \brief Every process's `bytes`, in rank order, on rank 0 (empty elsewhere).
    virtual std::vector<std::string> GatherToRoot(const std::string& bytes) const = 0;
    /// \brief A new SharedCounter at 0, shared by every process. Collective: every process
    ///        makes it, and destroys it, at the same point.
    virtual std::unique_ptr<SharedCounter> MakeCounter() const = 0;
};

/// A SharedCounter of one process (SingleProcess(), and stand-ins in tests).
class LocalCounter final : public SharedCounter {
  public:
    std::uint64_t FetchAdd(std::uint64_t n) override;

  private:
    std::uint64_t value_ = 0;
};

/// \brief This process alone (Size() == 1): sums, maxima and copies are the identity.
const ProcessGroup& SingleProcess();

/// Thrown on the one process whose work failed, after every process learnt of the failure:
/// the command line prints it on that process (whatever its rank), once.
class RankFailure : public std::runtime_error {
  public:
    RankFailure(int rank, const std::string& what, int exit_status)
        : std::runtime_error("rank " + std::to_string(rank) + ": " + what),
          exit_status_(exit_status) {}
    int exit_status() const { return exit_status_; }

  private:
    int exit_status_;
};

/// Thrown on every other process when one failed (RankFailure there): nothing to print here.
class OtherRankFailed : public std::runtime_error {
  public:
    explicit OtherRankFailed(int exit_status)
        : std::runtime_error("another process failed"), exit_status_(exit_status) {}
    int exit_status() const { return exit_status_; }

  private:
    int exit_status_;
};

/// \brief A collective check after a step that may fail on some processes only (rank 0
///        creating the output directory, one process's share of a batch): when any process
///        failed, the lowest failing rank rethrows its error (as RankFailure when it is not
///        rank 0, so that it is printed there) and every other process throws OtherRankFailed.
///        Every process of the group must call it.
/// \param error this process's failure of the step, or null
/// \param exit_status what this process's failure exits with (2 bad input, 1 otherwise)
void AgreeOnFailure(const ProcessGroup& group, const std::exception_ptr& error, int exit_status);

/// AgreeOnFailure in two halves, for a caller that merges the check into a maximum it makes
/// anyway (one collective fewer): the two words this process contributes to the maximum, and,
/// after it, the throws of AgreeOnFailure from the two maximised words.
std::array<std::uint64_t, 2> FailureWords(const ProcessGroup& group,
                                          const std::exception_ptr& error, int exit_status);
void ActOnFailureWords(const ProcessGroup& group, const std::exception_ptr& error,
                       const std::array<std::uint64_t, 2>& status);

}  // namespace sssval
