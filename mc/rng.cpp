#include "mc/rng.h"

#include <Random123/philox.h>
#include <immintrin.h>

namespace sssval::mc {

namespace {

// r123::u01fixedpt<double> of a 64-bit word; the odd integer below 2^53 converts exactly and
// a signed conversion is one instruction.
inline double ToUniform(std::uint64_t word) {
    return static_cast<double>(static_cast<std::int64_t>((word >> 11) | 1u)) * 0x1p-53;
}

// Layout of a refill (mc/rng.h): uniform 32 s + 16 h + b is word pair h of block
// first_block + 16 s + b, for s, h in {0, 1} and b in [0, 16).
inline int RefillIndex(int block_in_refill, int pair) {
    return 32 * (block_in_refill / 16) + 16 * pair + block_in_refill % 16;
}

void PortableBlocks(std::uint64_t seed, std::uint64_t photon, std::uint64_t first_block,
                    double* out) {
    using Philox = r123::Philox4x32;
    const Philox::key_type key = {
        {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
    for (int j = 0; j < PhotonRng::kBlocksPerRefill; ++j) {
        const std::uint64_t block = first_block + static_cast<std::uint64_t>(j);
        const Philox::ctr_type ctr = {
            {static_cast<std::uint32_t>(block), static_cast<std::uint32_t>(block >> 32),
             static_cast<std::uint32_t>(photon), static_cast<std::uint32_t>(photon >> 32)}};
        const Philox::ctr_type w = Philox()(ctr, key);
        out[RefillIndex(j, 0)] = ToUniform(w.v[0] | static_cast<std::uint64_t>(w.v[1]) << 32);
        out[RefillIndex(j, 1)] = ToUniform(w.v[2] | static_cast<std::uint64_t>(w.v[3]) << 32);
    }
}

// Philox4x32-10 on 8 counters at once: lane j of c0..c3 holds word 0..3 of one block.
// mulhilo(M, c): _mm256_mul_epu32 multiplies the even 32-bit lanes into 64-bit products; the
// odd lanes are shifted down first; the halves are blended back into 8-lane vectors.
// Writes blocks first_block + [0, 8) to out[8 * 0 .. ] in the refill layout: out[16 h + b] is
// word pair h of block b (the caller offsets out to the block's group).
__attribute__((target("avx2"))) void Avx2Blocks(std::uint64_t seed, std::uint64_t photon,
                                                std::uint64_t first_block, double* out) {
    const __m256i m0 = _mm256_set1_epi32(static_cast<int>(PHILOX_M4x32_0));
    const __m256i m1 = _mm256_set1_epi32(static_cast<int>(PHILOX_M4x32_1));
    alignas(32) std::uint32_t lo[8], hi[8];
    for (int j = 0; j < 8; ++j) {
        const std::uint64_t block = first_block + static_cast<std::uint64_t>(j);
        lo[j] = static_cast<std::uint32_t>(block);
        hi[j] = static_cast<std::uint32_t>(block >> 32);
    }
    __m256i c0 = _mm256_load_si256(reinterpret_cast<const __m256i*>(lo));
    __m256i c1 = _mm256_load_si256(reinterpret_cast<const __m256i*>(hi));
    __m256i c2 = _mm256_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(photon)));
    __m256i c3 = _mm256_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(photon >> 32)));
    std::uint32_t k0 = static_cast<std::uint32_t>(seed),
                  k1 = static_cast<std::uint32_t>(seed >> 32);
    for (int round = 0; round < 10; ++round) {
        if (round > 0) {  // bump the key before every round but the first (Random123)
            k0 += PHILOX_W32_0;
            k1 += PHILOX_W32_1;
        }
        const __m256i even0 = _mm256_mul_epu32(c0, m0);
        const __m256i odd0 = _mm256_mul_epu32(_mm256_srli_epi64(c0, 32), m0);
        const __m256i even1 = _mm256_mul_epu32(c2, m1);
        const __m256i odd1 = _mm256_mul_epu32(_mm256_srli_epi64(c2, 32), m1);
        const __m256i lo0 = _mm256_blend_epi32(even0, _mm256_slli_epi64(odd0, 32), 0xAA);
        const __m256i hi0 = _mm256_blend_epi32(_mm256_srli_epi64(even0, 32), odd0, 0xAA);
        const __m256i lo1 = _mm256_blend_epi32(even1, _mm256_slli_epi64(odd1, 32), 0xAA);
        const __m256i hi1 = _mm256_blend_epi32(_mm256_srli_epi64(even1, 32), odd1, 0xAA);
        const __m256i key0 = _mm256_set1_epi32(static_cast<int>(k0));
        const __m256i key1 = _mm256_set1_epi32(static_cast<int>(k1));
        const __m256i n0 = _mm256_xor_si256(_mm256_xor_si256(hi1, c1), key0);
        const __m256i n2 = _mm256_xor_si256(_mm256_xor_si256(hi0, c3), key1);
        c0 = n0;
        c1 = lo1;
        c2 = n2;
        c3 = lo0;
    }
    alignas(32) std::uint32_t w[4][8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(w[0]), c0);
    _mm256_store_si256(reinterpret_cast<__m256i*>(w[1]), c1);
    _mm256_store_si256(reinterpret_cast<__m256i*>(w[2]), c2);
    _mm256_store_si256(reinterpret_cast<__m256i*>(w[3]), c3);
    for (int j = 0; j < 8; ++j) {
        out[j] = ToUniform(w[0][j] | static_cast<std::uint64_t>(w[1][j]) << 32);
        out[16 + j] = ToUniform(w[2][j] | static_cast<std::uint64_t>(w[3][j]) << 32);
    }
}

