#pragma once
// Starting a program (the built `sssval`, or mpirun running it) from a test: argv without a
// shell, stdout and stderr into files, the exit status decoded. One copy for every test folder.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace sssval::test {

/// \brief An exit status, or 128 + the signal that ended the process (the shell's convention).
inline int DecodeWaitStatus(int raw) {
    if (WIFEXITED(raw)) return WEXITSTATUS(raw);
    if (WIFSIGNALED(raw)) return 128 + WTERMSIG(raw);
    return -1;
}

/// Whether a started process leads a process group of its own (so that kill(-pid, ...) ends it
/// with every process it started, e.g. mpirun's ranks) or stays in the test's.
enum class ProcessGroup { kInherit, kOwn };

/// \brief Starts argv[0] (a path) with argv, its stdout and stderr written to the files
///        out_path and err_path, in working_dir when it is not empty.
/// \return the child's pid, never 0 or -1 (a failed fork throws: kill(-1, ...) on a failed
///         start would signal every process of the user)
inline pid_t StartProcess(std::vector<std::string> argv, const std::string& out_path,
                          const std::string& err_path, const std::string& working_dir = "",
                          ProcessGroup group = ProcessGroup::kInherit) {
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
        if (group == ProcessGroup::kOwn) ::setpgid(0, 0);
        // Started as from a terminal, whatever started the tests: an ignored or blocked signal
        // survives exec (the test binary run from `cmd &` in a script has SIGINT ignored, and
        // mpirun keeps ignoring it); ctest itself resets them.
        for (int sig : {SIGINT, SIGTERM, SIGQUIT, SIGHUP, SIGPIPE}) ::signal(sig, SIG_DFL);
        sigset_t none;
        ::sigemptyset(&none);
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        std::vector<char*> raw;
        for (std::string& a : argv) raw.push_back(a.data());
        raw.push_back(nullptr);
        // Raw descriptors, not freopen: that would flush the parent's buffered stdout again.
        const int out_fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err_fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (out_fd < 0 || err_fd < 0 || ::dup2(out_fd, 1) < 0 || ::dup2(err_fd, 2) < 0)
            ::_exit(127);
        if (!working_dir.empty() && ::chdir(working_dir.c_str()) != 0) ::_exit(127);
        ::execv(raw[0], raw.data());
        ::_exit(127);
    }
    return pid;
}

/// \brief Waits for a child started by StartProcess; its DecodeWaitStatus.
inline int WaitProcess(pid_t pid) {
    int raw = 0;
    while (::waitpid(pid, &raw, 0) < 0)
        if (errno != EINTR) return -1;
    return DecodeWaitStatus(raw);
}

}  // namespace sssval::test
