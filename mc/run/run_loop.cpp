// Run orchestration for `sssval mc` (run_loop.h): stopping, progress, checkpoints, signals.
#include "mc/run/run_loop.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/results_version.h"
#include "core/sha256.h"
#include "core/stop_signals.h"
#include "mc/photon_abort.h"
#include "mc/results.h"
#include "mc/run/distributed_run.h"
#include "mc/run/phase_timer.h"
#include "mc/simulation.h"
#include "sssval/version.h"

namespace sssval {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kProgressRefreshSeconds = 0.25;
// In target mode the worst error shown is refreshed by ending a Simulate call this often.
constexpr double kErrorRefreshSeconds = 2.0;

double Seconds(Clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

std::string Human(double x) {
    char buffer[32];
    if (x >= 1e9)
        std::snprintf(buffer, sizeof buffer, "%.3gG", x / 1e9);
    else if (x >= 1e6)
        std::snprintf(buffer, sizeof buffer, "%.3gM", x / 1e6);
    else if (x >= 1e3)
        std::snprintf(buffer, sizeof buffer, "%.3gk", x / 1e3);
    else
        std::snprintf(buffer, sizeof buffer, "%.3g", x);
    return buffer;
}

std::string Duration(double seconds) {
    if (!std::isfinite(seconds)) return "?";
    char buffer[32];
    if (seconds < 120)
        std::snprintf(buffer, sizeof buffer, "%.0fs", seconds);
    else if (seconds < 7200)
        std::snprintf(buffer, sizeof buffer, "%.0fmin", seconds / 60);
    else
        std::snprintf(buffer, sizeof buffer, "%.1fh", seconds / 3600);
    return buffer;
}

// The stderr progress line, rewritten in place with '\r'.
class ProgressLine {
  public:
    ProgressLine(const McConfig& config, bool on, std::uint64_t start_photons)
        : config_(config), on_(on), start_photons_(start_photons), start_(Clock::now()) {}

    void Show(std::uint64_t done, std::optional<double> worst, bool force = false) {
        if (!on_) return;
        const Clock::time_point now = Clock::now();
        if (!force && Seconds(now - last_) < kProgressRefreshSeconds) return;
        last_ = now;
        const double elapsed = Seconds(now - start_);
        const double rate = elapsed > 0 ? static_cast<double>(done - start_photons_) / elapsed : 0;
        const std::uint64_t total = config_.ResolvedPhotons();
        double remaining = static_cast<double>(total - done);
        const McStopRule& stop = config_.stop;
        if (stop.target_rel_error && worst && std::isfinite(*worst)) {
            // Relative errors fall as 1/sqrt(N): photons needed ~ done (worst / target)^2.
            const double needed =
                static_cast<double>(done) * std::pow(*worst / *stop.target_rel_error, 2);
            remaining = std::min(remaining, std::max(0.0, needed - static_cast<double>(done)));
        } else if (stop.target_rel_error) {
            remaining = std::numeric_limits<double>::infinity();
        }
        double eta = rate > 0 ? remaining / rate : std::numeric_limits<double>::infinity();
        if (stop.time_limit_seconds)
            eta = std::min(eta, std::max(0.0, *stop.time_limit_seconds - elapsed));
        std::string line = "sssval mc: " + Human(static_cast<double>(done)) + " photons";
        if (!stop.target_rel_error) line += " of " + Human(static_cast<double>(total));
        line += ", " + Human(rate) + "/s, ETA " + Duration(eta);
        if (worst) {
            char buffer[96];
            std::snprintf(
                buffer, sizeof buffer, ", worst rel. error in [%g, %g] mm: %.3g", stop.r_range_lo,
                std::min(stop.r_range_hi, config_.simulation.tallies.radial.r_max), *worst);
            line += buffer;
            if (stop.target_rel_error) {
                std::snprintf(buffer, sizeof buffer, " (target %g)", *stop.target_rel_error);
                line += buffer;
            }
        }
        std::fprintf(stderr, "\r%-*s", static_cast<int>(width_), line.c_str());
        width_ = std::max(width_, line.size());
        std::fflush(stderr);
        shown_ = true;
    }
    void Finish() {
        if (on_ && shown_) std::fputc('\n', stderr);
    }

  private:
    const McConfig& config_;
    bool on_;
    std::uint64_t start_photons_;
    Clock::time_point start_, last_{};
    std::size_t width_ = 0;
    bool shown_ = false;
};

}  // namespace

McRunRecord MakeMcRecord(const McConfig& config, const McRunState& state, McStopReason reason) {
    McRunRecord record;
    record.config = config;
    record.results = mc::Summarize(state.tally, config.simulation);
    record.wall_seconds = state.wall_seconds;
    record.stop_reason = reason;
    if (config.stop.target_rel_error)
        record.worst_rel_error = McWorstRelativeError(record.results, config.stop);
    return record;
}

void PrepareMcRun(const McConfig& config, McRunState& state, const McRunControl& control,
                  bool owns_checkpoint) {
    // A kill between writing a checkpoint's temporary and renaming it leaves the temporary
    // behind (issue 14, point 4): the next run in that directory removes it.
    if (owns_checkpoint && !control.checkpoint_path.empty()) {
        const std::filesystem::path parent =
            std::filesystem::path(control.checkpoint_path).parent_path();
        RemoveStaleTemporaries(parent.empty() ? "." : parent.string());
    }
    if (state.tally.photons() == 0)
        state.tally = mc::Tally(mc::LayoutFor(
            config.simulation.tallies, static_cast<int>(config.simulation.stack.layers.size())));
}

McRunOutcome RunMc(const McConfig& config, McRunState state, const McRunControl& control) {
    if (!config.geometry.is_null() && !control.simulate)
        throw BadInput(
            "geometry: a mesh geometry runs only through `sssval mc` (not through a cache)");
    if (control.processes != nullptr && control.processes->Size() > 1)
        return RunMcDistributed(config, std::move(state), control);
    // A signal also asks photons in flight to end (mc/photon_abort.h): a stop takes bounded
    // time even inside one very long photon.
    McRunAccounting accounting = StartAccounting();
    const PhaseTimer run_timer;
    mc::ResetPhotonAbort();
    const StopSignals signals(control.handle_signals, &mc::RequestPhotonAbort);
    PrepareMcRun(config, state, control, true);
    const std::uint64_t resumed_at = state.tally.photons();
    const McStopRule& stop = config.stop;
    const Clock::time_point start = Clock::now();
    const McStopCheck rule(config, start);
    const double wall_before = state.wall_seconds;
    Clock::time_point next_checkpoint =
        start + std::chrono::duration_cast<Clock::duration>(
                    std::chrono::duration<double>(control.checkpoint_every));
    const bool periodic = control.checkpoint_every > 0 && !control.checkpoint_path.empty();
    const bool show_error =
        rule.HasTarget() || stop.r_range_lo > 0 || std::isfinite(stop.r_range_hi);
    ProgressLine progress(config, control.progress, state.tally.photons());

    auto interrupted = [&] {
        return StopSignalReceived() != 0 || (control.stop_requested && control.stop_requested());
    };

    McStopReason reason = McStopReason::kPhotons;
    std::optional<double> worst = show_error ? rule.WorstError(state.tally) : std::nullopt;
    bool finished = rule.Done(state.tally.photons());
    if (!finished && rule.MetAtResume(state.tally)) {
        reason = McStopReason::kTargetReached;
        finished = true;
    }
    while (!finished) {
        if (interrupted()) {
            reason = McStopReason::kInterrupted;
            break;
        }
        if (rule.TimeUp(Clock::now())) {
            reason = McStopReason::kTimeLimit;
            break;
        }
        const std::uint64_t done = state.tally.photons();
        const std::uint64_t until = rule.SegmentEnd(done);
        const Clock::time_point segment_start = Clock::now();
        bool checkpoint_due = false;
        auto keep_going = [&](std::uint64_t segment_done) {
            progress.Show(done + segment_done, worst);
            if (interrupted() || rule.TimeUp(Clock::now())) return false;
            const Clock::time_point now = Clock::now();
            if (periodic && now >= next_checkpoint) {
                checkpoint_due = true;
                return false;
            }
            return !(control.progress && show_error &&
                     Seconds(now - segment_start) >= kErrorRefreshSeconds);
        };
        PhaseTimer transport;
        try {
            state.tally.Merge(
                control.simulate ? control.simulate(done, until - done, control.threads, keep_going)
                                 : mc::Simulate(config.simulation, done, until - done,
                                                control.threads, keep_going));
        } catch (const mc::PhotonsAborted&) {
            // A signal cut photons short: this segment has no valid tally. The state stays at
            // the last complete one (what the checkpoint and the partial outputs hold).
            reason = McStopReason::kInterrupted;
            transport.AddTo(accounting.transport);
            break;
        }
        transport.AddTo(accounting.transport);
        state.wall_seconds = wall_before + Seconds(Clock::now() - start);
        if (show_error) worst = rule.WorstError(state.tally);
        progress.Show(state.tally.photons(), worst, true);
        if (rule.MetAtSegmentEnd(state.tally, until)) {
            reason = McStopReason::kTargetReached;
            break;
        }
        if (rule.Done(state.tally.photons())) break;
        if (checkpoint_due) {
            WriteMcCheckpoint(control.checkpoint_path, config, state);
            next_checkpoint =
                Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(control.checkpoint_every));
        }
    }
    progress.Finish();
    state.wall_seconds = wall_before + Seconds(Clock::now() - start);
    McRunOutcome outcome;
    if (reason == McStopReason::kInterrupted) outcome.signal = StopSignalReceived();
    if (!control.checkpoint_path.empty() && state.tally.photons() > 0)
        WriteMcCheckpoint(control.checkpoint_path, config, state);
    if (state.tally.photons() > 0) outcome.record = MakeMcRecord(config, state, reason);
    accounting.photons = state.tally.photons() - resumed_at;
    outcome.state = std::move(state);
    FinishAccounting(accounting, run_timer);
    outcome.accounting = accounting;
    return outcome;
}

