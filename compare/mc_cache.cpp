// The Monte Carlo result cache; see mc_cache.h.
#include "compare/mc_cache.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "compare/atomic_file.h"
#include "core/fresnel.h"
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

McTotal Total(const mc::Estimate& e) {
    return {e.mean, e.std_error};
}

// The total of the light that scattered at least once: no model describes the unscattered
// part (for a slab, the ballistic beam reflected at the bottom or transmitted, at r = 0),
// just as none describes the specular reflection. The standard errors are combined as if the
// two were independent (an approximation: their per-photon covariance is not recorded).
McTotal Scattered(const mc::Estimate& all, const mc::Estimate& unscattered) {
    return {all.mean - unscattered.mean, std::hypot(all.std_error, unscattered.std_error)};
}

// 1 - F_r at the first surface for the source's incidence angle: exact, where the MC's
// R_specular is an estimate in the random-boundary mode.
double EntryTransmittance(const mc::SimulationConfig& simulation) {
    const double n_ratio = simulation.stack.n_above / simulation.stack.layers.front().n;
    return 1.0 - FresnelReflectance(std::cos(simulation.source.polar_angle), n_ratio);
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

McTallies McTalliesFromResult(const McResultFile& result, bool from_cache) {
    McTallies t;
    auto bins = [](const std::vector<McRadialBin>& in, std::vector<McBin>& total,
                   std::vector<McBin>& single, std::vector<McBin>& multiple) {
        for (const McRadialBin& b : in) {
            total.push_back({b.r_lo, b.r_hi, b.total.mean, b.total.std_error});
            single.push_back({b.r_lo, b.r_hi, b.single.mean, b.single.std_error});
            multiple.push_back({b.r_lo, b.r_hi, b.multiple.mean, b.multiple.std_error});
        }
    };
    bins(result.rd_bins, t.rd, t.rd_single, t.rd_multiple);
    bins(result.tt_bins, t.tt, t.tt_single, t.tt_multiple);
    t.rd_total = Scattered(result.rd, result.rd_unscattered);
    t.rd_single_total = Total(result.rd_single);
    t.rd_multiple_total = Total(result.rd_multiple);
    t.tt_total = Scattered(result.tt, result.tt_unscattered);
    t.tt_single_total = Total(result.tt_single);
    t.tt_multiple_total = Total(result.tt_multiple);
    t.entry_transmittance = EntryTransmittance(result.config.simulation);
    t.photons = result.photons;
    t.seed = result.seed;
    t.wall_seconds = result.wall_seconds;
    t.config = nlohmann::json::parse(McConfigToJson(result.config).dump());
    const nlohmann::json& s = result.summary;
    t.version = (s.contains("version") && s["version"].is_string() ? s["version"].get<std::string>()
                                                                   : std::string("?")) +
                " (git " +
                (s.contains("git") && s["git"].is_string() ? s["git"].get<std::string>()
                                                           : std::string("?")) +
                ")";
    t.source = result.dir;
    t.from_cache = from_cache;
    return t;
}

}  // namespace sssval
