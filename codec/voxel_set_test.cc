#include "codec/voxel_set.h"

#include <gtest/gtest.h>

#include "codec/point_quantizer.h"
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

TEST(PointQuantizer, ColouredPointsInOneVoxelAverage) {
  PointCloud cloud;
  cloud.positions = {{2.1, 3.0, 4.4}, {1.6, 2.5, 3.9}, {7.0, 0.0, 0.0}};  // the first two round to (2, 3, 4)
  cloud.colours = {{200, 0, 0, 255}, {100, 50, 0, 255}, {0, 0, 9, 255}};
  auto set = QuantizePointCloud(cloud, 8, CubeMapping::IntegerGrid(), Placement::kIntegerGrid);
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  // Morton order: (7, 0, 0) is 73, (2, 3, 4) is 282.
  ASSERT_EQ(set->codes, (std::vector<uint64_t>{MortonEncode(7, 0, 0), MortonEncode(2, 3, 4)}));
  EXPECT_EQ(set->colours[0], (Rgba8{0, 0, 9, 255}));
  EXPECT_EQ(set->colours[1], (Rgba8{150, 25, 0, 255}));
  // Integer grid: a point that rounds outside [0, R) is an error naming it.
  cloud.positions[2] = {7.6, 0, 0};
  auto outside = QuantizePointCloud(cloud, 8, CubeMapping::IntegerGrid(), Placement::kIntegerGrid);
  ASSERT_FALSE(outside.ok());
  EXPECT_NE(outside.status().message().find("point 2 (7.6, 0, 0)"), std::string::npos) << outside.status().message();
}

}  // namespace
}  // namespace oic
