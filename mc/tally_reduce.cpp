#include "mc/tally_reduce.h"

#include <cstddef>
#include <stdexcept>
#include <vector>

#include "core/errors.h"

namespace sssval::mc {
namespace {

// A cell's accumulators are multi-limb integers (192-bit s1, 320-bit s2). A sum of limbs over
// processes needs their carries, which an element-wise integer sum does not propagate; so each
// 64-bit limb travels as two 32-bit digits in 64-bit words. The sum of a digit over P < 2^31
// processes stays below 2^63, and the carries are propagated afterwards, exactly.
constexpr std::uint64_t kDigitMask = 0xffffffffu;
constexpr int kS1Limbs = 3, kS2Limbs = 5;
constexpr std::size_t kWordsPerCell = 2 * (kS1Limbs + kS2Limbs);

template <int N>
void ToDigits(const std::uint64_t (&limbs)[N], std::uint64_t* words) {
    for (int i = 0; i < N; ++i) {
        words[2 * i] = limbs[i] & kDigitMask;
        words[2 * i + 1] = limbs[i] >> 32;
    }
}

// Carries the summed digits back into N limbs, modulo 2^(64 N) as Tally::Merge adds.
template <int N>
void FromDigits(const std::uint64_t* words, std::uint64_t (&limbs)[N]) {
    std::uint64_t carry = 0;
    for (int i = 0; i < N; ++i) {
        std::uint64_t digits[2];
        for (int half = 0; half < 2; ++half) {
            const std::uint64_t t = words[2 * i + half] + carry;
            digits[half] = t & kDigitMask;
            carry = t >> 32;
        }
        limbs[i] = digits[0] | (digits[1] << 32);
    }
}

}  // namespace

void SumTallyOverProcesses(Tally& tally, const ProcessGroup& group) {
    if (group.Size() == 1) return;
    if (group.Size() >= (1 << 30))
        throw BadInput("processes = " + std::to_string(group.Size()) + ": must be < 2^30");
    // The layout's cell count first: a process with another layout is a bug, never summed.
    std::vector<std::uint64_t> check = {tally.cells_.size(), ~tally.cells_.size()};
    group.Max(check);
    if (check[0] != tally.cells_.size() || ~check[1] != tally.cells_.size())
        throw std::logic_error("tally layouts differ between processes");

    std::vector<std::uint64_t> words(2 + kWordsPerCell * tally.cells_.size());
    words[0] = tally.photons_;
    words[1] = tally.events_;
    for (std::size_t i = 0; i < tally.cells_.size(); ++i) {
        std::uint64_t* cell = words.data() + 2 + kWordsPerCell * i;
        ToDigits(tally.cells_[i].s1, cell);
        ToDigits(tally.cells_[i].s2, cell + 2 * kS1Limbs);
    }
    group.SumExact(words);
    tally.photons_ = words[0];
    tally.events_ = words[1];
    for (std::size_t i = 0; i < tally.cells_.size(); ++i) {
        const std::uint64_t* cell = words.data() + 2 + kWordsPerCell * i;
        FromDigits(cell, tally.cells_[i].s1);
        FromDigits(cell + 2 * kS1Limbs, tally.cells_[i].s2);
    }
}

}  // namespace sssval::mc
