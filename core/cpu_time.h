#pragma once
// CPU time of the process (every thread, user + system) or of the calling thread, for timings
// that stay meaningful on a shared machine, where wall time depends on the other processes' load.

#include <ctime>

namespace sssval {

/// \brief Seconds on one of the kernel's clocks (clock_gettime).
inline double ClockSeconds(clockid_t clock) {
    timespec t{};
    clock_gettime(clock, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// \brief CPU seconds used by this process so far (CLOCK_PROCESS_CPUTIME_ID).
inline double ProcessCpuSeconds() {
    return ClockSeconds(CLOCK_PROCESS_CPUTIME_ID);
}

/// \brief Wall seconds since this process started (exec, before the dynamic loader and main),
///        from the kernel's start time of the process (Linux /proc/self/stat, in clock ticks:
///        10 ms resolution); negative where that is not available.
double ProcessAgeSeconds();

/// \brief CPU seconds used by the calling thread so far (CLOCK_THREAD_CPUTIME_ID).
inline double ThreadCpuSeconds() {
    return ClockSeconds(CLOCK_THREAD_CPUTIME_ID);
}

}  // namespace sssval