// The same with AVX-512 on 2 x 16 counters; conversion to double with vcvtqq2pd (AVX512DQ).
// GCC 12's AVX-512 headers start from _mm512_undefined_epi32() and trip -Wuninitialized
// falsely inside these intrinsics; the warning is silenced for this function only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
__attribute__((target("avx512f,avx512dq"))) void Avx512Blocks(std::uint64_t seed,
                                                              std::uint64_t photon,
                                                              std::uint64_t first_block,
                                                              double* out) {
    // Two independent sets of 16 blocks are interleaved: one Philox round is a chain of
    // dependent multiply-blend-xor steps, and a second chain fills its latency.
    const __m512i m0 = _mm512_set1_epi32(static_cast<int>(PHILOX_M4x32_0));
    const __m512i m1 = _mm512_set1_epi32(static_cast<int>(PHILOX_M4x32_1));
    // unpacklo/hi_epi32 pair 32-bit lanes {0,1,4,5,8,9,12,13} / {2,3,6,7,10,11,14,15}
    // (128-bit lane structure); giving lane l the block lane_block[l] makes their outputs
    // blocks 0..7 and 8..15 in order, so every result is one contiguous vector store.
    const __m512i lane_block =
        _mm512_setr_epi32(0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15);
    __m512i c0[2], c1[2], c2[2], c3[2];
    for (int s = 0; s < 2; ++s) {
        // 64-bit block numbers first_block + 16 s + lane_block: add to the low word and carry
        // into the high word where the low word wrapped.
        const std::uint64_t base = first_block + 16 * static_cast<std::uint64_t>(s);
        const __m512i base_lo =
            _mm512_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(base)));
        const __m512i base_hi =
            _mm512_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(base >> 32)));
        c0[s] = _mm512_add_epi32(base_lo, lane_block);
        const __mmask16 wrapped = _mm512_cmplt_epu32_mask(c0[s], base_lo);
        c1[s] = _mm512_mask_add_epi32(base_hi, wrapped, base_hi, _mm512_set1_epi32(1));
        c2[s] = _mm512_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(photon)));
        c3[s] = _mm512_set1_epi32(static_cast<int>(static_cast<std::uint32_t>(photon >> 32)));
    }
    std::uint32_t k0 = static_cast<std::uint32_t>(seed),
                  k1 = static_cast<std::uint32_t>(seed >> 32);
    constexpr __mmask16 kOdd = 0xAAAA;
    for (int round = 0; round < 10; ++round) {
        if (round > 0) {
            k0 += PHILOX_W32_0;
            k1 += PHILOX_W32_1;
        }
        const __m512i key0 = _mm512_set1_epi32(static_cast<int>(k0));
        const __m512i key1 = _mm512_set1_epi32(static_cast<int>(k1));
        for (int s = 0; s < 2; ++s) {
            const __m512i even0 = _mm512_mul_epu32(c0[s], m0);
            const __m512i odd0 = _mm512_mul_epu32(_mm512_srli_epi64(c0[s], 32), m0);
            const __m512i even1 = _mm512_mul_epu32(c2[s], m1);
            const __m512i odd1 = _mm512_mul_epu32(_mm512_srli_epi64(c2[s], 32), m1);
            const __m512i lo0 = _mm512_mask_blend_epi32(kOdd, even0, _mm512_slli_epi64(odd0, 32));
            const __m512i hi0 = _mm512_mask_blend_epi32(kOdd, _mm512_srli_epi64(even0, 32), odd0);
            const __m512i lo1 = _mm512_mask_blend_epi32(kOdd, even1, _mm512_slli_epi64(odd1, 32));
            const __m512i hi1 = _mm512_mask_blend_epi32(kOdd, _mm512_srli_epi64(even1, 32), odd1);
            c0[s] = _mm512_xor_si512(_mm512_xor_si512(hi1, c1[s]), key0);
            c2[s] = _mm512_xor_si512(_mm512_xor_si512(hi0, c3[s]), key1);
            c1[s] = lo1;
            c3[s] = lo0;
        }
    }
    const __m512i one = _mm512_set1_epi64(1);
    const __m512d scale = _mm512_set1_pd(0x1p-53);
    for (int s = 0; s < 2; ++s) {
        // Word pair 0 of blocks 0..7, 8..15, then word pair 1 of blocks 0..7, 8..15.
        const __m512i words[4] = {
            _mm512_unpacklo_epi32(c0[s], c1[s]), _mm512_unpackhi_epi32(c0[s], c1[s]),
            _mm512_unpacklo_epi32(c2[s], c3[s]), _mm512_unpackhi_epi32(c2[s], c3[s])};
        for (int v = 0; v < 4; ++v) {
            const __m512i odd = _mm512_or_si512(_mm512_srli_epi64(words[v], 11), one);
            _mm512_storeu_pd(out + 32 * s + 8 * v, _mm512_mul_pd(_mm512_cvtepi64_pd(odd), scale));
        }
    }
}

