// Philox photon streams (mc/rng.h): the uniform format, independence of (seed, photon) keys,
// and agreement with Random123's own u01fixedpt conversion.
#include <Random123/philox.h>

#include <Random123/uniform.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <vector>

#include "mc/rng.h"

using sssval::mc::PhotonRng;

TEST_CASE("PhotonRng uniforms are Random123 u01fixedpt of Philox4x32 words", "[mc][rng]") {
    // The stream definition (mc/rng.h): key = seed, counter = (block, photon), two uniforms
    // per block from the 64-bit words word0 | word1 << 32 and word2 | word3 << 32.
    const std::uint64_t seed = 0x0123456789abcdefULL, photon = 0xfedcba9876543210ULL >> 1;
    // Refill layout: uniform 32 s + 16 h + b of a refill is pair h of block 16 s + b.
    for (std::uint64_t first : {std::uint64_t{0}, sssval::mc::kSourceStreamBlock}) {
        PhotonRng rng(seed, photon, first);
        std::vector<double> drawn(128);
        for (double& u : drawn) u = rng.Uniform();
        CHECK(rng.Draws() == 128);
        for (std::uint64_t block = 0; block < 64; ++block) {
            const std::uint64_t counter = first + block;
            const r123::Philox4x32::ctr_type ctr = {
                {static_cast<std::uint32_t>(counter), static_cast<std::uint32_t>(counter >> 32),
                 static_cast<std::uint32_t>(photon), static_cast<std::uint32_t>(photon >> 32)}};
            const r123::Philox4x32::key_type key = {
                {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
            const auto w = r123::Philox4x32()(ctr, key);
            const std::size_t at = 64 * (block / 32) + 32 * (block % 32 / 16) + block % 16;
            // Bitwise equality, whichever generator path this CPU uses.
            CHECK(drawn[at] == r123::u01fixedpt<double>(w.v[0] | std::uint64_t{w.v[1]} << 32));
            CHECK(drawn[at + 16] == r123::u01fixedpt<double>(w.v[2] | std::uint64_t{w.v[3]} << 32));
        }
    }
    INFO("generator in use: " << sssval::mc::PhiloxGenerator());
    // Every generator this CPU can run gives the portable path's bits, also where the block
    // number carries from the low into the high counter word inside one batch of 32.
    using sssval::mc::PhiloxPath;
    for (PhiloxPath path : {PhiloxPath::kAvx2, PhiloxPath::kAvx512}) {
        if (!sssval::mc::PhiloxPathAvailable(path)) continue;
        for (std::uint64_t first :
             {std::uint64_t{0}, (std::uint64_t{1} << 32) - 3, std::uint64_t{1} << 40}) {
            double vector[64], portable[64];
            sssval::mc::PhiloxUniformsVia(path, seed, photon, first, vector);
            sssval::mc::PhiloxUniformsVia(PhiloxPath::kPortable, seed, photon, first, portable);
            for (int i = 0; i < 64; ++i) CHECK(vector[i] == portable[i]);
        }
    }
}

TEST_CASE("PhotonRng never returns 0 or 1 and has 53-bit resolution", "[mc][rng]") {
    PhotonRng rng(1, 0);
    for (int i = 0; i < 100000; ++i) {
        const double u = rng.Uniform();
        REQUIRE(u > 0.0);
        REQUIRE(u < 1.0);
        // Odd multiples of 2^-53: u * 2^53 is an odd integer.
        const double k = u * 0x1p53;
        REQUIRE(k == std::floor(k));
        REQUIRE(std::fmod(k, 2.0) == 1.0);
        REQUIRE(std::isfinite(std::log(u)));
    }
}

TEST_CASE("PhotonRng streams differ between photons and seeds and repeat exactly", "[mc][rng]") {
    std::set<double> first_draws;
    for (std::uint64_t seed = 0; seed < 4; ++seed) {
        for (std::uint64_t photon = 0; photon < 256; ++photon) {
            PhotonRng a(seed, photon), b(seed, photon);
            const double u = a.Uniform();
            CHECK(u == b.Uniform());
            first_draws.insert(u);
        }
    }
    // 1024 draws of a 52-bit uniform: a collision would have probability ~1e-10.
    CHECK(first_draws.size() == 1024);
}

TEST_CASE("PhotonRng mean and variance match the uniform distribution", "[mc][rng]") {
    PhotonRng rng(9, 123456789);
    const int n = 400000;
    double sum = 0, sum_sq = 0;
    for (int i = 0; i < n; ++i) {
        const double u = rng.Uniform();
        sum += u;
        sum_sq += u * u;
    }
    const double mean = sum / n;
    // sigma of the mean is sqrt(1/12 / n) = 4.6e-4; 5 sigma: false-failure rate 6e-7.
    CHECK(std::abs(mean - 0.5) < 5.0 * std::sqrt(1.0 / 12.0 / n));
    // E[u^2] = 1/3, sd of u^2 is sqrt(4/45) = 0.298: 5 sigma of its mean.
    CHECK(std::abs(sum_sq / n - 1.0 / 3.0) < 5.0 * std::sqrt(4.0 / 45.0 / n));
}
