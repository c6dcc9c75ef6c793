// `sssval render --method mc`: the Monte Carlo ground-truth render (render/mc_renderer.h) of a
// scene, to a sample count or a target error, with checkpoints and --resume.
//
// Writes DIR/render.exr (every AOV with its standard error, provenance attributes),
// DIR/beauty.png (exposure 0: v clamped to [0, 1], sRGB; render/png_io.h), DIR/summary.json
// (method, spp, wall time, rays, steps, and each radiance AOV's image mean over the object mask
// with its standard error) and DIR/checkpoint.bin (the exact sums, for --resume).
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "cli/output.h"
#include "cli/parse.h"
#include "cli/processes.h"
#include "cli/render.h"
#include "cli/subcommands.h"
#include "core/errors.h"
#include "render/exr_io.h"
#include "render/mc_render_run.h"
#include "render/png_io.h"
#include "scene/scene_file.h"
#include "sssval/version.h"

namespace sssval::cli {

struct RenderMcSettings {
    std::string spp, target, time_limit, checkpoint_every, resume, long_flights, lights_inside,
        straight, split;
};

namespace {

namespace fs = std::filesystem;
constexpr const char* kCheckpointFile = "checkpoint.bin";

struct Plan {
    scene::Scene scene;
    render::McRenderOptions options;
    render::McRenderStop stop;
    render::McRenderSums start;
    double start_wall = 0.0;
    std::string out;
};

nlohmann::ordered_json Triple(const std::array<double, 3>& v) {
    return nlohmann::ordered_json::array({v[0], v[1], v[2]});
}

// --area-lights-from-inside's value and back: on, off, auto (nullopt: the scene decides).
// The one check of its values, for the option and for a checkpoint's header alike.
std::optional<bool> InsideOption(const std::string& text, const std::string& what) {
    if (text == "auto") return std::nullopt;
    if (text != "on" && text != "off")
        throw UsageError(DescribeBadValue(what, text, "must be on, off or auto"));
    return text == "on";
}

std::string InsideText(const std::optional<bool>& option) {
    return option ? (*option ? "on" : "off") : "auto";
}

void WriteOutputs(const Plan& plan, const render::McRenderOutcome& outcome, bool used_inside) {
    const render::AovImage image = render::McRenderImage(outcome.sums);
    const std::string hash = scene::SourceHash(plan.scene.source);
    const render::ExrAttributes attributes = {{"program", "sssval render"},
                                              {"sssval_version", kVersion},
                                              {"git", kGitRevision},
                                              {"scene", plan.scene.name},
                                              {"scene_hash", hash},
                                              {"method", "mc"},
                                              {"seed", std::to_string(plan.options.seed)},
                                              {"spp", std::to_string(outcome.sums.samples)}};
    render::WriteExr((fs::path(plan.out) / "render.exr").string(), image, attributes);
    render::WritePng((fs::path(plan.out) / "beauty.png").string(), image.Layer("beauty").mean,
                     image.Width(), image.Height(), 0.0);
    nlohmann::ordered_json summary;
    summary["method"] = "mc";
    summary["scene"] = plan.scene.name;
    summary["scene_hash"] = hash;
    summary["width"] = outcome.sums.width;
    summary["height"] = outcome.sums.height;
    summary["spp"] = outcome.sums.samples;
    summary["seed"] = plan.options.seed;
    summary["area_lights_from_inside"] = {
        {"option", InsideText(plan.options.area_lights_from_inside)}, {"used", used_inside}};
    summary["straight_through_expected"] = plan.options.straight_through_expected;
    summary["split_first_refraction"] = plan.options.split_first_refraction;
    summary["wall_seconds"] = outcome.wall_seconds;
    summary["prepare_seconds"] = outcome.prepare_seconds;
    summary["paths"] = outcome.sums.paths;
    summary["rays"] = outcome.sums.rays;
    summary["steps"] = outcome.sums.steps;
    summary["lost_paths"] = outcome.sums.lost_paths;
    summary["partial"] = outcome.stop_reason == "interrupted";
    summary["stop"] = {{"reason", outcome.stop_reason},
                       {"target_rel_error", plan.stop.target_rel_error},
                       {"worst_rel_error", outcome.worst_rel_error}};
    summary["aovs_over"] = "pixels with mask > 0 (all pixels when none)";
    nlohmann::ordered_json aovs;
    for (int a = 0; a < render::kRadianceAovs; ++a) {
        const auto aov = static_cast<render::RadianceAov>(a);
        const render::AovMean m = render::MaskedMean(outcome.sums, aov);
        aovs[render::AovName(aov)] = {{"mean", Triple(m.mean)}, {"stderr", Triple(m.std_error)}};
    }
    summary["aovs"] = aovs;
    summary["version"] = kVersion;
    summary["git"] = kGitRevision;
    summary["scene_source"] = nlohmann::ordered_json::parse(plan.scene.source);
    WriteFileAtomically("--out", (fs::path(plan.out) / "summary.json").string(),
                        summary.dump(2) + "\n");
}

// The stop rule as the checkpoint header holds it, and back.
nlohmann::json StopJson(const render::McRenderStop& stop) {
    return {{"spp", stop.spp},
            {"target_rel_error", stop.target_rel_error},
            {"time_limit", stop.time_limit}};
}

render::McRenderStop StopFromJson(const nlohmann::json& j) {
    render::McRenderStop stop;
    stop.spp = j.at("spp").get<std::uint64_t>();
    stop.target_rel_error = j.at("target_rel_error").get<double>();
    stop.time_limit = j.at("time_limit").get<double>();
    if (stop.spp < 1 || stop.spp > render::kMaxSpp)
        throw BadInput("spp " + std::to_string(stop.spp) + " outside [1, 2^32]");
    if (!(stop.target_rel_error >= 0.0 && stop.target_rel_error < 1.0))
        throw BadInput("target_rel_error outside [0, 1)");
    if (!(stop.time_limit >= 0.0 && std::isfinite(stop.time_limit)))
        throw BadInput("time_limit negative or not finite");
    return stop;
}

std::uint64_t ParseCount(const std::string& option, const std::string& text) {
    return static_cast<std::uint64_t>(ParseInteger(option, text, 1, 1ll << 32));
}

}  // namespace

std::shared_ptr<RenderMcSettings> AddRenderMcOptions(CLI::App& render) {
    auto s = std::make_shared<RenderMcSettings>();
    render.add_option("--spp", s->spp,
                      "mc: samples per pixel (with --target-rel-error: the most it may take) "
                      "[default 16; 2^32 with a target]");
    render.add_option("--target-rel-error", s->target,
                      "mc: stop when the beauty's mean over the mask has this relative standard "
                      "error (checked at 4, 8, 16, ... spp)");
    render.add_option("--time-limit", s->time_limit, "mc: stop after this many seconds");
    render.add_option("--checkpoint-every", s->checkpoint_every,
                      "mc: write DIR/checkpoint.bin this often (seconds) [default: at the end]");
    render.add_option("--chromatic-long-flights", s->long_flights,
                      "mc: inside a chromatic medium, favour the channels of longer free flights "
                      "by (sigma_t,min / sigma_t,c)^K when choosing each flight's channel, K in "
                      "[0, 4]; 0 is Cycles' rule (docs/guide/rendering.md) [default 0]");
    render.add_option("--area-lights-from-inside", s->lights_inside,
                      "mc: on = also reach quad and disc lights by next-event estimation from "
                      "every scattering event inside a medium; off = only by the paths that "
                      "leave the medium and hit them; auto = on where every translucent object "
                      "has at most one face plane such a light can lie above "
                      "(docs/guide/rendering.md) [default auto]");
    render.add_option("--straight-through", s->straight,
                      "mc: expected = inside a chromatic medium, the light seen straight through "
                      "it (no scattering) by its expectation where the exit ray meets only "
                      "emission; sampled = by the paths that pass (docs/guide/rendering.md) "
                      "[default expected]");
    render.add_option("--split-first-refraction", s->split,
                      "mc: on = where a camera path first enters a translucent object, trace "
                      "both the reflection (weight F_r) and the walk inside (weight 1 - F_r) "
                      "instead of one chosen at random (docs/guide/rendering.md) [default off]");
    render.add_option("--resume", s->resume,
                      "mc: continue the render in DIR to the spp, target and time limit it was "
                      "started with (--spp, --target-rel-error, --time-limit replace them; "
                      "--threads, --out may change)");
    return s;
}

int RunRenderMc(const RenderCommon& common, const RenderMcSettings& s) {
    Plan plan;
    nlohmann::json header;
    // Under mpirun (cli/processes.h) the processes share the rows of every pass; rank 0 alone
    // creates the output directory, shows progress and writes. Every process reads the scene
    // and checkpoint, and they agree on the outcome before the first collective
    // (AgreeOnSetup): a file missing on one process alone stops them all.
    const ProcessGroup& processes = Processes();
    const bool root = processes.IsRoot();
    render::McRenderControl control;
    std::optional<const render::RenderScene> prepared_scene;
    std::exception_ptr setup_error;
    try {
        plan.out = common.out;
        if (!s.resume.empty()) {
            const std::string path = (fs::path(s.resume) / kCheckpointFile).string();
            const render::McRenderCheckpoint c = render::ReadMcRenderCheckpoint(path);
            try {
                plan.scene = scene::ParseScene(c.header.at("scene_source").get<std::string>(),
                                               c.header.at("scene").get<std::string>());
                plan.scene.name = c.header.at("scene").get<std::string>();
                plan.options.seed = c.header.at("seed").get<std::uint64_t>();
                // Every header the results versions let through (ReadMcRenderCheckpoint) has
                // the settings the render continues with.
                plan.options.chromatic_long_flights =
                    c.header.at("chromatic_long_flights").get<double>();
                plan.options.area_lights_from_inside =
                    InsideOption(c.header.at("area_lights_from_inside").get<std::string>(),
                                 "area_lights_from_inside");
                plan.options.straight_through_expected =
                    c.header.at("straight_through_expected").get<bool>();
                // Checkpoints written before the option existed rendered without the split.
                plan.options.split_first_refraction =
                    c.header.value("split_first_refraction", false);
            } catch (const nlohmann::json::exception& e) {
                throw UsageError(path + ": bad checkpoint header: " + e.what());
            } catch (const BadInput& e) {
                throw UsageError(path + ": bad checkpoint header: " + e.what());
            }
            // The sums must be of the image the checkpoint's scene renders; the renderer's
            // own check would not name the file.
            if (c.sums.width != plan.scene.camera.width ||
                c.sums.height != plan.scene.camera.height)
                throw UsageError(path + ": the sums are of a " + std::to_string(c.sums.width) +
                                 "x" + std::to_string(c.sums.height) +
                                 " image, but the checkpoint's scene renders " +
                                 std::to_string(plan.scene.camera.width) + "x" +
                                 std::to_string(plan.scene.camera.height));
            // The render continues to the stop rule it was started with (as `sssval mc
            // --resume` continues to its own photon count); --spp, --target-rel-error and
            // --time-limit below replace it.
            try {
                plan.stop = StopFromJson(c.header.at("stop"));
            } catch (const std::exception& e) {
                throw UsageError(path + ": bad checkpoint header: key 'stop': " + e.what());
            }
            plan.start = c.sums;
            plan.start_wall = c.wall_seconds;
            if (!common.scene.empty() || !common.width.empty() || !common.height.empty() ||
                !common.seed.empty() || !s.long_flights.empty() || !s.lights_inside.empty() ||
                !s.straight.empty() || !s.split.empty())
                throw UsageError(
                    "--resume: the scene, size, seed, --chromatic-long-flights, "
                    "--area-lights-from-inside, --straight-through and --split-first-refraction "
                    "are the checkpoint's");
            if (!(plan.options.chromatic_long_flights >= 0.0 &&
                  plan.options.chromatic_long_flights <= render::kMaxChromaticLongFlights))
                throw UsageError(path +
                                 ": bad checkpoint header: chromatic_long_flights outside [0, 4]");
            if (common.out == "render_out") plan.out = s.resume;
        } else {
            plan.scene = LoadRenderScene(common);
            if (!common.seed.empty())
                plan.options.seed =
                    static_cast<std::uint64_t>(ParseInteger("--seed", common.seed, 0, 1ll << 62));
            if (!s.long_flights.empty()) {
                plan.options.chromatic_long_flights =
                    ParseNumber("--chromatic-long-flights", s.long_flights);
                if (!(plan.options.chromatic_long_flights >= 0.0 &&
                      plan.options.chromatic_long_flights <= render::kMaxChromaticLongFlights))
                    throw UsageError(DescribeBadValue("--chromatic-long-flights", s.long_flights,
                                                      "must be in [0, 4]"));
            }
            if (!s.lights_inside.empty())
                plan.options.area_lights_from_inside =
                    InsideOption(s.lights_inside, "--area-lights-from-inside");
            if (!s.straight.empty()) {
                if (s.straight != "expected" && s.straight != "sampled")
                    throw UsageError(DescribeBadValue("--straight-through", s.straight,
                                                      "must be expected or sampled"));
                plan.options.straight_through_expected = s.straight == "expected";
            }
            if (!s.split.empty()) {
                if (s.split != "on" && s.split != "off")
                    throw UsageError(
                        DescribeBadValue("--split-first-refraction", s.split, "must be on or off"));
                plan.options.split_first_refraction = s.split == "on";
            }
        }
        CheckRenderMemory(plan.scene, true, false);  // before the sums are allocated
        if (!common.threads.empty())
            plan.options.threads =
                static_cast<int>(ParseInteger("--threads", common.threads, 0, 4096));
        if (!s.target.empty()) {
            plan.stop.target_rel_error = ParseNumber("--target-rel-error", s.target);
            if (!(plan.stop.target_rel_error > 0.0 && plan.stop.target_rel_error < 1.0))
                throw UsageError(
                    DescribeBadValue("--target-rel-error", s.target, "must be in (0, 1)"));
            plan.stop.spp = std::uint64_t{1} << 32;
        }
        if (!s.spp.empty()) plan.stop.spp = ParseCount("--spp", s.spp);
        if (!s.time_limit.empty()) {
            plan.stop.time_limit = ParseNumber("--time-limit", s.time_limit);
            if (!(plan.stop.time_limit > 0.0))
                throw UsageError(DescribeBadValue("--time-limit", s.time_limit, "must be > 0"));
        }
        control.processes = &processes;
        control.progress = root && !common.quiet;
        if (!s.checkpoint_every.empty()) {
            control.checkpoint_every = ParseNumber("--checkpoint-every", s.checkpoint_every);
            if (!(control.checkpoint_every > 0.0))
                throw UsageError(
                    DescribeBadValue("--checkpoint-every", s.checkpoint_every, "must be > 0"));
        }
        if (plan.start.width == 0) {
            plan.start = render::McRenderSums(plan.scene.camera.width, plan.scene.camera.height);
        }
        if (plan.start.samples > plan.stop.spp)
            throw UsageError("--spp " + std::to_string(plan.stop.spp) + ": the checkpoint has " +
                             std::to_string(plan.start.samples) + " already");
        prepared_scene.emplace(plan.scene);  // validates meshes before any output
        if (root) PrepareRenderOut(plan.out);
    } catch (...) {
        setup_error = std::current_exception();
    }
    AgreeOnSetup(setup_error);
    const render::RenderScene& prepared = *prepared_scene;
    if (root) control.checkpoint_path = (fs::path(plan.out) / kCheckpointFile).string();

    header["scene"] = plan.scene.name;
    header["scene_source"] = plan.scene.source;
    header["seed"] = plan.options.seed;
    header["chromatic_long_flights"] = plan.options.chromatic_long_flights;
    header["area_lights_from_inside"] = InsideText(plan.options.area_lights_from_inside);
    header["straight_through_expected"] = plan.options.straight_through_expected;
    header["split_first_refraction"] = plan.options.split_first_refraction;
    header["version"] = kVersion;
    header["git"] = kGitRevision;
    header["stop"] = StopJson(plan.stop);
    const render::McRenderOutcome outcome = render::RunMcRender(
        prepared, plan.options, plan.stop, plan.start, plan.start_wall, control, header);
    if (!root) return outcome.stop_reason == "interrupted" ? 128 + outcome.signal : 0;
    if (outcome.sums.samples == 0) {
        std::fprintf(stderr, "sssval: render: stopped before the first pass; nothing written\n");
        return outcome.signal ? 128 + outcome.signal : 1;
    }
    WriteOutputs(plan, outcome, render::AreaLightsFromInside(prepared, plan.options));
    if (!common.quiet) {
        const render::AovMean m = render::MaskedMean(outcome.sums, render::kBeauty);
        std::printf("beauty (mask mean) %.6g %.6g %.6g +- %.2g %.2g %.2g; %llu spp, %.3g s\n",
                    m.mean[0], m.mean[1], m.mean[2], m.std_error[0], m.std_error[1], m.std_error[2],
                    static_cast<unsigned long long>(outcome.sums.samples), outcome.wall_seconds);
    }
    if (outcome.stop_reason == "interrupted") return 128 + outcome.signal;
    return 0;
}

}  // namespace sssval::cli
