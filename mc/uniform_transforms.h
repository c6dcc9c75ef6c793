#pragma once
// Branch-free transforms of the uniforms of rng.h into the samples of the transport kernel,
// written so that a loop over them vectorizes: mc/event_rng.cpp compiles one such loop for
// AVX-512, AVX2 and baseline x86-64. Only IEEE-rounded +, -, *, / and integer operations are
// used and the build forbids FMA contraction, so every path gives the same bits.
//
//   NegLogUniform(u) = -ln u     the optical depth of a free flight [Wang1995 eq. 3.2]
//   UniformAzimuth(u) = (cos 2 pi u, sin 2 pi u)   a uniformly distributed azimuth
//
// They replace glibc's scalar log (about 4 ns a call here) and the rejection samplers of the
// azimuth (2.55 uniforms and an unpredictable branch per sample). Accuracy, checked against long
// double references in tests/mc/test_uniform_transforms.cpp: -ln u within 1 ulp, cos and sin
// within 2^-52 absolute.
//
// -ln u [fdlibm e_log.c's reduction, our own series]: u = 2^e m with m in [sqrt(1/2), sqrt(2)),
// f = m - 1 (exact), s = f / (2 + f), so ln(1 + f) = 2 atanh(s) = 2 s + s R(s^2) with
// R(z) = sum_k 2 z^k / (2k + 1). |s| <= 3 - 2 sqrt(2) = 0.1716 and z <= 0.0295: the terms up to
// k = 10 leave 2 z^11 / 23 < 1.3e-18 relative, below 2^-59. Summed in fdlibm's order,
// -ln u = ((f^2/2 - (s (f^2/2 + R) + e ln2_lo)) - f) - e ln2_hi, where ln2_hi has 21 trailing
// zero bits (e ln2_hi is exact) and the leading f enters unrounded (0.86 ulp at most, measured).
//
// cos and sin of 2 pi u: 2 pi u = (q + r) pi / 2 with q = round(4u) and r = 4u - q in
// [-1/2, 1/2] (4u and r are exact), x = r pi / 2 in [-pi/4, pi/4]; Taylor series of sin x to
// x^17 and cos x to x^18 (first omitted terms (pi/4)^19 / 19! = 8e-20 and (pi/4)^20 / 20! =
// 3e-21), then the quadrant q mod 4 swaps and negates (cos x, sin x).
//
// References: [Wang1995] MCML manual; fdlibm 5.3 e_log.c (Sun Microsystems, 1993) for the
// argument reduction of the logarithm.

#include <bit>
#include <cstdint>

