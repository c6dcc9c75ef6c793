// BSSRDF composition (diffusion/bssrdf.h): the normalization's purpose checked by independent
// quadrature over the outgoing hemisphere, the classical convention against
// docs/formulas.md#101-boundary-coefficients,
// and the composition itself.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "core/fresnel.h"
#include "core/quadrature.h"
#include "diffusion/bssrdf.h"

using namespace sssval;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// A profile with a known closed form, so these tests check the composition alone:
// Rd(r) = e^{-r} / (2 pi), total 1; flagged kNearFieldUnreliable below r = 0.1 to check that
// flags pass through.
class ExponentialProfile final : public Profile {
  public:
    Evaluation Reflectance(double r) const override {
        return {std::exp(-r) / (2.0 * std::numbers::pi), r < 0.1 ? kNearFieldUnreliable : kValid};
    }
    Evaluation TotalReflectance() const override { return {1.0, kValid}; }
};

// int over the outgoing hemisphere of W(cos theta) cos theta d omega
//   = 2 pi int_0^{pi/2} W(cos theta) cos theta sin theta d theta,
// in the angle (not in mu, as the moments are computed), split at the critical angle of
// light arriving from outside onto a medium with eta < 1, where F_t has a kink.
template <typename W>
double HemisphereIntegral(const W& weight, double eta) {
    auto integrand = [&](double theta) {
        return 2.0 * std::numbers::pi * weight(std::cos(theta)) * std::cos(theta) * std::sin(theta);
    };
    const double half_pi = 0.5 * std::numbers::pi;
    if (eta >= 1.0) return Integrate(integrand, 0.0, half_pi, 1e-13).value;
    const double critical = std::asin(eta);
    return Integrate(integrand, 0.0, critical, 1e-13).value +
           Integrate(integrand, critical, half_pi, 1e-13).value;
}

Bssrdf Make(double eta, BssrdfConvention convention, MomentMethod moments = MomentMethod::Exact) {
    return Bssrdf(std::make_shared<ExponentialProfile>(), ComputeBoundary(eta, moments),
                  convention);
}

}  // namespace

TEST_CASE("BSSRDF: better-dipole normalization makes the outgoing lobe emit exactly Rd") {
    for (double eta : {0.5, 0.8, 1.0, 1.3, 1.5, 2.0, 2.5}) {
        CAPTURE(eta);
        const Bssrdf s = Make(eta, BssrdfConvention::kBetterDipole);
        const double emitted =
            HemisphereIntegral([&](double c) { return s.OutgoingWeight(c); }, eta);
        // Both sides are quadratures to ~1e-13 of the same function; 1e-10 leaves margin.
        CHECK_THAT(emitted, WithinAbs(1.0, 1e-10));
    }
}

TEST_CASE("BSSRDF: classical convention emits 1 - 2 C1(1/eta), docs/formulas.md §10.1") {
    // 1 - 2C1(1/eta) = eta^2 (1 - 2C1(eta)) (docs/formulas.md#12-moment-fits) with the exact 2C1
    // column of 10.1, printed to 6 decimals: the bound is eta^2 times half a unit in the last
    // place.
    struct Row {
        double eta, two_c1_exact;
    };
    for (const Row row :
         {Row{1.3, 0.444457}, Row{1.4, 0.528985}, Row{1.5, 0.596346}, Row{0.8, 0.052898}}) {
        CAPTURE(row.eta);
        const Bssrdf s = Make(row.eta, BssrdfConvention::kClassical);
        CHECK(s.Normalization() == 1.0);
        const double emitted =
            HemisphereIntegral([&](double c) { return s.OutgoingWeight(c); }, row.eta);
        const double expected = row.eta * row.eta * (1.0 - row.two_c1_exact);
        CHECK_THAT(emitted, WithinAbs(expected, row.eta * row.eta * 5.01e-7));
    }
    // Index-matched: nothing is reflected, so both conventions coincide and emit 1.
    CHECK_THAT(Make(1.0, BssrdfConvention::kClassical).Normalization(), WithinAbs(1.0, 0.0));
    CHECK(Make(1.0, BssrdfConvention::kBetterDipole).Normalization() == 1.0);
}

