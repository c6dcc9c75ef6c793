// core/stop_signals: the first SIGINT or SIGTERM is recorded, not fatal; the old handling comes
// back with the guard's end; a signal ignored at the start stays ignored.
#include <catch2/catch.hpp>
#include <csignal>

#include "core/stop_signals.h"

using sssval::StopSignalReceived;
using sssval::StopSignals;

namespace {

int g_hook_calls = 0;
void CountHook() {
    ++g_hook_calls;
}

// Sets a signal's handling for one scope and restores the old one.
class Disposition {
  public:
    Disposition(int signal, void (*handler)(int)) : signal_(signal) {
        old_ = std::signal(signal, handler);
    }
    ~Disposition() { std::signal(signal_, old_); }
    Disposition(const Disposition&) = delete;
    Disposition& operator=(const Disposition&) = delete;

  private:
    int signal_;
    void (*old_)(int);
};

}  // namespace

TEST_CASE("stop signals: the first SIGINT is recorded and calls the hook; the old handling returns",
          "[stop_signals]") {
    const Disposition default_now(SIGINT, SIG_DFL);
    {
        g_hook_calls = 0;
        const StopSignals guard(true, &CountHook);
        CHECK(StopSignalReceived() == 0);
        std::raise(SIGINT);
        CHECK(StopSignalReceived() == SIGINT);
        CHECK(g_hook_calls == 1);
    }
    struct sigaction now = {};
    sigaction(SIGINT, nullptr, &now);
    CHECK(now.sa_handler == SIG_DFL);
}

TEST_CASE("stop signals: SIGTERM is recorded like SIGINT; an inactive guard changes nothing",
          "[stop_signals]") {
    const Disposition ignored(SIGTERM, SIG_IGN);
    {
        const StopSignals inactive(false);
        std::raise(SIGTERM);  // ignored: would end the test process if the guard had acted
    }
    const Disposition default_now(SIGTERM, SIG_DFL);
    const StopSignals guard(true);
    std::raise(SIGTERM);
    CHECK(StopSignalReceived() == SIGTERM);
}

TEST_CASE("stop signals: a signal ignored at the start stays ignored", "[stop_signals]") {
    const Disposition ignored(SIGINT, SIG_IGN);
    const StopSignals guard(true);
    std::raise(SIGINT);  // would end the process if the guard had put SIG_DFL back
    CHECK(StopSignalReceived() == 0);
    CHECK(std::signal(SIGINT, SIG_IGN) == SIG_IGN);
}
