#include "renderer/voxel_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "decoder/morton.h"

namespace oic {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// The voxels of an r^3 grid (unit voxels at the origin) whose centres lie within half_thickness of the
// surface `distance` describes (a signed distance), in Morton order.
std::vector<Voxel> VoxelsNear(uint32_t r, double half_thickness,
                              const std::function<double(const Vec3&)>& distance) {
  std::vector<Voxel> voxels;
  for (uint32_t z = 0; z < r; ++z)
    for (uint32_t y = 0; y < r; ++y)
      for (uint32_t x = 0; x < r; ++x) {
        if (std::abs(distance({x + 0.5, y + 0.5, z + 0.5})) <= half_thickness) voxels.push_back({x, y, z});
      }
  return Bvo::FromVoxels(r, voxels).value().ToVoxels();
}

Vec3 ToVec3(const std::array<float, 3>& v) { return {v[0], v[1], v[2]}; }
double UnsignedAngle(const Vec3& a, const Vec3& b) { return std::acos(std::min(1.0, std::abs(Dot(a, b)))); }

TEST(VoxelBricksTest, FindsEveryBrickAndNoOther) {
  const std::vector<Voxel> voxels =
      VoxelsNear(64, 0.87, [](const Vec3& p) { return std::hypot(p[0] - 32, p[1] - 32, p[2] - 32) - 25; });
  const VoxelBricks bricks(voxels);
  EXPECT_EQ(bricks.voxel_count(), voxels.size());
  uint64_t voxels_in_bricks = 0;
  for (size_t b = 0; b < bricks.bricks().size(); ++b) {
    const VoxelBricks::Brick& brick = bricks.bricks()[b];
    EXPECT_EQ(bricks.FindBrick(brick.key), static_cast<int64_t>(b));
    EXPECT_EQ(brick.first, voxels_in_bricks);
    for (uint64_t word : brick.mask) voxels_in_bricks += static_cast<uint64_t>(std::popcount(word));
  }
  EXPECT_EQ(voxels_in_bricks, voxels.size());
  EXPECT_EQ(bricks.FindBrick(MortonEncode(4, 4, 4)), -1);  // the sphere's empty middle
  EXPECT_EQ(bricks.FindBrick(MortonEncode(1000, 0, 0)), -1);
}

// A tilted plane through the grid: every voxel away from the grid's border gets its normal.
TEST(FitPlanesTest, TiltedPlane) {
  const Vec3 n = Normalized({0.3, -0.5, 0.81});
  const std::vector<Voxel> voxels = VoxelsNear(48, 0.87, [&](const Vec3& p) {
    return Dot(n, Sub(p, {24, 24, 24}));
  });
  const std::vector<PlaneFit> fits = FitPlanes(VoxelBricks(voxels), 2).value();
  double worst = 0, sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < voxels.size(); ++i) {
    const Voxel& v = voxels[i];
    if (std::min({v.x, v.y, v.z}) < 4 || std::max({v.x, v.y, v.z}) > 43) continue;
    ASSERT_GE(fits[i].flatness, kMinFlatness);
    const double angle = UnsignedAngle(ToVec3(fits[i].normal), n);
    worst = std::max(worst, angle);
    sum += angle;
    ++count;
  }
  ASSERT_GT(count, 1000u);
  // Measured: mean 2.21, worst 4.43 degrees (the staircase of the voxels).
  EXPECT_LT(sum / static_cast<double>(count), 3 * kDegree);
  EXPECT_LT(worst, 6 * kDegree);
}

