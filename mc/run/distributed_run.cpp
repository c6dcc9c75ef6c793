// RunMc across processes (distributed_run.h).
#include "mc/run/distributed_run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/errors.h"
#include "core/parallel_loop.h"
#include "core/stop_signals.h"
#include "mc/photon_abort.h"
#include "mc/run/phase_timer.h"
#include "mc/run/stop_rule.h"
#include "mc/simulation.h"
#include "mc/tally_reduce.h"

namespace sssval {
namespace {

using Clock = std::chrono::steady_clock;

// A batch is sized for about this much wall time from the measured rate: long enough that
// the synchronisation between batches (the last piece of the batch, then one collective)
// costs little, and short enough that a signal reaching one process only, the progress line
// and the work lost with a dropped batch wait little. A signal under mpirun reaches every
// process and ends the batch in flight at once (its pieces stop at their next chunk), so the
// batch length does not delay that stop; a time limit and a periodic checkpoint shorten the
// batch that would pass them.
constexpr double kBatchSeconds = 1.0;
// The first batch, before any rate is known: this many chunks per process.
constexpr std::uint64_t kFirstBatchChunksPerProcess = 4;

double Seconds(Clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

// The words of the one exact sum after each batch (and of the one before the first, without
// a tally): rank 0's decisions for the next batch (the others add 0), then a slot per process
// that only that process writes, so that a sum tells every process what each one said.
enum Word : std::size_t { kTimeUp, kCheckpoint, kBatchPhotons, kWords };
enum Slot : std::size_t {
    kFailureStatus,  // 0, or what its failure exits with (1, 2: AgreeOnFailure)
    kAborted,        // its part of the batch was cut short by a signal
    kSignal,         // the signal it received, or 0
    kMicros,         // microseconds it spent on the batch (the accounting's idle time)
    kCells,          // its tally's cell count: the layouts must agree
    kSlots
};

std::size_t At(int rank, Slot slot) {
    return kWords + kSlots * static_cast<std::size_t>(rank) + slot;
}

// What every process learns from the summed words.
struct Agreed {
    std::array<std::uint64_t, 2> failure{};  // FailureWords' pair: {status, size - lowest rank}
    bool aborted = false;
    int signal = 0;
    double longest_seconds = 0;  // the longest process's time on the batch
};

Agreed Decode(const std::vector<std::uint64_t>& words, int size, std::uint64_t cells) {
    Agreed agreed;
    std::uint64_t longest = 0;
    for (int rank = size - 1; rank >= 0; --rank) {
        const std::uint64_t status = words[At(rank, kFailureStatus)];
        if (status != 0)
            agreed.failure = {std::max(agreed.failure[0], status),
                              static_cast<std::uint64_t>(size - rank)};
        agreed.aborted = agreed.aborted || words[At(rank, kAborted)] != 0;
        agreed.signal = std::max(agreed.signal, static_cast<int>(words[At(rank, kSignal)]));
        longest = std::max(longest, words[At(rank, kMicros)]);
        if (words[At(rank, kCells)] != cells)
            throw std::logic_error("tally layouts differ between processes");
    }
    agreed.longest_seconds = 1e-6 * static_cast<double>(longest);
    return agreed;
}

}  // namespace

std::vector<std::uint64_t> BatchPieces(std::uint64_t chunks, int processes, unsigned workers) {
    if (processes < 1 || workers < 1)
        throw BadInput("processes = " + std::to_string(processes) +
                       ", workers = " + std::to_string(workers) + ": must be >= 1");
    const std::uint64_t divisor = 2 * static_cast<std::uint64_t>(processes);
    std::vector<std::uint64_t> starts;
    for (std::uint64_t at = 0; at < chunks;) {
        starts.push_back(at);
        const std::uint64_t left = chunks - at;
        at += std::min(left, std::max<std::uint64_t>(left / divisor, workers));
    }
    starts.push_back(chunks);
    return starts;
}

std::uint64_t ClaimBatch(SharedCounter& counter, std::uint64_t base, std::uint64_t first,
                         std::uint64_t count, int processes, unsigned workers,
                         const std::function<bool(const PhotonShare&)>& run) {
    const std::uint64_t chunks = (count + mc::kChunkPhotons - 1) / mc::kChunkPhotons;
    const std::vector<std::uint64_t> starts = BatchPieces(chunks, processes, workers);
    const std::uint64_t pieces = starts.size() - 1;
    for (;;) {
        const std::uint64_t ticket = counter.FetchAdd(1);
        if (ticket < base) throw std::logic_error("ClaimBatch: the counter is behind the batch");
        const std::uint64_t piece = ticket - base;
        if (piece >= pieces) break;
        // Chunk j of the batch is photons [first + j chunks, ...), the last one short.
        const std::uint64_t from = starts[piece] * mc::kChunkPhotons;
        const std::uint64_t to = std::min(count, starts[piece + 1] * mc::kChunkPhotons);
        if (!run({first + from, to - from})) break;
    }
    return base + pieces + static_cast<std::uint64_t>(processes);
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
    McRunAccounting accounting = StartAccounting();
    PhaseTimer phase;  // restarted at each phase boundary
    const PhaseTimer run_timer;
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
    const std::uint64_t cells = state.tally.layout().Cells();
    // Every process's worker threads take one chunk each of the smallest piece; the pieces
    // must be the same on every process, so they are cut for the most threads any has.
    std::array<std::uint64_t, 1> workers = {ParallelWorkers(control.threads, std::size_t{1} << 20)};
    group.Max(workers);
    const std::unique_ptr<SharedCounter> counter = group.MakeCounter();
    std::uint64_t base = 0;  // the counter at the next batch's start

    // A piece stops early only for a signal; the batch is then dropped on every process.
    // Meanwhile the counter may need this process to serve the others' claims (Progress).
    const auto keep_going = [&](std::uint64_t) {
        counter->Progress();
        return StopSignalReceived() == 0;
    };
    auto simulate = [&](const PhotonShare& share) {
        return control.simulate
                   ? control.simulate(share.first, share.count, control.threads, keep_going)
                   : mc::Simulate(config.simulation, share.first, share.count, control.threads,
                                  keep_going);
    };

    // The words of the one sum before a batch: rank 0's decisions for the next batch, and this
    // process's signal, time on the batch just done and layout.
    std::vector<std::uint64_t> words(kWords + kSlots * processes, 0);
    auto decide = [&](double seconds) {
        words[At(group.Rank(), kSignal)] = static_cast<std::uint64_t>(StopSignalReceived());
        words[At(group.Rank(), kMicros)] =
            static_cast<std::uint64_t>(std::clamp(seconds, 0.0, 1e9) * 1e6);
        words[At(group.Rank(), kCells)] = cells;
        if (root) {
            const Clock::time_point now = Clock::now();
            words[kTimeUp] = rule.TimeUp(now);
            words[kCheckpoint] = periodic && now >= next_checkpoint;
            words[kBatchPhotons] = batch;
        }
    };
    Clock::time_point cycle_start = start;
    std::uint64_t cycle_photons = 0;  // of the batch that started at cycle_start; 0: none yet

    McStopReason reason = McStopReason::kPhotons;
    bool finished = rule.Done(state.tally.photons());
    if (!finished && rule.MetAtResume(state.tally)) {
        reason = McStopReason::kTargetReached;
        finished = true;
    }
    Agreed agreed;
    if (!finished) {
        decide(0);
        phase.AddTo(accounting.other);
        group.SumExact(words);
        phase.AddTo(accounting.sync);
        ++accounting.batches;
        agreed = Decode(words, group.Size(), cells);
    }
    while (!finished) {
        if (agreed.signal != 0) {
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
        const std::uint64_t done = state.tally.photons();
        const std::uint64_t until = rule.SegmentEnd(done);
        const std::uint64_t count = std::min(until - done, words[kBatchPhotons]);
        const Clock::time_point batch_start = Clock::now();
        // Rank 0's view of the last whole batch, from one start to the next (it includes the
        // wait for the last piece and the collective).
        const BatchCycle last_cycle = {
            cycle_photons, cycle_photons > 0 ? Seconds(batch_start - cycle_start) : 0.0};
        cycle_start = batch_start;
        cycle_photons = count;
        mc::Tally part(state.tally.layout());
        phase.AddTo(accounting.other);

        // This process's pieces of the batch, claimed until none is left.
        bool aborted = false;
        std::exception_ptr error;
        int exit_status = 1;
        base = ClaimBatch(*counter, base, done, count, group.Size(),
                          static_cast<unsigned>(workers[0]), [&](const PhotonShare& piece) {
                              ++accounting.claims;
                              try {
                                  const mc::Tally tally = simulate(piece);
                                  aborted = tally.photons() != piece.count;  // stopped by a signal
                                  if (!aborted) {
                                      part.Merge(tally);
                                      accounting.photons += piece.count;
                                  }
                              } catch (const mc::PhotonsAborted&) {
                                  aborted = true;
                              } catch (const BadInput&) {
                                  error = std::current_exception();
                                  exit_status = 2;
                              } catch (...) {
                                  error = std::current_exception();
                              }
                              return !aborted && !error && StopSignalReceived() == 0;
                          });
        const double simulated = Seconds(Clock::now() - batch_start);
        phase.AddTo(accounting.transport);
        if (root) {
            // The next batch from this one's rate (rank 0 worked until the batch's last piece;
            // the last whole cycle bounds it when it stopped early), shortened to end by the
            // time limit or the next checkpoint.
            const Clock::time_point now = Clock::now();
            double horizon = kBatchSeconds;
            horizon = std::min(horizon, rule.SecondsLeft(now));
            if (periodic) horizon = std::min(horizon, Seconds(next_checkpoint - now));
            batch = NextBatchPhotons(horizon, {count, simulated}, last_cycle, min_batch);
        }
        std::fill(words.begin(), words.end(), 0);
        words[At(group.Rank(), kFailureStatus)] =
            error ? static_cast<std::uint64_t>(exit_status) : 0;
        words[At(group.Rank(), kAborted)] = aborted;
        decide(simulated);
        phase.AddTo(accounting.other);
        // The one collective of the batch: the tallies and the words.
        mc::SumTallyOverProcesses(part, group, words);
        phase.AddTo(accounting.sync);
        ++accounting.batches;
        agreed = Decode(words, group.Size(), cells);
        accounting.idle_wall += std::max(0.0, agreed.longest_seconds - simulated);
        // One message, from the lowest failing rank.
        ActOnFailureWords(group, error, agreed.failure);
        if (agreed.aborted) {
            reason = McStopReason::kInterrupted;
            break;
        }
        if (part.photons() != count)
            throw std::logic_error("the pieces of a batch did not add up to the batch");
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
    FinishAccounting(accounting, run_timer);
    outcome.accounting = accounting;
    return outcome;
}

}  // namespace sssval
