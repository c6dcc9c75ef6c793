#pragma once
// SIGINT and SIGTERM as a request to stop a long run cleanly (DESIGN.md: an interrupted run
// loses nothing and resumes). While a StopSignals guard lives, the handler only records the
// signal (async-signal-safe) and the run polls StopSignalReceived() at its own safe points;
// a second signal while the first is pending restores the default action and re-raises it, so
// pressing Ctrl-C twice stops at once, without outputs.

#include <csignal>

namespace sssval {

class StopSignals {
  public:
    /// \param active false: a no-op guard (signals keep their current handling)
    explicit StopSignals(bool active);
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

  private:
    bool active_;
    struct sigaction old_int_ = {}, old_term_ = {};
};

/// \brief The signal received since the innermost active guard was made, or 0.
int StopSignalReceived();

}  // namespace sssval
