#include "core/stop_signals.h"

#include <unistd.h>

#include <atomic>

namespace sssval {
namespace {

std::atomic<int> g_signal{0};
std::atomic<void (*)()> g_on_first_signal{nullptr};
static_assert(std::atomic<int>::is_always_lock_free);
static_assert(std::atomic<void (*)()>::is_always_lock_free);

extern "C" void OnStopSignal(int signal) {
    if (g_signal.exchange(signal) != 0) {
        static const char kMessage[] =
            "\nsssval: second signal: stopping now, without writing outputs\n";
        // write(2) and _exit(2) are async-signal-safe; fprintf and exit are not.
        [[maybe_unused]] const ssize_t ignored = ::write(2, kMessage, sizeof kMessage - 1);
        ::_exit(128 + signal);
    }
    if (void (*hook)() = g_on_first_signal.load()) hook();
}

}  // namespace

StopSignals::StopSignals(bool active, void (*on_first_signal)()) : active_(active) {
    if (!active_) return;
    g_signal = 0;
    g_on_first_signal = on_first_signal;
    struct sigaction action = {};
    action.sa_handler = &OnStopSignal;
    sigemptyset(&action.sa_mask);
    Catch(SIGINT, action, old_int_);
    Catch(SIGTERM, action, old_term_);
}

// A signal ignored when the run starts stays ignored, as shells and mpirun do: `cmd &` in a
// script or nohup means the user's Ctrl-C is not for this run.
void StopSignals::Catch(int signal, const struct sigaction& action, struct sigaction& old) {
    sigaction(signal, nullptr, &old);
    if (old.sa_handler != SIG_IGN) sigaction(signal, &action, nullptr);
}

StopSignals::~StopSignals() {
    if (!active_) return;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    g_on_first_signal = nullptr;
}

int StopSignalReceived() {
    return g_signal.load();
}

}  // namespace sssval
