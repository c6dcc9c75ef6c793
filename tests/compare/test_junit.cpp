// JUnit XML writer: the report reads back with an independent XML reader and says what the
// checks said, including messages that need escaping.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compare/junit.h"
#include "tests/support/xml_reader.h"

using sssval::JUnitSuite;
using sssval::JUnitTestCase;
using sssval::test::XmlReader;

namespace {

JUnitSuite ExampleSuite() {
    JUnitSuite suite;
    suite.name = "gate <default> & \"friends\"";
    suite.timestamp = "2025-01-31T12:00:00";
    suite.seconds = 1.25;
    suite.properties = {{"spec", "data/gates/default.json"}, {"git", "abc'123"}};
    suite.cases.push_back({"gate.skin1-R", "bd R l1 all [0.1,20) mfp", 0.002,
                           JUnitTestCase::Outcome::kPassed, "", "", "measured 0.01 <= bound 0.05"});
    suite.cases.push_back(
        {"gate.skin1-R", "dipole R l1 < 1 & > 0", 0.003, JUnitTestCase::Outcome::kFailed,
         "measured 0.0612 > bound 0.05 <bad> & \"quoted\"", "line1\nline2 \x01 control", ""});
    suite.cases.push_back({"gate.slab", "qd T l1", 0.0, JUnitTestCase::Outcome::kError,
                           "no resolved bin in range", "", ""});
    return suite;
}

}  // namespace

TEST_CASE("XmlEscape escapes markup and replaces forbidden characters", "[junit]") {
    CHECK(sssval::XmlEscape("a<b>&\"c'") == "a&lt;b&gt;&amp;&quot;c&apos;");
    // Tab, LF and CR are legal XML characters; other C0 controls are not, even as references.
    CHECK(sssval::XmlEscape(std::string("x\ty\nz\r\x01\x1f\x7f", 9)) == "x\ty\nz\r???");
}

TEST_CASE("JUnit XML reads back with one testcase per check", "[junit]") {
    const JUnitSuite suite = ExampleSuite();
    const auto root = XmlReader::Parse(sssval::ToJUnitXml(suite));
    REQUIRE(root->name == "testsuites");
    CHECK(root->Attr("tests") == "3");
    CHECK(root->Attr("failures") == "1");
    CHECK(root->Attr("errors") == "1");
    const auto suites = root->Children("testsuite");
    REQUIRE(suites.size() == 1);
    const auto& ts = *suites[0];
    CHECK(ts.Attr("name") == suite.name);  // escaped on write, decoded on read: round trip
    CHECK(ts.Attr("tests") == "3");
    CHECK(ts.Attr("time") == "1.250");
    CHECK(ts.Attr("timestamp") == suite.timestamp);
    const auto props = ts.Children("properties");
    REQUIRE(props.size() == 1);
    REQUIRE(props[0]->Children("property").size() == 2);
    CHECK(props[0]->Children("property")[1]->Attr("value") == "abc'123");

    const auto cases = ts.Children("testcase");
    REQUIRE(cases.size() == 3);
    CHECK(cases[0]->Attr("classname") == "gate.skin1-R");
    CHECK(cases[0]->Children("failure").empty());
    REQUIRE(cases[0]->Children("system-out").size() == 1);
    CHECK(cases[0]->Children("system-out")[0]->text == "measured 0.01 <= bound 0.05");

    CHECK(cases[1]->Attr("name") == "dipole R l1 < 1 & > 0");
    const auto failure = cases[1]->Children("failure");
    REQUIRE(failure.size() == 1);
    CHECK(failure[0]->Attr("message") == "measured 0.0612 > bound 0.05 <bad> & \"quoted\"");
    CHECK(failure[0]->text == "line1\nline2 ? control");

    const auto error = cases[2]->Children("error");
    REQUIRE(error.size() == 1);
    CHECK(error[0]->Attr("message") == "no resolved bin in range");
    CHECK(cases[2]->Children("failure").empty());
}

TEST_CASE("The XML reader used above rejects malformed documents", "[junit]") {
    // Guards the test itself: if the reader accepted anything, the read-back proved nothing.
    CHECK_THROWS(XmlReader::Parse("<a><b></a>"));
    CHECK_THROWS(XmlReader::Parse("<a x=1/>"));
    CHECK_THROWS(XmlReader::Parse("<a>x & y</a>"));
    CHECK_THROWS(XmlReader::Parse("<a>\x01</a>"));
    CHECK_THROWS(XmlReader::Parse("<a x=\"1\" x=\"2\"/>"));
    CHECK_THROWS(XmlReader::Parse("<a/><b/>"));
    CHECK_NOTHROW(XmlReader::Parse("<?xml version=\"1.0\"?>\n<a x='&lt;'>t&amp;<b/></a>\n"));
}

TEST_CASE("WriteJUnitXml writes the file atomically and fails cleanly", "[junit]") {
    const auto dir = std::filesystem::temp_directory_path() / "sssval_test_junit";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "report.xml").string();
    sssval::WriteJUnitXml(ExampleSuite(), path);
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    CHECK(text.str() == sssval::ToJUnitXml(ExampleSuite()));
    // Only the report itself: no temporary file left behind.
    CHECK(std::distance(std::filesystem::directory_iterator(dir), {}) == 1);

    const std::string bad = (dir / "missing-dir" / "report.xml").string();
    CHECK_THROWS_WITH(sssval::WriteJUnitXml(ExampleSuite(), bad), Catch::Contains(bad));
    CHECK(!std::filesystem::exists(bad));
    std::filesystem::remove_all(dir);
}
