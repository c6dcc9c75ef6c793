#pragma once
// Numbers in messages and provenance lines: one formatter instead of a copy per file.

#include <string>

namespace sssval {

/// \brief v with `digits` significant digits as std::ostream prints it ("0.1235", "1e-05",
/// "inf"); digits = 17 reads back as the same double.
std::string FormatSignificant(double v, int digits);

}  // namespace sssval
