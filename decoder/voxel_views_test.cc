#include "decoder/voxel_views.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "decoder/morton.h"
#include "testing/test_shapes.h"

namespace oic {
namespace {

// A one-voxel-thick sphere surface (26-connected shell) in a cube of side r, unit voxels at the origin; the
// distance of each voxel from the centre, in Bvo order.
Bvo Sphere(uint32_t r, std::vector<double>* radius_of_voxel) {
  const Bvo bvo = SphereShell(r, r / 2.0 - 1, 0.87, CubeMapping{{0, 0, 0}, 1.0});
  for (const Voxel& v : bvo.ToVoxels()) radius_of_voxel->push_back(DistanceToCubeCentre(v, r));
  return bvo;
}

// Six orthographic cameras on the faces of the cube [0, r]^3, in the order +X -X +Y -Y +Z -Z.
std::vector<Camera> FaceCameras(uint32_t r) {
  const Vec3 dirs[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  std::vector<Camera> cameras;
  const double c = r / 2.0;
  for (const Vec3& d : dirs) {
    Camera cam;
    cam.position = {static_cast<float>(c - d[0] * (c + 1)), static_cast<float>(c - d[1] * (c + 1)),
                    static_cast<float>(c - d[2] * (c + 1))};
    cam.orientation = OrientationLookingAlong(d, std::abs(d[1]) > 0.5 ? Vec3{0, 0, 1} : Vec3{0, 1, 0});
    cam.field_of_view = {static_cast<float>(r), static_cast<float>(r)};
    cam.near_plane = 0;
    cam.far_plane = static_cast<float>(r + 2);
    cam.width = cam.height = r;
    cameras.push_back(cam);
  }
  return cameras;
}

TEST(VoxelViewsTest, EachSphereVoxelIsBestSeenAlongItsDominantAxis) {
  const uint32_t r = 64;
  std::vector<double> radius;
  Bvo bvo = Sphere(r, &radius);
  const std::vector<Camera> cameras = FaceCameras(r);
  const VoxelViews views = FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, {}).value();
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  size_t outer = 0, agree = 0, outer_unseen = 0;
  for (size_t i = 0; i < voxels.size(); ++i) {
    if (radius[i] < r / 2.0 - 1.3) continue;  // inner voxels may hide behind their outer neighbours
    ++outer;
    const int expected = DominantFace(voxels[i], r);
    if (views.best_camera[i] < 0) ++outer_unseen;
    if (views.best_camera[i] == expected) ++agree;
  }
  EXPECT_EQ(outer_unseen, 0u);
  // Near the 45-degree seams two cameras are almost equally good; elsewhere the dominant axis must win.
  EXPECT_GT(static_cast<double>(agree) / static_cast<double>(outer), 0.85);
}

TEST(VoxelViewsTest, APreferredCameraWinsWithinTheSlack) {
  const uint32_t r = 32;
  std::vector<double> radius;
  Bvo bvo = Sphere(r, &radius);
  const std::vector<Camera> cameras = FaceCameras(r);
  const VoxelViews plain = FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, {}).value();
  const std::vector<int32_t> preferred(plain.best_camera.size(), 0);
  VoxelViewOptions no_slack;
  no_slack.preferred = preferred;
  no_slack.relative_slack = no_slack.absolute_slack = 0;
  const VoxelViews strict = FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, {}, no_slack).value();
  VoxelViewOptions any;
  any.preferred = preferred;
  any.relative_slack = any.absolute_slack = 1e9;
  const VoxelViews loose = FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, {}, any).value();
  // Camera 0 (on +X) sees the +X half; given any slack it takes every voxel it sees, and only those.
  const VoxelViews only_zero =
      FindBestViews(bvo.ToVoxels(), bvo.mapping(), std::span(cameras).first(1), {}).value();
  size_t changed_strict = 0;
  for (size_t i = 0; i < plain.best_camera.size(); ++i) {
    const bool seen_by_zero = only_zero.best_camera[i] == 0;
    EXPECT_EQ(loose.best_camera[i], seen_by_zero ? 0 : plain.best_camera[i]) << i;
    changed_strict += strict.best_camera[i] != plain.best_camera[i];
    if (strict.best_camera[i] != plain.best_camera[i]) {
      EXPECT_EQ(strict.best_camera[i], 0);
    }
  }
  EXPECT_LT(changed_strict, plain.best_camera.size() / 20);  // exact ties only
}

