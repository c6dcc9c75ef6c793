// Monte Carlo references for gates, sweeps and benchmarks; see mc_reference.h.
#include "compare/mc_reference.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "compare/mc_tallies.h"
#include "compare/report.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "mc/run/cache.h"

namespace sssval {

McConfig MakeReferenceConfig(const OpticalParams& medium, const McReferenceSettings& settings) {
    medium.Validate();
    if (!(settings.r_max_mfp > 0) || settings.bins < 2)
        throw BadInput("MC reference: r_max_mfp must be > 0 and bins >= 2");
    if (settings.log_bins && !(settings.r_min_mfp > 0 && settings.r_min_mfp < settings.r_max_mfp))
        throw BadInput("MC reference: r_min_mfp must be in (0, r_max_mfp)");
    const double mfp = medium.MeanFreePath();
    McConfig config;
    SetSingleMedium(medium, config.simulation);
    config.simulation.tallies.radial.r_max = settings.r_max_mfp * mfp;
    config.simulation.tallies.radial.bins = settings.bins;
    config.simulation.tallies.radial.log_spacing = settings.log_bins;
    if (settings.log_bins) config.simulation.tallies.radial.r_min = settings.r_min_mfp * mfp;
    config.simulation.seed = settings.seed;
    if (!(settings.incidence_angle >= 0 && settings.incidence_angle < 0.5 * std::numbers::pi))
        throw BadInput("MC reference: incidence angle must be in [0, 90) degrees");
    config.simulation.source.polar_angle = settings.incidence_angle;
    if (settings.xy_bins > 0) {
        if (!(settings.xy_half_width_mfp > 0) || std::isinf(settings.xy_half_width_mfp))
            throw BadInput("MC reference: xy_half_width_mfp must be finite and > 0");
        config.simulation.tallies.xy_bins = settings.xy_bins;
        config.simulation.tallies.xy_half_width = settings.xy_half_width_mfp * mfp;
        config.simulation.tallies.xy_multiple = true;
    }
    if (settings.target_rel_error) {
        config.stop.target_rel_error = settings.target_rel_error;
        config.stop.r_range_lo = settings.target_range_mfp.min * mfp;
        config.stop.r_range_hi = settings.target_range_mfp.max * mfp;
        config.photons = settings.max_photons;  // with a target: the most to simulate
    } else {
        config.photons = settings.photons;
    }
    ValidateMcConfig(config);
    return config;
}

namespace {

namespace fs = std::filesystem;

// A fresh temporary directory, removed with this object.
struct TemporaryDir {
    fs::path dir;
    TemporaryDir() {
        static std::atomic<unsigned> counter{0};
        dir = fs::temp_directory_path() /
              ("sssval_mc_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    }
    ~TemporaryDir() {
        std::error_code ignored;
        fs::remove_all(dir, ignored);
    }
    TemporaryDir(const TemporaryDir&) = delete;
    TemporaryDir& operator=(const TemporaryDir&) = delete;
};

// A result directory's files packed into one byte string ("name\0size\0bytes" per file), and
// unpacked into another directory.
std::string PackFiles(const std::string& dir) {
    std::string packed;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
        if (!entry.is_regular_file()) continue;
        std::ifstream in(entry.path(), std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        const std::string bytes = text.str();
        packed += entry.path().filename().string() + '\0' + std::to_string(bytes.size()) + '\0';
        packed += bytes;
    }
    return packed;
}

void UnpackFiles(const std::string& packed, const fs::path& dir) {
    fs::create_directories(dir);
    std::size_t at = 0;
    while (at < packed.size()) {
        const std::size_t name_end = packed.find('\0', at);
        const std::size_t size_end = packed.find('\0', name_end + 1);
        if (name_end == std::string::npos || size_end == std::string::npos)
            throw std::runtime_error("MC reference: malformed result sent by rank 0");
        const std::string name = packed.substr(at, name_end - at);
        const std::size_t size = std::stoull(packed.substr(name_end + 1, size_end - name_end - 1));
        WriteFileAtomically((dir / name).string(), packed.substr(size_end + 1, size));
        at = size_end + 1 + size;
    }
}

// A reference over several processes (McReferenceControl::processes): rank 0 looks the
// configuration up once and tells the others. A hit is sent as rank 0's files; a miss runs on
// every process together (the run is bitwise that of one process), rank 0 storing it in the
// cache, the others reading their identical outputs from a temporary directory.
McTallies DistributedReference(const McConfig& config, const McReferenceControl& control,
                               const McRunControl& run, const std::string& label) {
    const ProcessGroup& group = *control.processes;
    const std::string cache_dir =
        control.cache_dir.empty() ? kDefaultMcCacheDir : control.cache_dir;
    std::optional<CachedMcResult> hit;
    if (group.IsRoot() && control.use_cache) hit = LookUpMc(config, cache_dir);
    std::array<std::uint64_t, 1> found = {hit ? 1u : 0u};
    group.Max(found);
    const TemporaryDir mine;
    if (found[0] != 0) {
        std::string packed = group.IsRoot() ? PackFiles(hit->dir) : std::string();
        group.Broadcast(packed);
        if (group.IsRoot()) return McTalliesFromResult(hit->result, true);
        UnpackFiles(packed, mine.dir);
        return McTalliesFromResult(LoadMcResult(mine.dir.string()), true);
    }
    if (group.IsRoot() && control.use_cache)
        return McTalliesFromResult(RunIntoMcCache(config, cache_dir, run).result, false);
    if (group.IsRoot() && !control.fresh_dir.empty()) {
        fs::create_directories(control.fresh_dir);
        const std::string dir = (fs::path(control.fresh_dir) / ("mc_" + Slug(label))).string();
        return McTalliesFromResult(RunMcIntoDir(config, dir, run), false);
    }
    McTallies tallies = McTalliesFromResult(RunMcIntoDir(config, mine.dir.string(), run), false);
    tallies.source = "(not cached)";
    return tallies;
}

}  // namespace

McReferenceProvider CachedMcReferences(const McReferenceControl& control) {
    return [control](const OpticalParams& medium, const McReferenceSettings& settings,
                     const std::string& label) {
        const McConfig config = MakeReferenceConfig(medium, settings);
        McRunControl run;
        run.threads = control.threads;
        run.progress = control.progress;
        run.processes = control.processes;
        if (control.processes != nullptr && control.processes->Size() > 1) {
            // A failure on one process (a file it cannot write) must not leave the others
            // waiting in the next reference's collectives: all agree, then all end.
            std::optional<McTallies> tallies;
            std::exception_ptr error;
            try {
                tallies = DistributedReference(config, control, run, label);
            } catch (const OtherRankFailed&) {
                throw;
            } catch (const RankFailure&) {
                throw;
            } catch (...) {
                error = std::current_exception();
            }
            AgreeOnFailure(*control.processes, error, 1);
            return std::move(*tallies);
        }
        if (control.use_cache) {
            const CachedMcResult cached = RunOrLoadMc(
                config, control.cache_dir.empty() ? kDefaultMcCacheDir : control.cache_dir, run);
            return McTalliesFromResult(cached.result, cached.hit);
        }
        if (!control.fresh_dir.empty()) {
            fs::create_directories(control.fresh_dir);
            const std::string dir = (fs::path(control.fresh_dir) / ("mc_" + Slug(label))).string();
            return McTalliesFromResult(RunMcIntoDir(config, dir, run), false);
        }
        static std::atomic<unsigned> counter{0};
        const fs::path dir =
            fs::temp_directory_path() /
            ("sssval_mc_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        struct Cleanup {
            fs::path dir;
            ~Cleanup() {
                std::error_code ignored;
                fs::remove_all(dir, ignored);
            }
        } cleanup{dir};
        McTallies tallies = McTalliesFromResult(RunMcIntoDir(config, dir.string(), run), false);
        tallies.source = "(not cached)";
        return tallies;
    };
}

}  // namespace sssval
