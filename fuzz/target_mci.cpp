// MCML input files (`sssval mc --mci FILE.mci`): mc/run/mcml_input.h. The CLI checks every
// run's configuration before it runs any, as here.
#include "fuzz/fuzz_target.h"
#include "mc/run/mcml_input.h"

SSSVAL_FUZZ_TARGET(mci) {
    for (const sssval::MciRun& run : sssval::ParseMci(std::string(data), "fuzz.mci"))
        sssval::ValidateMcConfig(run.config);
}
