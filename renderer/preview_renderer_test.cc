#include "renderer/preview_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace oic {
namespace {

Bvo SphereShell(uint32_t resolution, double radius) {
  std::vector<Voxel> voxels;
  const double c = resolution / 2.0;
  for (uint32_t z = 0; z < resolution; ++z)
    for (uint32_t y = 0; y < resolution; ++y)
      for (uint32_t x = 0; x < resolution; ++x) {
        const double d = std::hypot(x + 0.5 - c, y + 0.5 - c, z + 0.5 - c);
        if (std::abs(d - radius) < 0.87) voxels.push_back({x, y, z});
      }
  return Bvo::FromVoxels(resolution, voxels).value();
}

TEST(PreviewRenderer, SphereCoversItsDiskWithoutHoles) {
  const uint32_t r = 64;
  const double radius = 24;
  const Bvo bvo = SphereShell(r, radius);
  PreviewOptions options;
  options.width = options.height = 256;
  PreviewStats stats;
  const RgbaImage image = RenderPreview(bvo, options, &stats);
  ASSERT_EQ(image.rgba.size(), 256u * 256u * 4u);
  // Framed on the shell's bounding box at level 5 (cells of 2 voxels): voxels 7..56 give [6, 58)^3.
  const double ppv = 0.96 * 256 / (52 * std::sqrt(3.0));
  const double disk = std::numbers::pi * (radius * ppv) * (radius * ppv);
  // Square splats overshoot the silhouette by up to a splat; the disk must be covered, no more than a rim more.
  EXPECT_GT(static_cast<double>(stats.covered_pixels), disk);
  EXPECT_LT(static_cast<double>(stats.covered_pixels), std::numbers::pi * std::pow((radius + 1.8) * ppv, 2));
  // No holes: every pixel within the disk (shrunk by a pixel) is covered.
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 256; ++x) {
      if (std::hypot(x + 0.5 - 128, y + 0.5 - 128) < radius * ppv - 1.5) {
        ASSERT_EQ(image.rgba[(static_cast<size_t>(y) * 256 + x) * 4 + 3], 255) << x << "," << y;
      }
    }
  }
  // Corners are background.
  EXPECT_EQ(image.rgba[3], 0);
  EXPECT_EQ(stats.splats, bvo.voxel_count());  // at this zoom every voxel is bigger than a pixel
}

TEST(PreviewRenderer, LightFromTheUpperLeftShadesThatSideBrighter) {
  const Bvo bvo = SphereShell(64, 24);
  PreviewOptions options;
  options.width = options.height = 128;
  options.view_direction = {0, 0, -1};
  const RgbaImage image = RenderPreview(bvo, options);
  auto red = [&](int x, int y) { return image.rgba[(static_cast<size_t>(y) * 128 + x) * 4]; };
  // Upper left of the disk faces the light; lower right faces away.
  EXPECT_GT(red(64 - 12, 64 - 12), red(64 + 12, 64 + 12) + 40);
}

TEST(PreviewRenderer, LevelOfDetailStopsAtAPixel) {
  const Bvo bvo = SphereShell(128, 60);
  PreviewOptions options;
  // Framed on [0, 128)^3 (voxels 3..124, level-5 cells of 4 voxels), a voxel is 0.96 * 32 / (128 sqrt 3) =
  // 0.139 px: level-4 nodes (8 voxels, 1.1 px) are opened, level-5 nodes (4 voxels, 0.55 px) are the first
  // under a pixel, each drawn as one splat.
  options.width = options.height = 32;
  PreviewStats stats;
  RenderPreview(bvo, options, &stats);
  EXPECT_EQ(stats.splats, bvo.LevelNodeCount(5));
  EXPECT_GT(stats.covered_pixels, 100u);
}

TEST(PreviewRenderer, EmptyAndSingleVoxel) {
  PreviewOptions options;
  options.width = options.height = 16;
  PreviewStats stats;
  const RgbaImage empty = RenderPreview(Bvo(), options, &stats);
  EXPECT_EQ(stats.covered_pixels, 0u);
  for (size_t i = 3; i < empty.rgba.size(); i += 4) EXPECT_EQ(empty.rgba[i], 0);
  const Bvo one = Bvo::FromVoxels(1, std::vector<Voxel>{{0, 0, 0}}).value();
  RenderPreview(one, options, &stats);
  EXPECT_EQ(stats.splats, 1u);
  EXPECT_GT(stats.covered_pixels, 16u);
}

}  // namespace
}  // namespace oic
