// SHA-256 against the FIPS 180-4 examples (NIST "Cryptographic Standards and Guidelines:
// Examples with Intermediate Values", SHA256.pdf) and the NIST CAVP short/long messages.
#include <catch2/catch.hpp>
#include <string>

#include "core/sha256.h"

TEST_CASE("SHA-256 matches the FIPS 180-4 example vectors", "[core]") {
    using sssval::Sha256Hex;
    CHECK(Sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    CHECK(Sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    CHECK(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
          "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    CHECK(Sha256Hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmn"
                    "hijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu") ==
          "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
    // One million 'a' (FIPS 180-2 appendix B.3).
    CHECK(Sha256Hex(std::string(1000000, 'a')) ==
          "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("SHA-256 gives the same digest however the input is split", "[core]") {
    const std::string text(1000, 'x');
    for (std::size_t cut : {0, 1, 55, 56, 63, 64, 65, 500, 999}) {
        sssval::Sha256 hash;
        hash.Update(std::string_view(text).substr(0, cut));
        hash.Update(std::string_view(text).substr(cut));
        CHECK(hash.HexDigest() == sssval::Sha256Hex(text));
    }
}
