#include "core/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace sssval {

void WriteFileAtomically(const std::string& path, std::string_view text) {
    static std::atomic<unsigned> counter{0};
    const std::string temp =
        path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
    auto fail = [&](const char* what) {
        const std::string reason = std::strerror(errno);
        std::remove(temp.c_str());
        throw std::runtime_error("cannot write " + path + ": " + what + " (" + reason + ")");
    };
    std::FILE* file = std::fopen(temp.c_str(), "wb");
    if (!file) {
        const std::string reason = std::strerror(errno);
        throw std::runtime_error("cannot write " + path + ": " + reason);
    }
    const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
    const bool flushed = std::fflush(file) == 0;
    const bool closed = std::fclose(file) == 0;
    if (!written || !flushed || !closed) fail("write failed");
    if (std::rename(temp.c_str(), path.c_str()) != 0) fail("rename failed");
}

namespace {

// The pid of a temporary name "NAME.tmp.<pid>.<n>", or 0 when name is not one.
pid_t TemporaryOwner(const std::string& name) {
    const std::size_t tag = name.rfind(".tmp.");
    if (tag == std::string::npos || tag == 0) return 0;
    const std::string rest = name.substr(tag + 5);
    const std::size_t dot = rest.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == rest.size()) return 0;
    const std::string pid = rest.substr(0, dot), serial = rest.substr(dot + 1);
    if (pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos ||
        serial.find_first_not_of("0123456789") != std::string::npos)
        return 0;
    return static_cast<pid_t>(std::stol(pid));
}

}  // namespace

int RemoveStaleTemporaries(const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code error;
    int removed = 0;
    for (fs::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
        const pid_t owner = TemporaryOwner(it->path().filename().string());
        if (owner <= 0 || !it->is_regular_file(error)) continue;
        // kill(pid, 0) fails with ESRCH only when no such process exists.
        if (::kill(owner, 0) == 0 || errno != ESRCH) continue;
        if (fs::remove(it->path(), error)) ++removed;
    }
    return removed;
}

}  // namespace sssval
