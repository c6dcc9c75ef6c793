#pragma once
// The processes this invocation of sssval runs on (MPI ranks under mpirun, dist/mpi_context.h;
// one process otherwise), set once in main. Rank 0 alone writes outputs and prints; every
// process parses the same command line, so bad input fails identically everywhere and main
// prints it once, from rank 0.

#include "core/process_group.h"

namespace sssval::cli {

/// \brief The group set by main (SingleProcess() until then).
const ProcessGroup& Processes();
void SetProcesses(const ProcessGroup& group);

}  // namespace sssval::cli
