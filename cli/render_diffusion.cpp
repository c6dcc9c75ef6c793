// `sssval render --method diffusion`: the thesis's diffusion shading pipeline (issue 9, not
// built yet): the option is refused with exit 2 until render/ has the pipeline.
#include "cli/render.h"
#include "cli/subcommands.h"

namespace sssval::cli {

struct RenderDiffusionSettings {};

std::shared_ptr<RenderDiffusionSettings> AddRenderDiffusionOptions(CLI::App&) {
    return std::make_shared<RenderDiffusionSettings>();
}

int RunRenderDiffusion(const RenderCommon&, const RenderDiffusionSettings&) {
    throw UsageError("--method diffusion: the diffusion pipeline is not part of this build yet");
}

}  // namespace sssval::cli
