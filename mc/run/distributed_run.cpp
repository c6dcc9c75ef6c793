// RunMc across processes (distributed_run.h).
#include "mc/run/distributed_run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "core/errors.h"
#include "core/stop_signals.h"
#include "mc/photon_abort.h"
#include "mc/run/stop_rule.h"
#include "mc/simulation.h"
#include "mc/tally_reduce.h"

namespace sssval {
namespace {

using Clock = std::chrono::steady_clock;
__extension__ typedef unsigned __int128 Uint128;

// A batch is sized for about this much wall time from the measured rate: long enough that
// the synchronisation between batches (every process waits for the slowest share, then the
// collectives) costs little, and short enough that a signal reaching one process only, the
// progress line and the work lost with a dropped batch wait little. A signal under mpirun
// reaches every process and ends the batch in flight at once (its shares stop at their next
// chunk), so the batch length does not delay that stop; a time limit and a periodic checkpoint
// shorten the batch that would pass them.
constexpr double kBatchSeconds = 1.0;
// The first batch, before any rate is known: this many chunks per process.
constexpr std::uint64_t kFirstBatchChunksPerProcess = 4;

double Seconds(Clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

// The words of the one maximum after each batch (and one before the first): a failure and an
// incomplete share on any process (AgreeOnFailure's two words, kAborted), any process's
// signal, and what rank 0 decides for the next batch; the processes' rates of the batch
// follow (word kWords + rank, 0 elsewhere).
enum Word : std::size_t {
    kFailureStatus,
    kFailureRank,
    kAborted,
    kSignal,
    kTimeUp,
    kCheckpoint,
    kBatchPhotons,
    kWords
};

// The chunk boundary at cumulative weight `below` of `total_weight`: floor(below chunks / total),
// in 128 bits (below chunks may exceed 2^64).
std::uint64_t Boundary(std::uint64_t below, std::uint64_t total_weight, std::uint64_t chunks,
                       std::uint64_t count) {
    const auto chunk =
        static_cast<std::uint64_t>(static_cast<Uint128>(below) * chunks / total_weight);
    return std::min(count, chunk * mc::kChunkPhotons);
}

}  // namespace

PhotonShare ShareOfBatch(std::uint64_t first, std::uint64_t count, int rank, int size) {
    if (size < 1 || rank < 0 || rank >= size)
        throw BadInput("rank " + std::to_string(rank) + " of " + std::to_string(size) +
                       ": not a process");
    const std::vector<std::uint64_t> equal(static_cast<std::size_t>(size), 1);
    return ShareOfBatch(first, count, rank, equal);
}

PhotonShare ShareOfBatch(std::uint64_t first, std::uint64_t count, int rank,
                         std::span<const std::uint64_t> weights) {
    if (rank < 0 || static_cast<std::size_t>(rank) >= weights.size())
        throw BadInput("rank " + std::to_string(rank) + " of " + std::to_string(weights.size()) +
                       ": not a process");
    std::uint64_t below = 0, total_weight = 0;
    for (std::size_t i = 0; i < weights.size(); ++i) {
        if (weights[i] == 0 || weights[i] > (std::uint64_t{1} << 40))
            throw BadInput("share weight " + std::to_string(weights[i]) + ": must be in [1, 2^40]");
        if (i < static_cast<std::size_t>(rank)) below += weights[i];
        total_weight += weights[i];
    }
    const std::uint64_t chunks = (count + mc::kChunkPhotons - 1) / mc::kChunkPhotons;
    const std::uint64_t begin = Boundary(below, total_weight, chunks, count);
    const std::uint64_t end =
        Boundary(below + weights[static_cast<std::size_t>(rank)], total_weight, chunks, count);
    return {first + begin, end - begin};
}

std::uint64_t NextBatchPhotons(double horizon_seconds, BatchCycle own, BatchCycle last_cycle,
                               std::uint64_t min_batch) {
    double rate = own.seconds > 0 ? static_cast<double>(own.photons) / own.seconds : 0.0;
    if (last_cycle.photons > 0 && last_cycle.seconds > 0)
        rate = std::min(rate, static_cast<double>(last_cycle.photons) / last_cycle.seconds);
    const double wanted = std::min(std::max(horizon_seconds, 0.0) * rate, 0x1p62);
    const std::uint64_t batches = static_cast<std::uint64_t>(wanted) / min_batch;
    return std::max<std::uint64_t>(1, batches + 1) * min_batch;
}

McRunOutcome RunMcDistributed(const McConfig& config, McRunState state,
                              const McRunControl& control) {
    const ProcessGroup& group = *control.processes;
    const bool root = group.IsRoot();
    mc::ResetPhotonAbort();
    const StopSignals signals(control.handle_signals, &mc::RequestPhotonAbort);
    PrepareMcRun(config, state, control, root);
    const Clock::time_point start = Clock::now();
    const McStopCheck rule(config, start);
    const std::uint64_t total = rule.Total();
    const double wall_before = state.wall_seconds;
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(control.checkpoint_every));
    Clock::time_point next_checkpoint = start + period;
    const bool periodic = control.checkpoint_every > 0 && !control.checkpoint_path.empty();
    const auto processes = static_cast<std::uint64_t>(group.Size());
    const std::uint64_t min_batch = processes * mc::kChunkPhotons;
    std::uint64_t batch = kFirstBatchChunksPerProcess * min_batch;

