#include "compare/check_table.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "core/format.h"

namespace sssval {

std::string CheckMessage(const std::optional<double>& measured, double bound, bool passed,
                         const std::string& error) {
    if (!measured) return "not evaluated: " + error;
    return "measured " + FormatSignificant(*measured, 4) + (passed ? " <= " : " > ") + "bound " +
           FormatSignificant(bound, 4);
}

std::string FormatCheckTable(const std::string& gate_name, std::span<const CheckTableRow> rows,
                             double seconds) {
    std::size_t case_width = 4, check_width = 5;
    for (const CheckTableRow& r : rows) {
        case_width = std::max(case_width, r.case_id.size());
        check_width = std::max(check_width, r.check.size());
    }
    std::ostringstream out;
    // Case and check left-aligned in columns as wide as their longest entry, the numbers
    // right-aligned in 10 characters; streams, not a fixed buffer: an error may be long.
    const auto line = [&](const std::string& case_id, const std::string& check,
                          const std::string& measured, const std::string& bound,
                          const std::string& verdict) {
        out << std::left << std::setw(static_cast<int>(case_width)) << case_id << "  "
            << std::setw(static_cast<int>(check_width)) << check << "  " << std::right
            << std::setw(10) << measured << "  " << std::setw(10) << bound << "  " << verdict
            << "\n";
    };
    line("case", "check", "measured", "bound", "verdict");
    std::size_t failed = 0, errors = 0;
    for (const CheckTableRow& r : rows) {
        std::string verdict = !r.measured ? "ERROR (" + r.error + ")" : r.passed ? "pass" : "FAIL";
        if (!r.note.empty()) verdict += "  [" + r.note + "]";
        failed += r.measured && !r.passed;
        errors += !r.measured;
        line(r.case_id, r.check, r.measured ? FormatSignificant(*r.measured, 4) : "-",
             FormatSignificant(r.bound, 4), verdict);
    }
    out << gate_name << ": " << rows.size() - failed - errors << "/" << rows.size()
        << " checks passed";
    if (failed) out << ", " << failed << " failed";
    if (errors) out << ", " << errors << " not evaluated";
    out << " (" << FormatSignificant(seconds, 4) << " s)\n";
    return out.str();
}

}  // namespace sssval
