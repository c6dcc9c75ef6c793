// MCML output files as a Monte Carlo reference (`sssval compare --mco FILE.mco`):
// mc/run/mcml_output.h read through compare/mc_tallies.h, the reference compare builds.
#include "compare/mc_tallies.h"
#include "fuzz/fuzz_target.h"

SSSVAL_FUZZ_TARGET(mco) {
    (void)sssval::McoReferenceFromFile(sssval::fuzz::FuzzInputFile(data, ".mco"));
}
