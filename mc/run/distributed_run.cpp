// RunMc across processes (distributed_run.h).
#include "mc/run/distributed_run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/stop_signals.h"
#include "mc/photon_abort.h"
#include "mc/simulation.h"
#include "mc/tally_reduce.h"

namespace sssval {
namespace {

using Clock = std::chrono::steady_clock;
__extension__ typedef unsigned __int128 Uint128;

// A batch is sized for about this much wall time from the measured rate: long enough that
// the collectives between batches cost nothing measurable, short enough that a time limit,
// a checkpoint or a signal waits little (mpirun kills its processes about 1 s after a signal).
constexpr double kBatchSeconds = 0.25;
// The first batch, before any rate is known: this many chunks per process.
constexpr std::uint64_t kFirstBatchChunksPerProcess = 4;

double Seconds(Clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

// What rank 0 decides before a batch, merged with every process's signal by one maximum.
enum Decision : std::size_t { kSignal, kTimeUp, kCheckpoint, kBatchPhotons, kDecisions };

}  // namespace

PhotonShare ShareOfBatch(std::uint64_t first, std::uint64_t count, int rank, int size) {
    if (size < 1 || rank < 0 || rank >= size)
        throw std::invalid_argument("rank " + std::to_string(rank) + " of " + std::to_string(size) +
                                    ": not a process");
    const std::uint64_t chunks = (count + mc::kChunkPhotons - 1) / mc::kChunkPhotons;
    const auto r = static_cast<std::uint64_t>(rank), p = static_cast<std::uint64_t>(size);
    // Chunk boundaries floor(k chunks / p), in 128 bits (k chunks may exceed 2^64).
    auto boundary = [&](std::uint64_t k) {
        const auto chunk = static_cast<std::uint64_t>(static_cast<Uint128>(k) * chunks / p);
        return std::min(count, chunk * mc::kChunkPhotons);
    };
    const std::uint64_t begin = boundary(r), end = boundary(r + 1);
    return {first + begin, end - begin};
}

McRunOutcome RunMcDistributed(const McConfig& config, McRunState state,
                              const McRunControl& control) {
    const ProcessGroup& group = *control.processes;
    const bool root = group.IsRoot();
    mc::ResetPhotonAbort();
    const StopSignals signals(control.handle_signals, &mc::RequestPhotonAbort);
    if (root && !control.checkpoint_path.empty()) {
        const std::filesystem::path parent =
            std::filesystem::path(control.checkpoint_path).parent_path();
        RemoveStaleTemporaries(parent.empty() ? "." : parent.string());
    }
    const mc::TallyLayout layout = mc::LayoutFor(
        config.simulation.tallies, static_cast<int>(config.simulation.stack.layers.size()));
    if (state.tally.photons() == 0) state.tally = mc::Tally(layout);
    const McStopRule& stop = config.stop;
    const std::uint64_t total = config.ResolvedPhotons();
    const Clock::time_point start = Clock::now();
    const double wall_before = state.wall_seconds;
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(control.checkpoint_every));
    Clock::time_point next_checkpoint = start + period;
    const bool periodic = control.checkpoint_every > 0 && !control.checkpoint_path.empty();
    const auto processes = static_cast<std::uint64_t>(group.Size());
    const std::uint64_t min_batch = processes * mc::kChunkPhotons;
    std::uint64_t batch = kFirstBatchChunksPerProcess * min_batch;

    auto target_met = [&] {
        const std::optional<double> worst =
            McWorstRelativeError(mc::Summarize(state.tally, config.simulation), stop);
        return worst && *worst <= *stop.target_rel_error;
    };
    auto simulate = [&](const PhotonShare& share) {
        // Never stopped early: a share is all or nothing, so that the shares tile the batch.
        const auto keep_going = [](std::uint64_t) { return true; };
        return control.simulate
                   ? control.simulate(share.first, share.count, control.threads, keep_going)
                   : mc::Simulate(config.simulation, share.first, share.count, control.threads,
                                  keep_going);
    };

    McStopReason reason = McStopReason::kPhotons;
    bool finished = state.tally.photons() >= total;
    // As RunMc: a run resumed exactly at a met check point stops there.
    if (!finished && stop.target_rel_error && McIsCheckPoint(state.tally.photons()) &&
        target_met()) {
        reason = McStopReason::kTargetReached;
        finished = true;
    }
    while (!finished) {
        std::array<std::uint64_t, kDecisions> decision = {};
        decision[kSignal] = static_cast<std::uint64_t>(StopSignalReceived());
        if (root) {
            decision[kTimeUp] = stop.time_limit_seconds &&
                                Seconds(Clock::now() - start) >= *stop.time_limit_seconds;
            decision[kCheckpoint] = periodic && Clock::now() >= next_checkpoint;
            decision[kBatchPhotons] = batch;
        }
        group.Max(decision);
        if (decision[kSignal] != 0) {
            reason = McStopReason::kInterrupted;
            break;
        }
        if (decision[kTimeUp] != 0) {
            reason = McStopReason::kTimeLimit;
            break;
        }
        if (decision[kCheckpoint] != 0 && root) {
            WriteMcCheckpoint(control.checkpoint_path, config, state);
            next_checkpoint = Clock::now() + period;
        }

        const std::uint64_t done = state.tally.photons();
        const std::uint64_t until =
            stop.target_rel_error ? std::min(McNextCheck(done), total) : total;
        const std::uint64_t count = std::min(until - done, decision[kBatchPhotons]);
        const PhotonShare share = ShareOfBatch(done, count, group.Rank(), group.Size());
        const Clock::time_point batch_start = Clock::now();
        mc::Tally part(layout);
        std::array<std::uint64_t, 1> aborted = {0};
        std::exception_ptr error;
        int exit_status = 1;
        try {
            if (share.count > 0) part = simulate(share);
        } catch (const mc::PhotonsAborted&) {
            aborted[0] = 1;
        } catch (const std::invalid_argument&) {
            error = std::current_exception();
            exit_status = 2;
        } catch (...) {
            error = std::current_exception();
        }
        AgreeOnFailure(group, error, exit_status);  // one message, from the lowest failing rank
        group.Max(aborted);
        if (aborted[0] != 0) {
            reason = McStopReason::kInterrupted;
            break;
        }
        mc::SumTallyOverProcesses(part, group);
        state.tally.Merge(part);
        state.wall_seconds = wall_before + Seconds(Clock::now() - start);
        if (root) {
            const double seconds = Seconds(Clock::now() - batch_start);
            const double rate = seconds > 0 ? static_cast<double>(count) / seconds : 0;
            const double wanted = std::min(rate * kBatchSeconds, 0x1p62);
            batch = std::max(min_batch, static_cast<std::uint64_t>(wanted) / min_batch * min_batch);
            if (control.progress) {
                std::fprintf(stderr, "\rsssval mc: %llu of %llu photons on %d processes, %.3g/s",
                             static_cast<unsigned long long>(state.tally.photons()),
                             static_cast<unsigned long long>(total), group.Size(), rate);
                std::fflush(stderr);
            }
        }
        if (stop.target_rel_error && state.tally.photons() == until && target_met()) {
            reason = McStopReason::kTargetReached;
            break;
        }
        if (state.tally.photons() >= total) break;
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
