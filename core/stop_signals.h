#pragma once
// SIGINT and SIGTERM as a request to stop a long run cleanly (docs/design.md#file-contracts: an
// interrupted run loses nothing and resumes). While a StopSignals guard lives, the first signal is
// only
// recorded (and an optional async-signal-safe hook is called, e.g. to end photons in flight:
// mc/photon_abort.h); the run polls StopSignalReceived() at its own safe points. A second
// signal while the first is pending exits at once with a message on stderr and status
// 128 + signal, without outputs (issue 14, point 5). A signal ignored at the start (nohup,
// `cmd &` in a script) is left ignored.

#include <csignal>

namespace sssval {

class StopSignals {
  public:
    /// \param active false: a no-op guard (signals keep their current handling)
    /// \param on_first_signal called from the handler on the first signal; must be
    ///        async-signal-safe (nullptr: none)
    explicit StopSignals(bool active, void (*on_first_signal)() = nullptr);
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

  private:
    static void Catch(int signal, const struct sigaction& action, struct sigaction& old);

    bool active_;
    struct sigaction old_int_ = {}, old_term_ = {};
};

/// \brief The signal received since the innermost active guard was made, or 0.
int StopSignalReceived();

}  // namespace sssval
