// The kernel's vectorized transforms (mc/uniform_transforms.h) and its per-event draws
// (mc/event_rng.h): accuracy against long double references, the stream layout, identical
// bits on every instruction-set path, and the distributions of the draws.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "mc/event_rng.h"
#include "mc/rng.h"
#include "mc/uniform_transforms.h"
#include "tests/support/chi2.h"

using namespace sssval::mc;

namespace {

constexpr long double kTwoPi = 6.283185307179586476925286766559005768L;

// Units in the last place of the double nearest x.
double Ulp(long double x) {
    const double d = std::fabs(static_cast<double>(x));
    return std::nextafter(d, INFINITY) - d;
}

// Uniforms of rng.h's form, plus the extremes and the points where the log's reduction
// switches (sqrt(1/2) 2^-k) or its result is tiny (1 - 2^-k).
std::vector<double> TestUniforms() {
    std::vector<double> u;
    PhotonRng rng(11, 12);
    for (int i = 0; i < 2000000; ++i) u.push_back(rng.Uniform());
    for (int k = 1; k <= 53; ++k) {
        u.push_back(std::ldexp(1.0, -k));
        u.push_back(1.0 - std::ldexp(1.0, -k));
        const double edge = std::ldexp(std::sqrt(0.5), 1 - k);
        if (edge < 1.0) {
            u.push_back(edge);
            u.push_back(std::nextafter(edge, 0.0));
            u.push_back(std::nextafter(edge, 1.0));
        }
    }
    return u;
}

}  // namespace

TEST_CASE("NegLogUniform is within 1 ulp of -ln u", "[mc][transforms]") {
    double worst = 0.0;
    for (double u : TestUniforms()) {
        const long double exact = -std::log(static_cast<long double>(u));
        const double error = static_cast<double>(std::fabs(NegLogUniform(u) - exact)) / Ulp(exact);
        worst = std::max(worst, error);
    }
    INFO("worst error " << worst << " ulp");
    CHECK(worst < 1.0);
    CHECK(NegLogUniform(0x1p-53) == Approx(53 * std::log(2.0)).epsilon(1e-15));
    CHECK(NegLogUniform(1.0 - 0x1p-53) == Approx(0x1p-53).epsilon(1e-15));
}

TEST_CASE("UniformAzimuth is within 2^-52 of (cos 2 pi u, sin 2 pi u)", "[mc][transforms]") {
    double worst_cos = 0.0, worst_sin = 0.0;
    for (double u : TestUniforms()) {
        const Azimuth a = UniformAzimuth(u);
        const long double angle = kTwoPi * static_cast<long double>(u);
        worst_cos =
            std::max(worst_cos, static_cast<double>(std::fabs(a.cos_phi - std::cos(angle))));
        worst_sin =
            std::max(worst_sin, static_cast<double>(std::fabs(a.sin_phi - std::sin(angle))));
    }
    INFO("worst errors " << worst_cos / 0x1p-52 << ", " << worst_sin / 0x1p-52 << " x 2^-52");
    CHECK(worst_cos <= 0x1p-52);
    CHECK(worst_sin <= 0x1p-52);
    // Quadrant boundaries land on exact values.
    CHECK(UniformAzimuth(0.0).cos_phi == 1.0);
    CHECK(UniformAzimuth(0.25).sin_phi == 1.0);
    CHECK(UniformAzimuth(0.5).cos_phi == -1.0);
    CHECK(UniformAzimuth(0.75).sin_phi == -1.0);
}

TEST_CASE("EventRng draws are the documented transforms of the photon's Philox stream",
          "[mc][transforms]") {
    const std::uint64_t seed = 0x5eed, photon = 987654321;
    EventRng events(seed, photon);
    for (std::uint64_t refill = 0; refill < 3; ++refill) {
        double u[64];
        PhiloxUniforms(seed, photon, 32 * refill, u);
        for (int i = 0; i < EventRng::kEventsPerRefill; ++i) {
            const EventDraws d = events.Next();
            CHECK(d.tau == NegLogUniform(u[i]));
            CHECK(d.mu_u == u[16 + i]);
            const Azimuth a = UniformAzimuth(u[32 + i]);
            CHECK(d.azimuth.cos_phi == a.cos_phi);
            CHECK(d.azimuth.sin_phi == a.sin_phi);
            CHECK(d.aux == u[48 + i]);
        }
    }
    CHECK(events.Events() == 48);
    // Every instruction-set path of the transform gives the scalar bits.
    for (PhiloxPath path : {PhiloxPath::kPortable, PhiloxPath::kAvx2, PhiloxPath::kAvx512}) {
        if (!PhiloxPathAvailable(path)) continue;
        for (std::uint64_t block : {std::uint64_t{0}, std::uint64_t{1} << 40}) {
            double u[64], sin_phi[16];
            PhiloxUniforms(seed, photon, block, u);
            const std::vector<double> original(u, u + 64);
            TransformEventUniformsVia(path, u, sin_phi);
            for (int i = 0; i < 16; ++i) {
                CHECK(u[i] == NegLogUniform(original[i]));
                CHECK(u[16 + i] == original[16 + i]);
                CHECK(u[32 + i] == UniformAzimuth(original[32 + i]).cos_phi);
                CHECK(sin_phi[i] == UniformAzimuth(original[32 + i]).sin_phi);
                CHECK(u[48 + i] == original[48 + i]);
            }
        }
    }
}

TEST_CASE("EventRng optical depths are exponential and its uniforms uniform", "[mc][transforms]") {
    EventRng events(21, 22);
    const int n = 400000;
    std::vector<EventDraws> draws(n);
    for (EventDraws& d : draws) d = events.Next();
    // Sidak: 1 % family-wise false-failure rate over the three tests.
    const double level = sssval::test::SidakLevel(0.01, 3);
    std::size_t k = 0;
    // tau = -ln u is exponential exactly when e^-tau is uniform on (0, 1).
    const auto tau = sssval::test::Chi2TestLine([&] { return std::exp(-draws[k++].tau); },
                                                [](double) { return 1.0; }, 0.0, 1.0, 101, n);
    INFO(tau.table);
    CHECK(tau.p_value > level);
    k = 0;
    const auto mu = sssval::test::Chi2TestLine([&] { return draws[k++].mu_u; },
                                               [](double) { return 1.0; }, 0.0, 1.0, 101, n);
    CHECK(mu.p_value > level);
    k = 0;
    const auto aux = sssval::test::Chi2TestLine([&] { return draws[k++].aux; },
                                                [](double) { return 1.0; }, 0.0, 1.0, 101, n);
    CHECK(aux.p_value > level);
}