TEST(VoxelViewsTest, ThreadCountDoesNotChangeTheResult) {
  std::vector<double> radius;
  Bvo bvo = Sphere(40, &radius);
  const std::vector<Camera> cameras = FaceCameras(40);
  VoxelViewOptions one;
  one.threads = 1;
  const VoxelViews reference = FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, {}, one).value();
  std::vector<int32_t> preferred(reference.best_camera.size());
  for (size_t i = 0; i < preferred.size(); ++i) preferred[i] = static_cast<int32_t>(i % 6);
  for (unsigned threads : {2u, 3u, 5u, 16u}) {
    VoxelViewOptions many;
    many.threads = threads;
    EXPECT_EQ(FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, {}, many).value().best_camera,
              reference.best_camera)
        << threads;
    one.preferred = many.preferred = preferred;
    EXPECT_EQ(FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, {}, many).value().best_camera,
              FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, {}, one).value().best_camera)
        << threads;
    one.preferred = {};
  }
}

// Projections far outside any image (a field of view of 1e-30, a voxel at the eye) and voxels far wider than
// a pixel must neither overflow an integer conversion (UBSan checks it) nor cost more than a bounded splat.
TEST(VoxelViewsTest, ExtremeProjectionsAreSafe) {
  Bvo bvo = Bvo::FromVoxels(4, std::vector<Voxel>{{0, 0, 0}, {1, 2, 3}, {3, 3, 3}}).value();
  bvo.set_mapping(CubeMapping{{0, 0, 0}, 1.0});
  std::vector<Camera> cameras = FaceCameras(4);
  cameras[0].field_of_view = {1e-30f, 1e-30f};
  cameras[1].orthographic = false;
  cameras[1].position = {0.5f, 0.5f, 0.5f};  // inside voxel (0, 0, 0)
  cameras[1].near_plane = 1e-6f;
  cameras[1].field_of_view = {3.1f, 3.1f};
  cameras[2].width = cameras[2].height = 2048;  // a voxel is 512 pixels wide
  cameras[3].position = {1e30f, 0, 0};
  cameras[3].far_plane = 3e30f;
  const VoxelViews views = FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, {}).value();
  ASSERT_EQ(views.best_camera.size(), 3u);
  for (int32_t c : views.best_camera) EXPECT_LT(c, 6);
  // The 2048-pixel camera (on +Y) still sees the voxels facing it.
  const VoxelViews fine =
      FindBestViews(bvo.ToVoxels(), bvo.mapping(), std::span(cameras).subspan(2, 1), {}).value();
  EXPECT_EQ(fine.best_camera[2], 0);  // (3, 3, 3), the topmost
}

TEST(VoxelViewsTest, AlphaMasksAndOcclusionHideVoxels) {
  // Two voxels on one line of sight of the -Z camera (index 4, standing on +Z): only the nearer is seen.
  Bvo bvo = Bvo::FromVoxels(4, std::vector<Voxel>{{1, 1, 0}, {1, 1, 3}}).value();
  bvo.set_mapping(CubeMapping{{0, 0, 0}, 1.0});
  std::vector<Camera> cameras = {FaceCameras(4)[4]};
  VoxelViews views = FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, {}).value();
  // Morton order: (1,1,0) first.
  EXPECT_EQ(views.best_camera, (std::vector<int32_t>{-1, 0}));
  EXPECT_EQ(views.unseen, 1u);
  // An image whose alpha is 0 everywhere sees nothing.
  std::vector<ReferenceImage> images(1);
  images[0].pixels = RgbaImage(4, 4);
  views = FindBestViews(bvo.ToVoxels(), bvo.mapping(), cameras, images).value();
  EXPECT_EQ(views.unseen, 2u);
  // Colour comes from the pixel under the voxel centre.
  images[0].pixels.at(1, 2)[0] = 200;  // voxel y = 1 -> row 4 - 1 - 1 = 2 for a camera with +Y up
  images[0].pixels.at(1, 2)[3] = 255;
  const std::vector<uint8_t> rgba =
      ColourVoxelsFromImages(bvo.ToVoxels(), bvo.mapping(), cameras, images, std::vector<int32_t>{-1, 0});
  EXPECT_EQ(rgba, (std::vector<uint8_t>{128, 128, 128, 255, 200, 0, 0, 255}));
}

}  // namespace
}  // namespace oic

