#include "tools/cloud_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "testing/test_shapes.h"

namespace oic {
namespace {

VoxelCloud CloudOf(const std::vector<Voxel>& voxels, bool colour) {
  VoxelCloud cloud;
  for (const Voxel& v : voxels) {
    cloud.points.push_back({static_cast<int32_t>(v.x), static_cast<int32_t>(v.y), static_cast<int32_t>(v.z)});
    if (colour) {
      cloud.colours.push_back({static_cast<uint8_t>(10 * v.x), static_cast<uint8_t>(20 + 7 * v.y),
                               static_cast<uint8_t>(200 - 3 * v.z), 255});
    }
  }
  return cloud;
}

CloudComparison Compare(const VoxelCloud& reference, const VoxelCloud& decoded, double peak = 7) {
  CloudCompareOptions options;
  options.peak = peak;
  auto result = CompareClouds(reference, decoded, options);
  EXPECT_TRUE(result.ok()) << result.status().ToString();
  return result.ok() ? *result : CloudComparison{};
}

TEST(CloudMetrics, IdenticalCloudsLoseNothing) {
  const VoxelCloud cloud = CloudOf(SphereShellVoxels(32, 12, 0.87), true);
  const CloudComparison c = Compare(cloud, cloud, 31);
  EXPECT_EQ(c.reference_points, cloud.points.size());
  EXPECT_EQ(c.reference_voxels, cloud.points.size());
  EXPECT_EQ(c.decoded_voxels, cloud.points.size());
  EXPECT_EQ(c.missing, 0u);
  EXPECT_EQ(c.extra, 0u);
  EXPECT_EQ(c.d1_mse, 0);
  EXPECT_TRUE(std::isinf(D1Psnr(c.d1_mse, c.peak)));
  ASSERT_TRUE(c.colour());
  EXPECT_EQ(c.colour_mse, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(c.exact_points, cloud.points.size());
  EXPECT_EQ(FormatComparison(c),
            "geometry: 0 missing, 0 extra, D1 PSNR inf dB (peak 31)\n"
            "colour: Y-PSNR inf dB, U-PSNR inf dB, V-PSNR inf dB (BT.709, symmetric)\n"
            "exact: 100.00 % of reference points\n");
}

// A 4x4x4 box without its corner (0, 0, 0): the corner's nearest decoded voxel is a face neighbour, 1 away.
TEST(CloudMetrics, OneMissingVoxelGivesAKnownD1) {
  const std::vector<Voxel> box = SolidCubeVoxels(4);
  std::vector<Voxel> without_corner(box.begin() + 1, box.end());
  ASSERT_EQ(box[0], (Voxel{0, 0, 0}));
  const CloudComparison c = Compare(CloudOf(box, false), CloudOf(without_corner, false), 7);
  EXPECT_EQ(c.missing, 1u);
  EXPECT_EQ(c.extra, 0u);
  EXPECT_DOUBLE_EQ(c.d1_mse_reference, 1.0 / 64);
  EXPECT_EQ(c.d1_mse_decoded, 0);
  EXPECT_DOUBLE_EQ(c.d1_mse, 1.0 / 64);
  // 10 log10(3 * 7^2 * 64) = 10 log10(9408)
  EXPECT_NEAR(D1Psnr(c.d1_mse, c.peak), 39.7350, 1e-4);
  EXPECT_EQ(FormatComparison(c, "no colour here"),
            "geometry: 1 missing, 0 extra, D1 PSNR 39.73 dB (peak 7)\n"
            "colour: not compared (the reference has no colour)\n");
}

// One voxel decoded 7 voxels beyond the box's face: an extra voxel 49 voxels squared from the reference.
TEST(CloudMetrics, AnExtraVoxelFarAwayCountsInTheDecodedDirection) {
  const std::vector<Voxel> box = SolidCubeVoxels(4);
  std::vector<Voxel> with_extra = box;
  with_extra.push_back({10, 0, 0});
  VoxelCloud reference = CloudOf(box, true);
  VoxelCloud decoded = CloudOf(with_extra, false);
  const CloudComparison c = Compare(reference, decoded, 15);
  EXPECT_EQ(c.missing, 0u);
  EXPECT_EQ(c.extra, 1u);
  EXPECT_EQ(c.d1_mse_reference, 0);
  EXPECT_DOUBLE_EQ(c.d1_mse_decoded, 49.0 / 65);
  EXPECT_DOUBLE_EQ(c.d1_mse, 49.0 / 65);
  EXPECT_FALSE(c.colour());
  EXPECT_NE(FormatComparison(c, "the stream has no reference images")
                .find("colour: not compared (the stream has no reference images)\n"),
            std::string::npos);
}

// Red 10 too high everywhere: dY = 2.126, dCb = -2.126 / 1.8556, dCr = 7.874 / 1.5748 = 5.
TEST(CloudMetrics, AColourOffsetGivesAKnownPsnr) {
  VoxelCloud reference = CloudOf(SolidCubeVoxels(4), false), decoded = reference;
  reference.colours.assign(reference.points.size(), {100, 100, 100, 255});
  decoded.colours.assign(decoded.points.size(), {110, 100, 100, 17});  // alpha is not compared
  const CloudComparison c = Compare(reference, decoded);
  ASSERT_TRUE(c.colour());
  EXPECT_NEAR(c.colour_mse[0], 2.126 * 2.126, 1e-9);
  EXPECT_NEAR(c.colour_mse[1], std::pow(2.126 / 1.8556, 2), 1e-9);
  EXPECT_NEAR(c.colour_mse[2], 25.0, 1e-9);
  EXPECT_EQ(c.colour_mse_reference, c.colour_mse_decoded);
  EXPECT_NEAR(ColourPsnr(c.colour_mse[0]), 41.5795, 1e-4);  // 20 log10(255 / 2.126)
  EXPECT_NEAR(ColourPsnr(c.colour_mse[1]), 46.9492, 1e-4);  // 20 log10(255 * 1.8556 / 2.126)
  EXPECT_NEAR(ColourPsnr(c.colour_mse[2]), 34.1514, 1e-4);  // 20 log10(255 / 5)
  EXPECT_EQ(c.exact_points, 0u);
  EXPECT_EQ(FormatComparison(c),
            "geometry: 0 missing, 0 extra, D1 PSNR inf dB (peak 7)\n"
            "colour: Y-PSNR 41.58 dB, U-PSNR 46.95 dB, V-PSNR 34.15 dB (BT.709, symmetric)\n"
            "exact: 0.00 % of reference points\n");
}

TEST(CloudMetrics, ExactCountsReferencePointsWhoseVoxelKeptTheirColour) {
  VoxelCloud reference = CloudOf(SolidCubeVoxels(4), true), decoded = reference;
  for (size_t i = 0; i < decoded.colours.size(); i += 4) decoded.colours[i][1] ^= 1;  // a quarter changed
  decoded.points.pop_back();  // and one voxel lost: its point is not exact either
  decoded.colours.pop_back();
  const CloudComparison c = Compare(reference, decoded);
  EXPECT_EQ(c.missing, 1u);
  EXPECT_EQ(c.exact_points, 64u - 16u - 1u);
  EXPECT_NE(FormatComparison(c).find("exact: 73.44 % of reference points\n"), std::string::npos);
}

// Equally near voxels of the other side share out their colour: a reference point between two decoded voxels
// sees their mean, and each of them sees the point.
TEST(CloudMetrics, TiesAreAveraged) {
  VoxelCloud reference, decoded;
  reference.points = {{1, 0, 0}};
  reference.colours = {{50, 50, 50, 255}};
  decoded.points = {{0, 0, 0}, {2, 0, 0}};
  decoded.colours = {{0, 0, 0, 255}, {100, 100, 100, 255}};
  const CloudComparison c = Compare(reference, decoded);
  EXPECT_EQ(c.missing, 1u);
  EXPECT_EQ(c.extra, 2u);
  EXPECT_EQ(c.d1_mse_reference, 1);
  EXPECT_EQ(c.d1_mse_decoded, 1);
  EXPECT_NEAR(c.colour_mse_reference[0], 0, 1e-20);
  EXPECT_NEAR(c.colour_mse_decoded[0], 2500, 1e-9);  // grey 50 apart: Y 50 apart, Cb and Cr equal
  EXPECT_NEAR(c.colour_mse_decoded[1], 0, 1e-9);
  EXPECT_NEAR(c.colour_mse[0], 2500, 1e-9);  // the larger direction
  EXPECT_NEAR(ColourPsnr(c.colour_mse[0]), 14.1514, 1e-4);
}

// Points that share a voxel: each counts in its own direction, and the other side sees their mean.
TEST(CloudMetrics, PointsSharingAVoxelAreAveragedForTheOtherSide) {
  VoxelCloud reference, decoded;
  reference.points = {{3, 3, 3}, {3, 3, 3}};
  reference.colours = {{10, 10, 10, 255}, {30, 30, 30, 255}};
  decoded.points = {{3, 3, 3}};
  decoded.colours = {{20, 20, 20, 255}};
  const CloudComparison c = Compare(reference, decoded);
  EXPECT_EQ(c.reference_points, 2u);
  EXPECT_EQ(c.reference_voxels, 1u);
  EXPECT_EQ(c.missing + c.extra, 0u);
  EXPECT_NEAR(c.colour_mse_reference[0], 100, 1e-9);
  EXPECT_NEAR(c.colour_mse_decoded[0], 0, 1e-9);
  EXPECT_EQ(c.exact_points, 0u);
}

// The slow and obvious computation: every pair.
struct BruteForce {
  double d1_ab = 0, d1_ba = 0;
  std::array<double, 3> colour_ab{}, colour_ba{};
};

std::array<double, 3> Yuv(double r, double g, double b) {
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  return {y, (b - y) / 1.8556 + 128, (r - y) / 1.5748 + 128};
}

void OneWay(const VoxelCloud& a, const VoxelCloud& b, double* d1, std::array<double, 3>* colour) {
  for (size_t i = 0; i < a.points.size(); ++i) {
    int64_t best = std::numeric_limits<int64_t>::max();
    std::array<double, 3> sum{};
    double count = 0;
    for (size_t j = 0; j < b.points.size(); ++j) {
      int64_t d2 = 0;
      for (int k = 0; k < 3; ++k)
        d2 += int64_t{a.points[i][k] - b.points[j][k]} * (a.points[i][k] - b.points[j][k]);
      if (d2 < best) {
        best = d2;
        sum = {};
        count = 0;
      }
      if (d2 == best) {
        for (int k = 0; k < 3; ++k) sum[k] += b.colours[j][k];
        ++count;
      }
    }
    *d1 += static_cast<double>(best);
    const std::array<double, 3> own = Yuv(a.colours[i][0], a.colours[i][1], a.colours[i][2]);
    const std::array<double, 3> other = Yuv(sum[0] / count, sum[1] / count, sum[2] / count);
    for (int k = 0; k < 3; ++k) (*colour)[k] += (own[k] - other[k]) * (own[k] - other[k]);
  }
  *d1 /= static_cast<double>(a.points.size());
  for (double& c : *colour) c /= static_cast<double>(a.points.size());
}

VoxelCloud RandomCloud(size_t n, int32_t lo, int32_t hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int32_t> coordinate(lo, hi);
  std::uniform_int_distribution<int> channel(0, 255);
  VoxelCloud cloud;
  for (size_t i = 0; i < n; ++i) {
    cloud.points.push_back({coordinate(rng), coordinate(rng), coordinate(rng)});
    cloud.colours.push_back({static_cast<uint8_t>(channel(rng)), static_cast<uint8_t>(channel(rng)),
                             static_cast<uint8_t>(channel(rng)), 255});
  }
  return cloud;
}

// The k-d tree search against every pair, on clouds with duplicates, ties, points outside the cube and a
// cluster far from the rest; and the same results at 1 and 2 threads.
TEST(CloudMetrics, NearestNeighboursMatchABruteForceSearch) {
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    VoxelCloud reference = RandomCloud(1500, 0, 20, seed), decoded = RandomCloud(1200, -3, 24, seed + 100);
    const VoxelCloud far = RandomCloud(40, 900, 905, seed + 200);
    decoded.points.insert(decoded.points.end(), far.points.begin(), far.points.end());
    decoded.colours.insert(decoded.colours.end(), far.colours.begin(), far.colours.end());
    BruteForce expected;
    OneWay(reference, decoded, &expected.d1_ab, &expected.colour_ab);
    OneWay(decoded, reference, &expected.d1_ba, &expected.colour_ba);

    CloudCompareOptions options;
    options.peak = 1023;
    options.threads = 1;
    auto one = CompareClouds(reference, decoded, options);
    options.threads = 2;
    auto two = CompareClouds(reference, decoded, options);
    ASSERT_TRUE(one.ok() && two.ok());
    EXPECT_NEAR(one->d1_mse_reference, expected.d1_ab, 1e-9);
    EXPECT_NEAR(one->d1_mse_decoded, expected.d1_ba, 1e-9);
    EXPECT_GT(one->d1_mse_decoded, 100);  // the far cluster counts
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(one->colour_mse_reference[k], expected.colour_ab[k], 1e-6);
      EXPECT_NEAR(one->colour_mse_decoded[k], expected.colour_ba[k], 1e-6);
    }
    EXPECT_EQ(one->d1_mse, two->d1_mse);
    EXPECT_EQ(one->colour_mse, two->colour_mse);
    EXPECT_EQ(one->exact_points, two->exact_points);
    EXPECT_EQ(one->missing, two->missing);
  }
}

// A larger cloud, over several of the comparison's pieces, so that the threads' split is exercised.
TEST(CloudMetrics, ResultsDoNotDependOnTheThreads) {
  const VoxelCloud reference = CloudOf(SphereShellVoxels(160, 70, 0.87), true);
  VoxelCloud decoded = CloudOf(SphereShellVoxels(160, 70.5, 0.87), true);
  for (size_t i = 0; i < decoded.colours.size(); i += 3) decoded.colours[i][0] ^= 8;
  ASSERT_GT(reference.points.size(), size_t{1} << 16);
  CloudCompareOptions options;
  options.peak = 159;
  options.threads = 1;
  const CloudComparison one = CompareClouds(reference, decoded, options).value();
  options.threads = 2;
  const CloudComparison two = CompareClouds(reference, decoded, options).value();
  EXPECT_GT(one.missing, 0u);
  EXPECT_GT(one.extra, 0u);
  EXPECT_EQ(one.d1_mse_reference, two.d1_mse_reference);
  EXPECT_EQ(one.d1_mse_decoded, two.d1_mse_decoded);
  EXPECT_EQ(one.colour_mse_reference, two.colour_mse_reference);
  EXPECT_EQ(one.colour_mse_decoded, two.colour_mse_decoded);
  EXPECT_EQ(FormatComparison(one), FormatComparison(two));
}

TEST(CloudMetrics, ReferencePointsTakeTheStreamsVoxels) {
  const CubeMapping mapping{{-1.0, 2.0, 0.0}, 0.5};
  const std::vector<std::array<double, 3>> positions = {
      {-1.0, 2.0, 0.0},   // the cube's corner: voxel 0
      {-0.4, 2.6, 1.3},   // floor of 1.2, 1.2, 2.6
      {3.0, 6.0, 4.0},    // the far faces of a cube of side 8: clamped into voxel 7
      {-1.2, 2.0, 0.0},   // a hair below the origin: voxel 0, as the encoder places it
      {5.0, 2.0, 0.0},    // 12 voxels along: outside the cube, kept there
      {-3.0, 2.0, 0.0}};  // -4: likewise
  auto cloud = VoxelizeReference(positions, {}, mapping, 8);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_EQ(cloud->points, (std::vector<std::array<int32_t, 3>>{
                               {0, 0, 0}, {1, 1, 2}, {7, 7, 7}, {0, 0, 0}, {12, 0, 0}, {-4, 0, 0}}));
  EXPECT_TRUE(cloud->colours.empty());

  const std::vector<std::array<double, 3>> far = {{0, 0, 0}, {1e30, 0, 0}};
  auto refused = VoxelizeReference(far, {}, mapping, 8);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(refused.status().message().find("point 1 "), std::string::npos) << refused.status().message();

  auto rounded = RoundToVoxels(std::vector<std::array<double, 3>>{{1.4, 1.6, -2.5}}, {});
  ASSERT_TRUE(rounded.ok());
  EXPECT_EQ(rounded->points[0], (std::array<int32_t, 3>{1, 2, -3}));
}

TEST(CloudMetrics, BadCloudsAreRefused) {
  const VoxelCloud box = CloudOf(SolidCubeVoxels(2), true);
  auto empty = CompareClouds(VoxelCloud{}, box);
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.status().message(), "the reference cloud has no points");
  auto empty_decoded = CompareClouds(box, VoxelCloud{});
  ASSERT_FALSE(empty_decoded.ok());
  EXPECT_EQ(empty_decoded.status().message(), "the decoded cloud has no points");
  VoxelCloud unparallel = box;
  unparallel.colours.pop_back();
  EXPECT_EQ(CompareClouds(unparallel, box).status().code(), StatusCode::kInvalidArgument);
  VoxelCloud outside = box;
  outside.points[3][2] = kCloudCoordinateLimit;
  EXPECT_EQ(CompareClouds(box, outside).status().code(), StatusCode::kInvalidArgument);
  CloudCompareOptions no_peak;
  no_peak.peak = 0;
  EXPECT_EQ(CompareClouds(box, box, no_peak).status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(VoxelizeReference(std::vector<std::array<double, 3>>{{0, 0, 0}},
                                 std::vector<Rgba8>{{1, 2, 3, 4}, {5, 6, 7, 8}}, CubeMapping{}, 4)
                   .ok());
}

}  // namespace
}  // namespace oic
