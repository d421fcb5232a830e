// The TBVO stream as docs/bitstream.md §6 describes it, on its worked example: which value of the uniform
// flag means uniform, which table codes the root's flag, and what an empty octree's stream is. (Round trips
// need the encoder: codec/encoders/tbvo_test.cc.)
#include "decoder/tbvo_decoder.h"

#include <gtest/gtest.h>

#include <vector>

namespace oic {
namespace {

// The worked example of docs/bitstream.md §6: R = 4, voxels (0,0,0) (1,0,0) (2,0,0) (3,0,0) (node bytes
// 03 03 03) with images 1 1 0 1. Coded, in order: root index 0 (root table), root flag 0 (flag table 0),
// child 0 index 1 (table of parent index 0), its flag 1 (table 2: level 1, index differs from the parent's),
// child 1 index 0, its flag 0 (table 3: level 1, same index), then child 1's voxels 0 and 1 (table of parent
// index 0). EncodeTbvo gives these bytes, and so does a range encoder driven by hand through that list.
const std::vector<uint8_t> kExampleStream = {0x00, 0x00, 0xC0, 0x00, 0x89, 0x2A, 0xA2, 0x00};

Bvo ExampleOctree() {
  const std::vector<Voxel> voxels = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  StatusOr<Bvo> bvo = Bvo::FromVoxels(4, voxels);
  EXPECT_TRUE(bvo.ok());
  return std::move(bvo).value();
}

TEST(TbvoDecoderTest, WorkedExampleDecodes) {
  const Bvo bvo = ExampleOctree();
  ASSERT_EQ(std::vector<uint8_t>(bvo.nodes().begin(), bvo.nodes().end()), (std::vector<uint8_t>{3, 3, 3}));
  const auto decoded = DecodeTbvo(kExampleStream, bvo, 2);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  // Flag value 0 read as "uniform" would give 0 0 0 0 and leave 3 bytes; the root's flag coded in level 1's
  // table would misread everything after it.
  EXPECT_EQ(*decoded, (std::vector<uint8_t>{1, 1, 0, 1}));
  // An index must be below image_count: the child's index 1 of a 1-image stream is corrupt.
  const auto one_image = DecodeTbvo(kExampleStream, bvo, 1);
  EXPECT_EQ(one_image.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(one_image.status().message().find("image index 1"), std::string::npos)
      << one_image.status().message();
}

TEST(TbvoDecoderTest, AnEmptyOctreeHasNoStreamAtAll) {
  const Bvo empty;
  const auto decoded = DecodeTbvo({}, empty, 3);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_TRUE(decoded->empty());
  // Not the 4 bytes of a flushed range coder, as an empty afx BVO is.
  for (size_t bytes : {1u, 4u}) {
    const auto flushed = DecodeTbvo(std::vector<uint8_t>(bytes, 0), empty, 3);
    EXPECT_EQ(flushed.status().code(), StatusCode::kCorrupt) << bytes;
  }
}

}  // namespace
}  // namespace oic
