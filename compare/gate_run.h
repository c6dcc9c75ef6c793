#pragma once
// Evaluating a gate spec (compare/gate_spec.h): one Monte Carlo reference per case (supplied by
// the caller, normally from the MC cache), the comparison of the rows the checks name, and one
// pass/fail verdict per check. The CLI (cli/gate.cpp) prints the table and writes the
// JUnit XML; this file holds the rules, so tests can drive them with synthetic tallies.
//
// A check passes when its metric is defined and |metric| <= bound. A metric that cannot be
// evaluated (the model rejected the medium, no bin in the range, no resolved bin for
// max_rel_error, no MC total) is an error, which fails the gate like a failed check: a gate
// that silently skips what it cannot measure would pass broken builds.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compare/check_table.h"
#include "compare/comparison.h"
#include "compare/gate_spec.h"
#include "compare/junit.h"
#include "compare/mc_reference.h"

namespace sssval {

/// The verdict on one check, with what the profile gates add.
struct GateCheckResult : CheckResult<GateCheck> {
    unsigned flags = kValid;  ///< model validity flags over the bins used
    double seconds = 0.0;     ///< model evaluation time of the row (for JUnit)
};

/// The Monte Carlo reference and the comparison of one case. The result owns a copy of its
/// case: a GateResult may outlive the spec it was computed from (issue 14, point 1).
struct GateCaseResult {
    GateCase gate_case;
    MediumComparison comparison;
};

struct GateResult {
    std::vector<GateCaseResult> cases;
    std::vector<GateCheckResult> checks;
    int failed = 0;  ///< checks over their bound
    int errors = 0;  ///< checks that could not be evaluated
    double seconds = 0.0;
    bool Passed() const { return failed == 0 && errors == 0; }
};

/// \brief The registry models the checks of case `index` need (the models of their rows).
std::vector<const ModelInfo*> ModelsForCase(const GateSpec& spec, std::size_t index);

/// \brief Evaluates one check against the comparison of its case.
GateCheckResult EvaluateCheck(const GateCheck& check, const GateCase& gate_case,
                              const MediumComparison& comparison);

/// \brief Runs every case (MC from provider) and evaluates every check, in spec order.
/// MC references are obtained one case after another; the comparisons then run in parallel
/// over cases on `jobs` threads (0 = all cores); the result does not depend on it.
/// \param progress optional, called with a line per case before its MC
GateResult RunGate(const GateSpec& spec, const McReferenceProvider& provider,
                   const std::function<void(const std::string&)>& progress = {}, int jobs = 0);

/// \brief The console table: one line per check (case, check, measured, bound, verdict).
std::string FormatGateTable(const GateSpec& spec, const GateResult& result);

/// \brief The JUnit suite: one testcase per check, provenance as properties.
JUnitSuite GateJUnitSuite(const GateSpec& spec, const GateResult& result);

}  // namespace sssval