    // A share stops early only for a signal; the batch is then dropped on every process.
    auto simulate = [&](const PhotonShare& share) {
        const auto keep_going = [](std::uint64_t) { return StopSignalReceived() == 0; };
        return control.simulate
                   ? control.simulate(share.first, share.count, control.threads, keep_going)
                   : mc::Simulate(config.simulation, share.first, share.count, control.threads,
                                  keep_going);
    };
    // Each process's share is in proportion to its own rate in the last batch (equal at
    // first), so that the shares end together when one process is slower (a loaded core, a
    // slower node). Any tiling sums to the same exact tally.
    std::vector<std::uint64_t> weights(group.Size(), 1);
    double own_rate = 0;  // this process's photons per second of simulation, last batch

    // What this process adds to the maximum before a batch: its signal, rank 0's decisions
    // (time limit, checkpoint, batch size) and its rate in the last batch.
    auto decide = [&](std::vector<std::uint64_t>& words) {
        words[kSignal] = static_cast<std::uint64_t>(StopSignalReceived());
        if (root) {
            const Clock::time_point now = Clock::now();
            words[kTimeUp] = rule.TimeUp(now);
            words[kCheckpoint] = periodic && now >= next_checkpoint;
            words[kBatchPhotons] = batch;
        }
        // Rates clamped to [1, 2^40] photons per second (the weights' range); 0: none.
        words[kWords + static_cast<std::size_t>(group.Rank())] =
            own_rate > 0 ? static_cast<std::uint64_t>(std::clamp(own_rate, 1.0, 0x1p40)) : 0;
    };
    std::vector<std::uint64_t> words(kWords + processes, 0);
    Clock::time_point cycle_start = start;
    std::uint64_t cycle_photons = 0;  // of the batch that started at cycle_start; 0: none yet

