#pragma once
// Timing the phases of a run into its McRunAccounting (run_loop.h), wall and process CPU time.

#include <chrono>

#include "core/cpu_time.h"
#include "mc/run/run_loop.h"

namespace sssval {

/// Wall and CPU time since it was made (or last restarted).
class PhaseTimer {
  public:
    using Clock = std::chrono::steady_clock;

    PhaseTimer() : wall_(Clock::now()), cpu_(ProcessCpuSeconds()) {}

    /// \brief Adds the time since the start to `phase` and starts again.
    void AddTo(McPhaseSeconds& phase) {
        const Clock::time_point wall = Clock::now();
        const double cpu = ProcessCpuSeconds();
        phase.wall += std::chrono::duration<double>(wall - wall_).count();
        phase.cpu += cpu - cpu_;
        wall_ = wall;
        cpu_ = cpu;
    }

  private:
    Clock::time_point wall_;
    double cpu_;
};

/// The accounting of a run that starts now: start-up is the process's life until now.
inline McRunAccounting StartAccounting() {
    McRunAccounting accounting;
    accounting.startup = {ProcessAgeSeconds(), ProcessCpuSeconds()};
    return accounting;
}

/// \brief Completes an accounting: `other` is the run's time (since `run`, made at its start)
///        that no other phase holds.
inline void FinishAccounting(McRunAccounting& accounting, PhaseTimer run) {
    McPhaseSeconds total;
    run.AddTo(total);
    accounting.other = {total.wall - accounting.transport.wall - accounting.sync.wall,
                        total.cpu - accounting.transport.cpu - accounting.sync.cpu};
}

}  // namespace sssval
