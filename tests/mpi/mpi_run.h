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
    const pid_t pid = ::fork();
    if (pid == 0) {
        std::vector<char*> argv;
        for (std::string& a : storage) argv.push_back(a.data());
        argv.push_back(nullptr);
        const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (out_fd < 0 || err_fd < 0 || ::dup2(out_fd, 1) < 0 || ::dup2(err_fd, 2) < 0)
            ::_exit(127);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    return pid;
}

}  // namespace sssval::test
