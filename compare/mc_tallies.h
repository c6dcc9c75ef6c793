#pragma once
// From an MC result file (mc/run/output.h) to what a comparison needs (comparison.h): the
// radial bins and totals of the scattered light, and the exact entry transmittance that puts
// the models per incident photon.

#include "compare/comparison.h"
#include "mc/run/output.h"

namespace sssval {

/// \brief The tallies a comparison needs, from a result read back.
/// \param from_cache recorded in the tallies' provenance
McTallies McTalliesFromResult(const McResultFile& result, bool from_cache);

}  // namespace sssval
