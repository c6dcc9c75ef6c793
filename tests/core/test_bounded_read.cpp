// Bounded readers (issue 14, point 2): every input file we did not write this run is read
// through ReadFileBounded and, for JSON, with a nesting-depth limit checked before parsing.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "core/bounded_read.h"
#include "core/json_locate.h"

namespace {

namespace fs = std::filesystem;

struct TempDir {
    fs::path dir =
        fs::temp_directory_path() / ("sssval-test-bounded-" + std::to_string(::getpid()));
    TempDir() { fs::create_directories(dir); }
    ~TempDir() { fs::remove_all(dir); }
    std::string Write(const std::string& name, const std::string& text) const {
        const fs::path path = dir / name;
        std::ofstream(path, std::ios::binary) << text;
        return path.string();
    }
};

std::string MessageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "(no exception)";
}

}  // namespace

TEST_CASE("ReadFileBounded reads a regular file within its limit", "[core]") {
    const TempDir t;
    const std::string path = t.Write("a.json", "{\"x\": 1}\n");
    CHECK(sssval::ReadFileBounded(path, 9, "test") == "{\"x\": 1}\n");
}

TEST_CASE("ReadFileBounded refuses a file over the size limit, naming the limit", "[core]") {
    const TempDir t;
    const std::string path = t.Write("big.json", std::string(1000, ' '));
    const std::string message = MessageOf([&] { sssval::ReadFileBounded(path, 999, "MC config"); });
    CHECK_THAT(message, Catch::StartsWith(path + ": 1000 bytes exceeds the size limit of 999 "
                                                 "bytes for a MC config file"));
}

TEST_CASE("ReadFileBounded refuses devices, directories and FIFOs without reading", "[core]") {
    // /dev/zero would be read without end by a plain ifstream (issue 14).
    CHECK_THAT(MessageOf([] { sssval::ReadFileBounded("/dev/zero", 1000, "MC config"); }),
               Catch::Contains("/dev/zero: not a regular file") &&
                   Catch::Contains("cannot be a MC config file"));
    const TempDir t;
    CHECK_THAT(MessageOf([&] { sssval::ReadFileBounded(t.dir.string(), 1000, "checkpoint"); }),
               Catch::Contains("is a directory, not a checkpoint file"));
    const std::string fifo = (t.dir / "fifo").string();
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    // Opening a FIFO for reading would block until a writer comes; this must return at once.
    CHECK_THAT(MessageOf([&] { sssval::ReadFileBounded(fifo, 1000, "gate spec"); }),
               Catch::Contains("not a regular file"));
    CHECK_THAT(MessageOf([&] { sssval::ReadFileBounded((t.dir / "missing").string(), 10, "x"); }),
               Catch::Contains("cannot read the file (No such file or directory)"));
}

TEST_CASE("JSON nested beyond the depth limit is refused before parsing", "[core]") {
    // 10^4 levels overflowed the stack in a recursive copy (issue 14); the pre-scan is linear.
    const std::string deep = std::string(10000, '[') + std::string(10000, ']');
    const std::string message = MessageOf([&] { sssval::JsonDocument::Parse(deep, "deep.json"); });
    CHECK(message == "deep.json:1: nesting deeper than 64 levels (the nesting-depth limit)");
    // Brackets inside strings do not count; exactly the limit is accepted.
    const std::string at_limit = std::string(63, '[') + "\"[[[[{{{{\"" + std::string(63, ']');
    CHECK_NOTHROW(sssval::JsonDocument::Parse(at_limit, "ok.json"));
    const std::string over = std::string(65, '{');
    CHECK_THAT(MessageOf([&] { sssval::CheckJsonDepth(over, "o.json", 64); }),
               Catch::Contains("nesting-depth limit"));
    CHECK_NOTHROW(sssval::CheckJsonDepth(std::string(64, '{'), "o.json", 64));
    // A file through Load gets both limits.
    const TempDir t;
    const std::string path = t.Write("deep.json", deep);
    CHECK_THAT(MessageOf([&] { sssval::JsonDocument::Load(path); }),
               Catch::Contains("nesting-depth limit"));
    CHECK_THAT(MessageOf([&] {
                   sssval::JsonDocument::Load(path, {100, 64, "gate spec"});
               }),
               Catch::Contains("size limit of 100 bytes for a gate spec file"));
}

TEST_CASE("EscapeForMessage escapes control bytes and invalid UTF-8 only", "[core]") {
    using sssval::EscapeForMessage;
    CHECK(EscapeForMessage("plain ascii: 1.5 mm") == "plain ascii: 1.5 mm");
    CHECK(EscapeForMessage("\xc2\xb5m and \xce\xbc_a") == "\xc2\xb5m and \xce\xbc_a");  // µ, μ
    CHECK(EscapeForMessage("\x1b[31mred") == "\\x1b[31mred");  // a terminal escape
    CHECK(EscapeForMessage("bad \xff\xfe end") == "bad \\xff\\xfe end");
    CHECK(EscapeForMessage("\xc0\xaf") == "\\xc0\\xaf");           // overlong '/'
    CHECK(EscapeForMessage("\xed\xa0\x80") == "\\xed\\xa0\\x80");  // a surrogate
    CHECK(EscapeForMessage("cut \xe2\x82") == "cut \\xe2\\x82");   // truncated sequence
    CHECK(EscapeForMessage("\xc2\x9b") == "\\xc2\\x9b");           // C1 control (CSI)
    CHECK(EscapeForMessage("\xf0\x9f\x98\x80") == "\xf0\x9f\x98\x80");
    // Idempotent: escaping an escaped message changes nothing.
    CHECK(EscapeForMessage(EscapeForMessage("a\xff")) == "a\\xff");
}