namespace oic {
namespace {

// Voxel views (docs/bitstream.md §5): the winner of a pixel, the owner of a voxel, its colour.

Camera LookingDownZ(uint32_t r) {
  return FaceCameras(r)[4];  // on the +Z side, looking along -Z: depth grows as z falls
}

TEST(VoxelOwnersTest, TheNearestVoxelWinsItsPixelAndTheFirstWinsATie) {
  const uint32_t r = 8;
  const CubeMapping mapping{{0, 0, 0}, 1.0};
  const CameraModel model(LookingDownZ(r));
  // Column (2, 3): z = 6 is nearer the +Z camera than z = 1.
  const std::vector<Voxel> voxels = {{2, 3, 1}, {2, 3, 6}, {5, 5, 5}};
  std::vector<float> depth;
  std::vector<int32_t> winners;
  SplatVoxelCentres(model, voxels, mapping, depth, &winners);
  ASSERT_EQ(winners.size(), size_t{r} * r);
  const auto pixel = [&](const Voxel& v) {
    const auto p = model.Project(mapping.VoxelCentre(v));
    return static_cast<size_t>(p->y) * r + static_cast<size_t>(p->x);
  };
  EXPECT_EQ(winners[pixel(voxels[0])], 1);
  EXPECT_EQ(winners[pixel(voxels[2])], 2);
  EXPECT_EQ(std::count(winners.begin(), winners.end(), -1), static_cast<ptrdiff_t>(r * r - 2));
  // The same voxel twice: the first in order keeps the pixel.
  const std::vector<Voxel> twice = {{4, 4, 4}, {4, 4, 4}};
  SplatVoxelCentres(model, twice, mapping, depth, &winners);
  EXPECT_EQ(winners[pixel(twice[0])], 0);
  EXPECT_EQ(std::count(winners.begin(), winners.end(), 1), 0);
}

TEST(VoxelOwnersTest, HiddenVoxelsHaveNoOwnerAndNearPlanesReachThem) {
  const uint32_t r = 8;
  const CubeMapping mapping{{0, 0, 0}, 1.0};
  // A column of three voxels along z; only +Z and -Z look along it.
  const std::vector<Voxel> voxels = {{3, 3, 2}, {3, 3, 3}, {3, 3, 4}};
  std::vector<Camera> cameras = {FaceCameras(r)[4], FaceCameras(r)[5]};
  auto owners = FindVoxelOwners(voxels, mapping, cameras);
  ASSERT_TRUE(owners.ok());
  EXPECT_EQ(owners->best_camera, (std::vector<int32_t>{1, -1, 0}));
  EXPECT_EQ(owners->unseen, 1u);
  // A third camera on the +Z side whose near plane lies between z = 4 and z = 3 sees the middle voxel.
  Camera layer = FaceCameras(r)[4];
  const double face_depth = layer.position[2] - static_cast<double>(r);  // depth of the z = r face
  layer.near_plane = static_cast<float>(face_depth + (r - 4));           // the plane z = 4
  cameras.push_back(layer);
  owners = FindVoxelOwners(voxels, mapping, cameras);
  ASSERT_TRUE(owners.ok());
  EXPECT_EQ(owners->best_camera, (std::vector<int32_t>{1, 2, 0}));
  EXPECT_EQ(owners->unseen, 0u);
}

TEST(VoxelOwnersTest, TheCameraWithMorePixelsOrTheFlatterViewOwns) {
  const uint32_t r = 16;
  const CubeMapping mapping{{0, 0, 0}, 1.0};
  const std::vector<Voxel> voxels = {{8, 8, 8}};
  Camera coarse = FaceCameras(r)[4], fine = coarse;
  fine.width = fine.height = 2 * r;  // each voxel covers 2 x 2 pixels
  const std::vector<Camera> cameras = {coarse, fine};
  auto owners = FindVoxelOwners(voxels, mapping, cameras);
  ASSERT_TRUE(owners.ok());
  EXPECT_EQ(owners->best_camera[0], 1);
  // Equal cameras: the lower index.
  const std::vector<Camera> same = {coarse, coarse};
  owners = FindVoxelOwners(voxels, mapping, same);
  ASSERT_TRUE(owners.ok());
  EXPECT_EQ(owners->best_camera[0], 0);
}

TEST(VoxelOwnersTest, EachVoxelTakesTheMeanOfItsOwnedPixelsExactly) {
  const uint32_t r = 16;
  const CubeMapping mapping{{0, 0, 0}, 1.0};
  const std::vector<Voxel> voxels = {{3, 4, 5}, {9, 9, 9}, {9, 9, 2}};  // the last hidden behind the second
  Camera camera = FaceCameras(r)[4];
  camera.width = camera.height = 2 * r;  // 2 x 2 pixels per voxel
  const std::vector<Camera> cameras = {camera};
  ReferenceImage image;
  image.pixels.width = image.pixels.height = 2 * r;
  image.pixels.rgba.assign(size_t{4} * r * r * 4, 7);
  const CameraModel model(camera);
  std::vector<float> depth;
  std::vector<int32_t> winners;
  SplatVoxelCentres(model, voxels, mapping, depth, &winners);
  // Voxel 0's four pixels: 10, 20, 30, 41 in red: mean 25.25 -> 25; voxel 1 all 200.
  int k = 0;
  for (size_t p = 0; p < winners.size(); ++p) {
    if (winners[p] == 0) image.pixels.rgba[4 * p] = static_cast<uint8_t>(k == 3 ? 41 : 10 * ++k);
    if (winners[p] == 1) image.pixels.rgba[4 * p] = 200;
  }
  const std::vector<ReferenceImage> images = {image};
  auto owners = FindVoxelOwners(voxels, mapping, cameras);
  ASSERT_TRUE(owners.ok());
  const std::vector<uint8_t> rgba =
      ColourVoxelsFromOwnedPixels(voxels, mapping, cameras, images, owners->best_camera);
  EXPECT_EQ(rgba[0], 25);
  EXPECT_EQ(rgba[4], 200);
  EXPECT_EQ(rgba[1], 7);
  // The hidden voxel (-1) is no neighbour of a seen one: it keeps the fallback grey.
  EXPECT_EQ(owners->best_camera[2], -1);
  EXPECT_EQ(rgba[8], 128);
}

TEST(VoxelOwnersTest, UnseenVoxelsTakeTheirKnownNeighboursMeanRingByRing) {
  // A line of five voxels along x (Morton order), the ends known.
  std::vector<Voxel> voxels = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}};
  std::sort(voxels.begin(), voxels.end(), [](const Voxel& a, const Voxel& b) {
    return MortonEncode(a.x, a.y, a.z) < MortonEncode(b.x, b.y, b.z);
  });
  std::vector<uint8_t> known(5, 0), rgba(20, 0);
  auto at = [&](uint32_t x) {
    return static_cast<size_t>(std::find(voxels.begin(), voxels.end(), Voxel{x, 0, 0}) - voxels.begin());
  };
  known[at(0)] = known[at(4)] = 1;
  rgba[4 * at(0)] = 100;
  rgba[4 * at(4)] = 201;
  FillUnseenColours(voxels, known, rgba);
  EXPECT_EQ(rgba[4 * at(1)], 100);  // ring 1: its one known neighbour
  EXPECT_EQ(rgba[4 * at(3)], 201);
  EXPECT_EQ(rgba[4 * at(2)], 151);  // ring 2: (100 + 201 + 1) / 2, rounded
  EXPECT_TRUE(std::all_of(known.begin(), known.end(), [](uint8_t k) { return k == 1; }));
}

}  // namespace
}  // namespace oic
