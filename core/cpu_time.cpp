#include "core/cpu_time.h"

#include <unistd.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace sssval {

double ProcessAgeSeconds() {
    std::ifstream in("/proc/self/stat");
    const std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Field 2 (the command) is in parentheses and may hold spaces: the fields after the last
    // ')' are 3, 4, ...; the start time since boot is field 22.
    const std::size_t close = stat.rfind(')');
    const long ticks_per_second = ::sysconf(_SC_CLK_TCK);
    if (close == std::string::npos || ticks_per_second <= 0) return -1;
    std::istringstream fields(stat.substr(close + 1));
    std::string field;
    for (int i = 3; i < 22; ++i) fields >> field;
    unsigned long long start_ticks = 0;
    if (!(fields >> start_ticks)) return -1;
    // The kernel counts the start time on the boot-time clock.
    timespec now{};
    if (clock_gettime(CLOCK_BOOTTIME, &now) != 0) return -1;
    const double since_boot =
        static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
    return since_boot - static_cast<double>(start_ticks) / static_cast<double>(ticks_per_second);
}

}  // namespace sssval
