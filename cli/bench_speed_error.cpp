// `sssval bench speed-error`: every model's cost per evaluation against its error versus the
// Monte Carlo on a declared set of media, and the Monte Carlo's error against photons and wall
// time (issue 4, section 3; the method is in compare/speed_error.h).
//
// Writes --out DIR/speed_error.json, pareto.png, mc_error_vs_photons.png and
// mc_error_vs_time.png, and prints the table. Timings are of this machine; they are
// benchmarks, never test assertions.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <thread>

#include "cli/medium_options.h"
#include "cli/model_list.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "cli/subcommands.h"
#include "cli/user_models.h"
#include "compare/junit.h"
#include "compare/model_selection.h"
#include "compare/speed_error.h"
#include "core/materials.h"
#include "mc/run/cache.h"
#include "sssval/version.h"

namespace sssval::cli {
namespace {

namespace fs = std::filesystem;

// The declared default media: skin (absorbing, alpha' 0.68-0.96) and marble (alpha' ~ 0.999),
// all three channels each, the two materials docs/formulas.md#104-dipole-profiles tabulates.
constexpr const char* kDefaultMaterials[] = {"skin1", "marble"};

struct SpeedErrorSettings {
    MediumOptions medium;
    std::string models = "all";
    std::string metric = "l1";
    std::string r_range = "0.1,20";
    std::string photons = "1000000", seed = "1";
    std::string mc_min_photons = "4096", mc_steps = "6", target_error = "0.01";
    std::string threads = "0";
    std::string cache_dir = kDefaultMcCacheDir;
    bool no_cache = false, no_plots = false, quiet = false;
    std::string out = "results/bench";
};

std::vector<StudyMedium> ResolveMedia(const SpeedErrorSettings& s) {
    std::vector<StudyMedium> media;
    if (s.medium.AnyGiven()) {
        for (const NamedMedium& m : s.medium.Resolve()) media.push_back({m.label, m.params});
        return media;
    }
    for (const char* name : kDefaultMaterials) {
        const MeasuredMaterial& material = FindMaterial(name);
        for (const Channel c : {Channel::kRed, Channel::kGreen, Channel::kBlue})
            media.push_back({std::string(name) + ":" + ToString(c), material.Params(c)});
    }
    return media;
}

int RunSpeedErrorCommand(const SpeedErrorSettings& s) {
    const std::vector<StudyMedium> media = ResolveMedia(s);
    SpeedErrorOptions options;
    if (s.models != "all") options.models = ParseModelList("--models", s.models);
    const std::vector<std::string> keys = ErrorTableMetricKeys();
    if (std::find(keys.begin(), keys.end(), s.metric) == keys.end()) {
        std::string list;
        for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
        throw UsageError(
            DescribeBadValue("--metric", s.metric, "unknown metric (known: " + list + ")"));
    }
    options.metric = s.metric;
    const std::vector<double> range = ParseNumberList("--r-range", s.r_range);
    if (range.size() != 2 || !(range[0] >= 0) || !(range[1] > range[0]))
        throw UsageError(DescribeBadValue("--r-range", s.r_range,
                                          "must be MIN,MAX in mean free paths, 0 <= MIN < MAX"));
    options.range_mfp = {range[0], range[1]};
    options.reference.photons = static_cast<std::uint64_t>(
        ParseInteger("--photons", s.photons, 1, static_cast<long long>(mc::kMaxPhotons - 1)));
    options.reference.seed = static_cast<std::uint64_t>(
        ParseInteger("--seed", s.seed, 0, std::numeric_limits<long long>::max() - 1));
    options.mc_min_photons = static_cast<std::uint64_t>(
        ParseInteger("--mc-min-photons", s.mc_min_photons, 1, 1LL << 40));
    options.mc_steps = static_cast<int>(ParseInteger("--mc-steps", s.mc_steps, 2, 20));
    options.target_error = ParseNumber("--target-error", s.target_error);
    if (!(options.target_error > 0 && options.target_error < 1))
        throw UsageError(DescribeBadValue("--target-error", s.target_error, "must be in (0, 1)"));
    options.threads = static_cast<int>(ParseInteger("--threads", s.threads, 0, 4096));
    if (s.cache_dir.empty())
        throw UsageError(DescribeBadValue("--cache-dir", s.cache_dir, "empty directory name"));
    std::error_code error;
    fs::create_directories(s.out, error);
    if (error || !fs::is_directory(s.out))
        throw UsageError(DescribeBadValue("--out", s.out, "cannot create the directory"));

    McReferenceControl control;
    control.threads = options.threads;
    control.cache_dir = s.cache_dir;
    control.use_cache = !s.no_cache;
    if (s.no_cache) control.fresh_dir = (fs::path(s.out) / "mc").string();
    control.progress = !s.quiet && isatty(STDERR_FILENO);
    auto progress = [&](const std::string& line) {
        if (!s.quiet) std::fprintf(stderr, "sssval bench speed-error: %s\n", line.c_str());
    };
    const SpeedErrorResult result =
        RunSpeedError(media, options, CachedMcReferences(control), progress);

    const nlohmann::json provenance = {
        {"program", "sssval bench speed-error"},
        {"version", kVersion},
        {"git", kGitRevision},
        {"date", IsoTimestampNow()},
        {"threads", options.threads},
        {"hardware_threads", std::thread::hardware_concurrency()},
        {"reference_photons", options.reference.photons},
        {"seed", options.reference.seed},
        {"note", "costs and wall times are of this machine; errors are deterministic"}};
    WriteFileAtomically("--out", (fs::path(s.out) / "speed_error.json").string(),
                        SpeedErrorJson(result, provenance).dump(2) + "\n");
    std::vector<std::string> plots;
    if (!s.no_plots) {
        try {
            plots = WriteSpeedErrorPlots(result, s.out);
        } catch (const std::runtime_error& e) {
            std::fprintf(stderr, "sssval bench speed-error: warning: no plots: %s\n", e.what());
        }
    }
    const std::string table = FormatSpeedErrorTable(result);
    std::fwrite(table.data(), 1, table.size(), stdout);
    std::printf("Wrote %s/speed_error.json", s.out.c_str());
    for (const std::string& p : plots) std::printf(", %s", p.c_str());
    std::printf("\n");
    if (std::fflush(stdout) != 0) throw std::runtime_error("cannot write to standard output");
    return 0;
}

}  // namespace

Action AddBenchSpeedErrorCommand(CLI::App& bench) {
    CLI::App* sub = bench.add_subcommand(
        "speed-error",
        "Cost per evaluation of every model against its error versus the Monte Carlo on a set of\n"
        "media (default: skin1 and marble, all channels), a Pareto plot, and the Monte Carlo's\n"
        "error against photons and wall time (1/sqrt(N) fit, photons for a target error).\n"
        "Example: sssval bench speed-error --material skin1 --photons 500000");
    auto s = std::make_shared<SpeedErrorSettings>();
    s->medium.AddTo(*sub);
    auto option = [&](const char* name, std::string& value, const char* help, const char* type) {
        sub->add_option(name, value, help)->capture_default_str()->type_name(type);
    };
    option("--models", s->models, "models, comma-separated, or all", "LIST");
    option("--metric", s->metric,
           "error metric (compare/metrics.h), e.g. l1, far_l1, total_rel_error", "NAME");
    option("--r-range", s->r_range, "radii of the metric, MIN,MAX in mean free paths 1/sigma_t'",
           "MIN,MAX");
    option("--photons", s->photons, "photons of each medium's reference Monte Carlo (cached)", "N");
    option("--seed", s->seed, "seed of the references (convergence runs use seed + 1)", "S");
    option("--mc-min-photons", s->mc_min_photons, "first Monte Carlo convergence run", "N");
    option("--mc-steps", s->mc_steps, "convergence runs, doubling the photons each time", "K");
    option("--target-error", s->target_error, "relative error to predict the photons for", "E");
    option("--threads", s->threads, "Monte Carlo threads, 0 = all cores", "T");
    option("--cache-dir", s->cache_dir, "Monte Carlo result cache", "DIR");
    sub->add_flag("--no-cache", s->no_cache, "always run the reference Monte Carlo");
    option("--out", s->out, "output directory (created)", "DIR");
    sub->add_flag("--no-plots", s->no_plots, "skip the PNG plots");
    sub->add_flag("--quiet", s->quiet, "no progress on stderr");
    return WithUserModels(*sub, [s] { return RunSpeedErrorCommand(*s); });
}

}  // namespace sssval::cli
