// The MC renderer's checkpoint (`sssval render --method mc --resume`): render/mc_render_run.h.
#include "fuzz/fuzz_target.h"
#include "render/mc_render_run.h"

SSSVAL_FUZZ_TARGET(render_checkpoint) {
    (void)sssval::render::ReadMcRenderCheckpoint(sssval::fuzz::FuzzInputFile(data, ".bin"));
}
