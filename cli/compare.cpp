// `sssval compare`: Monte Carlo ground truth against the diffusion models (issue 4, section 1).
//
// The MC reference is an existing result directory (--mc DIR, from `sssval mc`), an MCML
// output file (--mco FILE, compare/mc_tallies.h: McoReferenceFromFile), or it is run
// here for the media given by the medium options, through the MC cache (mc/run/cache.h)
// unless --no-cache. Each medium is compared against every report row (compare/pairing.h);
// the outputs go into --out DIR: report.md, errors.csv, summary.json and two PNG plots per
// medium (compare/report.h, compare/plots.h). The error table is printed on stdout.
//
// Everything is computed before the report files are written; each is written atomically.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "cli/medium_options.h"
#include "cli/model_auto.h"
#include "cli/model_list.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "cli/subcommands.h"
#include "cli/user_models.h"
#include "compare/comparison.h"
#include "compare/html_report.h"
#include "compare/mc_tallies.h"
#include "compare/oblique.h"
#include "compare/plots.h"
#include "compare/report.h"
#include "mc/run/cache.h"
#include "mc/run/config.h"

namespace sssval::cli {
namespace {

namespace fs = std::filesystem;

struct CompareSettings {
    CLI::App* command = nullptr;
    std::vector<std::string> mc_dirs;
    std::vector<std::string> mco_files;
    MediumOptions medium;
    std::string models = "all";
    std::string r_range = "0.1,20";
    std::string out = "results/compare";
    std::string photons = std::to_string(kDefaultMcPhotons);
    std::string seed = "1";
    std::string threads = "0";
    std::string bins = "100";
    std::string r_min_mfp = "0.01";
    std::string r_max_mfp = "25";
    bool linear_bins = false;
    std::string incidence_angle;  // degrees; empty = normal incidence without the map
    std::string xy_bins = "60";
    std::string xy_half_width_mfp = "6";
    std::string max_mc_rel_stderr = "0.1";
    bool no_cache = false;
    std::string cache_dir = kDefaultMcCacheDir;
    bool no_plots = false;
    std::string plot_size =
        std::to_string(PlotOptions{}.width) + "x" + std::to_string(PlotOptions{}.height);
    bool quiet = false;
    ModelAutoOptions model_auto;  // --models auto
};

// "WIDTHxHEIGHT" in pixels.
PlotOptions ResolvePlotSize(const std::string& text) {
    const size_t x = text.find('x');
    if (x == std::string::npos)
        throw UsageError(DescribeBadValue("--plot-size", text, "must be WIDTHxHEIGHT in pixels"));
    PlotOptions options;
    options.width = static_cast<int>(ParseInteger("--plot-size", text.substr(0, x), 200, 10000));
    options.height = static_cast<int>(ParseInteger("--plot-size", text.substr(x + 1), 150, 10000));
    return options;
}

RadialRange ResolveRange(const std::string& text) {
    const std::vector<double> v = ParseNumberList("--r-range", text);
    if (v.size() != 2 || !(v[0] >= 0) || !(v[1] > v[0]))
        throw UsageError(DescribeBadValue("--r-range", text,
                                          "must be MIN,MAX in mean free paths, 0 <= MIN < MAX"));
    return {v[0], v[1]};
}

// The MC run of one medium, from the options: a pencil beam, radial bins scaled with the
// medium's mean free path so every channel is resolved alike.
McConfig MakeMcConfig(const CompareSettings& s, const OpticalParams& medium) {
    McConfig config;
    SetSingleMedium(medium, config.simulation);
    config.photons = ParsePhotonCount("--photons", s.photons);
    config.simulation.seed = static_cast<std::uint64_t>(
        ParseInteger("--seed", s.seed, 0, std::numeric_limits<long long>::max()));
    const double mfp = medium.MeanFreePath();
    const double r_max = ParseNumber("--r-max-mfp", s.r_max_mfp);
    if (!(r_max > 0)) throw UsageError(DescribeBadValue("--r-max-mfp", s.r_max_mfp, "must be > 0"));
    mc::RadialBins& bins = config.simulation.tallies.radial;
    bins.bins = static_cast<int>(ParseInteger("--bins", s.bins, 2, 1000000));
    bins.r_max = r_max * mfp;
    bins.log_spacing = !s.linear_bins;
    if (bins.log_spacing) {
        const double r_min = ParseNumber("--r-min-mfp", s.r_min_mfp);
        if (!(r_min > 0 && r_min < r_max))
            throw UsageError(DescribeBadValue("--r-min-mfp", s.r_min_mfp,
                                              "must be in (0, --r-max-mfp) mean free paths"));
        bins.r_min = r_min * mfp;
    }
    // --incidence-angle: the beam tilts towards +x and the run keeps the Rd(x, y) maps (all the
    // light, and the multiply scattered part) the oblique comparison needs (compare/oblique.h),
    // their extent scaled with the mean free path.
    if (!s.incidence_angle.empty()) {
        const double deg = ParseNumber("--incidence-angle", s.incidence_angle);
        if (!(deg >= 0 && deg < 90))
            throw UsageError(DescribeBadValue("--incidence-angle", s.incidence_angle,
                                              "must be in [0, 90) degrees"));
        config.simulation.source.polar_angle = RadiansOf(deg);
        mc::TallyOptions& tallies = config.simulation.tallies;
        tallies.xy_bins = static_cast<int>(ParseInteger("--xy-bins", s.xy_bins, 2, 3000));
        const double half_width = ParseNumber("--xy-half-width-mfp", s.xy_half_width_mfp);
        if (!(half_width > 0 && std::isfinite(half_width)))
            throw UsageError(DescribeBadValue("--xy-half-width-mfp", s.xy_half_width_mfp,
                                              "must be > 0 (mean free paths)"));
        tallies.xy_half_width = half_width * mfp;
        // The multiply scattered map too: the rows of a multiple-scattering model are compared
        // with it, like for like (compare/oblique.h).
        tallies.xy_multiple = true;
    }
    return config;
}

// "sssval compare" and every option given, for provenance.
std::string CommandLine(const CLI::App& command) {
    std::string line = "sssval compare";
    for (const CLI::Option* option : command.get_options()) {
        if (option->count() == 0 || option->get_name() == "--help") continue;
        const std::string name = option->get_name(false, true);
        if (option->get_expected_min() == 0) {  // a flag
            line += " " + name;
            continue;
        }
        for (const std::string& value : option->results()) line += " " + name + " " + value;
    }
    return line;
}

struct Reference {
    std::string label;
    OpticalParams params;
    McTallies tallies;
    double theta_i = 0.0;       ///< the run's incidence angle (radians)
    std::optional<McXyMap> xy;  ///< the run's Rd(x, y) map, when it has one
};

// The map and angle of a result, for the oblique comparison.
void AddMap(Reference& ref, const McResultFile& result) {
    ref.theta_i = result.config.simulation.source.polar_angle;
    if (result.config.simulation.tallies.xy_bins > 0) ref.xy = LoadMcXyMap(result);
}

std::vector<Reference> LoadReferences(const CompareSettings& s) {
    std::vector<Reference> refs;
    for (const std::string& dir : s.mc_dirs) {
        const McResultFile result = LoadMcResult(dir);
        if (!result.medium)
            throw UsageError(DescribeBadValue(
                "--mc", dir, "a layer stack; compare needs one homogeneous layer"));
        if (result.partial)
            throw UsageError(
                DescribeBadValue("--mc", dir, "a partial (interrupted) run; resume it first"));
        std::string label = fs::path(dir).lexically_normal().filename().string();
        if (label.empty()) label = fs::path(dir).lexically_normal().parent_path().filename();
        refs.push_back({label, *result.medium, McTalliesFromResult(result, false), 0.0, {}});
        AddMap(refs.back(), result);
    }
    for (const std::string& file : s.mco_files) {
        McoReference mco = McoReferenceFromFile(file);
        refs.push_back(
            {fs::path(file).stem().string(), mco.medium, std::move(mco.tallies), 0.0, {}});
    }
    return refs;
}

// The MC runs of the media the options describe, resolved (and checked) before anything runs.
struct RunPlan {
    std::vector<NamedMedium> media;
    std::vector<McConfig> configs;
    McRunControl control;
};

RunPlan PlanRuns(const CompareSettings& s) {
    RunPlan plan;
    plan.media = s.medium.Resolve();
    plan.control.threads = static_cast<int>(ParseInteger("--threads", s.threads, 0, 4096));
    plan.control.progress = !s.quiet && isatty(STDERR_FILENO);
    for (const NamedMedium& m : plan.media) plan.configs.push_back(MakeMcConfig(s, m.params));
    return plan;
}

std::vector<Reference> RunReferences(const CompareSettings& s, const RunPlan& plan) {
    std::vector<Reference> refs;
    for (size_t i = 0; i < plan.media.size(); ++i) {
        const NamedMedium& m = plan.media[i];
        const McConfig& config = plan.configs[i];
        std::optional<CachedMcResult> cached;
        if (!s.no_cache) cached = LookUpMc(config, s.cache_dir);
        if (!s.quiet && cached)
            std::fprintf(stderr, "sssval compare: %s: reusing the cached MC result %s\n",
                         m.label.c_str(), cached->dir.c_str());
        else if (!s.quiet)
            std::fprintf(stderr, "sssval compare: %s: running the MC, %llu photons%s\n",
                         m.label.c_str(), static_cast<unsigned long long>(*config.photons),
                         s.no_cache ? " (--no-cache)" : "");
        if (s.no_cache) {
            const std::string dir = (fs::path(s.out) / ("mc_" + Slug(m.label))).string();
            const McResultFile result = RunMcIntoDir(config, dir, plan.control);
            refs.push_back({m.label, m.params, McTalliesFromResult(result, false), 0.0, {}});
            AddMap(refs.back(), result);
            continue;
        }
        if (!cached) cached = RunOrLoadMc(config, s.cache_dir, plan.control);
        refs.push_back(
            {m.label, m.params, McTalliesFromResult(cached->result, cached->hit), 0.0, {}});
        AddMap(refs.back(), cached->result);
    }
    return refs;
}

// --models auto: per medium, the rows validated at the case's incidence angle (the run's, or
// --incidence-angle's), compared as any listed models would be (cli/model_auto.h).
std::vector<const ModelInfo*> ResolveAutoModels(CompareSettings& s, const RunPlan& plan,
                                                const std::vector<Reference>& refs) {
    std::vector<const ModelInfo*> chosen;
    auto add = [&chosen](const std::vector<const ModelInfo*>& models) {
        for (const ModelInfo* m : models)
            if (std::find(chosen.begin(), chosen.end(), m) == chosen.end()) chosen.push_back(m);
    };
    if (!plan.media.empty()) {
        double deg = 0.0;
        if (!s.incidence_angle.empty())
            deg = DegreesOf(plan.configs[0].simulation.source.polar_angle);
        add(s.model_auto.Resolve(plan.media, deg));
    }
    for (const Reference& ref : refs) {
        const NamedMedium medium{ref.label, "--mc", ref.params};
        add(s.model_auto.Resolve(std::span<const NamedMedium>(&medium, 1), DegreesOf(ref.theta_i)));
    }
    // In report order, whatever order the media chose them in.
    std::vector<const ModelInfo*> models;
    for (const ModelInfo* m : AllModelInfos())
        if (std::find(chosen.begin(), chosen.end(), m) != chosen.end()) models.push_back(m);
    return models;
}

int RunCompare(CompareSettings& s) {
    const auto start = std::chrono::steady_clock::now();
    CompareOptions options;
    const bool automatic = s.models == "auto";
    if (!automatic) {
        s.model_auto.RejectUnused();
        options.models = ParseModelList("--models", s.models);
    }
    options.range_mfp = ResolveRange(s.r_range);
    options.max_mc_rel_stderr = ParseNumber("--max-mc-rel-stderr", s.max_mc_rel_stderr);
    if (!(options.max_mc_rel_stderr > 0))
        throw UsageError(
            DescribeBadValue("--max-mc-rel-stderr", s.max_mc_rel_stderr, "must be > 0"));
    const PlotOptions plot_options = ResolvePlotSize(s.plot_size);
    if (s.incidence_angle.empty())
        for (const char* name : {"--xy-bins", "--xy-half-width-mfp"})
            if (s.command->get_option(name)->count() > 0)
                throw UsageError(std::string(name) + ": only with --incidence-angle DEG");
    if (s.out.empty()) throw UsageError(DescribeBadValue("--out", s.out, "empty directory name"));
    if (s.cache_dir.empty())
        throw UsageError(DescribeBadValue("--cache-dir", s.cache_dir, "empty directory name"));
    const bool given_results = !s.mc_dirs.empty() || !s.mco_files.empty();
    if (given_results && s.medium.AnyGiven())
        throw UsageError("--mc: give either --mc DIR (or --mco FILE) or medium options, not both");
    if (!given_results && !s.medium.AnyGiven())
        throw UsageError(
            "--mc: missing; give --mc DIR, or a medium (--material NAME, or --mua "
            "with --mus)");
    // Everything that can be wrong with the input is found before the output directory exists.
    std::vector<Reference> refs;
    RunPlan plan;
    if (!given_results)
        plan = PlanRuns(s);
    else
        refs = LoadReferences(s);
    // Last of the input checks: it prints each medium's choice.
    if (automatic) options.models = ResolveAutoModels(s, plan, refs);
    // Every output location is checked before the Monte Carlo (issue 14, point 6).
    OutputDirectory out_dir("out", s.out);
    std::optional<OutputDirectory> cache_dir;
    if (!given_results && !s.no_cache) cache_dir.emplace("cache-dir", s.cache_dir);

    if (!given_results) refs = RunReferences(s, plan);
    if (cache_dir) cache_dir->Keep();
    std::vector<MediumComparison> media;
    for (const Reference& ref : refs)
        media.push_back(CompareMedium(ref.label, ref.params, ref.tallies, options));

    ReportContext context;
    context.command_line = CommandLine(*s.command);
    if (!s.no_plots) {
        for (const MediumComparison& m : media) {
            try {
                context.plots.push_back(WriteComparisonPlots(m, s.out, plot_options));
            } catch (const std::runtime_error& e) {
                // The tables stand without the plots; say so rather than fail the report.
                std::fprintf(stderr, "sssval compare: warning: no plots for %s: %s\n",
                             m.name.c_str(), e.what());
                context.plots.emplace_back();
            }
        }
    }
    // The oblique comparison of every reference with an Rd(x, y) map (compare/oblique.h).
    std::vector<ObliqueComparison> oblique;
    for (const Reference& ref : refs) {
        if (!ref.xy) continue;
        oblique.push_back(CompareOblique(ref.label, ref.params, ref.theta_i,
                                         ref.tallies.entry_transmittance, *ref.xy, options.models,
                                         options.range_mfp, ref.tallies.rd_total.mean,
                                         ref.tallies.rd_single_total.mean, options.model_options));
    }
    const fs::path out(s.out);
    for (const ObliqueComparison& c : oblique) {
        WriteFileAtomically("--out", (out / ("oblique_map_" + Slug(c.name) + ".csv")).string(),
                            FormatObliqueMapCsv(c, context.command_line));
        WriteFileAtomically("--out", (out / ("oblique_cut_" + Slug(c.name) + ".csv")).string(),
                            FormatObliqueCutCsv(c, context.command_line));
    }
    if (!oblique.empty())
        WriteFileAtomically("--out", (out / "oblique.md").string(),
                            FormatObliqueMarkdown(oblique, context.command_line));
    WriteFileAtomically("--out", (out / "errors.csv").string(), FormatErrorsCsv(media, context));
    WriteFileAtomically("--out", (out / "summary.json").string(),
                        SummaryJson(media, context).dump(2) + "\n");
    const std::string markdown = FormatReportMarkdown(media, context);
    WriteFileAtomically("--out", (out / "report.md").string(), markdown);
    WriteHtmlReport(out.string(), markdown, "sssval compare");
    out_dir.Keep();

    std::string table = FormatErrorTable(media);
    for (const ObliqueComparison& c : oblique) table += FormatObliqueTable(c);
    std::fwrite(table.data(), 1, table.size(), stdout);
    std::printf("Wrote %s/report.md, errors.csv, summary.json%s", s.out.c_str(),
                oblique.empty() ? "" : ", oblique.md, oblique_map_*.csv, oblique_cut_*.csv");
    for (const auto& plots : context.plots)
        for (const std::string& plot : plots) std::printf(", %s", plot.c_str());
    std::printf(" (%.1f s)\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (std::fflush(stdout) != 0) throw std::runtime_error("cannot write to standard output");
    return 0;
}

}  // namespace

Action AddCompareCommand(CLI::App& app) {
    CLI::App* sub = app.add_subcommand(
        "compare",
        "Monte Carlo against every diffusion model: error tables, curves and plots in --out DIR.\n"
        "Examples: sssval compare --material skin1 --eta 1.3 --photons 2000000\n"
        "          sssval compare --mc results/mc --models dipole,bd,qd");
    auto s = std::make_shared<CompareSettings>();
    s->command = sub;
    std::string known;
    for (const std::string& name : AllModelNames()) known += (known.empty() ? "" : ", ") + name;

    CLI::Option* mc = sub->add_option("--mc", s->mc_dirs,
                                      "an existing `sssval mc` result directory (repeatable); "
                                      "instead of the medium options")
                          ->type_name("DIR")
                          ->group("Reference");
    CLI::Option* mco =
        sub->add_option("--mco", s->mco_files,
                        "an MCML 1.2 output file (repeatable; one layer): its Rd(r) and totals "
                        "are the MC reference. MCML writes no standard errors (taken as 0: every "
                        "bin counts as resolved, no z-scores), no single/multiple split (only "
                        "the rows against the MC total are compared), and its last r bin holds "
                        "the light beyond the grid (left out). MCML 1.2's RNG (ran3) has a "
                        "known bias of order 5e-4 in totals (mc/README.md)")
            ->type_name("FILE")
            ->group("Reference");
    s->medium.AddTo(*sub);
    sub->add_option(
           "--models", s->models,
           "models, comma-separated, or all (each gives its report rows, see report.md): " + known +
               "; or auto: per medium the cheapest row validated at the case's incidence angle "
               "(needs --max-error; the table's oblique cases with --incidence-angle)")
        ->capture_default_str()
        ->type_name("LIST");
    s->model_auto.AddTo(*sub);
    sub->add_option("--r-range", s->r_range,
                    "radii of the metrics, MIN,MAX in mean free paths 1/sigma_t'")
        ->capture_default_str()
        ->type_name("MIN,MAX");
    sub->add_option("--max-mc-rel-stderr", s->max_mc_rel_stderr,
                    "a bin counts for max |error| when the MC's relative standard error is below")
        ->capture_default_str()
        ->type_name("NUM");
    sub->add_option("--out", s->out, "output directory (created)")
        ->capture_default_str()
        ->type_name("DIR");
    sub->add_flag("--no-plots", s->no_plots, "skip the PNG plots (default: draw them)");
    sub->add_option("--plot-size", s->plot_size, "size of each PNG, WIDTHxHEIGHT pixels")
        ->capture_default_str()
        ->type_name("WxH");
    sub->add_flag("--quiet", s->quiet, "no progress on stderr");

    const std::vector<CLI::Option*> run_options = {
        sub->add_option("--photons", s->photons, "photons per medium")
            ->capture_default_str()
            ->type_name("N")
            ->group("Monte Carlo run"),
        sub->add_option("--seed", s->seed, "random seed")
            ->capture_default_str()
            ->type_name("S")
            ->group("Monte Carlo run"),
        sub->add_option("--bins", s->bins, "radial bins")
            ->capture_default_str()
            ->type_name("N")
            ->group("Monte Carlo run"),
        sub->add_option("--r-min-mfp", s->r_min_mfp,
                        "first logarithmic bin edge (mean free paths); bin 0 is [0, it)")
            ->capture_default_str()
            ->type_name("X")
            ->group("Monte Carlo run"),
        sub->add_option("--r-max-mfp", s->r_max_mfp,
                        "outer edge of the last bin (mean free paths); beyond is overflow")
            ->capture_default_str()
            ->type_name("X")
            ->group("Monte Carlo run"),
        sub->add_flag("--linear-bins", s->linear_bins,
                      "linear bins (default: logarithmic from --r-min-mfp)")
            ->group("Monte Carlo run"),
        sub->add_option("--incidence-angle", s->incidence_angle,
                        "run the beam at this incidence angle (degrees in [0, 90), tilted "
                        "towards +x) with Rd(x, y) maps of all and of the multiply scattered "
                        "light, and compare every row with the map of its light (M with the "
                        "multiple map, M@total, burley, dirpole with the whole one; oblique.md, "
                        "oblique_map_*.csv, oblique_cut_*.csv): a directional model (dirpole) "
                        "as Rd(x, y; theta), the others at the distance. A --mc DIR with a map "
                        "is compared so too (M rows need its --xy-multiple) [default: normal "
                        "incidence, no map]")
            ->type_name("DEG")
            ->group("Monte Carlo run"),
        sub->add_option("--xy-bins", s->xy_bins,
                        "cells per side of the Rd(x, y) map (with --incidence-angle)")
            ->capture_default_str()
            ->type_name("N")
            ->group("Monte Carlo run"),
        sub->add_option("--xy-half-width-mfp", s->xy_half_width_mfp,
                        "half width of the Rd(x, y) map in mean free paths (with "
                        "--incidence-angle)")
            ->capture_default_str()
            ->type_name("X")
            ->group("Monte Carlo run"),
        sub->add_flag("--no-cache", s->no_cache,
                      "always run the MC; its result goes into --out DIR/mc_<medium> and the "
                      "cache is not touched")
            ->group("Monte Carlo run"),
    };
    // Options that would change the MC result cannot go with an existing one.
    for (CLI::Option* option : run_options) {
        mc->excludes(option);
        mco->excludes(option);
    }
    sub->add_option("--threads", s->threads,
                    "worker threads, 0 = all cores (results do not depend on it)")
        ->capture_default_str()
        ->type_name("T")
        ->group("Monte Carlo run");
    sub->add_option("--cache-dir", s->cache_dir, "Monte Carlo result cache")
        ->capture_default_str()
        ->type_name("DIR")
        ->group("Monte Carlo run");
    return WithUserModels(*sub, [s] { return RunCompare(*s); });
}

}  // namespace sssval::cli
