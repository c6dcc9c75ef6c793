// The Monte Carlo result cache; see cache.h.
#include "mc/run/cache.h"

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "core/atomic_file.h"
#include "sssval/version.h"

namespace sssval {
namespace {

namespace fs = std::filesystem;

constexpr const char* kKeyFile = "cache_key.json";

// FNV-1a, 64 bits (offset basis 14695981039346656037, prime 1099511628211).
std::uint64_t Fnv1a64(const std::string& text) {
    std::uint64_t hash = 14695981039346656037ull;
    for (unsigned char c : text) {
        hash ^= c;
        hash *= 1099511628211ull;
    }
    return hash;
}

std::string ReadText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return {};
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// A sibling of dir no other process or thread uses: dir.tmp.<pid>.<n>.
fs::path TemporarySibling(const fs::path& dir) {
    static std::atomic<unsigned> counter{0};
    return fs::path(dir.string() + ".tmp." + std::to_string(getpid()) + "." +
                    std::to_string(counter++));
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
    const fs::path tmp = TemporarySibling(dir);
    std::error_code error;
    fs::create_directories(tmp, error);
    if (error) throw std::runtime_error("cannot create '" + tmp.string() + "': " + error.message());
    try {
        WriteMcOutputs(tmp.string(), outcome.record);
        if (key_text) WriteFileAtomically((tmp / kKeyFile).string(), *key_text);
        if (fs::exists(dir)) fs::remove_all(dir);
        fs::rename(tmp, dir);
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
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx",
                  static_cast<unsigned long long>(Fnv1a64(McCacheKeyText(config))));
    return hex;
}

McResultFile RunMcIntoDir(const McConfig& config, const std::string& dir,
                          const McRunControl& control) {
    return RunInto(config, dir, control, nullptr);
}

std::optional<CachedMcResult> LookUpMc(const McConfig& config, const std::string& cache_dir) {
    const fs::path entry = fs::path(cache_dir) / McCacheKey(config);
    if (ReadText(entry / kKeyFile) != McCacheKeyText(config)) return std::nullopt;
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
