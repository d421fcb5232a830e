#include "codec/views/voxel_view_painter.h"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "codec/encoders/octree_image_encoder.h"
#include "codec/views/layer_rig.h"
#include "decoder/morton.h"
#include "decoder/octree_image_decoder.h"
#include "decoder/voxel_colours.h"
#include "decoder/voxel_views.h"
#include "testing/test_shapes.h"

namespace oic {
namespace {

constexpr uint32_t kR = 48;

// Two nested, thick sphere shells (the inner one invisible from outside), as an octree with unit voxels.
Bvo NestedShells() {
  std::vector<Voxel> voxels = SphereShellVoxels(kR, 20, 1.2);
  const std::vector<Voxel> inner = SphereShellVoxels(kR, 11, 1.2);
  voxels.insert(voxels.end(), inner.begin(), inner.end());
  std::vector<uint64_t> codes;
  for (const Voxel& v : voxels) codes.push_back(MortonEncode(v.x, v.y, v.z));
  std::sort(codes.begin(), codes.end());
  codes.erase(std::unique(codes.begin(), codes.end()), codes.end());
  return Bvo::FromMortonCodes(kR, std::move(codes)).value();
}

// A different colour per voxel (noise: no neighbour predicts it).
std::vector<Rgba8> NoiseColours(size_t n, bool with_alpha) {
  std::mt19937 rng(7);
  std::vector<Rgba8> colours(n);
  for (Rgba8& c : colours) {
    for (int k = 0; k < 3; ++k) c[k] = static_cast<uint8_t>(rng() & 0xFF);
    c[3] = with_alpha ? static_cast<uint8_t>(64 + (rng() & 0x7F)) : 255;
  }
  return colours;
}

TEST(LayerRigTest, NearPlanesReachTheInnerShellThatBox6Misses) {
  const Bvo bvo = NestedShells();
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  LayerRigOptions outside;
  outside.layers = false;
  outside.min_gain = 0;
  uint64_t unseen_outside = 0, unseen_layers = 0;
  const std::vector<Camera> box = LayerRig(voxels, bvo.mapping(), kR, outside, &unseen_outside);
  EXPECT_EQ(box.size(), 6u);
  for (const Camera& c : box) EXPECT_EQ(c.near_plane, 0.0f);
  LayerRigOptions layers;
  layers.min_gain = 0;
  layers.max_cameras = 64;
  const std::vector<Camera> rig = LayerRig(voxels, bvo.mapping(), kR, layers, &unseen_layers);
  // The inner shell and the thick walls' middle layers are hidden from outside; layers show nearly all.
  EXPECT_GT(unseen_outside, voxels.size() / 2);
  EXPECT_LT(unseen_layers, voxels.size() / 50);
  EXPECT_TRUE(std::any_of(rig.begin(), rig.end(), [](const Camera& c) { return c.near_plane > 0; }));
  // What the rig says it shows is what the decoder's rule finds.
  auto owners = FindVoxelOwners(voxels, bvo.mapping(), rig);
  ASSERT_TRUE(owners.ok());
  EXPECT_EQ(owners->unseen, unseen_layers);
  // The default stops once a camera shows under 1/500 of the voxels.
  const std::vector<Camera> standard = LayerRig(voxels, bvo.mapping(), kR);
  EXPECT_LT(standard.size(), rig.size());
  EXPECT_GE(standard.size(), 6u);
}

// Paints, encodes, decodes and colours: every voxel some camera sees comes back exactly.
void ExpectSeenVoxelsExact(bool with_alpha, bool frame) {
  const Bvo bvo = NestedShells();
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  const std::vector<Rgba8> colours = NoiseColours(voxels.size(), with_alpha);
  auto views = PaintVoxelViews(voxels, colours, bvo.mapping(), LayerRig(voxels, bvo.mapping(), kR),
                               ImageCodec::kPng, frame);
  ASSERT_TRUE(views.ok()) << views.status().ToString();
  OctreeImage image;
  image.bvo = bvo;
  image.cameras = views->cameras;
  image.images = views->images;
  image.voxel_views = true;
  for (const ReferenceImage& r : image.images) EXPECT_EQ(r.has_alpha, with_alpha);
  EncodeOptions options;
  options.image_codec = ImageCodec::kPng;
  auto bytes = EncodeOctreeImage(image, options);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  auto decoded = DecodeOctreeImage(*bytes);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  ASSERT_TRUE(decoded->voxel_views);
  auto chosen = ChooseVoxelImages(*decoded, bvo.depth(), voxels, bvo.mapping());
  ASSERT_TRUE(chosen.ok());
  const std::vector<uint8_t> rgba = ColourVoxels(*decoded, bvo.depth(), voxels, bvo.mapping(), *chosen);
  uint64_t seen = 0, exact = 0;
  for (size_t i = 0; i < voxels.size(); ++i) {
    if ((*chosen)[i] < 0) continue;
    ++seen;
    exact += std::equal(colours[i].begin(), colours[i].end(), rgba.begin() + static_cast<ptrdiff_t>(4 * i));
  }
  EXPECT_EQ(seen, voxels.size() - views->unseen);
  EXPECT_EQ(exact, seen);
  EXPECT_GT(seen, voxels.size() * 9 / 10);
}

TEST(VoxelViewPainterTest, EverySeenVoxelDecodesExactlyFromLosslessImages) {
  ExpectSeenVoxelsExact(false, true);
}
TEST(VoxelViewPainterTest, AlphaToo) { ExpectSeenVoxelsExact(true, true); }
TEST(VoxelViewPainterTest, UncroppedViewsToo) { ExpectSeenVoxelsExact(false, false); }

TEST(VoxelViewPainterTest, CroppedViewsKeepThePixelGridAndDropEmptyCameras) {
  const Bvo bvo = NestedShells();
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  std::vector<Camera> cameras = LayerRig(voxels, bvo.mapping(), kR);
  cameras.push_back(cameras[0]);  // a duplicate owns nothing (the lower index wins every tie)
  auto views = PaintVoxelViews(voxels, {}, bvo.mapping(), cameras, ImageCodec::kJpeg);
  ASSERT_TRUE(views.ok());
  EXPECT_EQ(views->cameras.size(), cameras.size() - 1);
  for (const Camera& c : views->cameras) {
    EXPECT_LE(c.width, kR);
    EXPECT_LE(c.height, kR);
    EXPECT_FLOAT_EQ(c.field_of_view[0], static_cast<float>(c.width));  // one pixel per voxel side
    EXPECT_FLOAT_EQ(c.field_of_view[1], static_cast<float>(c.height));
  }
  // No colours: white where owned.
  for (const ReferenceImage& r : views->images) EXPECT_FALSE(r.has_alpha);
  EXPECT_EQ(PaintVoxelViews(voxels, NoiseColours(3, false), bvo.mapping(), cameras, ImageCodec::kPng)
                .status()
                .code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace oic

namespace oic {
namespace {

// JPEG voxel views keep the colour of a voxel whose alpha is 0: the image encoder's fill of transparent
// pixels (for rendered views, whose transparent pixels are background) must not run over voxel views.
TEST(VoxelViewPainterTest, TransparentVoxelsKeepTheirColourInJpeg) {
  const Bvo bvo = NestedShells();
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  std::vector<Rgba8> colours(voxels.size());
  for (size_t i = 0; i < voxels.size(); ++i)
    colours[i] = voxels[i].x < kR / 2 ? Rgba8{230, 20, 20, 0} : Rgba8{20, 20, 230, 255};
  auto views =
      PaintVoxelViews(voxels, colours, bvo.mapping(), LayerRig(voxels, bvo.mapping(), kR), ImageCodec::kJpeg);
  ASSERT_TRUE(views.ok());
  OctreeImage image;
  image.bvo = bvo;
  image.cameras = views->cameras;
  image.images = views->images;
  image.voxel_views = true;
  EncodeOptions options;
  options.image_codec = ImageCodec::kJpeg;
  options.jpeg_quality = 90;
  auto decoded = DecodeOctreeImage(EncodeOctreeImage(image, options).value());
  ASSERT_TRUE(decoded.ok());
  auto chosen = ChooseVoxelImages(*decoded, bvo.depth(), voxels, bvo.mapping());
  ASSERT_TRUE(chosen.ok());
  const std::vector<uint8_t> rgba = ColourVoxels(*decoded, bvo.depth(), voxels, bvo.mapping(), *chosen);
  size_t red = 0, transparent = 0;
  for (size_t i = 0; i < voxels.size(); ++i) {
    if (colours[i][3] != 0 || (*chosen)[i] < 0) continue;
    ++transparent;
    red += rgba[4 * i] > 150 && rgba[4 * i + 2] < 100 && rgba[4 * i + 3] == 0;
  }
  ASSERT_GT(transparent, 1000u);
  EXPECT_GT(red, transparent * 95 / 100);
}

}  // namespace
}  // namespace oic
