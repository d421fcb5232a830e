// SHA-256 against the FIPS 180-4 examples (and the NIST one-million-'a' vector), whole and in pieces.
#include "conformance/sha256.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace oic {
namespace {

TEST(Sha256Test, FipsVectors) {
  EXPECT_EQ(Sha256Hex(std::string_view("")),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex(std::string_view("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(std::string_view("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // The 896-bit example: two blocks of padding decisions apart from the 448-bit one.
  EXPECT_EQ(Sha256Hex(std::string_view("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmn"
                                       "hijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu")),
            "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
}

// Every length around the block and padding boundaries, fed whole and one byte at a time.
TEST(Sha256Test, IncrementalEqualsWhole) {
  std::vector<uint8_t> message;
  for (size_t n = 0; n < 200; ++n) {
    Sha256 pieces;
    for (uint8_t b : message) pieces.Update(std::span<const uint8_t>(&b, 1));
    EXPECT_EQ(ToHex(pieces.Finish()), Sha256Hex(message)) << n;
    message.push_back(static_cast<uint8_t>(n * 37 + 11));
  }
}

TEST(Sha256Test, FinishResets) {
  Sha256 hash;
  hash.Update(std::string_view("abc"));
  EXPECT_EQ(ToHex(hash.Finish()), Sha256Hex(std::string_view("abc")));
  EXPECT_EQ(ToHex(hash.Finish()), Sha256Hex(std::string_view("")));
}

TEST(Sha256Test, Hex) {
  const uint8_t bytes[] = {0x00, 0x0f, 0xa5, 0xff};
  EXPECT_EQ(ToHex(bytes), "000fa5ff");
}

}  // namespace
}  // namespace oic