    McStopReason reason = McStopReason::kPhotons;
    bool finished = rule.Done(state.tally.photons());
    if (!finished && rule.MetAtResume(state.tally)) {
        reason = McStopReason::kTargetReached;
        finished = true;
    }
    if (!finished) {
        decide(words);
        group.Max(words);
    }
    while (!finished) {
        if (words[kSignal] != 0) {
            reason = McStopReason::kInterrupted;
            break;
        }
        if (words[kTimeUp] != 0) {
            reason = McStopReason::kTimeLimit;
            break;
        }
        if (words[kCheckpoint] != 0 && root) {
            WriteMcCheckpoint(control.checkpoint_path, config, state);
            next_checkpoint = Clock::now() + period;
        }
        // New weights only when every process measured its rate (a process with no share in
        // the last batch has none).
        if (std::all_of(words.begin() + kWords, words.end(), [](std::uint64_t r) { return r > 0; }))
            weights.assign(words.begin() + kWords, words.end());

        const std::uint64_t done = state.tally.photons();
        const std::uint64_t until = rule.SegmentEnd(done);
        const std::uint64_t count = std::min(until - done, words[kBatchPhotons]);
        const PhotonShare share = ShareOfBatch(done, count, group.Rank(), weights);
        const Clock::time_point batch_start = Clock::now();
        // Rank 0's view of the last whole batch, from one start to the next (it includes the
        // wait for the slowest share).
        const BatchCycle last_cycle = {
            cycle_photons, cycle_photons > 0 ? Seconds(batch_start - cycle_start) : 0.0};
        cycle_start = batch_start;
        cycle_photons = count;
        mc::Tally part(state.tally.layout());
        bool aborted = false;
        std::exception_ptr error;
        int exit_status = 1;
        try {
            if (share.count > 0) part = simulate(share);
            aborted = part.photons() != share.count;  // stopped by a signal
        } catch (const mc::PhotonsAborted&) {
            aborted = true;
        } catch (const BadInput&) {
            error = std::current_exception();
            exit_status = 2;
        } catch (...) {
            error = std::current_exception();
        }
        const double simulated = Seconds(Clock::now() - batch_start);
        own_rate = share.count > 0 && simulated > 0 && !aborted
                       ? static_cast<double>(share.count) / simulated
                       : 0;
        if (root) {
            // The next batch from this one's rate (rank 0's time is the batch's when the shares
            // end together; the last whole cycle bounds it when they do not), shortened to end
            // by the time limit or the next checkpoint.
            const Clock::time_point now = Clock::now();
            double horizon = kBatchSeconds;
            horizon = std::min(horizon, rule.SecondsLeft(now));
            if (periodic) horizon = std::min(horizon, Seconds(next_checkpoint - now));
            batch = NextBatchPhotons(horizon, {count, simulated}, last_cycle, min_batch);
        }
        std::fill(words.begin(), words.end(), 0);
        const std::array<std::uint64_t, 2> failure = FailureWords(group, error, exit_status);
        words[kFailureStatus] = failure[0];
        words[kFailureRank] = failure[1];
        words[kAborted] = aborted;
        decide(words);
        group.Max(words);
        // One message, from the lowest failing rank.
        ActOnFailureWords(group, error, {words[kFailureStatus], words[kFailureRank]});
        if (words[kAborted] != 0) {
            reason = McStopReason::kInterrupted;
            break;
        }
        mc::SumTallyOverProcesses(part, group);
        state.tally.Merge(part);
        state.wall_seconds = wall_before + Seconds(Clock::now() - start);
        if (root && control.progress) {
            const double seconds = Seconds(Clock::now() - batch_start);
            std::fprintf(stderr, "\rsssval mc: %llu of %llu photons on %d processes, %.3g/s",
                         static_cast<unsigned long long>(state.tally.photons()),
                         static_cast<unsigned long long>(total), group.Size(),
                         seconds > 0 ? static_cast<double>(count) / seconds : 0.0);
            std::fflush(stderr);
        }
        if (rule.MetAtSegmentEnd(state.tally, until)) {
            reason = McStopReason::kTargetReached;
            break;
        }
        if (rule.Done(state.tally.photons())) break;
    }
    if (root && control.progress) std::fputc('\n', stderr);
    state.wall_seconds = wall_before + Seconds(Clock::now() - start);
    McRunOutcome outcome;
    if (reason == McStopReason::kInterrupted) {
        // The signal as any process saw it (the same one on every process under mpirun).
        std::array<std::uint64_t, 1> signal = {static_cast<std::uint64_t>(StopSignalReceived())};
        group.Max(signal);
        outcome.signal = static_cast<int>(signal[0]);
    }
    if (root && !control.checkpoint_path.empty() && state.tally.photons() > 0)
        WriteMcCheckpoint(control.checkpoint_path, config, state);
    if (state.tally.photons() > 0) outcome.record = MakeMcRecord(config, state, reason);
    outcome.state = std::move(state);
    return outcome;
}

}  // namespace sssval
