#pragma once
// What the benchmark programs share: the process's CPU clock and the rendering case.

#include <ctime>

#include "mc/simulation.h"

namespace sssval::bench {

/// CPU time of the whole process (all threads), seconds: on a shared machine this, not the wall
/// time, shows what a core achieves.
inline double ProcessCpuSeconds() {
    timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// The rendering case: semi-infinite, albedo 0.99, g = 0, eta = 1.3, mu_t = 1 / mm, Rd(r) in
/// 2000 bins of 0.01 mm (issue 28 goal 1's first case).
inline mc::SimulationConfig RenderingCase() {
    mc::SimulationConfig c;
    c.stack.layers = {mc::Layer{0.01, 0.99, 0.0, 1.3, kInfinity}};
    c.tallies.radial = {20.0, 2000};
    c.Validate();
    return c;
}

}  // namespace sssval::bench
