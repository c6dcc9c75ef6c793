#pragma once
// Numbers in messages and provenance lines: one formatter instead of a copy per file.

#include <string>

namespace sssval {

/// \brief v with `digits` significant digits as std::ostream prints it ("0.1235", "1e-05",
/// "inf"); digits = 17 reads back as the same double.
std::string FormatSignificant(double v, int digits);

/// \brief Throws std::invalid_argument("<field> = <value>: <requirement>"), the value with 17
/// significant digits: the one message format of every Validate() and option check.
[[noreturn]] void RejectValue(const std::string& field, double value,
                              const std::string& requirement);

}  // namespace sssval
