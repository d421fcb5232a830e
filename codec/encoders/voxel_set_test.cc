#include "codec/encoders/voxel_set.h"

#include <gtest/gtest.h>

#include "decoder/morton.h"

namespace oic {
namespace {

TEST(VoxelSetBuilder, SortsDeduplicatesAndAveragesColours) {
  VoxelSetBuilder builder(16, CubeMapping{});
  const uint64_t a = MortonEncode(3, 1, 2), b = MortonEncode(0, 0, 0), c = MortonEncode(15, 15, 15);
  builder.Add(a, {10, 20, 30, 255});
  builder.Add(c, {1, 2, 3, 4});
  builder.Add(a, {11, 20, 35, 0});
  builder.Add(b, {100, 100, 100, 100});
  builder.Add(a, {11, 23, 30, 255});
  const VoxelSet set = builder.Finish();
  ASSERT_EQ(set.codes, (std::vector<uint64_t>{b, a, c}));
  ASSERT_EQ(set.colours.size(), 3u);
  // a: means (10+11+11)/3 = 10.67 -> 11, (20+20+23)/3 = 21, (30+35+30)/3 = 31.67 -> 32, (255+0+255)/3 = 170.
  EXPECT_EQ(set.colours[1], (Rgba8{11, 21, 32, 170}));
  EXPECT_EQ(set.colours[0], (Rgba8{100, 100, 100, 100}));
  EXPECT_EQ(set.colours[2], (Rgba8{1, 2, 3, 4}));
}

TEST(VoxelSetBuilder, UncolouredHitsGiveNoColours) {
  VoxelSetBuilder builder(4, CubeMapping{});
  builder.Add(5);
  builder.Add(5);
  builder.Add(1);
  const VoxelSet set = builder.Finish();
  EXPECT_EQ(set.codes, (std::vector<uint64_t>{1, 5}));
  EXPECT_TRUE(set.colours.empty());
}

}  // namespace
}  // namespace oic
