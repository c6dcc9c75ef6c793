// Concurrent use of one MC cache (issue 14, point 8): before the fix, two processes filling
// one entry raced (exists -> remove_all -> rename) and 2 of 60 trials failed with "cannot read
// the file" or "cannot rename: Directory not empty". Now the first rename publishes the entry
// and the others discard their copies; no process ever removes an entry another may read.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "tests/cli/mc_cli_support.h"

using namespace sssval::test;

namespace {

pid_t StartSssval(const std::string& dir, const std::vector<std::string>& args) {
    std::vector<std::string> storage = {SSSVAL_CLI};
    storage.insert(storage.end(), args.begin(), args.end());
    const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
    return StartProcess(storage, out, err);
}

}  // namespace

TEST_CASE("8 concurrent compare runs on one cache entry all succeed with identical results",
          "[cli][hostile]") {
    Scratch scratch;
    constexpr int kProcesses = 8;
    constexpr int kTrials = 6;  // 48 runs racing for 6 fresh entries
    for (int trial = 0; trial < kTrials; ++trial) {
        const std::string cache = scratch / ("cache" + std::to_string(trial));
        std::vector<pid_t> pids;
        std::vector<std::string> outs;
        for (int p = 0; p < kProcesses; ++p) {
            const std::string out =
                scratch / ("t" + std::to_string(trial) + "_" + std::to_string(p));
            fs::create_directories(out);
            outs.push_back(out);
            pids.push_back(StartSssval(
                out, {"compare", "--mua",      "0.05",         "--mus",     "2",  "--eta",
                      "1.3",     "--photons",  "4096",         "--bins",    "20", "--models",
                      "dipole",  "--no-plots", "--quiet",      "--threads", "1",  "--cache-dir",
                      cache,     "--out",      out + "/report"}));
        }
        for (int p = 0; p < kProcesses; ++p) {
            const int status = WaitProcess(pids[static_cast<std::size_t>(p)]);
            INFO("trial " << trial << " process " << p << ": "
                          << ReadText(outs[static_cast<std::size_t>(p)] + "/stderr.txt"));
            CHECK(status == 0);
        }
        // One entry (no temporaries or stale copies left), and every run reports the same
        // MC numbers: errors.csv without its timing column.
        int entries = 0;
        for (const auto& e : fs::directory_iterator(cache)) {
            INFO(e.path().string());
            CHECK(e.path().filename().string().find('.') == std::string::npos);
            ++entries;
        }
        CHECK(entries == 1);
        const std::string first =
            WithoutLinesContaining(ReadText(outs[0] + "/report/errors.csv"), "# ");
        CHECK_FALSE(first.empty());
        for (int p = 1; p < kProcesses; ++p)
            CHECK(WithoutLinesContaining(
                      ReadText(outs[static_cast<std::size_t>(p)] + "/report/errors.csv"), "# ") ==
                  first);
    }
}
