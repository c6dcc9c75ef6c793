#pragma once
// SHA-256 [FIPS 180-4], for the integrity digest of checkpoints (issue 14, point 4): a
// checkpoint whose configuration or tallies were altered by hand, or that belongs to another
// run, must be refused rather than resumed under a wrong label. This is an integrity check
// against accidents and casual edits, not an authentication against an attacker (anyone can
// recompute the digest). Tested against the FIPS 180-4 / NIST CAVP example vectors.
//
// References: [FIPS180-4] NIST FIPS PUB 180-4, Secure Hash Standard (2015), sections 4.1.2,
// 4.2.2, 5.1.1, 5.3.3 and 6.2.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace sssval {

/// Incremental SHA-256: Update() any number of times, then HexDigest() once.
class Sha256 {
  public:
    Sha256();
    void Update(std::string_view bytes);
    /// \brief The 64 lower-case hex digits of the digest; the object is spent afterwards.
    std::string HexDigest();

  private:
    void Compress(const unsigned char* block);

    std::array<std::uint32_t, 8> state_;
    std::array<unsigned char, 64> buffer_{};
    std::size_t buffered_ = 0;
    std::uint64_t length_ = 0;  ///< message length in bytes
};

/// \brief SHA-256 of bytes as 64 lower-case hex digits.
std::string Sha256Hex(std::string_view bytes);

}  // namespace sssval
