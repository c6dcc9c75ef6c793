// `sssval mc`: Monte Carlo ground truth for a semi-infinite medium, a slab or a layer stack
// (docs/design.md#the-command-line, issue 3 section 3). Writes DIR/summary.json, DIR/rd.csv,
// DIR/tt.csv (slabs) and DIR/checkpoint.json (for --resume); see mc/run/output.h and
// mc/run/run_loop.h.
//
// Order of work: every option and the config file are parsed and validated first, then the
// output directory is created and probed, then the run starts. Bad input therefore exits with
// status 2 and one line on stderr before anything is written (a directory created for an
// unwritable output is removed again).
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "cli/mc_mci.h"
#include "cli/medium_options.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "cli/processes.h"
#include "cli/subcommands.h"
#include "core/atomic_file.h"
#include "core/cpu_time.h"
#include "mc/run/config.h"
#include "mc/run/output.h"
#include "mc/run/run_loop.h"
#include "scene/mesh_run.h"
#include "sssval/version.h"

namespace sssval::cli {
namespace {

namespace fs = std::filesystem;

struct Value {
    std::string text;
    CLI::Option* option = nullptr;
    bool Given() const { return option != nullptr && option->count() > 0; }
};

struct McSettings {
    MediumOptions medium;
    Value config, photons, seed, threads, r_max, bins, r_min, log_bins_flag, estimator, boundary,
        source, beam_radius, incidence_angle, angle_bins, xy_bins, xy_half_width, path_bins,
        path_max, target, r_range, time_limit, out, checkpoint_every, resume, mesh, entry,
        entry_direction, z_bins, dz, alpha_bins, mci, close_holes_flag, xy_multiple_flag;
    bool log_bins = false;
    bool xy_multiple = false;
    bool close_holes = false;
    bool quiet = false;

