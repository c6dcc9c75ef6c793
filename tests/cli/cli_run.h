#pragma once
// Running the built `sssval` (SSSVAL_CLI) from the gate, sweep and bench tests: argv without
// a shell, stdout and stderr captured, a scratch directory per test case.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/process.h"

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
    SssvalRun r;
    r.status = WaitProcess(StartProcess(storage, out, err, scratch.dir.string()));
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
