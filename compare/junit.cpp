#include "compare/junit.h"

#include <ctime>
#include <sstream>

#include "core/atomic_file.h"
#include "core/format.h"
#include "sssval/version.h"

namespace sssval {
namespace {

// Seconds with millisecond resolution, the precision CI readers display.
std::string Seconds(double s) {
    std::ostringstream out;
    out.setf(std::ios::fixed);
    out.precision(3);
    out << (s > 0 ? s : 0.0);
    return out.str();
}

}  // namespace

std::string ToJUnitXml(const JUnitSuite& suite) {
    int failures = 0, errors = 0;
    for (const JUnitTestCase& c : suite.cases) {
        failures += c.outcome == JUnitTestCase::Outcome::kFailed;
        errors += c.outcome == JUnitTestCase::Outcome::kError;
    }
    const std::string counts = " tests=\"" + std::to_string(suite.cases.size()) + "\" failures=\"" +
                               std::to_string(failures) + "\" errors=\"" + std::to_string(errors) +
                               "\"";
    std::ostringstream xml;
    xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    xml << "<testsuites name=\"" << XmlEscape(suite.name) << "\"" << counts << " time=\""
        << Seconds(suite.seconds) << "\">\n";
    xml << "  <testsuite name=\"" << XmlEscape(suite.name) << "\"" << counts
        << " skipped=\"0\" time=\"" << Seconds(suite.seconds) << "\" timestamp=\""
        << XmlEscape(suite.timestamp) << "\">\n";
    if (!suite.properties.empty()) {
        xml << "    <properties>\n";
        for (const auto& [key, value] : suite.properties)
            xml << "      <property name=\"" << XmlEscape(key) << "\" value=\"" << XmlEscape(value)
                << "\"/>\n";
        xml << "    </properties>\n";
    }
    for (const JUnitTestCase& c : suite.cases) {
        xml << "    <testcase classname=\"" << XmlEscape(c.classname) << "\" name=\""
            << XmlEscape(c.name) << "\" time=\"" << Seconds(c.seconds) << "\"";
        const bool passed = c.outcome == JUnitTestCase::Outcome::kPassed;
        if (passed && c.system_out.empty()) {
            xml << "/>\n";
            continue;
        }
        xml << ">\n";
        if (!passed) {
            const char* tag = c.outcome == JUnitTestCase::Outcome::kFailed ? "failure" : "error";
            const char* type =
                c.outcome == JUnitTestCase::Outcome::kFailed ? "BoundExceeded" : "NotEvaluated";
            xml << "      <" << tag << " message=\"" << XmlEscape(c.message) << "\" type=\"" << type
                << "\">" << XmlEscape(c.details.empty() ? c.message : c.details) << "</" << tag
                << ">\n";
        }
        if (!c.system_out.empty())
            xml << "      <system-out>" << XmlEscape(c.system_out) << "</system-out>\n";
        xml << "    </testcase>\n";
    }
    xml << "  </testsuite>\n</testsuites>\n";
    return xml.str();
}

void WriteJUnitXml(const JUnitSuite& suite, const std::string& path) {
    WriteFileAtomically(path, ToJUnitXml(suite));
}

std::string IsoTimestampNow() {
    const std::time_t now = std::time(nullptr);
    std::tm local{};
    localtime_r(&now, &local);
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &local);
    return buffer;
}

JUnitSuite GateSuite(const std::string& spec_name, const std::string& spec_source, double seconds) {
    JUnitSuite suite;
    suite.name = spec_name;
    suite.timestamp = IsoTimestampNow();
    suite.seconds = seconds;
    suite.properties = {
        {"spec", spec_source}, {"sssval_version", kVersion}, {"sssval_git", kGitRevision}};
    return suite;
}

JUnitTestCase GateCheckCase(std::string classname, const std::string& title, double bound,
                            bool measured, bool passed, std::string message, std::string details) {
    JUnitTestCase t;
    t.classname = std::move(classname);
    t.name = title + " <= " + FormatSignificant(bound, 4);
    t.outcome = !measured ? JUnitTestCase::Outcome::kError
                : passed  ? JUnitTestCase::Outcome::kPassed
                          : JUnitTestCase::Outcome::kFailed;
    t.message = std::move(message);
    (passed ? t.system_out : t.details) = std::move(details);
    return t;
}

}  // namespace sssval
