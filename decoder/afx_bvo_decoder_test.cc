// What docs/afx-coding.md §5 says of the afx decoder's checks, each at its edge: the symbol bound, the
// level-boundary checks and which failure a broken stream reports. (Round trips, truncation sweeps and the
// golden stream need the encoder: codec/encoders/afx_bvo_test.cc.)
#include "decoder/afx_bvo_decoder.h"

#include <gtest/gtest.h>

#include <vector>

namespace oic {
namespace {

// EncodeAfxBvo of 73 node bytes 0xFF at depth 3: a full octree through level 2, whose level 3 would have 512
// nodes. Decoded at depth 4 it is the start of a tree that needs more bytes than there are.
const std::vector<uint8_t> kFull73 = {0xFF, 0xFF, 0xFE, 0xEC, 0x4A, 0x51, 0x78};

TEST(AfxBvoDecoderTest, SymbolBoundIsFloorOfEightBitsTimesLimitOver255PerByteAfterThree) {
  EXPECT_EQ(AfxMaxSymbolsForStreamBytes(0), 0u);
  EXPECT_EQ(AfxMaxSymbolsForStreamBytes(3), 0u);
  EXPECT_EQ(AfxMaxSymbolsForStreamBytes(4), 514u);   // floor(8 * 1 * 16384 / 255) = floor(514.007)
  EXPECT_EQ(AfxMaxSymbolsForStreamBytes(5), 1028u);  // floor(1028.015)
  EXPECT_EQ(AfxMaxSymbolsForStreamBytes(7), 2056u);
  // The payload of a chunk is at most 2^32 - 1 bytes; the bound's arithmetic is exact there.
  EXPECT_EQ(AfxMaxSymbolsForStreamBytes(0xFFFFFFFFull), 8 * (0xFFFFFFFFull - 3) * 16384 / 255);

  // node_count <= the bound passes this check (and then fails on the 4 bytes' content); one more does not.
  DecodeLimits limits;
  const std::vector<uint8_t> four(4, 0);
  const auto at_bound = DecodeAfxBvo(four, 4, 514, limits);
  ASSERT_FALSE(at_bound.ok());
  EXPECT_EQ(at_bound.status().code(), StatusCode::kTruncated);
  EXPECT_EQ(at_bound.status().message().find("cannot be coded"), std::string::npos)
      << at_bound.status().message();
  const auto past_bound = DecodeAfxBvo(four, 4, 515, limits);
  EXPECT_EQ(past_bound.status().code(), StatusCode::kTruncated);
  EXPECT_NE(past_bound.status().message().find("515 nodes cannot be coded in 4 bytes"), std::string::npos)
      << past_bound.status().message();
}

TEST(AfxBvoDecoderTest, AnEmptyOctreeIsFourBytesOfAnyValue) {
  for (const std::vector<uint8_t>& stream :
       {std::vector<uint8_t>{0, 0, 0, 0}, std::vector<uint8_t>{0x12, 0x34, 0x56, 0x78}}) {
    const auto decoded = DecodeAfxBvo(stream, 8, 0, {}, 0);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_TRUE(decoded->empty());
  }
  EXPECT_EQ(DecodeAfxBvo(std::vector<uint8_t>(3, 0), 8, 0, {}, 0).status().code(), StatusCode::kTruncated);
  EXPECT_EQ(DecodeAfxBvo(std::vector<uint8_t>(5, 0), 8, 0, {}, 0).status().code(), StatusCode::kCorrupt);
}

// At each level boundary, before the level is decoded, its size is checked against the declared voxel count:
// a stream that lies is refused as corrupt with only the levels before it decoded, not as the truncation that
// decoding the oversized level into the missing bytes would run into.
TEST(AfxBvoDecoderTest, ALevelWithMoreNodesThanTheVoxelsIsCorruptAtItsBoundary) {
  const uint64_t full4 = 1 + 8 + 64 + 512;  // the node bytes of a full depth-4 tree
  const auto lying = DecodeAfxBvo(kFull73, 4, full4, {}, 147);
  ASSERT_FALSE(lying.ok());
  EXPECT_EQ(lying.status().code(), StatusCode::kCorrupt) << lying.status().ToString();
  EXPECT_NE(lying.status().message().find("level 3 has 512 nodes, more than the 147 voxels"),
            std::string::npos)
      << lying.status().message();

  // With counts that allow level 3, decoding it runs out of bytes: truncated.
  EXPECT_EQ(DecodeAfxBvo(kFull73, 4, full4, {}, 4096).status().code(), StatusCode::kTruncated);
  // A level larger than the nodes left of node_count is corrupt at its boundary too.
  const auto too_few_nodes = DecodeAfxBvo(kFull73, 4, full4 - 1, {}, 4096);
  EXPECT_EQ(too_few_nodes.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(too_few_nodes.status().message().find("level 3 has 512 nodes, more than the 511 left"),
            std::string::npos)
      << too_few_nodes.status().message();
  // More nodes than a tree of the depth holds: corrupt before anything is decoded.
  EXPECT_EQ(DecodeAfxBvo(kFull73, 3, 74, {}, 512).status().code(), StatusCode::kCorrupt);
  // The stream itself, at its own depth.
  const auto exact = DecodeAfxBvo(kFull73, 3, 73, {}, 512);
  ASSERT_TRUE(exact.ok()) << exact.status().ToString();
  EXPECT_EQ(*exact, std::vector<uint8_t>(73, 0xFF));
}

// Every structural error found once the range decoder has read past the end is reported as that truncation.
TEST(AfxBvoDecoderTest, ErrorsAfterTheStreamRanOutAreTruncated) {
  const std::vector<uint8_t> cut(kFull73.begin(), kFull73.end() - 1);
  const auto decoded = DecodeAfxBvo(cut, 4, 1 + 8 + 64 + 512, {}, 147);
  ASSERT_FALSE(decoded.ok());
  EXPECT_EQ(decoded.status().code(), StatusCode::kTruncated) << decoded.status().ToString();
  std::vector<uint8_t> longer = kFull73;
  longer.push_back(0);
  EXPECT_EQ(DecodeAfxBvo(longer, 3, 73, {}, 512).status().code(), StatusCode::kCorrupt);
}

}  // namespace
}  // namespace oic