#pragma GCC diagnostic pop

bool DetectAvx512() {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
}

bool DetectAvx2() {
    __builtin_cpu_init();  // may run before libgcc's own initializer (static init order)
    return __builtin_cpu_supports("avx2");
}

const bool kHasAvx2 = DetectAvx2();
const bool kHasAvx512 = DetectAvx512();

}  // namespace

void PhiloxUniformsVia(PhiloxPath path, std::uint64_t seed, std::uint64_t photon,
                       std::uint64_t first_block, double* out) {
    static_assert(PhotonRng::kBlocksPerRefill == 32, "the generators make 32 blocks");
    switch (path) {
        case PhiloxPath::kAvx512:
            Avx512Blocks(seed, photon, first_block, out);
            return;
        case PhiloxPath::kAvx2:
            // Group s of 16 blocks fills out[32 s, 32 s + 32); its halves of 8 start at 8 p.
            for (int i = 0; i < 4; ++i)
                Avx2Blocks(seed, photon, first_block + 8 * i, out + 32 * (i / 2) + 8 * (i % 2));
            return;
        case PhiloxPath::kPortable:
            PortableBlocks(seed, photon, first_block, out);
            return;
    }
}

bool PhiloxPathAvailable(PhiloxPath path) {
    if (path == PhiloxPath::kAvx512) return kHasAvx512;
    if (path == PhiloxPath::kAvx2) return kHasAvx2;
    return true;
}

PhiloxPath BestPhiloxPath() {
    return kHasAvx512 ? PhiloxPath::kAvx512 : kHasAvx2 ? PhiloxPath::kAvx2 : PhiloxPath::kPortable;
}

void PhiloxUniforms(std::uint64_t seed, std::uint64_t photon, std::uint64_t first_block,
                    double* out) {
    static const PhiloxPath best = BestPhiloxPath();
    PhiloxUniformsVia(best, seed, photon, first_block, out);
}

void PhotonRng::Refill() {
    PhiloxUniforms(seed_, photon_, block_, buffer_);
    block_ += kBlocksPerRefill;
    next_ = 0;
}

const char* PhiloxGenerator() {
    switch (BestPhiloxPath()) {
        case PhiloxPath::kAvx512:
            return "avx512";
        case PhiloxPath::kAvx2:
            return "avx2";
        case PhiloxPath::kPortable:
            break;
    }
    return "portable";
}

}  // namespace sssval::mc