    // Options that change the physics or the tallies, which a resumed run must keep.
    std::vector<const Value*> Fixed() const {
        return {&config,
                &seed,
                &r_max,
                &bins,
                &r_min,
                &log_bins_flag,
                &estimator,
                &boundary,
                &source,
                &beam_radius,
                &incidence_angle,
                &angle_bins,
                &xy_bins,
                &xy_half_width,
                &path_bins,
                &path_max,
                &mesh,
                &entry,
                &entry_direction,
                &z_bins,
                &dz,
                &alpha_bins,
                &close_holes_flag,
                &xy_multiple_flag};
    }
};

double Positive(const Value& v, const std::string& name, const char* what) {
    const double x = ParseNumber(name, v.text);
    if (!(x > 0)) throw UsageError(DescribeBadValue(name, v.text, what));
    return x;
}

double NonNegative(const Value& v, const std::string& name, const char* what) {
    const double x = ParseNumber(name, v.text);
    if (!(x >= 0)) throw UsageError(DescribeBadValue(name, v.text, what));
    return x;
}

int Count(const Value& v, const std::string& name, long long min) {
    return static_cast<int>(ParseInteger(name, v.text, min, 10'000'000));
}

// The stop rule from the flags (on top of the file's or the checkpoint's).
void ApplyStopFlags(const McSettings& s, McConfig& config) {
    if (s.photons.Given()) config.photons = ParsePhotonCount("--photons", s.photons.text);
    if (s.target.Given())
        config.stop.target_rel_error = Positive(s.target, "--target-rel-error", "must be > 0");
    if (s.r_range.Given()) {
        const std::vector<double> range = ParseNumberList("--r-range", s.r_range.text);
        if (range.size() != 2 || !(range[0] >= 0 && range[1] > range[0]))
            throw UsageError(
                DescribeBadValue("--r-range", s.r_range.text, "must be a,b with 0 <= a < b (mm)"));
        config.stop.r_range_lo = range[0];
        config.stop.r_range_hi = range[1];
    }
    if (s.time_limit.Given())
        config.stop.time_limit_seconds =
            Positive(s.time_limit, "--time-limit", "must be > 0 seconds");
}

McConfig ResolveConfig(const McSettings& s) {
    McConfig config;
    if (s.config.Given())
        ReadMcConfig(JsonDocument::Load(s.config.text, kMcConfigFileLimits), JsonPointer(""),
                     config);
    mc::SimulationConfig& sim = config.simulation;
    if (s.medium.AnyGiven()) {
        SetSingleMedium(s.medium.ResolveSingle().params, sim);
    } else if (sim.stack.layers.empty()) {
        throw UsageError(
            "no medium: give --mua with --mus (or --sigma-s-prime, or --material NAME:C), or "
            "--config FILE with \"layers\"");
    }
    if (s.seed.Given()) {
        const long long seed =
            ParseInteger("--seed", s.seed.text, 0, std::numeric_limits<long long>::max());
        sim.seed = static_cast<std::uint64_t>(seed);
    }
    mc::RadialBins& radial = sim.tallies.radial;
    if (s.r_max.Given()) radial.r_max = Positive(s.r_max, "--r-max", "must be > 0 (mm)");
    if (s.bins.Given()) radial.bins = Count(s.bins, "--bins", 1);
    if (s.log_bins_flag.Given()) radial.log_spacing = true;
    if (s.r_min.Given()) radial.r_min = NonNegative(s.r_min, "--r-min", "must be >= 0 (mm)");
    // Checks across values that may come from the file or the flags name both spellings.
    if (radial.log_spacing && radial.bins < 2)
        throw UsageError("--bins (tallies.bins) = " + std::to_string(radial.bins) +
                         ": logarithmic bins need at least 2");
    if (radial.r_min >= radial.r_max && radial.r_min > 0)
        throw UsageError("--r-min (tallies.r_min) = " + FormatNumber(radial.r_min) +
                         ": must be < r_max = " + FormatNumber(radial.r_max) + " mm");
    if (s.estimator.Given()) {
        const auto e = mc::ParseEstimator(s.estimator.text);
        if (!e)
            throw UsageError(
                DescribeBadValue("--estimator", s.estimator.text, "use weighted or analog"));
        sim.estimator = *e;
    }
    if (s.boundary.Given()) {
        const auto b = mc::ParseBoundaryMode(s.boundary.text);
        if (!b)
            throw UsageError(
                DescribeBadValue("--boundary", s.boundary.text, "use split or random"));
        sim.boundary = *b;
    }
    if (s.source.Given()) {
        const auto k = mc::ParseSourceKind(s.source.text);
        if (!k)
            throw UsageError(
                DescribeBadValue("--source", s.source.text, "use pencil, gaussian or flat"));
        sim.source.kind = *k;
    }
    if (s.beam_radius.Given())
        sim.source.radius = NonNegative(s.beam_radius, "--beam-radius", "must be >= 0 (mm)");
    if (sim.source.kind != mc::SourceKind::kPencil && !(sim.source.radius > 0))
        throw UsageError("--beam-radius (source.radius): a " +
                         std::string(mc::ToString(sim.source.kind)) +
                         " beam needs a radius > 0 mm");
    if (s.incidence_angle.Given()) {
        const double deg = ParseNumber("--incidence-angle", s.incidence_angle.text);
        if (!(deg >= 0 && deg < 90))
            throw UsageError(DescribeBadValue("--incidence-angle", s.incidence_angle.text,
                                              "must be in [0, 90) degrees"));
        sim.source.polar_angle = RadiansOf(deg);
    }
    if (s.angle_bins.Given()) sim.tallies.angle_bins = Count(s.angle_bins, "--angle-bins", 0);
    if (s.xy_bins.Given()) sim.tallies.xy_bins = Count(s.xy_bins, "--xy-bins", 0);
    if (s.xy_half_width.Given())
        sim.tallies.xy_half_width =
            Positive(s.xy_half_width, "--xy-half-width", "must be > 0 (mm)");
    if (sim.tallies.xy_bins > 0 && !(sim.tallies.xy_half_width > 0))
        throw UsageError("--xy-bins (tallies.xy_bins): needs --xy-half-width > 0 (mm)");
    if (s.xy_multiple_flag.Given()) sim.tallies.xy_multiple = true;
    if (sim.tallies.xy_multiple && sim.tallies.xy_bins == 0)
        throw UsageError("--xy-multiple (tallies.xy_multiple): needs --xy-bins > 0");
    if (s.path_bins.Given()) sim.tallies.path_bins = Count(s.path_bins, "--path-bins", 0);
    if (s.path_max.Given())
        sim.tallies.path_max = Positive(s.path_max, "--path-max", "must be > 0 (mm)");
    if (sim.tallies.path_bins > 0 && !(sim.tallies.path_max > 0))
        throw UsageError("--path-bins (tallies.path_bins): needs --path-max > 0 (mm)");
    if (s.z_bins.Given()) sim.tallies.z_bins = Count(s.z_bins, "--z-bins", 0);
    if (s.dz.Given()) sim.tallies.dz = Positive(s.dz, "--dz", "must be > 0 (mm)");
    if (sim.tallies.z_bins > 0 && !(sim.tallies.dz > 0))
        throw UsageError("--z-bins (tallies.z_bins): needs --dz > 0 (mm)");
    if (s.alpha_bins.Given()) sim.tallies.alpha_bins = Count(s.alpha_bins, "--alpha-bins", 0);
    ApplyStopFlags(s, config);
    return config;
}

void PrintResult(const McRunRecord& record, const std::string& dir) {
    const mc::Results& r = record.results;
    auto pm = [](const mc::Estimate& e) {
        char buffer[64];
        std::snprintf(buffer, sizeof buffer, "%.6g +- %.2g", e.mean, e.std_error);
        return std::string(buffer);
    };
    std::printf("sssval mc: %llu photons in %.3g s, stopped by %s\n",
                static_cast<unsigned long long>(r.photons), record.wall_seconds,
                ToString(record.stop_reason));
    std::printf("  Rd = %s (specular excluded), R_specular = %s\n", pm(r.rd_total).c_str(),
                pm(r.r_specular).c_str());
    std::printf("  Tt = %s, A = %s\n", pm(r.tt_total).c_str(), pm(r.absorbed).c_str());
    if (record.worst_rel_error)
        std::printf("  worst relative error of Rd(r) in the r range: %.3g\n",
                    *record.worst_rel_error);
    std::printf("  results in %s/\n", dir.c_str());
}

// --mesh FILE --entry X,Y,Z --entry-direction DX,DY,DZ: the run's geometry (scene/mesh_run.h).
void ApplyMeshFlags(const McSettings& s, McConfig& config) {
    if (!s.mesh.Given()) {
        if (s.entry.Given() || s.entry_direction.Given() || s.close_holes)
            throw UsageError("--entry, --entry-direction, --close-holes: need --mesh");
        return;
    }
    if (!s.entry.Given() || !s.entry_direction.Given())
        throw UsageError("--mesh: needs --entry X,Y,Z and --entry-direction DX,DY,DZ");
    auto triple = [](const Value& v) {
        const std::vector<double> x = ParseNumberList(v.option->get_name(), v.text);
        if (x.size() != 3)
            throw UsageError(DescribeBadValue(v.option->get_name(), v.text, "must be X,Y,Z"));
        return nlohmann::ordered_json::array({x[0], x[1], x[2]});
    };
    std::error_code error;
    const fs::path path = fs::absolute(s.mesh.text, error);
    nlohmann::ordered_json shape = {{"type", "mesh"}, {"path", path.string()}};
    if (s.close_holes) shape["close_holes"] = true;
    config.geometry = {
        {"shape", shape}, {"entry", triple(s.entry)}, {"direction", triple(s.entry_direction)}};
}

// --mci FILE: the runs of an MCML input file (cli/mc_mci.h); the file gives the medium, the
// grid and the photon counts, the command line only the seed, the estimator, the boundary
// mode, the threads and the output directory.
int RunMciCommand(const McSettings& s) {
    std::vector<const Value*> fixed = s.Fixed();
    for (const Value* v :
         {&s.photons, &s.target, &s.r_range, &s.time_limit, &s.checkpoint_every, &s.resume})
        fixed.push_back(v);
    for (const Value* v : fixed) {
        if (v == &s.seed || v == &s.estimator || v == &s.boundary) continue;
        if (v->Given())
            throw UsageError(v->option->get_name() +
                             ": cannot be combined with --mci (the .mci file gives the media, "
                             "grid and photon counts)");
    }
    if (s.medium.AnyGiven())
        throw UsageError(
            "--mci: cannot be combined with medium options (the .mci file gives them)");
    MciRunOptions options;
    if (s.out.Given()) options.out_dir = s.out.text;
    if (s.seed.Given())
        options.seed = static_cast<std::uint64_t>(
            ParseInteger("--seed", s.seed.text, 0, std::numeric_limits<long long>::max()));
    if (s.estimator.Given()) {
        options.estimator = mc::ParseEstimator(s.estimator.text);
        if (!options.estimator)
            throw UsageError(
                DescribeBadValue("--estimator", s.estimator.text, "use weighted or analog"));
    }
    if (s.boundary.Given()) {
        options.boundary = mc::ParseBoundaryMode(s.boundary.text);
        if (!options.boundary)
            throw UsageError(
                DescribeBadValue("--boundary", s.boundary.text, "use split or random"));
    }
    options.threads = s.threads.Given()
                          ? static_cast<int>(ParseInteger("--threads", s.threads.text, 0, 4096))
                          : 0;
    options.quiet = s.quiet;
    options.progress = !s.quiet && ::isatty(2) == 1;
    return RunMciFile(s.mci.text, options);
}

// SSSVAL_MC_TIMING set: one line per process on stderr, where its time went
// (docs/guide/mc.md#where-the-time-of-a-run-goes; bench/mpi_scaling.sh reads it).
void PrintAccounting(const McRunAccounting& a, const McPhaseSeconds& outputs) {
    const ProcessGroup& group = Processes();
    std::fprintf(stderr,
                 "sssval mc timing: rank %d of %d: photons %llu, batches %llu, claims %llu; "
                 "wall/cpu s: startup %.3f/%.3f transport %.3f/%.3f sync %.3f/%.3f "
                 "(idle %.3f) other %.3f/%.3f outputs %.3f/%.3f\n",
                 group.Rank(), group.Size(), static_cast<unsigned long long>(a.photons),
                 static_cast<unsigned long long>(a.batches),
                 static_cast<unsigned long long>(a.claims), a.startup.wall, a.startup.cpu,
                 a.transport.wall, a.transport.cpu, a.sync.wall, a.sync.cpu, a.idle_wall,
                 a.other.wall, a.other.cpu, outputs.wall, outputs.cpu);
}

// What a run needs, from the options and input files (the setup every process does alone).
struct McSetup {
    McConfig config;
    McRunState state;
    std::string out;
    McRunControl control;
};

McSetup PrepareMc(const McSettings& s) {
    McConfig config;
    McRunState state;
    std::string out = s.out.text;
    if (s.resume.Given()) {
        for (const Value* v : s.Fixed())
            if (v->Given())
                throw UsageError(v->option->get_name() +
                                 ": cannot be combined with --resume (the configuration comes "
                                 "from the checkpoint)");
        if (s.medium.AnyGiven())
            throw UsageError(
                "--resume: cannot be combined with medium options (the "
                "configuration comes from the checkpoint)");
        McCheckpoint checkpoint = LoadMcCheckpoint(s.resume.text + "/checkpoint.json");
        config = std::move(checkpoint.config);
        state = std::move(checkpoint.state);
        ApplyStopFlags(s, config);
        if (config.ResolvedPhotons() < state.tally.photons())
            throw UsageError(DescribeBadValue("--photons", s.photons.text,
                                              "the checkpoint already holds " +
                                                  std::to_string(state.tally.photons()) +
                                                  " photons"));
        if (!s.out.Given()) out = s.resume.text;
        if (checkpoint.git != kGitRevision && !s.quiet)
            std::fprintf(stderr,
                         "sssval mc: warning: the checkpoint was written by git revision %s, this "
                         "is %s; the continued result may differ from an uninterrupted run\n",
                         checkpoint.git.c_str(), kGitRevision);
    } else {
        config = ResolveConfig(s);
        ApplyMeshFlags(s, config);
    }
    ValidateMcConfig(config);
    McRunControl control;
    if (!config.geometry.is_null()) {
        auto mesh = std::make_shared<const scene::MeshRun>(config.geometry, config.simulation);
        if (!mesh->Repair().empty() && !s.quiet && Processes().IsRoot())
            std::fprintf(stderr, "sssval mc: --mesh: %s\n", mesh->Repair().c_str());
        control.simulate = [mesh, simulation = config.simulation](
                               std::uint64_t first, std::uint64_t count, int threads,
                               const std::function<bool(std::uint64_t)>& keep_going) {
            return mesh->Simulate(simulation, first, count, threads, keep_going);
        };
    }
    control.threads = s.threads.Given()
                          ? static_cast<int>(ParseInteger("--threads", s.threads.text, 0, 4096))
                          : 0;
    if (s.checkpoint_every.Given())
        control.checkpoint_every =
            Positive(s.checkpoint_every, "--checkpoint-every", "must be > 0 seconds");
    if (config.stop.target_rel_error && !McRangeHasBins(config))
        throw UsageError("--r-range: no radial bin lies in the range");
    // Under mpirun (cli/processes.h) the processes share the photons; rank 0 alone creates the
    // output directory, shows progress and writes.
    const ProcessGroup& processes = Processes();
    control.processes = &processes;
    const bool root = processes.IsRoot();
    control.progress = root && !s.quiet && ::isatty(2) == 1;
    control.checkpoint_path = root ? out + "/checkpoint.json" : "";
    return {std::move(config), std::move(state), std::move(out), std::move(control)};
}

int RunMcCommand(const McSettings& s) {
    if (s.mci.Given()) return RunMciCommand(s);
    const bool root = Processes().IsRoot();
    std::optional<McSetup> setup;
    // Removed again (if still empty) on every way out that writes nothing.
    std::optional<OutputDirectory> out_dir;
    std::exception_ptr setup_error;
    try {
        setup.emplace(PrepareMc(s));
        if (root) out_dir.emplace("out", setup->out);
    } catch (...) {
        setup_error = std::current_exception();
    }
    AgreeOnSetup(setup_error);  // a file missing on one process alone stops every process
    const std::string& out = setup->out;
    McRunOutcome outcome = RunMc(setup->config, std::move(setup->state), setup->control);
    const bool timing = std::getenv("SSSVAL_MC_TIMING") != nullptr;
    if (!root) {
        if (timing) PrintAccounting(outcome.accounting, {});
        return outcome.signal != 0 ? 128 + outcome.signal : 0;
    }
    const double outputs_wall = ProcessAgeSeconds(), outputs_cpu = ProcessCpuSeconds();
    if (outcome.state.tally.photons() > 0) {
        WriteMcOutputs(out, outcome.record);
        out_dir->Keep();
    }
    if (timing)
        PrintAccounting(outcome.accounting,
                        {ProcessAgeSeconds() - outputs_wall, ProcessCpuSeconds() - outputs_cpu});
    if (outcome.state.tally.photons() == 0) {
        std::fprintf(stderr,
                     "sssval mc: interrupted before any photon was done; nothing written\n");
        return 128 + outcome.signal;
    }
    if (outcome.signal != 0) {
        std::fprintf(stderr,
                     "sssval mc: interrupted by %s after %llu photons; partial results in %s/ "
                     "(continue with: sssval mc --resume %s)\n",
                     outcome.signal == SIGTERM ? "SIGTERM" : "SIGINT",
                     static_cast<unsigned long long>(outcome.record.results.photons), out.c_str(),
                     out.c_str());
        return 128 + outcome.signal;
    }
    if (!s.quiet) PrintResult(outcome.record, out);
    return 0;
}

}  // namespace

Action AddMcCommand(CLI::App& app) {
    CLI::App* sub = app.add_subcommand(
        "mc",
        "Monte Carlo ground truth for a semi-infinite medium, a slab or a layer stack.\n"
        "Writes DIR/summary.json (totals with standard errors), DIR/rd.csv (Rd(r)), DIR/tt.csv\n"
        "(slabs) and DIR/checkpoint.json (for --resume). Same seed and photon count give\n"
        "bitwise identical files for any --threads. Exit 0 done, 2 bad input, 128+signal when\n"
        "interrupted (the outputs are then marked \"partial\": true).\n"
        "Example: sssval mc --mua 0.01 --mus 0.99 --eta 1.3 --photons 1e6 --out runs/half_space");
    auto s = std::make_shared<McSettings>();
    const mc::SimulationConfig defaults;
    auto add = [&](const char* name, Value& value, const std::string& description,
                   const std::string& default_text, const char* type, const char* group) {
        value.option = sub->add_option(name, value.text, description)
                           ->type_name(type)
                           ->default_str(default_text)
                           ->group(group);
    };
    s->medium.AddTo(*sub);
    add("--config", s->config,
        "JSON file with layers, ambient indices, source, tallies, estimator, photons, seed, stop "
        "(schema in docs/guide/mc.md); command-line options override it, medium options replace "
        "its "
        "layers and ambient indices",
        "none", "FILE", "Medium");
    add("--photons", s->photons,
        "photons to simulate (integer or e.g. 1e6); with --target-rel-error the most to simulate",
        std::to_string(kDefaultMcPhotons) + " (no limit with a target)", "N", "Run");
    add("--seed", s->seed, "random seed (Philox streams keyed by seed and photon index)",
        std::to_string(defaults.seed), "S", "Run");
    add("--threads", s->threads, "worker threads (0 = all cores); results do not depend on it", "0",
        "T", "Run");
    add("--target-rel-error", s->target,
        "stop when every Rd(r) bin overlapping --r-range has relative standard error <= E", "none",
        "E", "Run");
    add("--r-range", s->r_range, "radii a,b (mm) for --target-rel-error and the progress line",
        "0,r_max", "a,b", "Run");
    add("--time-limit", s->time_limit, "stop after SECONDS of wall time (summary says which stop)",
        "none", "SECONDS", "Run");
    add("--checkpoint-every", s->checkpoint_every,
        "write DIR/checkpoint.json every SECONDS (always written at the end and on SIGINT/SIGTERM)",
        "at the end only", "SECONDS", "Run");
    add("--resume", s->resume,
        "continue the run in DIR from DIR/checkpoint.json (with --photons, --target-rel-error, "
        "--r-range, --time-limit, --threads, --out allowed)",
        "none", "DIR", "Run");
    add("--mci", s->mci,
        "run every run of an MCML 1.2 input file (cm, cm^-1 converted to mm) and write each "
        "run's .mco (MCML's format and units) into --out (default: the working directory, as "
        "MCML), with sssval's outputs and standard errors in NAME.mco.sssval/",
        "none", "FILE", "Physics");
    add("--mesh", s->mesh,
        "run in a closed triangle mesh (OBJ, PLY, STL) instead of layers: the medium flags give "
        "its "
        "medium; Rd(r) by distance from the entry point (a config file's \"geometry\" takes "
        "procedural shapes too)",
        "none", "FILE", "Physics");
    s->close_holes_flag.option =
        sub->add_flag("--close-holes", s->close_holes,
                      "with --mesh: fill the holes of a scanned mesh first (CGAL's hole "
                      "filling; without it an open mesh is refused with its first open edge)")
            ->group("Physics");
    add("--entry", s->entry, "with --mesh: the beam's entry point on the surface (mm)", "none",
        "X,Y,Z", "Physics");
    add("--entry-direction", s->entry_direction,
        "with --mesh: the beam's direction (into the mesh)", "none", "DX,DY,DZ", "Physics");
    add("--out", s->out, "output directory (created if missing)", "mc_out", "DIR", "Output");
    s->out.text = "mc_out";
    sub->add_flag("--quiet", s->quiet,
                  "no progress line on stderr and no result lines on stdout (default: off)")
        ->group("Output");
    add("--r-max", s->r_max, "outer edge of the radial bins (mm); light beyond is overflow",
        FormatNumber(defaults.tallies.radial.r_max), "MM", "Tallies");
    add("--bins", s->bins, "number of radial bins", std::to_string(defaults.tallies.radial.bins),
        "N", "Tallies");
    s->log_bins_flag.option =
        sub->add_flag(
               "--log-bins", s->log_bins,
               "logarithmic bins: [0, r_min), then log-spaced edges to r_max (default: linear)")
            ->group("Tallies");
    add("--r-min", s->r_min, "first logarithmic edge (mm); 0 = r_max * 1e-3", "0", "MM", "Tallies");
    add("--angle-bins", s->angle_bins, "bins of exit polar angle for Rd(r, theta) (0 = off)", "0",
        "N", "Tallies");
    add("--xy-bins", s->xy_bins, "cells per side of the Rd(x, y) map (0 = off)", "0", "N",
        "Tallies");
    add("--xy-half-width", s->xy_half_width, "half width of the Rd(x, y) map (mm)", "none", "MM",
        "Tallies");
    s->xy_multiple_flag.option =
        sub->add_flag("--xy-multiple", s->xy_multiple,
                      "a second Rd(x, y) map of the multiply scattered light only (columns "
                      "rd_multiple, rd_multiple_stderr of rd_xy.csv; default: off)")
            ->group("Tallies");
    add("--path-bins", s->path_bins, "bins of path length for Rd by path (0 = off)", "0", "N",
        "Tallies");
    add("--path-max", s->path_max, "largest path length binned (mm)", "none", "MM", "Tallies");
    add("--z-bins", s->z_bins,
        "bins of depth for absorption A(z) and A(r, z) (a_z.csv, a_rz.csv; 0 = off)", "0", "N",
        "Tallies");
    add("--dz", s->dz, "depth bin width of --z-bins (mm)", "none", "MM", "Tallies");
    add("--alpha-bins", s->alpha_bins,
        "bins of exit angle alpha in [0, 90] degrees for Rd(alpha), Tt(alpha), Rd(r, alpha), "
        "Tt(r, alpha) (rd_alpha.csv, ...; 0 = off)",
        "0", "N", "Tallies");
    add("--estimator", s->estimator, "weighted (implicit absorption + Russian roulette) or analog",
        mc::ToString(defaults.estimator), "weighted|analog", "Physics");
    add("--boundary", s->boundary,
        "at interfaces: random (one Fresnel reflect/transmit choice) or split (Fresnel weight "
        "split)",
        mc::ToString(defaults.boundary), "split|random", "Physics");
    add("--source", s->source, "pencil beam, or gaussian / flat circular beam",
        mc::ToString(defaults.source.kind), "pencil|gaussian|flat", "Physics");
    add("--beam-radius", s->beam_radius, "1/e^2 radius (gaussian) or disk radius (flat), mm", "0",
        "MM", "Physics");
    add("--incidence-angle", s->incidence_angle,
        "polar angle of incidence in the medium above (degrees, [0, 90)); refracted at entry", "0",
        "DEG", "Physics");
    return [s] { return RunMcCommand(*s); };
}

}  // namespace sssval::cli
