// The MC checkpoint (`sssval mc --resume DIR`): mc/run/run_loop.h.
#include "fuzz/fuzz_target.h"
#include "mc/results.h"
#include "mc/run/run_loop.h"

SSSVAL_FUZZ_TARGET(checkpoint) {
    const sssval::McCheckpoint checkpoint =
        sssval::ParseMcCheckpoint(std::string(data), "fuzz/checkpoint.json");
    // What a resume does next with an accepted checkpoint.
    (void)sssval::mc::Summarize(checkpoint.state.tally, checkpoint.config.simulation);
}
