// Monte Carlo references for gates, sweeps and benchmarks; see mc_reference.h.
#include "compare/mc_reference.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>

#include "compare/mc_tallies.h"
#include "compare/report.h"
#include "mc/run/cache.h"

namespace sssval {

McConfig MakeReferenceConfig(const OpticalParams& medium, const McReferenceSettings& settings) {
    medium.Validate();
    if (!(settings.r_max_mfp > 0) || settings.bins < 2)
        throw std::invalid_argument("MC reference: r_max_mfp must be > 0 and bins >= 2");
    if (settings.log_bins && !(settings.r_min_mfp > 0 && settings.r_min_mfp < settings.r_max_mfp))
        throw std::invalid_argument("MC reference: r_min_mfp must be in (0, r_max_mfp)");
    const double mfp = medium.MeanFreePath();
    McConfig config;
    SetSingleMedium(medium, config.simulation);
    config.simulation.tallies.radial.r_max = settings.r_max_mfp * mfp;
    config.simulation.tallies.radial.bins = settings.bins;
    config.simulation.tallies.radial.log_spacing = settings.log_bins;
    if (settings.log_bins) config.simulation.tallies.radial.r_min = settings.r_min_mfp * mfp;
    config.simulation.seed = settings.seed;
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

McReferenceProvider CachedMcReferences(const McReferenceControl& control) {
    return [control](const OpticalParams& medium, const McReferenceSettings& settings,
                     const std::string& label) {
        namespace fs = std::filesystem;
        const McConfig config = MakeReferenceConfig(medium, settings);
        McRunControl run;
        run.threads = control.threads;
        run.progress = control.progress;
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
