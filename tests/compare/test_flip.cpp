// FLIP (compare/image/flip.h, docs/rendering.md#41-flip): hand-derived values on uniform
// images, identity, symmetry and range, and values of NVIDIA's reference implementation on
// small synthetic images.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include "compare/image/flip.h"
#include "compare/image/image_diff.h"

using namespace sssval;

namespace {

constexpr int kW = 40, kH = 32;

struct Pair {
    std::vector<double> reference, test;
};

// A kW x kH pair from value(x, y, is_test) -> linear RGB.
Pair MakePair(const std::function<std::array<double, 3>(int, int, bool)>& value) {
    Pair p;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            for (bool t : {false, true}) {
                const std::array<double, 3> v = value(x, y, t);
                (t ? p.test : p.reference)
                    .insert((t ? p.test : p.reference).end(), v.begin(), v.end());
            }
    return p;
}

// The synthetic pairs, defined exactly as in the program that produced the reference values
// below (see "reference implementation").
// A: LDR content, a colour ramp over a 4-pixel checkerboard in blue; the test darkens a block
// by 0.7 and whitens one pixel.
Pair PairA() {
    return MakePair([](int x, int y, bool test) -> std::array<double, 3> {
        std::array<double, 3> v{x / double(kW - 1), y / double(kH - 1),
                                ((x / 4 + y / 4) % 2) ? 0.8 : 0.2};
        if (test) {
            if (x >= 10 && x < 20 && y >= 8 && y < 16)
                for (double& c : v) c *= 0.7;
            if (x == 30 && y == 20) v = {1.0, 1.0, 1.0};
        }
        return v;
    });
}

// B: HDR, 10 stops of exponential ramp in x with ripples in y; the test is modulated by 20 %
// and has a black 4 x 4 block.
Pair PairB() {
    return MakePair([](int x, int y, bool test) -> std::array<double, 3> {
        const double l = std::exp2(-6.0 + 10.0 * x / (kW - 1)) * (1.0 + 0.3 * std::sin(0.7 * y));
        std::array<double, 3> v{0.9 * l, 0.6 * l, 0.3 * l};
        if (test) {
            const double f = 1.0 + 0.2 * std::cos(0.9 * x + 0.4 * y);
            for (double& c : v) c *= f;
            if (x >= 5 && x < 9 && y >= 5 && y < 9) v = {0.0, 0.0, 0.0};
        }
        return v;
    });
}

// C: an object on a black background (most pixels black, the median luminance 0): a disk of
// radius 10; the test 5 % brighter inside and 0.01 outside.
Pair PairC() {
    return MakePair([](int x, int y, bool test) -> std::array<double, 3> {
        const double dx = x - 20, dy = y - 16;
        if (dx * dx + dy * dy <= 100) {
            const double s = 2.0 * (1.0 + 0.5 * x / kW) * (test ? 1.05 : 1.0);
            return {0.8 * s, 0.5 * s, 0.3 * s};
        }
        return test ? std::array<double, 3>{0.01, 0.01, 0.01} : std::array<double, 3>{0, 0, 0};
    });
}

std::vector<double> Uniform(double r, double g, double b) {
    std::vector<double> v;
    for (int i = 0; i < kW * kH; ++i) v.insert(v.end(), {r, g, b});
    return v;
}

double Mean(const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double At(const std::vector<double>& map, int x, int y) {
    return map[static_cast<std::size_t>(y) * kW + x];
}

}  // namespace

TEST_CASE("FLIP's default viewing setup is 67.02 pixels per degree", "[flip]") {
    // 0.7 m from a 0.7 m wide monitor of 3840 px: 3840 px per 0.7 m at 0.7 m,
    // (0.7 * 3840 / 0.7) * pi / 180 = 67.0206 px per degree.
    CHECK(FlipPixelsPerDegree(0.7, 3840, 0.7) == Approx(67.0206432).epsilon(1e-8));
    CHECK(kFlipDefaultPpd == Approx(FlipPixelsPerDegree(0.7, 3840, 0.7)).epsilon(1e-15));
}

TEST_CASE("FLIP of identical images is 0 at every pixel", "[flip]") {
    for (const Pair& p : {PairA(), PairB(), PairC()}) {
        for (double v : LdrFlip(p.reference, p.reference, kW, kH, kFlipDefaultPpd)) CHECK(v == 0.0);
        for (double v : HdrFlip(p.test, p.test, kW, kH, kFlipDefaultPpd).error) CHECK(v == 0.0);
    }
}

TEST_CASE("LDR-FLIP of black against white follows from the colour pipeline alone", "[flip]") {
    // Uniform images: the normalised CSF filters leave them unchanged and the edge and point
    // detectors (weights summing to 0) give 0, so the feature error is 0 and
    // FLIP = colour error^1. Black has L* = 0, white L* = 100, both a* = b* = 0: HyAB = 100,
    // 100^0.7 = 25.11886. cmax from the textbook CIELAB (D65) of the sRGB primaries,
    // green (87.7347, -86.1827, 83.1793), blue (32.3026, 79.1967, -107.8637); Hunt-adjusted
    // (a, b scaled by L / 100): green (87.7347, -75.6121, 72.9771), blue (32.3026, 25.5826,
    // -34.8428); HyAB = 55.4321 + hypot(101.1948, 107.8199) = 203.3020, cmax = 203.3020^0.7 =
    // 41.27614, knee pc cmax = 16.51046. 25.11886 > knee: FLIP = 0.95 + (25.11886 - 16.51046) /
    // (41.27614 - 16.51046) * 0.05 = 0.967380. The textbook values carry 4 decimals: 1e-5.
    const std::vector<double> black = Uniform(0, 0, 0), white = Uniform(1, 1, 1);
    for (double v : LdrFlip(black, white, kW, kH, kFlipDefaultPpd))
        CHECK(v == Approx(0.967380).margin(1e-5));
    for (double v : LdrFlip(white, black, kW, kH, kFlipDefaultPpd))
        CHECK(v == Approx(0.967380).margin(1e-5));
}

TEST_CASE("HDR-FLIP of two uniform greys follows from the exposures and the tone curve", "[flip]") {
    // Reference grey 0.5, test grey 1.0 (R = G = B): Y = 0.5 everywhere, so max = median and
    // start = stop = log2(x / 0.5) with x solving t(x) = 0.85 for the tone curve
    // t(x) = (0.9036 x^2 + 0.018 x) / (0.8748 x^2 + 0.354 x + 0.14):
    // 0.16002 x^2 - 0.2829 x - 0.119 = 0, x = 2.1188723, start = stop = 2.0832967,
    // count = max(2, ceil(0)) = 2 (the same exposure twice). There the reference is 0.85 and
    // the test t(2 x) = 0.9396736, both grey (a* = b* = 0); L* = 116 g^(1/3) - 16: 93.883116
    // and 97.618834, HyAB = 3.735718, ^0.7 = 2.516604 < knee 16.51046 (above):
    // FLIP = 2.516604 * 0.95 / 16.51046 = 0.1447526 (4 decimals of the textbook cmax: 2e-6).
    const std::vector<double> ref = Uniform(0.5, 0.5, 0.5), test = Uniform(1, 1, 1);
    const HdrFlipExposures e = HdrFlipExposureRange(ref, kW, kH);
    CHECK(e.start == Approx(2.0832967).margin(1e-7));
    CHECK(e.stop == Approx(2.0832967).margin(1e-7));
    CHECK(e.count == 2);
    CHECK(FlipToneMap(2.1188723239873157) == Approx(0.85).margin(1e-12));
    const HdrFlipResult r = HdrFlip(ref, test, kW, kH, kFlipDefaultPpd);
    for (double v : r.error) CHECK(v == Approx(0.1447526).margin(2e-6));
}

TEST_CASE("LDR-FLIP is symmetric and every FLIP map lies in [0, 1]", "[flip]") {
    const Pair a = PairA();
    const std::vector<double> ab = LdrFlip(a.reference, a.test, kW, kH, kFlipDefaultPpd);
    const std::vector<double> ba = LdrFlip(a.test, a.reference, kW, kH, kFlipDefaultPpd);
    for (std::size_t i = 0; i < ab.size(); ++i) CHECK(ab[i] == Approx(ba[i]).margin(1e-12));
    for (const Pair& p : {PairA(), PairB(), PairC()})
        for (double v : HdrFlip(p.reference, p.test, kW, kH, kFlipDefaultPpd).error) {
            CHECK(v >= 0.0);
            CHECK(v <= 1.0);
        }
    // A larger difference gives a larger error: the darkened block is the worst region.
    CHECK(At(ab, 15, 12) > At(ab, 35, 28));
}

// Reference implementation: NVlabs/flip at commit 1eb247c (BSD-3-Clause), its C++ header
// src/cpp/FLIP.h, not part of sssval: scripts/flip_reference.cpp builds these same pairs in
// float (FLIP::image<FLIP::color3>, values cast from the double formulas above), calls
// FLIP::evaluate(reference, test, useHDR, parameters, errorMap) with default FLIP::Parameters
// (ppd 67.0206, ACES) and prints the mean of the error map (summed in double) and two pixels:
// g++ -O2 -std=c++17 -I flip/src/cpp scripts/flip_reference.cpp -o flip_reference &&
// ./flip_reference (g++ 12, Debian 12). Its output:
//   A LDR mean 0.0409265 px(15,12) 0.4243267 px(30,20) 0.1833076
//   A HDR mean 0.0323546 start 1.136559 stop 2.077688 n 2
//   B HDR mean 0.1424843 start -2.653719 stop 2.731616 n 6 px(15,12) 0.1614526
// and for pair C, whose median luminance is 0 (the reference's own stop exposure is then
// infinite), with FLIP::Parameters startExposure / stopExposure set to sssval's exposures
// (0.488093790, 0.625597313, from the lit pixels' max and median: ./flip_reference
// 0.488093790 0.625597313):
//   C HDR mean 0.1032097 n 2 px(15,12) 0.0537248
// The reference computes in float (its misc/precision.md: its own implementations agree to
// about 1e-6 in the mean; sssval's double values differ from it by at most 5e-7 here):
// margins 2e-6 on means and exposures, 1e-5 on a pixel.
TEST_CASE("FLIP agrees with NVIDIA's reference implementation on synthetic images", "[flip]") {
    const Pair a = PairA(), b = PairB();
    const std::vector<double> ldr = LdrFlip(a.reference, a.test, kW, kH, kFlipDefaultPpd);
    CHECK(Mean(ldr) == Approx(0.0409265).margin(2e-6));
    CHECK(At(ldr, 15, 12) == Approx(0.4243267).margin(1e-5));
    CHECK(At(ldr, 30, 20) == Approx(0.1833076).margin(1e-5));

    const HdrFlipResult hdr_a = HdrFlip(a.reference, a.test, kW, kH, kFlipDefaultPpd);
    CHECK(hdr_a.exposures.start == Approx(1.136559).margin(2e-6));
    CHECK(hdr_a.exposures.stop == Approx(2.077688).margin(2e-6));
    CHECK(hdr_a.exposures.count == 2);
    CHECK(Mean(hdr_a.error) == Approx(0.0323546).margin(2e-6));

    const HdrFlipResult hdr_b = HdrFlip(b.reference, b.test, kW, kH, kFlipDefaultPpd);
    CHECK(hdr_b.exposures.start == Approx(-2.653719).margin(2e-6));
    CHECK(hdr_b.exposures.stop == Approx(2.731616).margin(2e-6));
    CHECK(hdr_b.exposures.count == 6);
    CHECK(Mean(hdr_b.error) == Approx(0.1424843).margin(2e-6));
    CHECK(At(hdr_b.error, 15, 12) == Approx(0.1614526).margin(1e-5));

    const Pair c = PairC();
    const HdrFlipResult hdr_c = HdrFlip(c.reference, c.test, kW, kH, kFlipDefaultPpd);
    CHECK(hdr_c.exposures.start == Approx(0.488093790).margin(1e-8));
    CHECK(hdr_c.exposures.stop == Approx(0.625597313).margin(1e-8));
    CHECK(Mean(hdr_c.error) == Approx(0.1032097).margin(2e-6));
    CHECK(At(hdr_c.error, 15, 12) == Approx(0.0537248).margin(1e-5));
}

TEST_CASE("HDR-FLIP of an object on black takes the stop exposure from the lit pixels", "[flip]") {
    // 317 of the 1280 pixels are lit: the median luminance is 0 (the reference implementation
    // then has an infinite stop exposure); sssval takes the median over the lit pixels.
    const Pair c = PairC();
    std::vector<double> lit;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const double dx = x - 20, dy = y - 16;
            if (dx * dx + dy * dy <= 100) {
                const double s = 2.0 * (1.0 + 0.5 * x / kW);
                lit.push_back((0.2126 * 0.8 + 0.7152 * 0.5 + 0.0722 * 0.3) * s);
            }
        }
    std::sort(lit.begin(), lit.end());
    const HdrFlipExposures e = HdrFlipExposureRange(c.reference, kW, kH);
    CHECK(std::string(e.stop_source) == "median of the lit pixels");
    const double x085 = 2.1188723239873157;  // t(x) = 0.85, derived in the uniform-grey test
    CHECK(e.start == Approx(std::log2(x085 / lit.back())).margin(1e-9));
    CHECK(e.stop == Approx(std::log2(x085 / lit[lit.size() / 2])).margin(1e-9));
    CHECK(HdrFlipExposureRange(Uniform(0, 0, 0), kW, kH).stop_source ==
          std::string("black reference"));
}

