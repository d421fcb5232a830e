#include "decoder/voxel_colours.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "decoder/tbvo_labels.h"
#include "decoder/voxel_views.h"
#include "testing/test_shapes.h"

namespace oic {
namespace {

// An R = 8 slab (z = 0..1) seen by two orthographic cameras, from above (+Z) and from the side (+X), each
// with an image of one colour.
OctreeImage Slab() {
  const std::vector<Voxel> voxels = SolidBoxVoxels(8, 8, 2);
  OctreeImage image;
  image.bvo = Bvo::FromVoxels(8, voxels).value();
  Camera top;  // looks down -Z
  top.position = {4, 4, 20};
  top.field_of_view = {8, 8};
  top.near_plane = 1;
  top.far_plane = 40;
  top.width = top.height = 8;
  Camera side = top;  // looks down -X
  side.position = {20, 4, 4};
  side.orientation = {0, 1, 0, 1.5707963f};
  for (const auto& [camera, red] : {std::pair{top, uint8_t{200}}, std::pair{side, uint8_t{50}}}) {
    image.cameras.push_back(camera);
    ReferenceImage r;
    r.pixels = RgbaImage(camera.width, camera.height);
    for (size_t p = 0; p < r.pixels.pixel_count(); ++p) {
      r.pixels.rgba[4 * p] = red;
      r.pixels.rgba[4 * p + 3] = 255;
    }
    image.images.push_back(std::move(r));
  }
  return image;
}

TEST(VoxelColoursTest, WithoutTbvoTheBestViewWithUnseenVoxelsFilled) {
  const OctreeImage image = Slab();
  for (int level = 0; level <= image.bvo.depth(); ++level) {
    const Bvo cut = image.bvo.CutToLevel(level);
    const std::vector<Voxel> voxels = cut.ToVoxels();
    const auto chosen = ChooseVoxelImages(image, level, voxels, cut.mapping());
    ASSERT_TRUE(chosen.ok()) << chosen.status().ToString();
    std::vector<int32_t> want =
        FindBestViews(voxels, cut.mapping(), image.cameras, image.images).value().best_camera;
    FillUnseenFromNeighbours(want);
    EXPECT_EQ(*chosen, want) << level;
  }
  // The slab's top faces the top camera: most voxels take its image.
  const std::vector<Voxel> voxels = image.bvo.ToVoxels();
  const std::vector<int32_t> chosen = ChooseVoxelImages(image, 3, voxels, image.bvo.mapping()).value();
  EXPECT_GT(std::count(chosen.begin(), chosen.end(), 0), 64);
}

TEST(VoxelColoursTest, WithTbvoItsIndexAndAtACutItsLabels) {
  OctreeImage image = Slab();
  image.voxel_image_index.resize(image.bvo.voxel_count());
  for (size_t i = 0; i < image.voxel_image_index.size(); ++i) image.voxel_image_index[i] = i % 3 == 0 ? 1 : 0;
  const TbvoLabels labels = LabelTbvoNodes(image.bvo, image.voxel_image_index);
  for (int level = 0; level <= image.bvo.depth(); ++level) {
    const Bvo cut = image.bvo.CutToLevel(level);
    const std::vector<int32_t> chosen =
        ChooseVoxelImages(image, level, cut.ToVoxels(), cut.mapping()).value();
    const std::vector<uint8_t>& want = labels.index[static_cast<size_t>(level)];
    EXPECT_EQ(chosen, std::vector<int32_t>(want.begin(), want.end())) << level;
  }
  const std::vector<int32_t> full =
      ChooseVoxelImages(image, image.bvo.depth(), image.bvo.ToVoxels(), image.bvo.mapping()).value();
  EXPECT_TRUE(
      std::equal(full.begin(), full.end(), image.voxel_image_index.begin(), image.voxel_image_index.end()));
}

TEST(VoxelColoursTest, RefusesWhatItCannotChoose) {
  OctreeImage image = Slab();
  const std::vector<Voxel> voxels = image.bvo.ToVoxels();
  const int depth = image.bvo.depth();
  EXPECT_EQ(CheckVoxelImageChoice(image, depth + 1).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(CheckVoxelImageChoice(image, -1).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ChooseVoxelImages(image, depth, std::span(voxels).first(5), image.bvo.mapping()).status().code(),
            StatusCode::kInvalidArgument);
  // 2^16 cameras and a solid 32^3 cube: over 2^30 pairs without a TBVO, within it at a coarser cut or with
  // one.
  OctreeImage many;
  const std::vector<Voxel> cube = SolidCubeVoxels(32);
  many.bvo = Bvo::FromVoxels(32, cube).value();
  many.cameras.assign(size_t{1} << 16, image.cameras[0]);
  many.images.assign(size_t{1} << 16, image.images[0]);
  const Status over = CheckVoxelImageChoice(many, many.bvo.depth());
  EXPECT_EQ(over.code(), StatusCode::kLimitExceeded);
  EXPECT_NE(over.message().find("(voxel, camera) pairs"), std::string::npos) << over.message();
  EXPECT_EQ(
      ChooseVoxelImages(many, many.bvo.depth(), many.bvo.ToVoxels(), many.bvo.mapping()).status().code(),
      StatusCode::kLimitExceeded);
  EXPECT_TRUE(CheckVoxelImageChoice(many, 0).ok());
  many.voxel_image_index.assign(many.bvo.voxel_count(), 0);
  EXPECT_TRUE(CheckVoxelImageChoice(many, many.bvo.depth()).ok());
  // Voxel views splat every voxel into every camera: over the limit at any cut, TBVO or not.
  many.voxel_views = true;
  EXPECT_EQ(CheckVoxelImageChoice(many, many.bvo.depth()).code(), StatusCode::kLimitExceeded);
  EXPECT_EQ(CheckVoxelImageChoice(many, 0).code(), StatusCode::kLimitExceeded);
  EXPECT_NE(CheckVoxelImageChoice(many, 0).message().find("as voxel views"), std::string::npos);
  image.cameras.clear();
  image.images.clear();
  EXPECT_EQ(CheckVoxelImageChoice(image, depth).code(), StatusCode::kInvalidArgument);
}

TEST(VoxelColoursTest, ImagesOfOneColourCarryNone) {
  OctreeImage image = Slab();
  image.images[1] = image.images[0];
  EXPECT_FALSE(ImagesCarryColour(image));
  // Uncovered pixels do not count, whatever their colour.
  image.images[1].pixels.rgba[0] = 0;
  image.images[1].pixels.rgba[3] = 0;
  EXPECT_FALSE(ImagesCarryColour(image));
  EXPECT_TRUE(ImagesCarryColour(Slab()));  // red 200 and red 50: half the pixels differ
  for (ReferenceImage& r : image.images) std::fill(r.pixels.rgba.begin(), r.pixels.rgba.end(), 0);
  EXPECT_FALSE(ImagesCarryColour(image));  // nothing covered
}

}  // namespace
}  // namespace oic