TEST_CASE("BSSRDF: with the moment fits the normalization is only as good as the fit") {
    // docs/formulas.md#101-boundary-coefficients: 1 - 2C1(1/1.3) is 0.938884 by the fit and 1.69 (1
    // - 0.444457) = 0.938868 exactly, so the lobe emits 0.938868 / 0.938884 = 0.999983: within 1e-4
    // of 1, not equal.
    const Bssrdf s = Make(1.3, BssrdfConvention::kBetterDipole, MomentMethod::Fit);
    const double emitted = HemisphereIntegral([&](double c) { return s.OutgoingWeight(c); }, 1.3);
    CHECK_THAT(emitted, WithinAbs(0.999983, 2e-6));
    CHECK(std::abs(emitted - 1.0) > 1e-6);
}

TEST_CASE("BSSRDF: composition, reciprocity and flags") {
    const double eta = 1.3;
    const Bssrdf s = Make(eta, BssrdfConvention::kBetterDipole);
    // Normal incidence and exit: F_t = 1 - ((eta - 1)/(eta + 1))^2 = 1 - (0.3/2.3)^2.
    const double ft0 = 1.0 - (0.3 / 2.3) * (0.3 / 2.3);
    CHECK_THAT(FresnelTransmittance(1.0, eta), WithinRel(ft0, 1e-14));
    const double r = 0.7;
    const double rd = std::exp(-r) / (2.0 * std::numbers::pi);
    const Evaluation e = s.Evaluate(r, 1.0, 1.0);
    CHECK_THAT(e.value, WithinRel(ft0 * rd * ft0 * s.Normalization() / std::numbers::pi, 1e-14));
    CHECK(e.flags == kValid);
    // Sd is symmetric in the two directions (docs/formulas.md sections 2, 3).
    CHECK(s.Evaluate(r, 0.3, 0.8).value == s.Evaluate(r, 0.8, 0.3).value);
    // Grazing directions transmit nothing.
    CHECK(s.Evaluate(r, 0.0, 0.5).value == 0.0);
    // The profile's flags pass through.
    CHECK(s.Evaluate(0.01, 0.5, 0.5).flags == kNearFieldUnreliable);
    // The better-dipole value is the classical one times 1 / (1 - 2 C1(1/eta)).
    const Bssrdf classical = Make(eta, BssrdfConvention::kClassical);
    CHECK_THAT(s.Evaluate(r, 0.4, 0.9).value / classical.Evaluate(r, 0.4, 0.9).value,
               WithinRel(1.0 / (1.0 - 2.0 * FresnelMoment1(1.0 / eta)), 1e-13));
}

TEST_CASE("BSSRDF: invalid input is rejected") {
    const Bssrdf s = Make(1.3, BssrdfConvention::kBetterDipole);
    CHECK_THROWS_AS(s.Evaluate(-1e-9, 1.0, 1.0), std::invalid_argument);
    CHECK_THROWS_AS(s.Evaluate(std::nan(""), 1.0, 1.0), std::invalid_argument);
    CHECK_THROWS_AS(s.Evaluate(1.0, 1.5, 1.0), std::invalid_argument);
    CHECK_THROWS_AS(s.Evaluate(1.0, 1.0, -0.1), std::invalid_argument);
    CHECK_THROWS_AS(s.Evaluate(1.0, std::nan(""), 1.0), std::invalid_argument);
    CHECK_THROWS_AS(Bssrdf(nullptr, ComputeBoundary(1.3), BssrdfConvention::kClassical),
                    std::invalid_argument);
}

TEST_CASE("BSSRDF: MakeBssrdf uses the registry model and the medium's top face") {
    OpticalParams p = FromReduced(0.032, 0.74, 1.3);  // skin1 red, docs/formulas.md §10.3
    const Bssrdf s = MakeBssrdf("bd", p, BssrdfConvention::kBetterDipole);
    CHECK(s.Eta() == 1.3);
    const auto profile = MakeProfile("bd", p);
    const double r = 1.0;
    CHECK_THAT(s.Evaluate(r, 1.0, 1.0).value,
               WithinRel(FresnelTransmittance(1.0, 1.3) * profile->Reflectance(r).value *
                             s.OutgoingWeight(1.0),
                         1e-14));
    CHECK_THROWS_AS(MakeBssrdf("nope", p, BssrdfConvention::kClassical), std::invalid_argument);
}
