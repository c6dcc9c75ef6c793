// Henyey-Greenstein and direction sampling (issue 3, test e): chi-square goodness of fit
// against the textbook densities integrated over each cell, the sampled mean cosine against
// g, and Sample/PDF/Invert consistency (docs/design.md#tests).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/quadrature.h"
#include "mc/direction_sampling.h"
#include "mc/event_rng.h"
#include "mc/henyey_greenstein.h"
#include "mc/rng.h"
#include "tests/support/chi2.h"

using namespace sssval::mc;
using sssval::Vec3;
using sssval::test::Chi2TestLine;
using sssval::test::SidakLevel;

namespace {

const std::vector<double> kAsymmetries = {-0.9, -0.5, 0.0, 0.3, 0.75, 0.9, 0.99};

// Family-wise 1 % false-failure rate over the chi-square tests of this file (Sidak).
const double kLevel = SidakLevel(0.01, 12);

// The textbook HG density per unit cos theta, written independently of the header's.
double TextbookHg(double g, double mu) {
    return 0.5 * (1 - g * g) / std::pow(1 + g * g - 2 * g * mu, 1.5);
}

// An isotropic direction from the kernel's event draws (vectorized azimuth, event_rng.h).
Vec3 NextIsotropic(EventRng& events) {
    const EventDraws d = events.Next();
    return IsotropicDirection(d.mu_u, d.azimuth);
}

}  // namespace

TEST_CASE("HG sampling passes a chi-square test against the HG density", "[mc][hg]") {
    for (double g : kAsymmetries) {
        PhotonRng rng(2024, static_cast<std::uint64_t>(1000 * (g + 1)));
        const auto result =
            Chi2TestLine([&] { return SampleHenyeyGreenstein(g, rng.Uniform()); },
                         [g](double mu) { return TextbookHg(g, mu); }, -1.0, 1.0, 101, 400000);
        INFO("g = " << g << "\n" << result.table);
        CHECK(result.p_value > kLevel);
    }
}

TEST_CASE("HG sampled mean cosine equals g", "[mc][hg]") {
    for (double g : kAsymmetries) {
        PhotonRng rng(77, static_cast<std::uint64_t>(1000 * (g + 1)));
        const int n = 400000;
        double sum = 0, sum_sq = 0;
        for (int i = 0; i < n; ++i) {
            const double mu = SampleHenyeyGreenstein(g, rng.Uniform());
            sum += mu;
            sum_sq += mu * mu;
        }
        const double mean = sum / n;
        const double sigma = std::sqrt((sum_sq / n - mean * mean) / n);
        INFO("g = " << g << " mean " << mean << " sigma " << sigma);
        // 4 sigma over 7 values of g: false-failure rate 4.4e-4.
        CHECK(std::abs(mean - g) < 4.0 * sigma);
    }
}

TEST_CASE("HG density, CDF and sampler are consistent", "[mc][hg]") {
    for (double g : kAsymmetries) {
        // The density integrates to 1 (quadrature, not the closed-form CDF).
        const double total =
            sssval::Integrate([g](double mu) { return HenyeyGreensteinPdf(g, mu); }, -1, 1, 1e-13)
                .value;
        CHECK(total == Approx(1.0).epsilon(1e-10));
        for (double u : {1e-9, 0.1, 0.37, 0.5, 0.81, 0.999999}) {
            const double mu = SampleHenyeyGreenstein(g, u);
            // Round trip through the CDF; 1e-9 absolute: the CDF is steep at g = 0.99.
            CHECK(InvertHenyeyGreensteinSample(g, mu) == Approx(u).margin(1e-9));
            CHECK(HenyeyGreensteinPdf(g, mu) == Approx(TextbookHg(g, mu)).epsilon(1e-12));
        }
        // The ends of the range map to backward and forward scattering (to rounding).
        CHECK(SampleHenyeyGreenstein(g, 0.0) == Approx(-1.0).margin(1e-15));
        CHECK(SampleHenyeyGreenstein(g, 1.0) == Approx(1.0).margin(1e-15));
    }
}

