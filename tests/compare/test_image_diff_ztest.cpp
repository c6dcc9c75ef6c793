// The z statistics of compare/image/image_diff.h on seeded noisy copies of a reference: a copy with
// Gaussian noise of exactly the reference's stated standard error is accepted, a copy biased by
// 1 % with a small standard error is rejected.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <random>

#include "compare/image/image_diff.h"

using namespace sssval;
using sssval::render::AovImage;

namespace {

// Standard normal deviates by Box-Muller from a seeded mt19937_64 (whose output the C++
// standard fixes), so the test draws the same numbers on every platform.
struct Normal {
    std::mt19937_64 engine;
    explicit Normal(std::uint64_t seed) : engine(seed) {}
    double Uniform() {  // (0, 1]
        return (static_cast<double>(engine() >> 11) + 1.0) * 0x1.0p-53;
    }
    double operator()() {
        const double u1 = Uniform(), u2 = Uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    }
};

constexpr int kSide = 64;  // 4096 pixels, 12288 pooled values

// Reference: a smooth image 0.2 .. 1.2 with standard error s_rel * r; test: r (1 + bias) plus
// Gaussian noise of standard deviation s_rel * r, no standard error of its own.
ImageDiffResult NoisyCopy(double s_rel, double bias, std::uint64_t seed) {
    AovImage ref(kSide, kSide), test(kSide, kSide);
    auto& r = ref.AddLayer("beauty", true);
    auto& t = test.AddLayer("beauty", false);
    Normal normal(seed);
    for (int y = 0; y < kSide; ++y)
        for (int x = 0; x < kSide; ++x)
            for (int c = 0; c < 3; ++c) {
                const std::size_t i = ref.Index(x, y, c);
                const double value = 0.2 + (x + y + 16.0 * c) / (2.0 * kSide + 32.0);
                r.mean[i] = static_cast<float>(value);
                r.std_error[i] = static_cast<float>(s_rel * value);
                t.mean[i] = static_cast<float>(value * (1 + bias) + s_rel * value * normal());
            }
    return DiffImages(ref, test, {});
}

const ErrorMetrics& Pooled(const ImageDiffResult& result) {
    return result.pairs.at(0).channels.back().all;  // "rgb"
}

}  // namespace

TEST_CASE("a noisy copy with the stated standard error passes the Sidak test", "[image_diff]") {
    // Under the null hypothesis each of the N = 12288 pooled values rejects with probability
    // alpha_p = 1 - 0.99^(1/N) = 8.2e-7; the 99.75 % rule needs 31 rejections (expected
    // 0.01), so the false-failure rate of the pass is below 1e-80. The fraction of |z| > 3 is
    // binomial(N, 0.0027): sd 4.7e-4; the 5-sd band fails with probability 6e-7. The strict
    // rule (no rejection at all) is NOT asserted: it fails with probability alpha = 1 %.
    const ImageDiffResult result = NoisyCopy(0.01, 0.0, 20261217);
    const ErrorMetrics& m = Pooled(result);
    REQUIRE(m.z);
    const ZTestResult& z = *m.z;
    CHECK(z.values == 3 * kSide * kSide);
    CHECK(z.alpha == 0.01);
    CHECK(z.alpha_per_value == Approx(-std::expm1(std::log1p(-0.01) / 12288.0)).epsilon(1e-12));
    CHECK(z.z_threshold > 4.9);
    CHECK(z.z_threshold < 5.0);
    CHECK(z.passed);
    const double p3 = std::erfc(3.0 / std::sqrt(2.0));  // 0.0026998
    const double sd = std::sqrt(p3 * (1 - p3) / 12288.0);
    CHECK(std::abs(z.fraction_above_3 - p3) < 5 * sd);
    // Per channel too (N = 4096; 11 rejections needed for a failure, expected 0.01).
    for (int c = 0; c < 4; ++c)
        CHECK(result.pairs[0].channels[static_cast<std::size_t>(c)].all.z->passed);
    // The bias is zero within its standard error: the sd of the mean difference relative to
    // the mean is 0.01 rms(r) / (mean(r) sqrt(N)) = 0.01 * 1.05 / 111 = 0.0095 %; 5 sd = 0.05 %
    // (false-failure rate 6e-7).
    CHECK(std::abs(*m.bias_percent) < 0.05);
}

TEST_CASE("a copy biased by 1 % with small standard errors is rejected", "[image_diff]") {
    // s = 0.1 % of r: z ~ N(10, 1), far beyond z_c ~ 4.93; P(|z| <= z_c) ~ 2e-7 per value, so
    // the accepted fraction is ~0 and the test fails with certainty for practical purposes.
    const ImageDiffResult result = NoisyCopy(0.001, 0.01, 7);
    const ErrorMetrics& m = Pooled(result);
    REQUIRE(m.z);
    CHECK_FALSE(m.z->passed);
    CHECK(m.z->accepted_fraction < 0.01);
    CHECK(m.z->fraction_above_3 > 0.99);
    CHECK(*m.bias_percent == Approx(1.0).margin(0.01));
    ImageDiffGates gates;
    gates.max_z3_fraction = 0.01;
    CHECK(CheckImageDiffGates(result, gates).size() == 1);
}
