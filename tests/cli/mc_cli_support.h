#pragma once
// Helpers for the `sssval mc` end-to-end tests (test_cli_mc*.cpp): run the built CLI
// (SSSVAL_CLI) with captured output, scratch directories, file comparison.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/process.h"

namespace sssval::test {

namespace fs = std::filesystem;

struct CliResult {
    int status = -1;  ///< exit status, or 128 + signal when killed by one
    std::string out, err;
};

inline std::string ReadText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

inline void WriteText(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

/// A fresh scratch directory per test case, removed afterwards.
struct Scratch {
    fs::path dir;
    Scratch() {
        static int counter = 0;
        dir = fs::temp_directory_path() /
              ("sssval-test-mc-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~Scratch() { fs::remove_all(dir); }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
    std::string operator/(const std::string& name) const { return (dir / name).string(); }
};

/// Starts `sssval mc ARGS...` with stdout/stderr redirected to files in scratch; returns the pid.
inline pid_t StartMc(const Scratch& scratch, const std::vector<std::string>& args) {
    const std::string out = scratch / "stdout.txt", err = scratch / "stderr.txt";
    std::vector<std::string> argv_storage = {SSSVAL_CLI, "mc"};
    argv_storage.insert(argv_storage.end(), args.begin(), args.end());
    return StartProcess(argv_storage, out, err);
}

inline CliResult WaitMc(const Scratch& scratch, pid_t pid) {
    CliResult r;
    r.status = WaitProcess(pid);
    r.out = ReadText(scratch / "stdout.txt");
    r.err = ReadText(scratch / "stderr.txt");
    return r;
}

/// Runs `sssval mc ARGS...` to completion.
inline CliResult RunMc(const Scratch& scratch, const std::vector<std::string>& args) {
    return WaitMc(scratch, StartMc(scratch, args));
}

/// Waits up to timeout for a file to appear.
inline bool WaitForFile(const fs::path& path, std::chrono::duration<double> timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        if (fs::exists(path)) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return fs::exists(path);
}

/// The text without lines containing `key` (e.g. "\"wall_seconds\"").
inline std::string WithoutLinesContaining(const std::string& text, const std::string& key) {
    std::istringstream in(text);
    std::string line, out;
    while (std::getline(in, line))
        if (line.find(key) == std::string::npos) out += line + '\n';
    return out;
}

inline int CountLines(const std::string& text) {
    int n = 0;
    for (char c : text) n += c == '\n';
    if (!text.empty() && text.back() != '\n') ++n;
    return n;
}

}  // namespace sssval::test
