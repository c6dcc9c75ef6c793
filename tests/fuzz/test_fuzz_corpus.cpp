// Every fuzz corpus file through its target (fuzz/fuzz_target.h): the seeds, and every input
// that once crashed a parser (issue 14, point 9), stay answered by a result or one
// std::invalid_argument. Under `make test-sanitize` this runs with ASan and UBSan as well.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "fuzz/fuzz_target.h"

namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace

TEST_CASE("every fuzz target has a seed corpus and survives every file in it", "[fuzz]") {
    const fs::path corpus = fs::path(SSSVAL_SOURCE_DIR) / "fuzz" / "corpus";
    const auto& targets = sssval::fuzz::Targets();
    std::set<std::string> names;
    for (const auto& t : targets) names.insert(t.name);
    // The parsers of issue 14: every reader of a file we did not write this run.
    for (const char* name :
         {"checkpoint", "gate_spec", "mc_config", "mc_result", "scene", "obj", "exr",
          "render_checkpoint", "mci", "mco", "mc_xy_map", "profile_table", "ply", "stl"})
        CHECK(names.count(name) == 1);
    for (const auto& target : targets) {
        const fs::path dir = corpus / target.name;
        REQUIRE(fs::is_directory(dir));
        int files = 0, accepted = 0;
        for (const auto& entry : fs::directory_iterator(dir)) {
            if (!entry.is_regular_file()) continue;
            INFO(target.name << ": " << entry.path().string());
            bool ok = false;
            CHECK_NOTHROW(ok = sssval::fuzz::RunOne(target, ReadBytes(entry.path())));
            ++files;
            accepted += ok;
        }
        INFO(target.name);
        CHECK(files >= 2);
        // Every corpus holds at least one valid input, so the parser's whole path is exercised.
        CHECK(accepted >= 1);
    }
}
