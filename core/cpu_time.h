#pragma once
// CPU time of the process (every thread, user + system) or of the calling thread, for timings
// that stay meaningful on a shared machine, where wall time depends on the other processes' load.

#include <ctime>

namespace sssval {

/// \brief CPU seconds used by this process so far (CLOCK_PROCESS_CPUTIME_ID).
inline double ProcessCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// \brief Wall seconds since this process started (exec, before the dynamic loader and main),
///        from the kernel's start time of the process (Linux /proc/self/stat, in clock ticks:
///        10 ms resolution); negative where that is not available.
double ProcessAgeSeconds();

/// \brief CPU seconds used by the calling thread so far (CLOCK_THREAD_CPUTIME_ID).
inline double ThreadCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace sssval
