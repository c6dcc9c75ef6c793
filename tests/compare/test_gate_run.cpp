// Gate evaluation on synthetic Monte Carlo tallies with known errors: the MC is the dipole's
// own annulus average scaled by 1.1 in every bin (and its total by 1.05), so every metric of
// the "dipole" row has an exact value, and a bound just above or below it must pass or fail.
#include <catch2/catch.hpp>
#include <cmath>
#include <type_traits>

#include "compare/gate_calibrate.h"
#include "compare/gate_run.h"
#include "compare/gate_spec.h"
#include "compare/metrics.h"
#include "diffusion/profile.h"

namespace {

const char* const kSpecTemplate = R"({
  "cases": [{"id": "skin", "medium": {"material": "skin1:R"}}],
  "checks": [
    {"case": "skin", "model": "dipole", "metric": "l1", "bound": L1},
    {"case": "skin", "model": "dipole", "metric": "max_rel_error", "band": "mid", "bound": MAX},
    {"case": "skin", "model": "dipole", "metric": "total_rel_error", "bound": TOTAL}
  ]
})";

std::string Spec(double l1, double max, double total) {
    std::string text = kSpecTemplate;
    auto put = [&](const std::string& key, double v) {
        text.replace(text.find(key), key.size(), std::to_string(v));
    };
    put("L1", l1);
    put("MAX", max);
    put("TOTAL", total);
    return text;
}

// MC bins = 1.1 x the dipole's annulus averages, relative standard error 1%; total = 1.05 x.
sssval::McTallies SyntheticTallies(const sssval::OpticalParams& medium) {
    const auto dipole = sssval::MakeProfile("dipole", medium);
    sssval::McTallies t;
    const double mfp = medium.MeanFreePath();
    for (int i = 0; i < 50; ++i) {
        sssval::McBin bin;
        bin.r_lo = 0.5 * i * mfp;
        bin.r_hi = 0.5 * (i + 1) * mfp;
        const auto avg = sssval::AnnulusAverage([&](double r) { return dipole->Reflectance(r); },
                                                bin.r_lo, bin.r_hi);
        bin.mean = 1.1 * avg.value;
        bin.std_error = 0.01 * bin.mean;
        t.rd_multiple.push_back(bin);
    }
    t.rd = t.rd_single = t.rd_multiple;
    const double total = 1.05 * dipole->TotalReflectance().value;
    t.rd_multiple_total = t.rd_total = {total, 1e-4};
    t.photons = 1;
    t.seed = 1;
    return t;
}

sssval::GateResult Run(const std::string& text) {
    const sssval::GateSpec spec = sssval::ParseGateSpec(text, "synthetic.json");
    return sssval::RunGate(
        spec, [](const sssval::OpticalParams& medium, const sssval::McReferenceSettings&,
                 const std::string&) { return SyntheticTallies(medium); });
}

// |model / mc - 1| with mc = 1.1 model: exactly 1/11 per bin, hence for L1 and max as well.
constexpr double kBinError = 1.0 / 11.0;
constexpr double kTotalError = 1.0 - 1.0 / 1.05;

}  // namespace

TEST_CASE("gate metrics on synthetic tallies have their exact values", "[gate]") {
    const auto result = Run(Spec(1, 1, 1));
    REQUIRE(result.checks.size() == 3);
    for (const auto& c : result.checks) REQUIRE(c.measured.has_value());
    // Quadrature tolerance 1e-8 of the annulus averages: 1e-7 relative is ample.
    CHECK(*result.checks[0].measured == Approx(kBinError).epsilon(1e-7));
    CHECK(*result.checks[1].measured == Approx(kBinError).epsilon(1e-7));
    CHECK(*result.checks[2].measured == Approx(kTotalError).epsilon(1e-12));
    CHECK(result.Passed());
}

