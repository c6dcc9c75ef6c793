#pragma once
// Running the built `sssval` under mpirun from the MPI tests (tests/mpi).

#include <utility>

#include "tests/cli/mc_cli_support.h"

namespace sssval::test {

// Starts `argv` with stdout and stderr to the scratch's stdout.txt and stderr.txt, in its own
// process group (so that a hung run can be killed with every process it started).
inline pid_t StartCommand(const Scratch& scratch, std::vector<std::string> storage) {
    const std::string out = scratch / "stdout.txt", err = scratch / "stderr.txt";
    return StartProcess(std::move(storage), out, err, "", ProcessGroup::kOwn);
}

// Starts `sssval ARGS...`, under `mpirun -q --oversubscribe -np N` when processes > 0 (-q:
// without mpirun's own notice about processes that exit with a non-zero status, so that the
// test sees sssval's lines only).
inline pid_t Start(const Scratch& scratch, int processes, const std::vector<std::string>& args) {
    std::vector<std::string> storage;
    if (processes > 0)
        storage = {SSSVAL_MPIEXEC, "-q", "--oversubscribe", "-np", std::to_string(processes)};
    storage.push_back(SSSVAL_CLI);
    storage.insert(storage.end(), args.begin(), args.end());
    return StartCommand(scratch, storage);
}

// Starts one process per element of `per_rank`, each `sssval` with its own arguments, with
// mpirun's MPMD syntax (`mpirun -np 1 sssval A... : -np 1 sssval B...`): rank i gets
// per_rank[i], e.g. an input file that exists on one "node" only.
inline pid_t StartMpmd(const Scratch& scratch,
                       const std::vector<std::vector<std::string>>& per_rank) {
    std::vector<std::string> storage = {SSSVAL_MPIEXEC, "-q", "--oversubscribe"};
    for (std::size_t i = 0; i < per_rank.size(); ++i) {
        if (i > 0) storage.push_back(":");
        storage.insert(storage.end(), {"-np", "1", SSSVAL_CLI});
        storage.insert(storage.end(), per_rank[i].begin(), per_rank[i].end());
    }
    return StartCommand(scratch, storage);
}

// Waits for a run started above at most `timeout`; a run still going then (hung in a
// collective) is killed with its process group and reported as status -1, so that a hang
// fails the test instead of blocking ctest.
inline CliResult WaitWithin(const Scratch& scratch, pid_t pid,
                            std::chrono::duration<double> timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    int raw = 0;
    while (::waitpid(pid, &raw, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > end) {
            ::kill(-pid, SIGKILL);
            ::waitpid(pid, &raw, 0);
            CliResult r;
            r.status = -1;
            r.err = ReadText(scratch / "stderr.txt");
            return r;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    CliResult r;
    r.status = DecodeWaitStatus(raw);
    r.out = ReadText(scratch / "stdout.txt");
    r.err = ReadText(scratch / "stderr.txt");
    return r;
}

}  // namespace sssval::test
