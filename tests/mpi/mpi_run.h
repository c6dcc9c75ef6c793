#pragma once
// Running the built `sssval` under mpirun from the MPI tests (tests/mpi).

#include "tests/cli/mc_cli_support.h"

namespace sssval::test {

// Starts `sssval ARGS...`, under `mpirun -q --oversubscribe -np N` when processes > 0 (-q:
// without mpirun's own notice about processes that exit with a non-zero status, so that the
// test sees sssval's lines only).
inline pid_t Start(const Scratch& scratch, int processes, const std::vector<std::string>& args) {
    const std::string out = scratch / "stdout.txt", err = scratch / "stderr.txt";
    std::vector<std::string> storage;
    if (processes > 0)
        storage = {SSSVAL_MPIEXEC, "-q", "--oversubscribe", "-np", std::to_string(processes)};
    storage.push_back(SSSVAL_CLI);
    storage.insert(storage.end(), args.begin(), args.end());
    return StartProcess(storage, out, err);
}

}  // namespace sssval::test
