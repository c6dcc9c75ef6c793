#pragma once
// The result object of sssval.mc and sssval.load_mc: one Monte Carlo result, read the way
// `sssval compare` reads a result directory (mc/run/output.h), so a fresh run and a loaded one
// are the same type with the same numbers.

#include <optional>

#include "mc/results.h"
#include "mc/run/output.h"

namespace sssval::python {

struct McResultObject {
    McResultFile file;
    /// The full summary of a run made in this process (with the optional angle, xy and path
    /// tallies); absent for a loaded directory.
    std::optional<mc::Results> results;
};

}  // namespace sssval::python
