#pragma once
// Counter-based random numbers: one independent Philox stream per photon.
//
// Photon i of a run with seed S draws from Philox4x32-10 [Salmon2011] keyed by the seed
// (key = S, 64 bits) with the counter (block, i): words 0-1 hold the 64-bit block number
// 0, 1, 2, ..., words 2-3 the 64-bit photon index. Distinct photons therefore use disjoint
// counters of one keyed bijection: independent streams, and no state shared between photons,
// so a photon's history depends only on (S, i), never on threads, chunks or processes.
//
// Each block gives four 32-bit words, i.e. two 64-bit words ("pairs") w = word[2h] |
// word[2h+1] << 32 (h = 0, 1), each turned into a uniform by r123::u01fixedpt<double>:
// (1 | (w >> 11)) * 2^-53, one of the 2^52 odd multiples of 2^-53 in (0, 1), equally likely.
// u is never 0 nor 1, so log(u) and log(1 - u) are always finite; -log(u) <= 53 ln 2 = 36.7
// (the exponential tail beyond, probability 2^-53, is not sampled: a bias below 1e-16).
//
// Blocks are generated kBlocksPerRefill = 32 at a time, with AVX-512 or AVX2 when the CPU has
// them (2 x 16 or 8 counters in parallel, mc/rng.cpp) and portable code otherwise: all three give
// the same bits (integer arithmetic only; tests/mc/test_rng.cpp checks). Within a refill the
// uniforms are in the order the AVX-512 registers hold them, so that they leave in whole-vector
// stores: uniform 32 s + 16 h + b is pair h of block 16 s + b (s, h in {0, 1}, b < 16), i.e.
// per group of 16 blocks first their 16 low pairs, then their 16 high pairs.
//
// Streams of one photon: the transport kernel draws from blocks 0, 1, 2, ... (EventRng,
// mc/event_rng.h); the source draws from blocks 2^63, 2^63 + 1, ... (kSourceStreamBlock).
//
// References: [Salmon2011] J. K. Salmon, M. A. Moraes, R. O. Dror, D. E. Shaw, "Parallel
// random numbers: as easy as 1, 2, 3", SC'11 (Random123).

#include <cstdint>

namespace sssval::mc {

/// First block of a photon's second stream (source sampling): far from the kernel's blocks.
inline constexpr std::uint64_t kSourceStreamBlock = std::uint64_t{1} << 63;

/// \brief The 64 uniforms of blocks [first_block, first_block + 32) of a stream, in the refill
/// layout above, by the fastest generator this CPU has.
void PhiloxUniforms(std::uint64_t seed, std::uint64_t photon, std::uint64_t first_block,
                    double* out);

class PhotonRng {
  public:
    static constexpr int kBlocksPerRefill = 32;
    static constexpr int kBuffered = 2 * kBlocksPerRefill;  ///< uniforms per refill

    /// \brief The stream of photon `photon` in a run with seed `seed`, from block `first_block`.
    PhotonRng(std::uint64_t seed, std::uint64_t photon, std::uint64_t first_block = 0)
        : seed_(seed), photon_(photon), first_block_(first_block), block_(first_block) {}

    /// \brief Next uniform in (0, 1): an odd multiple of 2^-53 (r123::u01fixedpt<double>).
    double Uniform() {
        if (next_ == kBuffered) Refill();  // out of line: keeps the hot path small
        return buffer_[next_++];
    }

    /// Number of uniforms drawn so far.
    std::uint64_t Draws() const {
        return 2 * (block_ - first_block_) - static_cast<std::uint64_t>(kBuffered - next_);
    }

  private:
    void Refill();

    std::uint64_t seed_, photon_, first_block_;
    std::uint64_t block_;  // next block to generate
    int next_ = kBuffered;
    double buffer_[kBuffered];
};

/// The implementations of the block generator (all give the same bits).
enum class PhiloxPath { kPortable, kAvx2, kAvx512 };

/// \brief Whether this CPU can run `path` (kPortable always).
bool PhiloxPathAvailable(PhiloxPath path);

/// \brief The fastest path this CPU can run (the one PhiloxUniforms uses; so do the event
/// transforms of event_rng.h).
PhiloxPath BestPhiloxPath();

/// \brief The 64 uniforms of blocks [first_block, first_block + 32) by one given path (for
/// tests); `path` must be available.
void PhiloxUniformsVia(PhiloxPath path, std::uint64_t seed, std::uint64_t photon,
                       std::uint64_t first_block, double* out);

/// \brief The generator PhotonRng uses on this CPU: "avx512", "avx2" or "portable".
const char* PhiloxGenerator();

}  // namespace sssval::mc
