#pragma once
// Running the built `sssval` (SSSVAL_CLI) from the gate, sweep and bench tests: argv without
// a shell, stdout and stderr captured, a scratch directory per test case.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sssval::test {

struct SssvalRun {
    int status = -1;  ///< exit status, or 128 + signal
    std::string out, err;
};

inline std::string ReadWhole(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

/// A fresh directory per test case, removed afterwards.
struct ScratchDir {
    std::filesystem::path dir;
    explicit ScratchDir(const std::string& tag) {
        static int counter = 0;
        dir = std::filesystem::temp_directory_path() /
              ("sssval-test-" + tag + "-" + std::to_string(::getpid()) + "-" +
               std::to_string(counter++));
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
    }
    ~ScratchDir() {
        std::error_code ignored;
        std::filesystem::remove_all(dir, ignored);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    std::string operator/(const std::string& name) const { return (dir / name).string(); }
};

/// Runs `sssval ARGS...` to completion in the scratch directory.
inline SssvalRun RunSssval(const ScratchDir& scratch, const std::vector<std::string>& args) {
    const std::string out = scratch / "stdout.txt", err = scratch / "stderr.txt";
    std::vector<std::string> storage = {SSSVAL_CLI};
    storage.insert(storage.end(), args.begin(), args.end());
    const pid_t pid = ::fork();
    if (pid == 0) {
        std::vector<char*> argv;
        for (std::string& a : storage) argv.push_back(a.data());
        argv.push_back(nullptr);
        if (::chdir(scratch.dir.c_str()) != 0 || !std::freopen(out.c_str(), "w", stdout) ||
            !std::freopen(err.c_str(), "w", stderr))
            ::_exit(127);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    int raw = 0;
    ::waitpid(pid, &raw, 0);
    SssvalRun r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : WIFSIGNALED(raw) ? 128 + WTERMSIG(raw) : -1;
    r.out = ReadWhole(out);
    r.err = ReadWhole(err);
    return r;
}

inline int LineCount(const std::string& text) {
    int n = 0;
    for (char c : text) n += c == '\n';
    if (!text.empty() && text.back() != '\n') ++n;
    return n;
}

}  // namespace sssval::test
