#pragma once
// RunMc across processes (MPI ranks: `mpirun -np N sssval mc ...`, dist/), bitwise the result
// of one process with the same configuration.
//
// The run advances in batches of whole chunks (mc::kChunkPhotons), each about a second long.
// After each batch the processes agree, in one maximum, on any failure, on whether any share
// was cut short, on what rank 0 decided for the next batch (the time limit, a checkpoint, the
// batch size from the measured rate), on whether any process received SIGINT or SIGTERM, and
// on each process's own rate; the shares' tallies are then summed exactly
// (mc/tally_reduce.h), so every process holds the same exact tally of photons [0, N). Each
// process simulates a contiguous share of the next batch in proportion to its rate in the last
// one (ShareOfBatch by weights), so the shares end together on a loaded core or a slower node;
// any tiling gives the same exact sums. Batches end at the target error's fixed check points
// (McNextCheck), so a target run stops at the same photon count as on one process, decided by
// every process from the same tally. A batch is all or nothing: a signal during a batch ends
// every share that saw it at its next chunk and drops the batch on every process (its photons
// may have been cut short, mc/photon_abort.h); the run stops at the previous batch boundary.
// A failure on one process is made known to all (RankFailure on the lowest failing rank,
// OtherRankFailed elsewhere) before anything else is written.
//
// Rank 0 alone removes stale temporaries, shows progress and writes checkpoints; every process
// returns the same outcome (the caller writes outputs on rank 0 only).

#include <cstdint>
#include <span>

#include "mc/run/run_loop.h"

namespace sssval {

/// Photons [first, first + count) of a process.
struct PhotonShare {
    std::uint64_t first = 0;
    std::uint64_t count = 0;
};

/// \brief The share of photons [first, first + count) of process `rank` of `size`: contiguous
///        runs of whole chunks, as even as chunks allow; the shares of ranks 0 .. size - 1 tile
///        the range in order (the last chunk may be short).
PhotonShare ShareOfBatch(std::uint64_t first, std::uint64_t count, int rank, int size);
/// \brief The share of process `rank` when the processes' shares are in proportion to
///        `weights` (one per process, each in [1, 2^40]) as whole chunks allow: boundaries at
///        floor(chunks * (weight below) / (total weight)), tiling the range in rank order.
PhotonShare ShareOfBatch(std::uint64_t first, std::uint64_t count, int rank,
                         std::span<const std::uint64_t> weights);

/// Photons done in a time.
struct BatchCycle {
    std::uint64_t photons = 0;
    double seconds = 0;
};

/// \brief Rank 0's size of the next batch: about `horizon_seconds` (<= 0: none) at the rate
///        of the batch just done, in whole multiples of min_batch, at least one.
/// \param own the batch just done (all shares' photons) in the time of rank 0's own share
/// \param last_cycle the batch before it from its start to the next batch's start (photons 0:
///        none yet), which includes the wait for the slowest share. The rate is the smaller of
///        the two: rank 0's own time alone is short when its share is small (its rate was low
///        in the batch before, e.g. descheduled at the start) and then sized one batch for the
///        rest of the run, which wrote no periodic checkpoint (the MPI SIGINT test's CI failure).
std::uint64_t NextBatchPhotons(double horizon_seconds, BatchCycle own, BatchCycle last_cycle,
                               std::uint64_t min_batch);

/// \brief RunMc (run_loop.h) over control.processes (Size() > 1).
McRunOutcome RunMcDistributed(const McConfig& config, McRunState state,
                              const McRunControl& control);

}  // namespace sssval