namespace {

// 3: the MC results version the tally is of (core/results_version.h), in the digest too.
constexpr int kCheckpointFormatVersion = 3;

// The integrity digest of a checkpoint (issue 14, point 4): SHA-256 over the canonical text of
// everything the checkpoint holds. The reader recomputes it from the values it parsed (the
// configuration and tally serializations round-trip exactly), so any altered value, and any
// checkpoint assembled from two runs, gives a different digest.
// config_text and tally_text are McConfigToJson(config).dump() and Tally::ToJson().dump().
std::string CheckpointDigest(const std::string& version, const std::string& git,
                             std::uint64_t results_version, const std::string& config_text,
                             const McRunState& state, const std::string& tally_text) {
    Sha256 hash;
    for (const std::string& part :
         {std::string("sssval-mc-checkpoint"), std::to_string(kCheckpointFormatVersion), version,
          git, std::to_string(results_version), config_text, std::to_string(state.tally.photons()),
          nlohmann::json(state.wall_seconds).dump(), tally_text}) {
        // Length-prefixed, so that no two different field lists give the same byte stream.
        hash.Update(std::to_string(part.size()) + ":");
        hash.Update(part);
    }
    return hash.HexDigest();
}

}  // namespace

void WriteMcCheckpoint(const std::string& path, const McConfig& config, const McRunState& state) {
    nlohmann::ordered_json checkpoint;
    checkpoint["format"] = "sssval-mc-checkpoint";
    checkpoint["format_version"] = kCheckpointFormatVersion;
    checkpoint["version"] = kVersion;
    checkpoint["git"] = kGitRevision;
    checkpoint["mc_results_version"] = kMcResultsVersion;
    checkpoint["config"] = McConfigToJson(config);
    checkpoint["photons"] = state.tally.photons();
    checkpoint["wall_seconds"] = state.wall_seconds;
    checkpoint["tally"] = state.tally.ToJson();
    checkpoint["sha256"] =
        CheckpointDigest(kVersion, kGitRevision, kMcResultsVersion, checkpoint["config"].dump(),
                         state, checkpoint["tally"].dump());
    WriteFileAtomically(path, checkpoint.dump() + "\n");
}

