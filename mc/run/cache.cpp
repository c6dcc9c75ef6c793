// The Monte Carlo result cache; see cache.h.
#include "mc/run/cache.h"

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "core/atomic_file.h"
#include "core/cache_entry.h"
#include "core/errors.h"
#include "core/fnv1a.h"
#include "core/results_version.h"

namespace sssval {
namespace {

namespace fs = std::filesystem;

constexpr const char* kKeyFile = "cache_key.json";

bool IsCompleteEntry(const fs::path& dir, const std::string* key_text) {
    if (key_text && ReadEntryKey(dir / kKeyFile) != *key_text) return false;
    try {
        return !LoadMcResult(dir.string()).partial;
    } catch (const BadInput&) {
        return false;
    }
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
    // Without a key (RunMcIntoDir) an existing directory is always replaced.
    EntryIsComplete complete;
    if (key_text)
        complete = [key_text](const fs::path& entry) { return IsCompleteEntry(entry, key_text); };
    StoreEntry(
        dir, "Monte Carlo result",
        [&](const fs::path& tmp) {
            WriteMcOutputs(tmp.string(), outcome.record);
            if (key_text) WriteFileAtomically((tmp / kKeyFile).string(), *key_text);
        },
        complete);
    return LoadMcResult(dir.string());
}

}  // namespace

std::string McCacheKeyText(const McConfig& config) {
    nlohmann::ordered_json key;
    key["config"] = McConfigToJson(config);
    key["mc_results_version"] = kMcResultsVersion;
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
    if (ReadEntryKey(entry / kKeyFile) != McCacheKeyText(config)) return std::nullopt;
    try {
        CachedMcResult out{LoadMcResult(entry.string()), true, entry.string()};
        if (!out.result.partial) return out;
    } catch (const BadInput&) {
        // A damaged entry (e.g. edited by hand) is a miss: it is run again and replaced.
    }
    return std::nullopt;
}

CachedMcResult RunOrLoadMc(const McConfig& config, const std::string& cache_dir,
                           const McRunControl& control) {
    if (config.stop.time_limit_seconds)
        throw BadInput("a run cut by a time limit depends on timing and cannot be cached");
    if (std::optional<CachedMcResult> hit = LookUpMc(config, cache_dir)) return std::move(*hit);
    return RunIntoMcCache(config, cache_dir, control);
}

CachedMcResult RunIntoMcCache(const McConfig& config, const std::string& cache_dir,
                              const McRunControl& control) {
    if (config.stop.time_limit_seconds)
        throw BadInput("a run cut by a time limit depends on timing and cannot be cached");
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
