#pragma once
// Running an MC configuration to its stop rule, with progress, checkpoints and signals
// (issue 3 section 3).
//
// Determinism. The tally of photons [0, N) is bitwise the same however the run is cut into
// Simulate calls (mc/tally.h: exact fixed-point sums), so stopping for a checkpoint, a
// progress refresh, a signal or a resume never changes a result. The target error is checked
// only at fixed photon counts (McCheckSchedule), so where a target run stops depends only on
// the configuration, never on timing or thread count. Only a time limit or a signal depends on
// timing; they stop at a chunk boundary (mc::kChunkPhotons), and the outputs of the photons
// done are still those of a run asked for exactly that many photons.
//
// Checkpoint file (JSON, written atomically):
//   {"format": "sssval-mc-checkpoint", "format_version": 2, "version": ..., "git": ...,
//    "config": <McConfigToJson>, "photons": N, "wall_seconds": t, "tally": <Tally::ToJson>,
//    "sha256": <digest>}
// The digest is SHA-256 over the length-prefixed canonical texts of every other field
// (issue 14, point 4); LoadMcCheckpoint recomputes it from the parsed values and refuses a
// checkpoint whose digest differs (altered by hand, or pieced together from two runs).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "core/process_group.h"
#include "mc/run/config.h"
#include "mc/run/output.h"
#include "mc/run/stop_rule.h"
#include "mc/tally.h"

namespace sssval {

/// How to run (none of it changes the results).
struct McRunControl {
    int threads = 0;                ///< worker threads, 0 = all cores
    bool progress = false;          ///< a progress line on stderr (photons, rate, ETA, error)
    double checkpoint_every = 0.0;  ///< seconds between checkpoints; 0 = only the final one
    std::string checkpoint_path;    ///< where checkpoints go; empty = no checkpoints
    bool handle_signals = true;     ///< SIGINT/SIGTERM stop the run (a second one aborts)
    /// Simulates photons [first, first + count) as mc::Simulate does, in the configuration's
    /// mesh geometry (McConfig::geometry; scene/mesh_run.h builds it). Empty: mc::Simulate on
    /// the layers, and a configuration with a geometry is refused.
    std::function<mc::Tally(std::uint64_t first, std::uint64_t count, int threads,
                            const std::function<bool(std::uint64_t)>& keep_going)>
        simulate;
    /// Polled with the stop signals at every safe point (on the calling thread, about every
    /// 0.1 s; must keep returning true once it has): true stops the run as a signal does
    /// (stop reason interrupted, partial outputs; McRunOutcome::signal stays 0). For hosts
    /// with their own interrupt handling, e.g. the Python module's KeyboardInterrupt. Empty: none.
    std::function<bool()> stop_requested;
    /// The processes the run is spread over (MPI ranks, mc/run/distributed_run.h); null or one
    /// process: this process alone. Never changes the results.
    const ProcessGroup* processes = nullptr;
};

/// A run so far: the exact tally of photons [0, tally.photons()) and the wall time spent.
struct McRunState {
    mc::Tally tally;
    double wall_seconds = 0.0;  ///< over every invocation of this run
};

/// Wall and CPU seconds (CPU: this process's, every thread, core/cpu_time.h) of one phase.
struct McPhaseSeconds {
    double wall = 0;
    double cpu = 0;
};

/// Where one process's time went in a run (docs/guide/mc.md#where-the-time-of-a-run-goes):
/// the phases add up to the process's life until the run returned. Never changes a result.
struct McRunAccounting {
    McPhaseSeconds startup;     ///< process start to the run's start (MPI_Init, options, inputs)
    McPhaseSeconds transport;   ///< simulating this process's photons (and claiming them)
    McPhaseSeconds sync;        ///< the collectives between batches: waiting for the slowest
                                ///< process, then the exact sums (MPI waits by polling: CPU too)
    double idle_wall = 0;       ///< of sync, the wait for the slowest: over the batches, the
                                ///< longest process's batch time minus this process's
    McPhaseSeconds other;       ///< the rest: checkpoints, merges, progress, the record
    std::uint64_t photons = 0;  ///< simulated by this process
    std::uint64_t batches = 0;  ///< synchronisations with the other processes
    std::uint64_t claims = 0;   ///< pieces of work this process took
};

/// What RunMc returns: the state to checkpoint and the record to write.
struct McRunOutcome {
    McRunState state;
    McRunRecord record;          ///< valid when state.tally.photons() > 0
    int signal = 0;              ///< the signal that stopped the run, or 0
    McRunAccounting accounting;  ///< this process's
};

/// \brief Continues a run (an empty state starts one) until the photon count, the target
///        error, the time limit or a signal stops it. Writes checkpoints as control says,
///        including a final one.
/// \param config validated (ValidateMcConfig)
McRunOutcome RunMc(const McConfig& config, McRunState state, const McRunControl& control);

/// \brief What every run does before its first photon (RunMc, RunMcDistributed): removes the
///        temporaries a kill during a checkpoint write left next to control.checkpoint_path
///        (when `owns_checkpoint`: the process that writes checkpoints), and gives an empty
///        state the configuration's empty tally.
void PrepareMcRun(const McConfig& config, McRunState& state, const McRunControl& control,
                  bool owns_checkpoint);

/// \brief Writes a checkpoint atomically.
/// \throw std::runtime_error naming the file when it cannot be written
void WriteMcCheckpoint(const std::string& path, const McConfig& config, const McRunState& state);

/// A checkpoint read back.
struct McCheckpoint {
    McConfig config;
    McRunState state;
    std::string git;  ///< the revision that wrote it
};

/// Limits of a checkpoint file (issue 14, point 2): two 16-hex-digit sums per tally cell;
/// 1 GiB holds tens of millions of cells.
inline constexpr JsonLimits kMcCheckpointLimits{1024 * kMiB, 64, "checkpoint"};

/// \brief Reads a checkpoint; the tally must match the configuration's layout.
/// \throw JsonInputError "FILE:LINE: problem"
McCheckpoint LoadMcCheckpoint(const std::string& path);
/// \brief Reads a checkpoint from its text (name stands for the file in messages); the entry
///        point of LoadMcCheckpoint and of the fuzz target (fuzz/).
McCheckpoint ParseMcCheckpoint(std::string text, const std::string& name);

/// \brief Summarizes a state into the record the writers need (photons > 0).
McRunRecord MakeMcRecord(const McConfig& config, const McRunState& state, McStopReason reason);

}  // namespace sssval
