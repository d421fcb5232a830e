#include "codec/ingest/point_quantizer.h"

#include <gtest/gtest.h>

#include "decoder/morton.h"

namespace oic {
namespace {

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
  EXPECT_NE(outside.status().message().find("point 2 (7.6, 0, 0)"), std::string::npos)
      << outside.status().message();
}

}  // namespace
}  // namespace oic
