#include "decoder/byte_reader.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "decoder/range_decoder.h"

namespace oic {
namespace {

TEST(ByteReader, ReadsLittleEndianAndReportsTheOverrun) {
  const std::vector<uint8_t> bytes = {0x01, 0x02, 0x03, 0x04, 0x05, 0x06};
  ByteReader in(bytes, 100);
  EXPECT_EQ(in.U16(), 0x0201u);
  EXPECT_EQ(in.U32(), 0x06050403u);
  EXPECT_TRUE(in.Close("record", true).ok());
  EXPECT_EQ(in.U8(), 0u);  // past the end: zero, and remembered
  const Status closed = in.Close("record", true);
  EXPECT_EQ(closed.code(), StatusCode::kTruncated);
  EXPECT_NE(closed.message().find("at byte offset 100"), std::string::npos) << closed.ToString();
}

// Debug builds catch a reader dropped with an overrun nobody looked at (zeros passing for data).
#ifndef NDEBUG
TEST(ByteReaderDeathTest, AnUncheckedOverrunAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::vector<uint8_t> bytes = {1, 2};
  EXPECT_DEATH(
      {
        ByteReader in(bytes);
        static_cast<void>(in.U32());
      },
      "ran past its end unchecked");
  // Seen before it goes: no complaint, even when the check came after the overrun.
  ByteReader checked(bytes);
  static_cast<void>(checked.U32());
  EXPECT_TRUE(checked.overrun());
}

TEST(RangeDecoderDeathTest, AnUncheckedFailureAborts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::vector<uint8_t> two = {0x12, 0x34};  // shorter than the 4-byte prefix
  EXPECT_DEATH({ RangeDecoder decoder(two); }, "failed unchecked");
  RangeDecoder checked(two);
  EXPECT_EQ(checked.Close().code(), StatusCode::kTruncated);
}
#else
TEST(ByteReaderDeathTest, AnUncheckedOverrunAborts) { GTEST_SKIP() << "release build: no debug assertions"; }
#endif

}  // namespace
}  // namespace oic
