#pragma once
// MPI_Finalize without Nagle's delay (docs/guide/mc.md#where-the-time-of-a-run-goes).
//
// Under OpenMPI 4.1 with PMIx 4.2 each process talks to mpirun's PMIx server over a TCP
// connection on the loopback that PMIx leaves with Nagle's algorithm on. MPI_Finalize sends it a
// few small messages in a row; Nagle holds each one after the first until the server has
// acknowledged the one before, and the server delays that acknowledgement (about 40 ms on
// Linux). Measured here: MPI_Finalize 0.06 s of wall for 0.015 s of CPU, 0.025 s with
// TCP_NODELAY set on the connection first. TCP_NODELAY changes only when small writes are
// sent, never what arrives, so it is set on every TCP socket of the process just before
// MPI_Finalize (sssval itself opens none; OpenMPI's own TCP transport sets it anyway).

namespace sssval::dist {

/// \brief Sets TCP_NODELAY on every open TCP stream socket (IPv4 or IPv6) of this process.
/// \return how many sockets it was set on
int SetTcpNoDelayOnAllSockets();

}  // namespace sssval::dist
