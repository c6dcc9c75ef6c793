// `sssval render SCENE --method mc|diffusion`: renders a scene file or a built-in scene
// (data/scenes/) with the Monte Carlo ground truth or the diffusion pipeline
// (docs/design.md#the-command-line, docs/rendering.md). The options of each method are in
// render_mc.cpp and render_diffusion.cpp.
#include "cli/render.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "cli/parse.h"
#include "cli/subcommands.h"
#include "cli/user_models.h"
#include "core/errors.h"
#include "render/memory_estimate.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"

namespace sssval::cli {

namespace fs = std::filesystem;

scene::Scene LoadRenderScene(const RenderCommon& common) {
    if (common.scene.empty()) throw UsageError("--scene: a scene file or built-in name is needed");
    scene::Scene s = scene::ReadScene(common.scene);
    const int max = scene::kMaxCameraResolution;
    if (!common.width.empty())
        s.camera.width = static_cast<int>(ParseInteger("--width", common.width, 1, max));
    if (!common.height.empty())
        s.camera.height = static_cast<int>(ParseInteger("--height", common.height, 1, max));
    s.source = scene::CanonicalSceneJson(s);  // provenance and checkpoints hold the size used
    // Each mesh file is read (and repaired) once, here; a mesh whose holes are closed says how
    // much surface was guessed.
    for (const std::string& repair : scene::LoadMeshFiles(s))
        if (!common.quiet) std::fprintf(stderr, "sssval: %s\n", repair.c_str());
    return s;
}

void CheckRenderMemory(const scene::Scene& scene, bool mc, bool diffusion) {
    const std::uint64_t pixels =
        static_cast<std::uint64_t>(scene.camera.width) * scene.camera.height;
    const std::uint64_t per_pixel = (mc ? render::McRenderBytesPerPixel() : 0) +
                                    (diffusion ? render::DiffusionRenderBytesPerPixel() : 0);
    const std::string method = mc && diffusion ? "mc and diffusion" : mc ? "mc" : "diffusion";
    try {
        render::CheckRenderFitsInMemory("a " + std::to_string(scene.camera.width) + "x" +
                                            std::to_string(scene.camera.height) + " " + method +
                                            " render (--width, --height or the scene's camera)",
                                        pixels * per_pixel);
    } catch (const BadInput& e) {
        throw UsageError(e.what());
    }
}

void PrepareRenderOut(const std::string& out) {
    std::error_code error;
    const bool existed = fs::exists(out, error);
    fs::create_directories(out, error);
    if (error || !fs::is_directory(out))
        throw UsageError("--out '" + out + "': cannot create the directory" +
                         (error ? ": " + error.message() : std::string()));
    if (access(out.c_str(), W_OK | X_OK) != 0) {
        if (!existed) fs::remove(out, error);
        throw UsageError("--out '" + out + "': the directory is not writable");
    }
}

Action AddRenderCommand(CLI::App& app) {
    CLI::App* sub = app.add_subcommand(
        "render",
        "Render a scene: Monte Carlo ground truth (--method mc) or the diffusion "
        "pipeline (--method diffusion)");
    auto common = std::make_shared<RenderCommon>();
    auto list = std::make_shared<bool>(false);
    sub->add_option("scene", common->scene, "Scene file or built-in scene name");
    sub->add_option("--scene", common->scene, "The same, as an option");
    sub->add_option("--method", common->method, "mc (ground truth) or diffusion")
        ->default_val("mc");
    sub->add_option("--width", common->width, "Image width (pixels); default: the scene's");
    sub->add_option("--height", common->height, "Image height (pixels); default: the scene's");
    sub->add_option("--out", common->out, "Output directory")->default_val("render_out");
    sub->add_option("--seed", common->seed, "Philox seed [default 1]");
    sub->add_option("--threads", common->threads, "Worker threads, 0 = all cores [default 0]");
    sub->add_flag("--quiet", common->quiet, "No progress line and no result lines");
    sub->add_flag("--list-scenes", *list, "List the built-in scenes and exit");
    auto mc = AddRenderMcOptions(*sub);
    auto diffusion = AddRenderDiffusionOptions(*sub);
    return WithUserModels(*sub, [common, list, mc, diffusion]() {
        if (*list) {
            for (const scene::BuiltInScene& s : scene::BuiltInScenes())
                std::printf("%-16s %s\n", s.name.c_str(), s.description.c_str());
            return 0;
        }
        if (common->method == "mc") return RunRenderMc(*common, *mc);
        if (common->method == "diffusion") return RunRenderDiffusion(*common, *diffusion);
        throw UsageError(DescribeBadValue("--method", common->method, "must be mc or diffusion"));
    });
}

}  // namespace sssval::cli
