// The gate spec (`sssval gate SPEC`): compare/gate_spec.h.
#include "compare/gate_spec.h"
#include "fuzz/fuzz_target.h"

SSSVAL_FUZZ_TARGET(gate_spec) {
    const sssval::GateSpec spec = sssval::ParseGateSpec(std::string(data), "fuzz.json");
    for (const sssval::GateCheck& check : spec.checks) (void)check.Title();
}