// A right-angled edge (the faces x = 20 and y = 20 of a block): voxels two or more cells from the edge take
// their own face's normal, not a blend of both.
TEST(FitPlanesTest, KeepsACreaseSharp) {
  const std::vector<Voxel> voxels = VoxelsNear(40, 0.5, [](const Vec3& p) {
    const double dx = p[0] - 20, dy = p[1] - 20;  // the block is x <= 20, y <= 20
    return dx <= 0 && dy <= 0 ? std::max(dx, dy) : std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  });
  const std::vector<PlaneFit> fits = FitPlanes(VoxelBricks(voxels), 1).value();
  double worst = 0;
  size_t count = 0;
  for (size_t i = 0; i < voxels.size(); ++i) {
    const Voxel& v = voxels[i];
    if (v.z < 4 || v.z > 35 || v.x < 4 || v.y < 4) continue;
    const double from_edge = std::max(20 - (v.x + 0.5), 20 - (v.y + 0.5));
    if (from_edge < 2) continue;
    const Vec3 face = std::abs(v.x + 0.5 - 20) < std::abs(v.y + 0.5 - 20) ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    worst = std::max(worst, UnsignedAngle(ToVec3(fits[i].normal), face));
    ++count;
  }
  ASSERT_GT(count, 500u);
  // Measured 3.9 degrees; without the refit 7.5.
  EXPECT_LT(worst, 5.5 * kDegree) << worst / kDegree;
}

// Inside a solid block no plane fits.
TEST(FitPlanesTest, NoPlaneInsideASolid) {
  const std::vector<Voxel> voxels = VoxelsNear(16, 100, [](const Vec3&) { return 0.0; });
  const std::vector<PlaneFit> fits = FitPlanes(VoxelBricks(voxels), 1).value();
  for (size_t i = 0; i < voxels.size(); ++i) {
    const Voxel& v = voxels[i];
    if (std::min({v.x, v.y, v.z}) < 3 || std::max({v.x, v.y, v.z}) > 12) continue;
    EXPECT_EQ(fits[i].normal, (std::array<float, 3>{0, 0, 0}));
  }
}

// A thin spherical shell with a wide hole (its cap above y = 44 cut off, a quarter of the sphere's height):
// the inside shows through the hole, yet the normals point out, because the probes see the shell from outside
// over more directions; where a voxel's own probes are split, its neighbours' decide.
TEST(GeometricNormalsTest, OpenShellFacesOutwards) {
  const uint32_t r = 64;
  std::vector<Voxel> voxels = VoxelsNear(r, 0.87, [](const Vec3& p) {
    return p[1] > 44 ? 100.0 : std::hypot(p[0] - 32, p[1] - 32, p[2] - 32) - 24;
  });
  const CubeMapping mapping{{0, 0, 0}, 1.0};
  const std::vector<SurfaceNormal> normals = GeometricNormals(voxels, mapping, r, 2).value();
  size_t inwards = 0, clear = 0, no_plane = 0;
  for (size_t i = 0; i < voxels.size(); ++i) {
    const Voxel& v = voxels[i];
    const Vec3 radial = Normalized({v.x + 0.5 - 32, v.y + 0.5 - 32, v.z + 0.5 - 32});
    const Vec3 n = Normalized(
        {double(normals[i].normal[0]), double(normals[i].normal[1]), double(normals[i].normal[2])});
    if (Dot(n, n) == 0) {
      EXPECT_GE(v.y, 42u) << "no plane away from the rim";  // a few corners of the rim are lines of cells
      ++no_plane;
      continue;
    }
    inwards += Dot(n, radial) < 0;
    clear += normals[i].exterior >= kClearExterior * kUnitScale;
  }
  // Measured: 2 of 9,184 inwards (inner-layer voxels only the probes through the hole see), 86 % clear, 8
  // without a plane.
  EXPECT_LE(inwards, voxels.size() / 1000);
  EXPECT_GT(static_cast<double>(clear), 0.8 * static_cast<double>(voxels.size()));
  EXPECT_LE(no_plane, 16u);
  // The same with any number of threads.
  const std::vector<SurfaceNormal> one_thread = GeometricNormals(voxels, mapping, r, 1).value();
  EXPECT_TRUE(std::equal(normals.begin(), normals.end(), one_thread.begin(),
                         [](const SurfaceNormal& a, const SurfaceNormal& b) {
                           return a.normal == b.normal && a.exterior == b.exterior;
                         }));
}

}  // namespace
}  // namespace oic
