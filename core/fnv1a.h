#pragma once
// FNV-1a, 64 bits (Fowler, Noll, Vo; offset basis 14695981039346656037, prime 1099511628211):
// the short content hash of cache keys and scene provenance. Not an integrity check (that is
// core/sha256.h): a cache compares the full key text on a hit, so a collision is a miss.

#include <cstdint>
#include <string>
#include <string_view>

namespace sssval {

constexpr std::uint64_t Fnv1a64(std::string_view text) {
    std::uint64_t hash = 14695981039346656037ull;
    for (const char c : text) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 1099511628211ull;
    }
    return hash;
}

/// \brief Fnv1a64(text) as 16 lower-case hex digits.
inline std::string Fnv1a64Hex(std::string_view text) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::uint64_t hash = Fnv1a64(text);
    std::string out(16, '0');
    for (int i = 15; i >= 0; --i, hash >>= 4) out[static_cast<std::size_t>(i)] = kHex[hash & 15];
    return out;
}

}  // namespace sssval
