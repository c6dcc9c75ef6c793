// OpticalParams: derived quantities and rejection of invalid input at construction.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/optical_params.h"

using namespace sssval;

TEST_CASE("Reduced quantities follow the docs/formulas.md §0 definitions") {
    OpticalParams p;
    p.sigma_a = 0.032;
    p.sigma_s = 1.48;
    p.g = 0.5;
    p.eta = 1.3;
    REQUIRE_NOTHROW(p.Validate());
    CHECK(p.SigmaSReduced() == 0.74);  // (1 - 0.5) * 1.48 is exact in binary
    CHECK(p.SigmaTReduced() == 0.032 + 0.74);
    CHECK(p.AlbedoReduced() == 0.74 / (0.032 + 0.74));
    CHECK(p.IsSemiInfinite());
    CHECK(p.EtaBelow() == 1.3);
    p.eta_below = 1.0;
    CHECK(p.EtaBelow() == 1.0);
}

namespace {
std::string RejectionMessage(const OpticalParams& p) {
    try {
        p.Validate();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("Invalid parameters are rejected with the parameter named") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const OpticalParams good = FromReduced(0.01, 1.0, 1.3);
    struct Case {
        const char* name;
        void (*mutate)(OpticalParams&, double);
        double value;
    };
    const Case cases[] = {
        {"sigma_a", [](OpticalParams& p, double v) { p.sigma_a = v; }, -1e-3},
        {"sigma_a", [](OpticalParams& p, double v) { p.sigma_a = v; }, nan},
        {"sigma_s", [](OpticalParams& p, double v) { p.sigma_s = v; }, -2.0},
        {"sigma_s", [](OpticalParams& p, double v) { p.sigma_s = v; }, kInfinity},
        {"g", [](OpticalParams& p, double v) { p.g = v; }, 1.0},
        {"g", [](OpticalParams& p, double v) { p.g = v; }, -1.0},
        {"g", [](OpticalParams& p, double v) { p.g = v; }, nan},
        {"eta", [](OpticalParams& p, double v) { p.eta = v; }, 0.0},
        {"eta", [](OpticalParams& p, double v) { p.eta = v; }, nan},
        {"thickness", [](OpticalParams& p, double v) { p.thickness = v; }, 0.0},
        {"thickness", [](OpticalParams& p, double v) { p.thickness = v; }, -1.0},
        {"eta_below", [](OpticalParams& p, double v) { p.eta_below = v; }, -1.3},
    };
    for (const Case& c : cases) {
        OpticalParams p = good;
        c.mutate(p, c.value);
        const std::string message = RejectionMessage(p);
        INFO(c.name << " = " << c.value << " -> '" << message << "'");
        CHECK(message.rfind(c.name, 0) == 0);  // the message starts with the parameter's name
    }
    OpticalParams vacuum = good;
    vacuum.sigma_a = vacuum.sigma_s = 0.0;
    CHECK_THROWS_AS(vacuum.Validate(), std::invalid_argument);
}
