// compare/check_table: the console table and messages both gates print.
#include <catch2/catch.hpp>
#include <sstream>
#include <vector>

#include "compare/check_table.h"

using namespace sssval;

TEST_CASE("FormatCheckTable: aligned columns, verdicts, notes and the count line", "[gate]") {
    const std::vector<CheckTableRow> rows = {
        {"skin1-R", "bd l1 0.1-20 mfp", 0.0123456, 0.05, true, "", ""},
        {"marble", "qd linf", 0.2, 0.1, false, "", "outside validity"},
        {"x", "pbd l1", std::nullopt, 0.1, false, "no resolved bin", ""},
    };
    const std::string table = FormatCheckTable("demo", rows, 1.5);
    std::istringstream in(table);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    REQUIRE(lines.size() == 5);
    CHECK(lines[0] == "case     check               measured       bound  verdict");
    CHECK(lines[1] == "skin1-R  bd l1 0.1-20 mfp     0.01235        0.05  pass");
    CHECK(lines[2] ==
          "marble   qd linf                  0.2         0.1  FAIL  [outside validity]");
    CHECK(lines[3] == "x        pbd l1                     -         0.1  ERROR (no resolved bin)");
    CHECK(lines[4] == "demo: 1/3 checks passed, 1 failed, 1 not evaluated (1.5 s)");
}

TEST_CASE("CheckMessage: the comparison with the bound, or why there is none", "[gate]") {
    CHECK(CheckMessage(0.0612, 0.05, false, "") == "measured 0.0612 > bound 0.05");
    CHECK(CheckMessage(0.04, 0.05, true, "") == "measured 0.04 <= bound 0.05");
    CHECK(CheckMessage(std::nullopt, 0.05, false, "no bins") == "not evaluated: no bins");
}
