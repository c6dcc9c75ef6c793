#include "core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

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

}  // namespace sssval