McCheckpoint LoadMcCheckpoint(const std::string& path) {
    return ParseMcCheckpoint(
        ReadFileBounded(path, kMcCheckpointLimits.max_bytes, kMcCheckpointLimits.kind), path);
}

McCheckpoint ParseMcCheckpoint(std::string text, const std::string& name) {
    const JsonDocument doc =
        JsonDocument::Parse(std::move(text), name, kMcCheckpointLimits.max_depth);
    if (!doc.Root().is_object() || !doc.Has(JsonPointer("/format")) ||
        !doc.Root()["format"].is_string() ||
        doc.String(JsonPointer("/format")) != "sssval-mc-checkpoint")
        doc.Fail(JsonPointer("/format"), "not an sssval mc checkpoint");
    if (doc.Unsigned(JsonPointer("/format_version")) != kCheckpointFormatVersion)
        doc.Fail(JsonPointer("/format_version"),
                 "unsupported version (this program reads " +
                     std::to_string(kCheckpointFormatVersion) +
                     ", with its results version and an integrity digest; start the run again)");
    doc.CheckObject(JsonPointer(""),
                    {"format", "format_version", "version", "git", "mc_results_version", "config",
                     "photons", "wall_seconds", "tally", "sha256"});
    // The photons to come are added to the tally's: both must be of the same estimator (results
    // versions differ exactly when some tally would).
    const std::uint64_t results_version = doc.Unsigned(JsonPointer("/mc_results_version"));
    if (results_version != static_cast<std::uint64_t>(kMcResultsVersion))
        doc.Fail(JsonPointer("/mc_results_version"),
                 "the tally is of MC results version " + std::to_string(results_version) +
                     ", this build's is " + std::to_string(kMcResultsVersion) +
                     ": the two cannot be summed; start the run again");
    McCheckpoint checkpoint;
    checkpoint.git = doc.String(JsonPointer("/git"));
    ReadMcConfig(doc, JsonPointer("/config"), checkpoint.config);
    try {
        ValidateMcConfig(checkpoint.config);
    } catch (const BadInput& e) {
        doc.Fail(JsonPointer("/config"), e.what());
    }
    try {
        checkpoint.state.tally = mc::Tally::FromJson(doc.At(JsonPointer("/tally")));
    } catch (const BadInput& e) {
        doc.Fail(JsonPointer("/tally"), e.what());
    }
    const mc::SimulationConfig& sim = checkpoint.config.simulation;
    if (!(checkpoint.state.tally.layout() ==
          mc::LayoutFor(sim.tallies, static_cast<int>(sim.stack.layers.size()))))
        doc.Fail(JsonPointer("/tally"), "its bins and layers do not match the configuration");
    if (doc.Unsigned(JsonPointer("/photons")) != checkpoint.state.tally.photons())
        doc.Fail(JsonPointer("/photons"), "differs from the tally's photon count");
    checkpoint.state.wall_seconds = doc.Number(JsonPointer("/wall_seconds"));
    if (!(checkpoint.state.wall_seconds >= 0))
        doc.Fail(JsonPointer("/wall_seconds"), "must be >= 0");
    // Cross-checks of the counts the digest also covers, for a clearer message.
    if (checkpoint.state.tally.photons() > checkpoint.config.ResolvedPhotons())
        doc.Fail(JsonPointer("/photons"), "exceeds config.photons");
    const std::string digest =
        CheckpointDigest(doc.String(JsonPointer("/version")), checkpoint.git, results_version,
                         McConfigToJson(checkpoint.config).dump(), checkpoint.state,
                         checkpoint.state.tally.ToJson().dump());
    if (doc.String(JsonPointer("/sha256")) != digest)
        doc.Fail(JsonPointer("/sha256"),
                 "integrity digest mismatch: the checkpoint was altered or assembled from "
                 "different runs; refusing to resume it");
    return checkpoint;
}

}  // namespace sssval
