#include "mc/tally_reduce.h"

#include <algorithm>
#include <cstddef>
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

void SumTallyOverProcesses(Tally& tally, const ProcessGroup& group, std::span<std::uint64_t> also) {
    if (group.Size() == 1) return;
    if (group.Size() >= (1 << 30))
        throw BadInput("processes = " + std::to_string(group.Size()) + ": must be < 2^30");
    const std::size_t head = 2 + also.size();
    std::vector<std::uint64_t> words(head + kWordsPerCell * tally.cells_.size());
    words[0] = tally.photons_;
    words[1] = tally.events_;
    std::copy(also.begin(), also.end(), words.begin() + 2);
    for (std::size_t i = 0; i < tally.cells_.size(); ++i) {
        std::uint64_t* cell = words.data() + head + kWordsPerCell * i;
        ToDigits(tally.cells_[i].s1, cell);
        ToDigits(tally.cells_[i].s2, cell + 2 * kS1Limbs);
    }
    group.SumExact(words);
    tally.photons_ = words[0];
    tally.events_ = words[1];
    std::copy(words.begin() + 2, words.begin() + static_cast<std::ptrdiff_t>(head), also.begin());
    for (std::size_t i = 0; i < tally.cells_.size(); ++i) {
        const std::uint64_t* cell = words.data() + head + kWordsPerCell * i;
        FromDigits(cell, tally.cells_[i].s1);
        FromDigits(cell + 2 * kS1Limbs, tally.cells_[i].s2);
    }
}

}  // namespace sssval::mc