namespace sssval::mc {

/// A direction's azimuth as (cos phi, sin phi).
struct Azimuth {
    double cos_phi, sin_phi;
};

/// \brief a[0] + a[1] z + ... + a[7] z^7 by Estrin's scheme (z2 = z^2, z4 = z^4): a tree of
/// depth 3 instead of Horner's chain of 7, so that the vectorized loops are not latency-bound.
inline double Estrin8(const double (&a)[8], double z, double z2, double z4) {
    const double p01 = a[0] + a[1] * z, p23 = a[2] + a[3] * z;
    const double p45 = a[4] + a[5] * z, p67 = a[6] + a[7] * z;
    return (p01 + p23 * z2) + (p45 + p67 * z2) * z4;
}

/// \brief -ln u for u in (0, 1) (any normal double there; the kernel's uniforms are odd
/// multiples of 2^-53), within 1 ulp.
inline double NegLogUniform(double u) {
    constexpr std::uint64_t kSqrtHalfBits = 0x3FE6A09E667F3BCDull;  // sqrt(1/2)
    constexpr std::uint64_t kBias = std::uint64_t{1024} << 52;
    constexpr std::uint64_t kTwo52Bits = 0x4330000000000000ull;  // 2^52
    constexpr double kLn2Hi = 6.93147180369123816490e-01;        // 0x3FE62E42FEE00000
    constexpr double kLn2Lo = 1.90821492927058770002e-10;        // ln 2 - kLn2Hi
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(u);
    // e + 1024 in [971, 1024]: subtracting the bits of sqrt(1/2) moves the boundary of m's
    // range to the exponent field's boundary (unsigned arithmetic, no shift of negatives).
    const std::uint64_t biased = (bits + kBias - kSqrtHalfBits) >> 52;
    const double m = std::bit_cast<double>(bits + ((std::uint64_t{1024} - biased) << 52));
    // e as a double without an int-to-float conversion (none exists in AVX2): 2^52 + e + 1024
    // has e + 1024 as its low mantissa bits.
    const double e = std::bit_cast<double>(kTwo52Bits | biased) - (0x1p52 + 1024.0);
    const double f = m - 1.0;
    const double s = f / (2.0 + f);
    const double z = s * s;
    // R(z) = z (2/3 + 2/5 z + ... + 2/21 z^9)
    constexpr double kLow[8] = {2.0 / 3.0,  2.0 / 5.0,  2.0 / 7.0,  2.0 / 9.0,
                                2.0 / 11.0, 2.0 / 13.0, 2.0 / 15.0, 2.0 / 17.0};
    const double z2 = z * z, z4 = z2 * z2;
    const double r = z * (Estrin8(kLow, z, z2, z4) + (z4 * z4) * (2.0 / 19.0 + (2.0 / 21.0) * z));
    const double half_f2 = 0.5 * f * f;
    return ((half_f2 - (s * (half_f2 + r) + e * kLn2Lo)) - f) - e * kLn2Hi;
}

/// \brief (cos 2 pi u, sin 2 pi u) for u in [0, 1], within 2^-52 absolute.
inline Azimuth UniformAzimuth(double u) {
    constexpr double kRound = 0x1.8p52;  // adding it rounds t in [0, 4] to an integer
    constexpr double kHalfPi = 1.57079632679489661923;
    const double t = 4.0 * u;
    const double shifted = t + kRound;
    const double q = shifted - kRound;
    const std::uint64_t quadrant = std::bit_cast<std::uint64_t>(shifted) & 3;
    const double x = (t - q) * kHalfPi;
    const double z = x * x;
    const double z2 = z * z, z4 = z2 * z2;
    // sin x = x + x z S(z), S(z) = sum_{k=1..8} (-1)^k z^(k-1) / (2k+1)!
    constexpr double kSin[8] = {
        -1.0 / 6.0,        1.0 / 120.0,        -1.0 / 5040.0,          1.0 / 362880.0,
        -1.0 / 39916800.0, 1.0 / 6227020800.0, -1.0 / 1307674368000.0, 1.0 / 355687428096000.0};
    const double sin_x = x + x * z * Estrin8(kSin, z, z2, z4);
    // cos x = (1 - z / 2) + z^2 C(z), C(z) = sum_{k=2..9} (-1)^k z^(k-2) / (2k)!
    constexpr double kCos[8] = {
        1.0 / 24.0,        -1.0 / 720.0,         1.0 / 40320.0,          -1.0 / 3628800.0,
        1.0 / 479001600.0, -1.0 / 87178291200.0, 1.0 / 20922789888000.0, -1.0 / 6402373705728000.0};
    const double cos_x = (1.0 - 0.5 * z) + z2 * Estrin8(kCos, z, z2, z4);
    // Quadrant q: (cos, sin) of q pi/2 + x = (C, S), (-S, C), (-C, -S), (S, -C).
    const bool swap = (quadrant & 1) != 0;
    const std::uint64_t cos_sign = ((quadrant + 1) & 2) << 62;
    const std::uint64_t sin_sign = (quadrant & 2) << 62;
    const double cos_abs = swap ? sin_x : cos_x;
    const double sin_abs = swap ? cos_x : sin_x;
    return {std::bit_cast<double>(std::bit_cast<std::uint64_t>(cos_abs) ^ cos_sign),
            std::bit_cast<double>(std::bit_cast<std::uint64_t>(sin_abs) ^ sin_sign)};
}

}  // namespace sssval::mc
