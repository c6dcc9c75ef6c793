// `sssval mc --mci FILE.mci` (mc_mci.h).
#include "cli/mc_mci.h"

#include <csignal>
#include <cstdio>
#include <filesystem>

#include "cli/output.h"
#include "mc/run/mcml_input.h"
#include "mc/run/mcml_output.h"
#include "mc/run/output.h"
#include "mc/run/run_loop.h"
#include "sssval/version.h"

namespace sssval::cli {
namespace {

namespace fs = std::filesystem;

// The provenance lines of an .mco, in its '#' comment block.
std::vector<std::string> McoComments(const McRunRecord& record, const std::string& mci) {
    const mc::SimulationConfig& sim = record.config.simulation;
    char time[128];
    std::snprintf(time, sizeof time, "User time: %.3f sec = %.4f hr.  Simulation time of this run.",
                  record.wall_seconds, record.wall_seconds / 3600.0);
    return {
        time,
        std::string("Written by sssval mc --mci ") + mci + " (sssval " + kVersion + ", git " +
            kGitRevision + "), seed " + std::to_string(sim.seed) + ", estimator " +
            mc::ToString(sim.estimator) + ", boundary " + mc::ToString(sim.boundary) +
            ", roulette " + std::to_string(sim.roulette.threshold) + "/" +
            std::to_string(sim.roulette.survival) + ": unbiased, as MCML's scheme is.",
        "MCML's units and bins (cm); overflow beyond the grid is in the last bins, as in MCML.",
        "A_l is the exact absorption per layer (MCML: by the layer of each z bin's centre).",
        "Standard errors of every value: see the .sssval directory beside this file.",
    };
}

}  // namespace

int RunMciFile(const std::string& path, const MciRunOptions& options) {
    std::vector<MciRun> runs = LoadMci(path);  // every run checked before any runs
    for (MciRun& run : runs) {
        mc::SimulationConfig& sim = run.config.simulation;
        if (options.seed) sim.seed = *options.seed;
        if (options.estimator) sim.estimator = *options.estimator;
        if (options.boundary) sim.boundary = *options.boundary;
        ValidateMcConfig(run.config);
    }
    OutputDirectory out_dir("--out", options.out_dir);
    for (const MciRun& run : runs) {
        const fs::path mco = fs::path(options.out_dir) / run.output_name;
        const fs::path details = fs::path(mco.string() + ".sssval");
        CheckOutputFile("--mci", mco.string());
        McRunControl control;
        control.threads = options.threads;
        control.progress = options.progress;
        if (!options.quiet)
            std::fprintf(stderr, "sssval mc: %s: run '%s', %llu photons\n", path.c_str(),
                         run.output_name.c_str(), static_cast<unsigned long long>(run.photons));
        McRunOutcome outcome = RunMc(run.config, McRunState{}, control);
        if (outcome.signal != 0) {
            std::fprintf(stderr, "sssval mc: interrupted; %s not written\n", mco.string().c_str());
            return 128 + outcome.signal;
        }
        OutputDirectory details_dir("--mci", details.string());
        WriteMcOutputs(details.string(), outcome.record);
        details_dir.Keep();
        const McoData data = McoFromTally(run, outcome.state.tally);
        WriteFileAtomically("--mci", mco.string(),
                            McoText(data, McoComments(outcome.record, path)));
        out_dir.Keep();
        if (!options.quiet)
            std::printf("sssval mc: %s: Rsp %.6g Rd %.6g A %.6g Tt %.6g (%s)\n",
                        mco.string().c_str(), data.rsp, data.rd, data.a, data.tt,
                        details.string().c_str());
    }
    return 0;
}

}  // namespace sssval::cli
