// The Monte Carlo result cache; see cache.h.
#include "mc/run/cache.h"

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "core/atomic_file.h"
#include "core/bounded_read.h"
#include "core/fnv1a.h"
#include "sssval/version.h"

namespace sssval {
namespace {

namespace fs = std::filesystem;

constexpr const char* kKeyFile = "cache_key.json";

// The key text of an entry, or "" when it cannot be read (a miss).
std::string ReadKeyText(const fs::path& path) {
    try {
        return ReadFileBounded(path.string(), 16 * kMiB, "cache key");
    } catch (const std::invalid_argument&) {
        return {};
    }
}

// A sibling of dir no other process or thread uses: dir.<tag>.<pid>.<n>.
fs::path UniqueSibling(const fs::path& dir, const char* tag) {
    static std::atomic<unsigned> counter{0};
    return fs::path(dir.string() + "." + tag + "." + std::to_string(getpid()) + "." +
                    std::to_string(counter++));
}

bool IsCompleteEntry(const fs::path& dir, const std::string* key_text) {
    if (key_text && ReadKeyText(dir / kKeyFile) != *key_text) return false;
    try {
        return !LoadMcResult(dir.string()).partial;
    } catch (const std::invalid_argument&) {
        return false;
    }
}

// Publishes the complete directory tmp as dir (issue 14, point 8). rename(2) of a directory
// is atomic and fails when dir exists and is not empty, so two processes filling one entry
// never see a half-moved one: the loser finds the winner's complete entry and discards its
// own copy. A published entry is never removed in place (a reader may be inside it): a
// damaged one is first renamed aside, atomically, and removed from there.
void Publish(const fs::path& tmp, const fs::path& dir, const std::string* key_text) {
    for (int attempt = 0; attempt < 8; ++attempt) {
        std::error_code error;
        fs::rename(tmp, dir, error);
        if (!error) return;
        if (error != std::errc::directory_not_empty && error != std::errc::file_exists)
            throw std::runtime_error("cannot rename '" + tmp.string() + "': " + error.message());
        if (key_text && IsCompleteEntry(dir, key_text)) {
            fs::remove_all(tmp, error);  // another process published the same result first
            return;
        }
        const fs::path aside = UniqueSibling(dir, "stale");
        fs::rename(dir, aside, error);  // may fail if another process moved it first: retry
        if (!error) fs::remove_all(aside, error);
    }
    throw std::runtime_error("cannot publish '" + dir.string() +
                             "': other processes keep replacing it");
}

// Runs config and moves its outputs (and key_text as cache_key.json, when given) into dir.
McResultFile RunInto(const McConfig& config, const fs::path& dir, const McRunControl& control,
                     const std::string* key_text) {
    ValidateMcConfig(config);
    McRunControl quiet_checkpoints = control;
    quiet_checkpoints.checkpoint_path.clear();  // a cached run is short and never resumed
    const McRunOutcome outcome = RunMc(config, McRunState{}, quiet_checkpoints);
    if (outcome.signal != 0 || outcome.record.stop_reason == McStopReason::kInterrupted)
        throw std::runtime_error("Monte Carlo run interrupted (signal " +
                                 std::to_string(outcome.signal) + "); nothing was written");
    const fs::path tmp = UniqueSibling(dir, "tmp");
    std::error_code error;
    fs::create_directories(tmp, error);
    if (error) throw std::runtime_error("cannot create '" + tmp.string() + "': " + error.message());
    try {
        WriteMcOutputs(tmp.string(), outcome.record);
        if (key_text) WriteFileAtomically((tmp / kKeyFile).string(), *key_text);
        Publish(tmp, dir, key_text);
    } catch (const std::exception& e) {
        fs::remove_all(tmp, error);
        throw std::runtime_error("cannot store the Monte Carlo result in '" + dir.string() +
                                 "': " + e.what());
    }
    return LoadMcResult(dir.string());
}

}  // namespace

std::string McCacheKeyText(const McConfig& config) {
    nlohmann::ordered_json key;
    key["config"] = McConfigToJson(config);
    key["version"] = kVersion;
    key["git"] = kGitRevision;
    key["mc_sources"] = kMcSourceHash;
    return key.dump(2) + "\n";
}

std::string McCacheKey(const McConfig& config) {
    return Fnv1a64Hex(McCacheKeyText(config));
}

McResultFile RunMcIntoDir(const McConfig& config, const std::string& dir,
                          const McRunControl& control) {
    return RunInto(config, dir, control, nullptr);
}

std::optional<CachedMcResult> LookUpMc(const McConfig& config, const std::string& cache_dir) {
    const fs::path entry = fs::path(cache_dir) / McCacheKey(config);
    if (ReadKeyText(entry / kKeyFile) != McCacheKeyText(config)) return std::nullopt;
    try {
        CachedMcResult out{LoadMcResult(entry.string()), true, entry.string()};
        if (!out.result.partial) return out;
    } catch (const std::invalid_argument&) {
        // A damaged entry (e.g. edited by hand) is a miss: it is run again and replaced.
    }
    return std::nullopt;
}

CachedMcResult RunOrLoadMc(const McConfig& config, const std::string& cache_dir,
                           const McRunControl& control) {
    if (config.stop.time_limit_seconds)
        throw std::invalid_argument(
            "a run cut by a time limit depends on timing and cannot be cached");
    if (std::optional<CachedMcResult> hit = LookUpMc(config, cache_dir)) return std::move(*hit);
    return RunIntoMcCache(config, cache_dir, control);
}

CachedMcResult RunIntoMcCache(const McConfig& config, const std::string& cache_dir,
                              const McRunControl& control) {
    if (config.stop.time_limit_seconds)
        throw std::invalid_argument(
            "a run cut by a time limit depends on timing and cannot be cached");
    std::error_code error;
    fs::create_directories(cache_dir, error);
    if (error)
        throw std::runtime_error("cannot create the cache directory '" + cache_dir +
                                 "': " + error.message());
    const std::string key_text = McCacheKeyText(config);
    const fs::path entry = fs::path(cache_dir) / McCacheKey(config);
    return {RunInto(config, entry, control, &key_text), false, entry.string()};
}

}  // namespace sssval
