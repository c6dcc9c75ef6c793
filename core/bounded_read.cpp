#include "core/bounded_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace sssval {
namespace {

// Closes a file descriptor on every path out of ReadFileBounded.
class FileDescriptor {
  public:
    explicit FileDescriptor(int fd) : fd_(fd) {}
    ~FileDescriptor() {
        if (fd_ >= 0) ::close(fd_);
    }
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    int get() const { return fd_; }

  private:
    int fd_;
};

[[noreturn]] void Fail(const std::string& path, const std::string& problem) {
    throw InputLimitError(EscapeForMessage(path) + ": " + problem);
}

// Length of the valid UTF-8 sequence at text[i] (RFC 3629: no overlong forms, no surrogates,
// at most U+10FFFF), or 0 when it is not one.
std::size_t Utf8SequenceLength(std::string_view text, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char c = byte(i);
    std::size_t length = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
        length = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
        length = 3;
        if (c == 0xE0) lo = 0xA0;
        if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        length = 4;
        if (c == 0xF0) lo = 0x90;
        if (c == 0xF4) hi = 0x8F;
    } else {
        return 0;
    }
    if (i + length > text.size()) return 0;
    if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
    for (std::size_t k = 2; k < length; ++k)
        if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
    return length;
}

}  // namespace

std::string ReadFileBounded(const std::string& path, std::uint64_t max_bytes,
                            std::string_view kind) {
    const std::string what(kind);
    // O_NONBLOCK: opening a FIFO must not wait for a writer; the type check below refuses it.
    const FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
    if (fd.get() < 0) {
        const int error = errno;
        struct stat info = {};
        if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
            Fail(path, "is a directory, not a " + what + " file");
        Fail(path, std::string("cannot read the file (") + std::strerror(error) + ")");
    }
    struct stat info = {};
    if (::fstat(fd.get(), &info) != 0)
        Fail(path, std::string("cannot read the file (") + std::strerror(errno) + ")");
    if (S_ISDIR(info.st_mode)) Fail(path, "is a directory, not a " + what + " file");
    if (!S_ISREG(info.st_mode))
        Fail(path, "not a regular file (a device, FIFO or socket): cannot be a " + what + " file");
    const auto too_large = [&](std::uint64_t size) {
        Fail(path, std::to_string(size) + (size > max_bytes ? "" : "+") +
                       " bytes exceeds the size limit of " + std::to_string(max_bytes) +
                       " bytes for a " + what + " file");
    };
    if (static_cast<std::uint64_t>(info.st_size) > max_bytes)
        too_large(static_cast<std::uint64_t>(info.st_size));
    std::string text;
    text.reserve(static_cast<std::size_t>(info.st_size));
    char buffer[1 << 16];
    for (;;) {
        const ssize_t n = ::read(fd.get(), buffer, sizeof buffer);
        if (n < 0) {
            if (errno == EINTR) continue;
            Fail(path, std::string("cannot read the file (") + std::strerror(errno) + ")");
        }
        if (n == 0) break;
        // A file that grows while being read is cut at the limit, not read to its end.
        if (text.size() + static_cast<std::size_t>(n) > max_bytes)
            too_large(text.size() + static_cast<std::size_t>(n));
        text.append(buffer, static_cast<std::size_t>(n));
    }
    return text;
}

std::string EscapeForMessage(std::string_view text) {
    static const char* const kHex = "0123456789abcdef";
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7F) {
            out += static_cast<char>(c);
            ++i;
            continue;
        }
        if (const std::size_t length = c >= 0x80 ? Utf8SequenceLength(text, i) : 0) {
            // C1 controls U+0080..U+009F (C2 80..C2 9F) are escaped like C0 controls.
            const bool c1_control = c == 0xC2 && static_cast<unsigned char>(text[i + 1]) < 0xA0;
            if (!c1_control) {
                out.append(text.substr(i, length));
                i += length;
                continue;
            }
        }
        out += "\\x";
        out += kHex[c >> 4];
        out += kHex[c & 15];
        ++i;
    }
    return out;
}

}  // namespace sssval
