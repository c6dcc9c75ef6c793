#pragma once
// RunMc across processes (MPI ranks: `mpirun -np N sssval mc ...`, dist/), bitwise the result
// of one process with the same configuration.
//
// The run advances in batches of whole chunks (mc::kChunkPhotons), each about a second long.
// Within a batch the chunks are handed out on demand (ClaimBatch): a process that is done with
// its piece claims the next one from a counter that every process shares
// (ProcessGroup::MakeCounter), in pieces that shrink as the batch runs out, so every process
// works until the batch's last piece and they finish within about one chunk of each other, on
// a loaded core or a slower node too. Who simulated which chunk never shows in the result:
// photon i is the same photon on every process and the tallies are exact sums. After each batch
// the processes make one collective, an exact sum of their tallies (mc/tally_reduce.h) that
// also carries, per process, any failure, a share cut short, the signal received and the time
// it worked, and rank 0's decisions for the next batch (the time limit, a checkpoint, the batch
// size from the measured rate); so every process holds the same exact tally of photons [0, N)
// and decides the same. Batches end at the target error's fixed check points (McNextCheck),
// so a target run stops at the same photon count as on one process, decided by every process
// from the same tally. A batch is all or nothing: a signal during a batch ends every share that
// saw it at its next chunk and drops the batch on every process (its photons may have been cut
// short, mc/photon_abort.h); the run stops at the previous batch boundary. A failure on one
// process is made known to all (RankFailure on the lowest failing rank, OtherRankFailed
// elsewhere) before anything else is written.
//
// Rank 0 alone removes stale temporaries, shows progress and writes checkpoints; every process
// returns the same outcome (the caller writes outputs on rank 0 only).

#include <cstdint>
#include <functional>
#include <vector>

#include "mc/run/run_loop.h"

namespace sssval {

/// Photons [first, first + count) of a process.
struct PhotonShare {
    std::uint64_t first = 0;
    std::uint64_t count = 0;
};

/// \brief The pieces a batch of `chunks` chunks is handed out in (guided self-scheduling),
///        the same on every process: each piece a 2P-th of what the batch has left after the
///        pieces before it, at least one chunk per worker thread, so the pieces shrink as the
///        batch runs out and the processes end within about one chunk of each other.
/// \param processes of the group (>= 1)
/// \param workers worker threads of a process (>= 1)
/// \return the first chunk of each piece, in order, then `chunks` (the end)
std::vector<std::uint64_t> BatchPieces(std::uint64_t chunks, int processes, unsigned workers);

/// \brief This process's part of a batch, photons [first, first + count) in chunks of
///        mc::kChunkPhotons, handed out as the pieces of BatchPieces: takes the next ticket of
///        `counter` until the tickets run out (piece t for ticket base + t) and calls `run` on
///        each piece it got, in order. Every process of the group calls it with the same batch;
///        their pieces tile it, each chunk in exactly one. Each process takes exactly one ticket
///        past the last piece, so once every process has claimed until the pieces ran out, the
///        counter is at the returned value on every process.
/// \param counter at `base` or beyond (other processes may have claimed already)
/// \param run simulates one piece; false stops this process's claims (a signal, a failure:
///        the run then ends after the batch, and the return value is no longer the counter's)
/// \return base + pieces + processes: the next batch's base
std::uint64_t ClaimBatch(SharedCounter& counter, std::uint64_t base, std::uint64_t first,
                         std::uint64_t count, int processes, unsigned workers,
                         const std::function<bool(const PhotonShare&)>& run);

/// Photons done in a time.
struct BatchCycle {
    std::uint64_t photons = 0;
    double seconds = 0;
};

/// \brief Rank 0's size of the next batch: about `horizon_seconds` (<= 0: none) at the rate
///        of the batch just done, in whole multiples of min_batch, at least one.
/// \param own the batch just done (all shares' photons) in the time of rank 0's own part
/// \param last_cycle the batch before it from its start to the next batch's start (photons 0:
///        none yet), which includes the wait for the slowest share. The rate is the smaller of
///        the two: rank 0's own time alone is short when it did a small part of the batch (it
///        stopped early, e.g. stalled) and then sized one batch for the rest of the run, which
///        wrote no periodic checkpoint (the MPI SIGINT test's CI failure, with static shares).
std::uint64_t NextBatchPhotons(double horizon_seconds, BatchCycle own, BatchCycle last_cycle,
                               std::uint64_t min_batch);

/// \brief RunMc (run_loop.h) over control.processes (Size() > 1).
McRunOutcome RunMcDistributed(const McConfig& config, McRunState state,
                              const McRunControl& control);

}  // namespace sssval
