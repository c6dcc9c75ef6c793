#pragma once
// What `sssval gate SPEC` prints for the checks of a profile or an image gate: one message per
// check (also the JUnit failure text) and one console table, so both kinds read alike.

#include <optional>
#include <span>
#include <string>

namespace sssval {

/// \brief "measured 0.0612 > bound 0.05" (or "<="), or "not evaluated: ERROR" without a
///        measured value.
std::string CheckMessage(const std::optional<double>& measured, double bound, bool passed,
                         const std::string& error);

/// \brief The verdict on one check of a gate (Check: GateCheck or ImageGateCheck, with a bound).
template <class Check>
struct CheckResult {
    Check check;
    std::string case_id;
    std::optional<double> measured;  ///< |metric|; absent when it could not be evaluated
    bool passed = false;
    std::string error;     ///< why it could not be evaluated (then passed = false)
    std::string evidence;  ///< e.g. "42 bins in [0.0946, 18.9) mm, max at r = 3.1 mm"

    /// \brief "measured 0.0612 > bound 0.05" (or "<="), or the error.
    std::string Message() const { return CheckMessage(measured, check.bound, passed, error); }
};

/// One check of a gate run, as the table shows it.
struct CheckTableRow {
    std::string case_id;
    std::string check;               ///< the check's title, e.g. "bd l1 0.1-20 mfp"
    std::optional<double> measured;  ///< absent: not evaluated (then `error` says why)
    double bound = 0.0;
    bool passed = false;
    std::string error;
    std::string note;  ///< shown in brackets after the verdict when not empty (validity flags)
};

/// \brief A header, one line per check (case, check, measured, bound, verdict: pass, FAIL or
///        ERROR (why)), then "NAME: P/N checks passed[, F failed][, E not evaluated] (S s)".
std::string FormatCheckTable(const std::string& gate_name, std::span<const CheckTableRow> rows,
                             double seconds);

}  // namespace sssval
