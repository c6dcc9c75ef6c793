// `sssval sweep`: errors of every model over a grid of albedo, g, eta and thickness
// (issue 4, section 2; the library part is compare/sweep.h).
//
// Writes into --out DIR: sweep.csv (one row per case, report row and quantity, with every
// metric, the cost per evaluation and provenance), PNG curves of the errors against each
// swept parameter, and with --error-table FILE the table `--model auto` reads
// (compare/model_selection.h). Progress goes to stderr; the Monte Carlo progress line appears
// when stderr is a terminal.
#include "compare/sweep.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>

#include "cli/model_list.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "cli/processes.h"
#include "cli/subcommands.h"
#include "cli/user_models.h"
#include "compare/junit.h"
#include "mc/run/cache.h"
#include "sssval/version.h"

namespace sssval::cli {
namespace {

namespace fs = std::filesystem;

struct SweepSettings {
    CLI::App* command = nullptr;
    std::string albedo = "0.9", g = "0", eta = "1.3", thickness = "inf", sigma_t = "1";
    std::string incidence_angle = "0", xy_bins = "60", xy_half_width_mfp = "6";
    std::string models = "all";
    std::string r_range = "0.1,20";
    std::string photons = "100000", seed = "1", bins = "100", r_min_mfp = "0.01", r_max_mfp = "25",
                max_mc_rel_stderr = "0.1";
    bool linear_bins = false;
    std::string threads = "0", jobs = "0";
    std::string out = "results/sweep";
    std::string error_table;
    std::string cache_dir = kDefaultMcCacheDir;
    bool no_cache = false, no_plots = false, no_cost = false, quiet = false;
};

// "0.5,0.9" or "a:b:n" (n evenly spaced values from a to b inclusive), or a mix.
std::vector<double> ParseGridValues(const std::string& option, const std::string& text,
                                    Infinity infinity = Infinity::kRejected) {
    std::vector<double> values;
    for (const std::string& item : SplitList(option, text)) {
        const std::size_t colon = item.find(':');
        if (colon == std::string::npos) {
            values.push_back(ParseNumber(option, item, infinity));
            continue;
        }
        const std::size_t second = item.find(':', colon + 1);
        if (second == std::string::npos)
            throw UsageError(DescribeBadValue(option, text, "a range is FROM:TO:COUNT"));
        const double from = ParseNumber(option, item.substr(0, colon));
        const double to = ParseNumber(option, item.substr(colon + 1, second - colon - 1));
        const long long n = ParseInteger(option, item.substr(second + 1), 2, 1000);
        for (long long i = 0; i < n; ++i)
            values.push_back(i == n - 1 ? to
                                        : from + (to - from) * static_cast<double>(i) /
                                                     static_cast<double>(n - 1));
    }
    for (std::size_t i = 0; i < values.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (values[i] == values[j])
                throw UsageError(DescribeBadValue(
                    option, text, "value " + FormatNumber(values[i]) + " listed twice"));
    return values;
}

std::string CommandLine(const CLI::App& command) {
    std::string line = "sssval sweep";
    for (const CLI::Option* option : command.get_options()) {
        if (option->count() == 0 || option->get_name() == "--help") continue;
        const std::string name = option->get_name(false, true);
        if (option->get_items_expected_max() == 0) {  // a flag: its name alone
            line += " " + name;
            continue;
        }
        for (const std::string& value : option->results()) line += " " + name + " " + value;
    }
    return line;
}

// The provenance's incidence: normal, or the angles with the oblique cases' map and pairing.
std::string IncidenceText(const SweepGrid& grid, const SweepOptions& options) {
    std::string angles;
    bool oblique = false;
    for (double deg : grid.incidence_deg) {
        angles += (angles.empty() ? "" : ", ") + FormatNumber(deg);
        oblique = oblique || deg != 0;
    }
    if (!oblique) return "normal incidence";
    return "incidence " + angles +
           " deg (tilted towards +x); oblique cases compared over the Rd(x, y) map, " +
           std::to_string(options.xy_bins) + "^2 cells over +-" +
           FormatNumber(options.xy_half_width_mfp) +
           " mfp, each row against the MC's like light (its multiply scattered map for rows "
           "against the multiple light), M+ss and ss rows left out";
}

int RunSweepCommand(const SweepSettings& s) {
    const auto start = std::chrono::steady_clock::now();
    SweepGrid grid;
    SweepOptions options;
    McReferenceSettings& mc = options.mc;
    McReferenceControl control;
    // Under mpirun (cli/processes.h) every case's MC is spread over the processes, each
    // process makes the same comparisons, and rank 0 alone prints and writes; the processes
    // agree on the options before the first MC (AgreeOnSetup).
    const bool root = Processes().IsRoot();
    std::exception_ptr setup_error;
    try {
        grid.albedo = ParseGridValues("--albedo", s.albedo);
        for (double a : grid.albedo)
            if (!(a > 0 && a <= 1))
                throw UsageError(
                    DescribeBadValue("--albedo", s.albedo, "each albedo must be in (0, 1]"));
        grid.g = ParseGridValues("--g", s.g);
        for (double g : grid.g)
            if (!(std::abs(g) < 1)) throw UsageError(DescribeBadValue("--g", s.g, "needs |g| < 1"));
        grid.eta = ParseGridValues("--eta", s.eta);
        for (double e : grid.eta)
            if (!(e > 0)) throw UsageError(DescribeBadValue("--eta", s.eta, "must be > 0"));
        grid.thickness = ParseGridValues("--thickness", s.thickness, Infinity::kAllowed);
        for (double d : grid.thickness)
            if (!(d > 0))
                throw UsageError(
                    DescribeBadValue("--thickness", s.thickness, "must be > 0 or inf (mm)"));
        grid.incidence_deg = ParseGridValues("--incidence-angle", s.incidence_angle);
        for (double deg : grid.incidence_deg)
            if (!(deg >= 0 && deg < 90))
                throw UsageError(DescribeBadValue("--incidence-angle", s.incidence_angle,
                                                  "each angle must be in [0, 90) degrees"));
        options.xy_bins = static_cast<int>(ParseInteger("--xy-bins", s.xy_bins, 2, 3000));
        options.xy_half_width_mfp = ParseNumber("--xy-half-width-mfp", s.xy_half_width_mfp);
        if (!(options.xy_half_width_mfp > 0 && std::isfinite(options.xy_half_width_mfp)))
            throw UsageError(DescribeBadValue("--xy-half-width-mfp", s.xy_half_width_mfp,
                                              "must be > 0 (mean free paths)"));
        grid.sigma_t = ParseNumber("--sigma-t", s.sigma_t);
        if (!(grid.sigma_t > 0))
            throw UsageError(DescribeBadValue("--sigma-t", s.sigma_t, "must be > 0 (mm^-1)"));
        const long long cases =
            static_cast<long long>(grid.albedo.size() * grid.g.size() * grid.eta.size() *
                                   grid.thickness.size() * grid.incidence_deg.size());
        if (cases > 10000)
            throw UsageError("--albedo: the grid has " + std::to_string(cases) +
                             " cases; at most 10000");

        if (s.models != "all") options.models = ParseModelList("--models", s.models);
        const std::vector<double> range = ParseNumberList("--r-range", s.r_range);
        if (range.size() != 2 || !(range[0] >= 0) || !(range[1] > range[0]))
            throw UsageError(DescribeBadValue(
                "--r-range", s.r_range, "must be MIN,MAX in mean free paths, 0 <= MIN < MAX"));
        options.range_mfp = {range[0], range[1]};
        mc.photons = static_cast<std::uint64_t>(
            ParseInteger("--photons", s.photons, 1, static_cast<long long>(mc::kMaxPhotons - 1)));
        mc.seed = static_cast<std::uint64_t>(
            ParseInteger("--seed", s.seed, 0, std::numeric_limits<long long>::max()));
        mc.bins = static_cast<int>(ParseInteger("--bins", s.bins, 2, 100000));
        mc.log_bins = !s.linear_bins;
        mc.r_max_mfp = ParseNumber("--r-max-mfp", s.r_max_mfp);
        if (!(mc.r_max_mfp > 0))
            throw UsageError(DescribeBadValue("--r-max-mfp", s.r_max_mfp, "must be > 0"));
        mc.r_min_mfp = ParseNumber("--r-min-mfp", s.r_min_mfp);
        if (mc.log_bins && !(mc.r_min_mfp > 0 && mc.r_min_mfp < mc.r_max_mfp))
            throw UsageError(
                DescribeBadValue("--r-min-mfp", s.r_min_mfp, "must be in (0, --r-max-mfp)"));
        mc.max_mc_rel_stderr = ParseNumber("--max-mc-rel-stderr", s.max_mc_rel_stderr);
        if (!(mc.max_mc_rel_stderr > 0))
            throw UsageError(
                DescribeBadValue("--max-mc-rel-stderr", s.max_mc_rel_stderr, "must be > 0"));
        options.jobs = static_cast<int>(ParseInteger("--jobs", s.jobs, 0, 4096));
        options.measure_cost = !s.no_cost;
        if (!s.error_table.empty() && s.no_cost)
            throw UsageError("--no-cost: the error table needs the cost column; drop --no-cost");

        control.threads = static_cast<int>(ParseInteger("--threads", s.threads, 0, 4096));
        control.cache_dir = s.cache_dir;
        control.use_cache = !s.no_cache;
        control.processes = &Processes();
        control.progress = root && !s.quiet && isatty(STDERR_FILENO);
        if (s.cache_dir.empty())
            throw UsageError(DescribeBadValue("--cache-dir", s.cache_dir, "empty directory name"));
        std::error_code error;
        fs::create_directories(s.out, error);
        if (error || !fs::is_directory(s.out))
            throw UsageError(DescribeBadValue("--out", s.out, "cannot create the directory"));
        if (s.no_cache) control.fresh_dir = (fs::path(s.out) / "mc").string();
        if (!s.error_table.empty() && !fs::is_directory(fs::absolute(s.error_table).parent_path()))
            throw UsageError(
                DescribeBadValue("--error-table", s.error_table, "its directory does not exist"));
    } catch (...) {
        setup_error = std::current_exception();
    }
    AgreeOnSetup(setup_error);

    auto progress = [&](const std::string& line) {
        if (root && !s.quiet) std::fprintf(stderr, "sssval sweep: %s\n", line.c_str());
    };
    const SweepResult result = RunSweep(grid, options, CachedMcReferences(control), progress);
    if (!root) return 0;

    const std::string command = CommandLine(*s.command);
    std::vector<std::string> provenance = {
        "program: sssval sweep",
        std::string("version: ") + kVersion,
        std::string("git: ") + kGitRevision,
        "command: " + command,
        "media: sigma_t = " + FormatNumber(grid.sigma_t) +
            "/mm, sigma_s = albedo sigma_t, sigma_a = (1 - albedo) sigma_t, eta_below = eta",
        "mc: pencil beam at " + IncidenceText(grid, options) + ", " + std::to_string(mc.photons) +
            " photons, seed " + std::to_string(mc.seed) + ", " + std::to_string(mc.bins) +
            (mc.log_bins ? " log bins from " + FormatNumber(mc.r_min_mfp) : " linear bins") +
            " to " + FormatNumber(mc.r_max_mfp) + " mfp; specular reflection excluded",
        "metrics: absolute values over [" + FormatNumber(options.range_mfp.min) + ", " +
            FormatNumber(options.range_mfp.max) +
            ") transport mean free paths (compare/metrics.h); near < 1, far > 5 mfp",
        "cost: ns per R(r) evaluation and us per construction (compare/eval_cost.h), this "
        "machine, " +
            std::to_string(options.jobs) + " comparison jobs (0 = all cores)",
    };
    const fs::path out(s.out);
    WriteFileAtomically("--out", (out / "sweep.csv").string(), FormatSweepCsv(result, provenance));
    std::vector<std::string> plots;
    if (!s.no_plots) {
        try {
            plots = WriteSweepPlots(result, s.out);
        } catch (const std::runtime_error& e) {
            std::fprintf(stderr, "sssval sweep: warning: no plots: %s\n", e.what());
        }
    }
    if (!s.error_table.empty()) {
        nlohmann::json prov = {{"generated_by", command},
                               {"version", kVersion},
                               {"git", kGitRevision},
                               {"date", IsoTimestampNow()},
                               {"notes", provenance}};
        WriteFileAtomically("--error-table", s.error_table,
                            ErrorTableToJson(MakeErrorTable(result, prov)).dump(1) + "\n");
    }

    const std::string table = FormatSweepTable(result);
    std::fwrite(table.data(), 1, table.size(), stdout);
    std::printf(
        "Wrote %s/sweep.csv and %zu plots%s%s (MC %.1f s, comparisons %.1f s, total %.1f s)\n",
        s.out.c_str(), plots.size(), s.error_table.empty() ? "" : ", ", s.error_table.c_str(),
        result.mc_seconds, result.compare_seconds,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (std::fflush(stdout) != 0) throw std::runtime_error("cannot write to standard output");
    return 0;
}

}  // namespace

Action AddSweepCommand(CLI::App& app) {
    CLI::App* sub = app.add_subcommand(
        "sweep",
        "Errors of every model over a grid of media (albedo x g x eta x thickness x incidence\n"
        "angle), each with\n"
        "its Monte Carlo reference (cached): sweep.csv, error-versus-parameter PNGs and, with\n"
        "--error-table, the table behind --model auto.\n"
        "Lists are comma-separated values or FROM:TO:COUNT ranges, e.g. --albedo 0.5,0.9:0.99:4\n"
        "Example: sssval sweep --albedo 0.5,0.9,0.99,0.999 --eta 1.0,1.3 --photons 200000");
    auto s = std::make_shared<SweepSettings>();
    s->command = sub;
    auto option = [&](const char* name, std::string& value, const char* help, const char* type,
                      const char* group) {
        sub->add_option(name, value, help)->capture_default_str()->type_name(type)->group(group);
    };
    const char* grid = "Grid";
    option("--albedo", s->albedo, "single-scattering albedos sigma_s / sigma_t", "LIST", grid);
    option("--g", s->g, "Henyey-Greenstein mean cosines", "LIST", grid);
    option("--eta", s->eta, "relative indices n_medium / n_outside (both faces)", "LIST", grid);
    option("--thickness", s->thickness, "slab thicknesses (mm), inf = semi-infinite", "LIST", grid);
    option("--sigma-t", s->sigma_t, "extinction coefficient of every medium (mm^-1)", "X", grid);
    option("--incidence-angle", s->incidence_angle,
           "polar angles of the pencil beam (degrees in [0, 90), tilted towards +x); an oblique "
           "case is compared over the MC's Rd(x, y) map (compare/oblique.h), each row against "
           "the like MC light; its M+ss and ss rows are left out",
           "LIST", grid);
    option("--xy-bins", s->xy_bins, "cells per side of the oblique cases' Rd(x, y) map", "N", grid);
    option("--xy-half-width-mfp", s->xy_half_width_mfp,
           "half width of the oblique cases' map in mean free paths 1/sigma_t'", "X", grid);
    const char* report = "Report";
    option("--models", s->models, "models, comma-separated, or all", "LIST", report);
    option("--r-range", s->r_range, "radii of the metrics, MIN,MAX in mean free paths 1/sigma_t'",
           "MIN,MAX", report);
    option("--max-mc-rel-stderr", s->max_mc_rel_stderr,
           "a bin counts for max |error| when the MC's relative standard error is below", "NUM",
           report);
    option("--out", s->out, "output directory (created)", "DIR", report);
    option("--error-table", s->error_table,
           "also write the --model auto error table (JSON) here, e.g. data/model_errors.json",
           "FILE", report);
    option("--jobs", s->jobs, "threads for the model comparisons, 0 = all cores", "J", report);
    sub->add_flag("--no-plots", s->no_plots, "skip the PNG plots")->group(report);
    sub->add_flag("--no-cost", s->no_cost, "do not time the models (no cost column)")
        ->group(report);
    sub->add_flag("--quiet", s->quiet, "no progress on stderr")->group(report);
    const char* run = "Monte Carlo run";
    option("--photons", s->photons, "photons per case", "N", run);
    option("--seed", s->seed, "random seed", "S", run);
    option("--bins", s->bins, "radial bins", "N", run);
    option("--r-min-mfp", s->r_min_mfp, "first logarithmic bin edge (mean free paths)", "X", run);
    option("--r-max-mfp", s->r_max_mfp, "outer edge of the last bin (mean free paths)", "X", run);
    sub->add_flag("--linear-bins", s->linear_bins, "linear bins (default: logarithmic)")
        ->group(run);
    option("--threads", s->threads,
           "MC worker threads, 0 = all cores (results do not depend on it)", "T", run);
    option("--cache-dir", s->cache_dir, "Monte Carlo result cache", "DIR", run);
    sub->add_flag("--no-cache", s->no_cache,
                  "always run the MC; results go to --out DIR/mc, the cache is not touched")
        ->group(run);
    return WithUserModels(*sub, [s] { return RunSweepCommand(*s); });
}

}  // namespace sssval::cli
