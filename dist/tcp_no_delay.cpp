// TCP_NODELAY on the process's TCP sockets before MPI_Finalize (tcp_no_delay.h).
#include "dist/tcp_no_delay.h"

#include <dirent.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <cstdlib>
#include <string>

namespace sssval::dist {
namespace {

bool IsTcpStream(int fd) {
    int type = 0;
    socklen_t length = sizeof type;
    if (::getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &length) != 0 || type != SOCK_STREAM)
        return false;  // not a socket, or not a stream
    sockaddr_storage address{};
    length = sizeof address;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) return false;
    return address.ss_family == AF_INET || address.ss_family == AF_INET6;
}

}  // namespace

int SetTcpNoDelayOnAllSockets() {
    // The open descriptors are /proc/self/fd's entries (Linux); without it, nothing is done.
    DIR* dir = ::opendir("/proc/self/fd");
    if (dir == nullptr) return 0;
    const int own = ::dirfd(dir);
    int count = 0;
    while (const dirent* entry = ::readdir(dir)) {
        char* end = nullptr;
        const long fd = std::strtol(entry->d_name, &end, 10);
        if (end == entry->d_name || *end != '\0' || fd == own) continue;  // ".", "..", the list
        const int socket = static_cast<int>(fd);
        const int one = 1;
        if (IsTcpStream(socket) &&
            ::setsockopt(socket, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one) == 0)
            ++count;
    }
    ::closedir(dir);
    return count;
}

}  // namespace sssval::dist