TEST_CASE("HDR-FLIP does not depend on the thread count", "[flip]") {
    const Pair b = PairB();
    const HdrFlipResult one = HdrFlip(b.reference, b.test, kW, kH, kFlipDefaultPpd, 1);
    const HdrFlipResult two = HdrFlip(b.reference, b.test, kW, kH, kFlipDefaultPpd, 2);
    CHECK(one.error == two.error);
    CHECK(one.exposure == two.exposure);
}

TEST_CASE("FLIP refuses a bad pixels-per-degree and mismatched sizes", "[flip]") {
    const Pair a = PairA();
    CHECK_THROWS_AS(LdrFlip(a.reference, a.test, kW, kH, 0.0), BadParameter);
    CHECK_THROWS_AS(HdrFlip(a.reference, a.test, kW, kH, std::nan("")), BadParameter);
    CHECK_THROWS_AS(LdrFlip(a.reference, a.test, kW + 1, kH, 67.0), BadInput);
}

TEST_CASE("imgdiff's FLIP: the pair's map, its statistics over the mask, the files",
          "[flip][image_diff]") {
    const Pair b = PairB();
    render::AovImage ref(kW, kH), test(kW, kH);
    ref.AddLayer("beauty", false);
    ref.AddLayer("mask", false);  // AddLayer invalidates earlier references: look up below
    test.AddLayer("beauty", false);
    auto& rl = ref.Layer("beauty");
    auto& mask = ref.Layer("mask");
    auto& tl = test.Layer("beauty");
    for (std::size_t i = 0; i < b.reference.size(); ++i) {
        rl.mean[i] = static_cast<float>(b.reference[i]);
        tl.mean[i] = static_cast<float>(b.test[i]);
        mask.mean[i] = (i / 3) % kW < 20 ? 1.0f : 0.0f;  // the left half
    }
    ImageDiffOptions options;
    options.pairs = ParseImageLayerPairs("beauty");
    options.mask = "mask";
    options.flip = true;
    const ImageDiffResult result = DiffImages(ref, test, options);
    REQUIRE(result.pairs[0].flip);
    const PairFlip& f = *result.pairs[0].flip;
    // The float images of the EXR layers, through HdrFlip directly.
    std::vector<double> r(rl.mean.begin(), rl.mean.end()), t(tl.mean.begin(), tl.mean.end());
    const HdrFlipResult direct = HdrFlip(r, t, kW, kH, kFlipDefaultPpd);
    CHECK(f.all.values == static_cast<std::size_t>(kW * kH));
    CHECK(f.all.mean == Approx(Mean(direct.error)).epsilon(1e-12));
    double left = 0.0;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < 20; ++x) left += At(direct.error, x, y);
    REQUIRE(f.in_mask);
    CHECK(f.in_mask->values == static_cast<std::size_t>(20 * kH));
    CHECK(f.in_mask->mean == Approx(left / (20 * kH)).epsilon(1e-12));
    CHECK(f.all.max == Approx(*std::max_element(direct.error.begin(), direct.error.end())));
    CHECK(f.all.p50 <= f.all.p95);
    CHECK(f.all.p95 <= f.all.max);
    const std::string json = ImageDiffMetricsJson(result, {}, {"r.exr", "t.exr"});
    CHECK_THAT(json, Catch::Contains("\"variant\": \"HDR-FLIP\""));
    CHECK_THAT(ImageDiffSummaryLine(result), Catch::Contains("HDR-FLIP mean"));
    options.flip_ppd = -1;
    CHECK_THROWS_AS(DiffImages(ref, test, options), BadParameter);
}
