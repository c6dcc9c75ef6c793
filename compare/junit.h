#pragma once
// JUnit XML reports for CI systems (GitLab, Jenkins, GitHub test reporters).
//
// The format is the de-facto Ant/Surefire one every CI reader accepts: one <testsuites> root,
// one <testsuite> per gate spec, one <testcase> per check. A failed check carries a <failure>
// whose message states the measured value and the bound; a check that could not be evaluated
// (for example no resolved bin in its range) carries an <error>. All text is XML-escaped, and
// characters XML 1.0 forbids (control characters other than tab, LF, CR) are replaced by '?',
// so any message yields a well-formed file.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "compare/markup_escape.h"  // XmlEscape, for callers that add their own XML

namespace sssval {

struct JUnitTestCase {
    enum class Outcome { kPassed, kFailed, kError };
    std::string classname;  ///< e.g. "gate.skin1-R" (the case the check belongs to)
    std::string name;       ///< e.g. "bd l1 0.1-20 mfp <= 0.05"
    double seconds = 0.0;   ///< time spent on the check (MC run time goes to the suite)
    Outcome outcome = Outcome::kPassed;
    std::string message;     ///< one line: "measured 0.0612 > bound 0.05" (failures, errors)
    std::string details;     ///< longer text inside the element (optional)
    std::string system_out;  ///< evidence printed for passed checks too (optional)
};

struct JUnitSuite {
    std::string name;       ///< testsuite name, e.g. the spec's name
    std::string timestamp;  ///< ISO 8601, e.g. "2025-01-31T12:00:00"
    double seconds = 0.0;   ///< total wall time
    std::vector<std::pair<std::string, std::string>> properties;  ///< provenance
    std::vector<JUnitTestCase> cases;
};

/// \brief The complete XML document for one suite.
std::string ToJUnitXml(const JUnitSuite& suite);

/// \brief Writes the document to path atomically (a temporary file in the same directory,
///        then rename), so a reader never sees a half-written report.
/// \throw std::runtime_error naming the path when it cannot be written
void WriteJUnitXml(const JUnitSuite& suite, const std::string& path);

/// \brief The current local time as "YYYY-MM-DDTHH:MM:SS".
std::string IsoTimestampNow();

/// \brief A gate's suite before its cases (`sssval gate`, a profile or an image gate spec):
///        the spec's name, now, the wall time, and the spec file, version and git revision as
///        properties.
JUnitSuite GateSuite(const std::string& spec_name, const std::string& spec_source, double seconds);

/// \brief One gate check as a test case named "TITLE <= BOUND": an error when it was not
///        measured, else passed or failed; `details` goes to system-out when it passed and
///        into the failure (or error) otherwise.
JUnitTestCase GateCheckCase(std::string classname, const std::string& title, double bound,
                            bool measured, bool passed, std::string message, std::string details);

}  // namespace sssval
