// dist/tcp_no_delay.h: TCP_NODELAY is set on the process's TCP stream sockets (a connection on
// the loopback, made here as PMIx makes its connection to mpirun) and on nothing else.
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "dist/tcp_no_delay.h"

namespace {

int NoDelay(int fd) {
    int value = -1;
    socklen_t length = sizeof value;
    REQUIRE(::getsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &value, &length) == 0);
    return value;
}

}  // namespace

TEST_CASE("SetTcpNoDelayOnAllSockets: a loopback TCP connection, not a UNIX socket pair",
          "[dist]") {
    const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
    REQUIRE(listener >= 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;  // any free port
    REQUIRE(::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0);
    REQUIRE(::listen(listener, 1) == 0);
    socklen_t length = sizeof address;
    REQUIRE(::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length) == 0);
    const int client = ::socket(AF_INET, SOCK_STREAM, 0);
    REQUIRE(client >= 0);
    REQUIRE(::connect(client, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0);
    const int server = ::accept(listener, nullptr, nullptr);
    REQUIRE(server >= 0);
    int pair[2] = {-1, -1};
    REQUIRE(::socketpair(AF_UNIX, SOCK_STREAM, 0, pair) == 0);

    REQUIRE(NoDelay(client) == 0);  // Nagle is on by default: the test can fail
    REQUIRE(NoDelay(server) == 0);
    // The listener, the two ends of the connection (and any TCP socket the test runner has).
    CHECK(sssval::dist::SetTcpNoDelayOnAllSockets() >= 3);
    CHECK(NoDelay(client) == 1);
    CHECK(NoDelay(server) == 1);
    // A UNIX socket has no TCP options: left alone (setting one would fail, not count).
    int value = -1;
    length = sizeof value;
    CHECK(::getsockopt(pair[0], IPPROTO_TCP, TCP_NODELAY, &value, &length) != 0);

    for (const int fd : {listener, client, server, pair[0], pair[1]}) ::close(fd);
}