TEST_CASE("gate fails a bound below the measured error and passes one above", "[gate]") {
    const auto below = Run(Spec(0.99 * kBinError, 0.99 * kBinError, 0.99 * kTotalError));
    CHECK(below.failed == 3);
    CHECK_FALSE(below.Passed());
    for (const auto& c : below.checks) CHECK_FALSE(c.passed);
    CHECK_THAT(below.checks[2].Message(), Catch::Contains("> bound"));

    const auto above = Run(Spec(1.01 * kBinError, 1.01 * kBinError, 1.01 * kTotalError));
    CHECK(above.failed == 0);
    CHECK(above.Passed());
    CHECK_THAT(above.checks[0].Message(), Catch::Contains("<= bound"));

    // The JUnit suite mirrors the verdicts.
    const auto suite =
        sssval::GateJUnitSuite(sssval::ParseGateSpec(Spec(0.99 * kBinError, 1, 1), "s.json"),
                               Run(Spec(0.99 * kBinError, 1, 1)));
    REQUIRE(suite.cases.size() == 3);
    CHECK(suite.cases[0].outcome == sssval::JUnitTestCase::Outcome::kFailed);
    CHECK(suite.cases[1].outcome == sssval::JUnitTestCase::Outcome::kPassed);
}

TEST_CASE("a check that cannot be evaluated fails the gate as an error", "[gate]") {
    // Far band of a 25-mfp tally whose range ends at 4 mfp: no bin, so no metric.
    std::string text = Spec(1, 1, 1);
    text.replace(text.find("\"band\": \"mid\""), 13,
                 "\"band\": \"far\", \"r_range_mfp\": [0.1, 4]");
    const auto result = Run(text);
    CHECK(result.errors == 1);
    CHECK_FALSE(result.Passed());
    CHECK_FALSE(result.checks[1].measured.has_value());
    CHECK_THAT(result.checks[1].Message(), Catch::Contains("not evaluated"));
}

TEST_CASE("calibration sets bound = margin x max + spread x sd, rounded up", "[gate]") {
    CHECK(sssval::RoundUpTwoDigits(0.01234) == 0.013);
    CHECK(sssval::RoundUpTwoDigits(0.012) == 0.012);
    CHECK(sssval::RoundUpTwoDigits(12.01) == 13);
    CHECK(sssval::RoundUpTwoDigits(99.5) == 100);
    // The synthetic tallies do not depend on the seed: sd = 0, bound = round_up(1.25 / 11).
    const sssval::GateSpec spec = sssval::ParseGateSpec(Spec(1, 1, 1), "s.json");
    const auto calibration = sssval::CalibrateGate(
        spec,
        [](const sssval::OpticalParams& m, const sssval::McReferenceSettings&, const std::string&) {
            return SyntheticTallies(m);
        },
        {1, 2}, 1.25, 2.0);
    REQUIRE(calibration.Complete());
    CHECK(calibration.checks[0].bound == sssval::RoundUpTwoDigits(1.25 * kBinError));
    CHECK(calibration.checks[0].bound == 0.12);
    const std::string text = sssval::CalibratedSpecText(Spec(1, 1, 1), calibration);
    const sssval::GateSpec again = sssval::ParseGateSpec(text, "calibrated.json");
    CHECK(again.checks[0].bound == 0.12);
    CHECK(again.checks[2].bound == sssval::RoundUpTwoDigits(1.25 * kTotalError));
    CHECK(Run(text).Passed());  // a calibrated spec passes by construction
}

TEST_CASE("a gate result owns its cases and outlives the spec it came from", "[gate]") {
    // Issue 14, point 1: GateCaseResult held a raw pointer into the spec, so a result used after
    // its spec died read freed memory (a heap-use-after-free under `make test-sanitize`).
    static_assert(std::is_same_v<decltype(sssval::GateCaseResult::gate_case), sssval::GateCase>,
                  "a result must own a copy of its case, not point into the spec");
    sssval::GateResult result;
    {
        const sssval::GateSpec spec = sssval::ParseGateSpec(Spec(1, 1, 1), "temporary.json");
        result = sssval::RunGate(
            spec, [](const sssval::OpticalParams& medium, const sssval::McReferenceSettings&,
                     const std::string&) { return SyntheticTallies(medium); });
    }
    // Overwrite the freed heap with another spec whose case has a different id.
    std::string other_text = Spec(1, 1, 1);
    for (std::size_t at; (at = other_text.find("\"skin\"")) != std::string::npos;)
        other_text.replace(at, 6, "\"OTHER\"");
    const sssval::GateSpec other = sssval::ParseGateSpec(other_text, "other.json");
    REQUIRE(result.cases.size() == 1);
    CHECK(result.cases[0].gate_case.id == "skin");
    CHECK(result.cases[0].gate_case.medium_label == "skin1:R eta=1.3");
    const auto suite = sssval::GateJUnitSuite(other, result);
    bool found = false;
    for (const auto& [key, value] : suite.properties) found = found || key == "case.skin";
    CHECK(found);
}
