// The image gate spec (`sssval gate SPEC` with "image_checks"): compare/image/image_gate_spec.h.
// Scene names resolve to the built-in scenes; a relative scene path to a folder that does not
// exist, so an input cannot reach files next to the fuzzer.
#include "compare/image/image_gate_spec.h"
#include "fuzz/fuzz_target.h"

SSSVAL_FUZZ_TARGET(image_gate_spec) {
    const sssval::ImageGateSpec spec =
        sssval::ParseImageGateSpec(std::string(data), "fuzz.json", "/nonexistent-fuzz-dir");
    for (const sssval::ImageGateCheck& check : spec.checks) (void)check.Title();
}
