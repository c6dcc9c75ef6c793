// The one mapping of errors to exit statuses and messages (cli/exit_status.h) and the spelling
// of BadParameter messages by each front end (core/errors.h).
#include <CLI/CLI.hpp>
#include <catch2/catch.hpp>
#include <stdexcept>

#include "cli/exit_status.h"
#include "cli/subcommands.h"
#include "core/errors.h"
#include "core/json_locate.h"

using namespace sssval;
using namespace sssval::cli;

namespace {

template <class E>
ErrorReport Report(const E& error) {
    return ReportOf(std::make_exception_ptr(error));
}

}  // namespace

TEST_CASE("exit status: bad input is 2, anything else 1, a stray invalid_argument a bug") {
    CHECK(Report(BadInput("x.json: broken")).exit_status == 2);
    CHECK(Report(BadInput("x.json: broken")).message == "x.json: broken");
    CHECK(Report(InputError("t.csv", 3, "eta", "must be > 0")).exit_status == 2);
    CHECK(Report(InputError("t.csv", 3, "eta", "must be > 0")).message ==
          "t.csv:3: key 'eta': must be > 0");
    CHECK(Report(JsonInputError("s.json:2: key 'a': bad")).exit_status == 2);
    CHECK(Report(UsageError("--out 'x': bad")).exit_status == 2);
    CHECK(Report(CLI::ParseError("--nope", 106)).exit_status == 2);
    const ErrorReport option = Report(BadParameter("pixel-samples", "must be >= 1"));
    CHECK(option.exit_status == 2);
    CHECK(option.message == "--pixel-samples: must be >= 1");

    // Not the input's fault: exit status 1, and a check no reader typed is reported as a bug.
    const ErrorReport bug = Report(std::invalid_argument("index out of range"));
    CHECK(bug.exit_status == 1);
    CHECK_THAT(bug.message, Catch::StartsWith("internal error: index out of range"));
    const ErrorReport failure = Report(std::runtime_error("disk full"));
    CHECK(failure.exit_status == 1);
    CHECK(failure.message == "error: disk full");
    CHECK(Report(42).exit_status == 1);
}

TEST_CASE("BadParameter: each front end spells every parameter it names its own way") {
    const BadParameter e("eta-below", "'1.2': needs a finite {thickness} (a slab)");
    CHECK(e.Message("--", '-') == "--eta-below '1.2': needs a finite --thickness (a slab)");
    CHECK(e.Message("", '_') == "eta_below '1.2': needs a finite thickness (a slab)");
    CHECK(std::string(e.what()) == "eta-below '1.2': needs a finite thickness (a slab)");
    CHECK(e.parameter() == "eta-below");
    // Braces that do not hold a parameter name are text.
    CHECK(BadParameter("crop", "'{1,2}': {} and {A} stay").Message("--", '-') ==
          "--crop '{1,2}': {} and {A} stay");
}