TEST_CASE("HG at g = 0 is exactly isotropic and stable for tiny g", "[mc][hg]") {
    for (double u : {0.0, 0.25, 0.5, 0.7, 1.0}) CHECK(SampleHenyeyGreenstein(0.0, u) == 2 * u - 1);
    // The classic form (1 + g^2 - ((1-g^2)/(1-g+2gu))^2)/(2g) loses all digits at g = 1e-10;
    // the rearranged form must stay within first order in g of the isotropic value.
    for (double u : {0.1, 0.5, 0.9}) {
        const double a = 2 * u - 1;
        CHECK(SampleHenyeyGreenstein(1e-10, u) ==
              Approx(a + 1e-10 * 1.5 * (1 - a * a)).margin(1e-15));
    }
}

TEST_CASE("Uniform sphere directions pass chi-square tests in cos theta and azimuth",
          "[mc][direction]") {
    EventRng events(5, 5);
    std::vector<Vec3> dirs;
    const int n = 300000;
    for (int i = 0; i < n; ++i) dirs.push_back(NextIsotropic(events));
    for (const Vec3& d : dirs) REQUIRE(std::abs(Dot(d, d) - 1.0) < 1e-14);
    std::size_t k = 0;
    const auto cos_test =
        Chi2TestLine([&] { return dirs[k++].z; }, [](double) { return 0.5; }, -1.0, 1.0, 101, n);
    INFO(cos_test.table);
    CHECK(cos_test.p_value > kLevel);
    k = 0;
    const auto phi_test = Chi2TestLine(
        [&] {
            const Vec3& d = dirs[k++];
            return std::atan2(d.y, d.x) + std::numbers::pi;
        },
        [](double) { return 0.5 / std::numbers::pi; }, 0.0, 2 * std::numbers::pi, 101, n);
    CHECK(phi_test.p_value > kLevel);
}

TEST_CASE("Uniform azimuth passes a chi-square test", "[mc][direction]") {
    // The scalar transform of plain uniforms (the kernel's vectorized one is tested above).
    PhotonRng rng(6, 6);
    const auto result = Chi2TestLine(
        [&] {
            const Azimuth a = UniformAzimuth(rng.Uniform());
            REQUIRE(std::abs(a.cos_phi * a.cos_phi + a.sin_phi * a.sin_phi - 1) < 1e-15);
            return std::atan2(a.sin_phi, a.cos_phi) + std::numbers::pi;
        },
        [](double) { return 0.5 / std::numbers::pi; }, 0.0, 2 * std::numbers::pi, 101, 300000);
    CHECK(result.p_value > kLevel);
}

TEST_CASE("Scattering about an arbitrary axis has the HG angle and a uniform azimuth",
          "[mc][direction]") {
    const double g = 0.75;
    PhotonRng rng(8, 8);
    // Axes everywhere, including the poles where MCML switches formulas.
    std::vector<Vec3> axes = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}};
    EventRng events(8, 9);
    for (int i = 0; i < 2000; ++i) axes.push_back(NextIsotropic(events));
    std::size_t k = 0;
    const auto result = Chi2TestLine(
        [&] {
            const Vec3& axis = axes[k++ % axes.size()];
            const Vec3 d = RotateAbout(axis, SampleHenyeyGreenstein(g, rng.Uniform()),
                                       UniformAzimuth(rng.Uniform()));
            REQUIRE(std::abs(Dot(d, d) - 1.0) < 1e-14);
            return std::clamp(Dot(d, axis), -1.0, 1.0);
        },
        [g](double mu) { return TextbookHg(g, mu); }, -1.0, 1.0, 101, 300000);
    INFO(result.table);
    CHECK(result.p_value > kLevel);
    // The azimuth about the z axis of directions scattered from (0,0,1) is uniform.
    const auto azimuth = Chi2TestLine(
        [&] {
            const Vec3 d = RotateAbout({0, 0, 1}, 0.3, UniformAzimuth(rng.Uniform()));
            return std::atan2(d.y, d.x) + std::numbers::pi;
        },
        [](double) { return 0.5 / std::numbers::pi; }, 0.0, 2 * std::numbers::pi, 101, 200000);
    CHECK(azimuth.p_value > kLevel);
}
