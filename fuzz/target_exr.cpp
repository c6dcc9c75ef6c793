// EXR images (`sssval imgdiff`, environment maps): render/exr_io.h.
#include "fuzz/fuzz_target.h"
#include "render/exr_io.h"

SSSVAL_FUZZ_TARGET(exr) {
    (void)sssval::render::ReadExr(sssval::fuzz::FuzzInputFile(data, ".exr"));
}
