#include "renderer/view_camera.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <numbers>

namespace oic {
namespace {

// The node structure of a render model (what BoundsOf reads); shades left default.
RenderModel StructureOf(const Bvo& bvo) {
  RenderModel model;
  model.resolution = bvo.resolution();
  model.depth = bvo.depth();
  model.mapping = bvo.mapping();
  model.level_begin.assign(static_cast<size_t>(bvo.depth()) + 2, 0);
  if (bvo.empty()) return model;
  for (int k = 0; k <= bvo.depth(); ++k)
    model.level_begin[k + 1] = model.level_begin[k] + bvo.LevelNodeCount(k);
  model.child_mask.assign(bvo.nodes().begin(), bvo.nodes().end());
  model.first_child.resize(model.level_begin[static_cast<size_t>(bvo.depth())]);
  for (int k = 0; k < bvo.depth(); ++k) {
    uint64_t next = model.level_begin[k + 1];
    for (uint64_t id = model.level_begin[k]; id < model.level_begin[k + 1]; ++id) {
      model.first_child[id] = next;
      next += static_cast<uint64_t>(std::popcount(model.child_mask[id]));
    }
  }
  model.shade.resize(model.level_begin.back());
  return model;
}

Bvo BoxOfVoxels(uint32_t resolution, Voxel lo, Voxel hi, CubeMapping mapping) {
  std::vector<Voxel> voxels;
  for (uint32_t z = lo.z; z <= hi.z; ++z)
    for (uint32_t y = lo.y; y <= hi.y; ++y)
      for (uint32_t x = lo.x; x <= hi.x; ++x) {
        if (x == lo.x || x == hi.x || y == lo.y || y == hi.y || z == lo.z || z == hi.z)
          voxels.push_back({x, y, z});
      }
  Bvo bvo = Bvo::FromVoxels(resolution, voxels).value();
  bvo.set_mapping(mapping);
  return bvo;
}

// Points on the sphere, spread over it.
std::vector<Vec3> SpherePoints(const ObjectBounds& b) {
  std::vector<Vec3> points;
  const int n = 2000;
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - y * y), t = golden * i;
    points.push_back({b.centre[0] + b.radius * r * std::cos(t), b.centre[1] + b.radius * y,
                      b.centre[2] + b.radius * r * std::sin(t)});
  }
  return points;
}

// The sphere's image lies inside the frame and between the planes, and spans more than 80 % of the smaller
// side.
void ExpectSphereFits(const Camera& camera, const ObjectBounds& bounds) {
  ASSERT_TRUE(CheckCamera(camera).ok()) << CheckCamera(camera).ToString();
  const CameraModel model(camera);
  const auto centre = model.Project(bounds.centre);
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x, camera.width / 2.0, 1e-3 * camera.width);
  EXPECT_NEAR(centre->y, camera.height / 2.0, 1e-3 * camera.height);
  double extent = 0;  // the largest distance from the image centre, in pixels
  for (const Vec3& p : SpherePoints(bounds)) {
    const auto q = model.Project(p);
    ASSERT_TRUE(q.has_value());
    EXPECT_GE(q->x, 0);
    EXPECT_LE(q->x, camera.width);
    EXPECT_GE(q->y, 0);
    EXPECT_LE(q->y, camera.height);
    EXPECT_GE(q->depth, camera.near_plane);
    EXPECT_LE(q->depth, camera.far_plane);
    extent = std::max(extent, std::hypot(q->x - centre->x, q->y - centre->y));
  }
  const double smaller = std::min(camera.width, camera.height);
  EXPECT_GT(2 * extent, 0.8 * smaller);
  EXPECT_LE(2 * extent, smaller * (1 + 1e-6));
  // Square pixels.
  EXPECT_NEAR(model.scale_x(), model.scale_y(), 1e-5 * model.scale_x());
}

TEST(ViewCamera, EmptyModelIsTheUnitSphere) {
  const ObjectBounds b = BoundsOf(StructureOf(Bvo()));
  EXPECT_EQ(b.centre, (Vec3{0, 0, 0}));
  EXPECT_EQ(b.radius, 1);
}

TEST(ViewCamera, BoundsOfAShallowModelAreExact) {
  const CubeMapping mapping{{1, 2, 3}, 0.5};
  const ObjectBounds b = BoundsOf(StructureOf(BoxOfVoxels(64, {10, 20, 30}, {40, 50, 60}, mapping)));
  // Voxels 10..40 span [10, 41) voxel sides on x, and so on.
  const Vec3 lo = {1 + 10 * 0.5, 2 + 20 * 0.5, 3 + 30 * 0.5}, hi = {1 + 41 * 0.5, 2 + 51 * 0.5, 3 + 61 * 0.5};
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(b.centre[a], 0.5 * (lo[a] + hi[a]));
  EXPECT_DOUBLE_EQ(b.radius, 0.5 * std::sqrt(3.0) * 31 * 0.5);
  const ObjectBounds direct = BoundsOf(BoxOfVoxels(64, {10, 20, 30}, {40, 50, 60}, mapping));
  EXPECT_EQ(direct.centre, b.centre);
  EXPECT_EQ(direct.radius, b.radius);
}

TEST(ViewCamera, BoundsOfADeepModelContainTheVoxels) {
  const Bvo bvo = BoxOfVoxels(1000, {100, 300, 5}, {700, 310, 990}, CubeMapping{{0, 0, 0}, 1});
  const ObjectBounds b = BoundsOf(StructureOf(bvo));
  const Vec3 lo = {100, 300, 5}, hi = {701, 311, 991};
  const Vec3 half = {300.5, 5.5, 493};
  // The coarse cells are 8 voxels wide (1024 / 2^7): each face at most that far out.
  EXPECT_GE(b.radius, std::sqrt(Dot(half, half)));
  EXPECT_LE(b.radius, std::sqrt(Dot(half, half)) + std::sqrt(3.0) * 8);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(b.centre[a], 0.5 * (lo[a] + hi[a]), 4);
  // From the octree alone: the same.
  const ObjectBounds direct = BoundsOf(bvo);
  EXPECT_EQ(direct.centre, b.centre);
  EXPECT_EQ(direct.radius, b.radius);
  EXPECT_EQ(BoundsOf(Bvo()).radius, 1);
}

TEST(ViewCamera, BoundsHugRoundShapes) {
  // A sphere shell at R = 512 (cells of 4 voxels): the sphere holds every voxel and is far smaller than the
  // box's half diagonal (sqrt 3 times the shell's radius).
  const uint32_t r = 512;
  const double c = 200, radius = 150;
  std::vector<Voxel> voxels;
  for (int i = 0; i < 20000; ++i) {
    const double z = 1 - 2 * (i + 0.5) / 20000, t = 2.39996 * i, s = std::sqrt(1 - z * z);
    voxels.push_back({static_cast<uint32_t>(c + radius * s * std::cos(t)),
                      static_cast<uint32_t>(c + radius * s * std::sin(t)),
                      static_cast<uint32_t>(c + radius * z)});
  }
  Bvo bvo = Bvo::FromVoxels(r, voxels).value();
  bvo.set_mapping({{-1, 2, 0.5}, 0.01});
  const ObjectBounds b = BoundsOf(bvo);
  for (const Voxel& v : voxels) {
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p = {-1 + (v.x + (corner & 1)) * 0.01, 2 + (v.y + ((corner >> 1) & 1)) * 0.01,
                      0.5 + (v.z + ((corner >> 2) & 1)) * 0.01};
      ASSERT_LE(std::sqrt(Dot(Sub(p, b.centre), Sub(p, b.centre))), b.radius * (1 + 1e-12));
    }
  }
  EXPECT_LT(b.radius, (radius + 8) * 0.01);
  const ObjectBounds m = BoundsOf(StructureOf(bvo));
  EXPECT_EQ(m.centre, b.centre);
  EXPECT_EQ(m.radius, b.radius);
}

// Issue 14, item 9: a stray voxel far from the object does not move the framing; many small parts all count.
TEST(ViewCamera, StrayVoxelsLeaveTheFraming) {
  const CubeMapping mapping{{0, 0, 0}, 1};
  Bvo body = BoxOfVoxels(512, {200, 150, 200}, {300, 480, 260}, mapping);
  std::vector<Voxel> with_stray = body.ToVoxels();
  with_stray.push_back({250, 0, 230});  // one voxel at y = 0, the rest above 150
  with_stray.push_back({10, 10, 500});
  Bvo scan = Bvo::FromVoxels(512, with_stray).value();
  scan.set_mapping(mapping);
  const ObjectBounds clean = BoundsOf(body), stray = BoundsOf(scan);
  EXPECT_EQ(stray.centre, clean.centre);
  EXPECT_EQ(stray.radius, clean.radius);
  EXPECT_EQ(stray.extent, clean.extent);
  const ObjectBounds from_model = BoundsOf(StructureOf(scan));
  EXPECT_EQ(from_model.centre, stray.centre);
  EXPECT_EQ(from_model.radius, stray.radius);

  // A cloud of isolated voxels: each is a part of its own, but together they are the object.
  std::vector<Voxel> sparse;
  for (uint32_t i = 0; i < 400; ++i) sparse.push_back({(i * 37) % 500, (i * 91) % 500, (i * 53) % 500});
  Bvo cloud = Bvo::FromVoxels(512, sparse).value();
  cloud.set_mapping(mapping);
  const ObjectBounds b = BoundsOf(cloud);
  for (const Voxel& v : sparse) {
    const Vec3 p = {v.x + 0.5, v.y + 0.5, v.z + 0.5};
    EXPECT_LE(std::sqrt(Dot(Sub(p, b.centre), Sub(p, b.centre))), b.radius);
  }
  // Two bodies of the same size far apart are both kept.
  std::vector<Voxel> pair = BoxOfVoxels(512, {10, 10, 10}, {40, 40, 40}, mapping).ToVoxels();
  for (const Voxel& v : BoxOfVoxels(512, {400, 400, 400}, {430, 430, 430}, mapping).ToVoxels())
    pair.push_back(v);
  Bvo two = Bvo::FromVoxels(512, pair).value();
  two.set_mapping(mapping);
  EXPECT_NEAR(BoundsOf(two).extent[0], 424, 8);
}

TEST(ViewCamera, LongestAxisSuggestsUp) {
  ObjectBounds b;
  b.extent = {1, 1, 3};
  EXPECT_EQ(LongestAxis(b), 2);
  b.extent = {0.5, 2, 0.6};
  EXPECT_EQ(LongestAxis(b), 1);
  b.extent = {1, 1.1, 1.2};
  EXPECT_EQ(LongestAxis(b), -1);
}

// Issue 14, item 8: an orbit about any signed axis keeps that axis up in the picture.
TEST(ViewCamera, OrbitKeepsTheUpAxisUp) {
  const ObjectBounds bounds{{1, -2, 3}, 2, {4, 4, 4}};
  for (int axis = 0; axis < 3; ++axis) {
    for (bool negative : {false, true}) {
      SCOPED_TRACE(testing::Message() << "axis " << axis << (negative ? " -" : " +"));
      Vec3 up = {0, 0, 0};
      up[axis] = negative ? -1 : 1;
      for (double az : {0.0, 30.0, 135.0, 290.0}) {
        for (double el : {-60.0, 0.0, 20.0, 80.0}) {
          OrbitView view;
          view.azimuth_deg = az;
          view.elevation_deg = el;
          view.up = {axis, negative};
          const Camera camera = OrbitCamera(bounds, view);
          ExpectSphereFits(camera, bounds);
          const CameraModel model(camera);
          // A point above the centre along the up axis is drawn above it; the elevation is the angle above
          // the plane across the axis.
          const auto centre = model.Project(bounds.centre);
          Vec3 top = bounds.centre;
          for (int a = 0; a < 3; ++a) top[a] += 0.5 * bounds.radius * up[a];
          const auto above = model.Project(top);
          ASSERT_TRUE(centre && above);
          EXPECT_LT(above->y, centre->y - 1);
          const Vec3 out = Sub(model.position(), bounds.centre);
          EXPECT_NEAR(std::asin(Dot(out, up) / std::sqrt(Dot(out, out))) * 180 / std::numbers::pi, el, 1e-4);
        }
      }
    }
  }
  // The default frame is +Y's: azimuth 0, elevation 0 looks from +Z; +Z up looks from -Y there.
  OrbitView view;
  view.azimuth_deg = 0;
  view.elevation_deg = 0;
  EXPECT_GT(CameraModel(OrbitCamera(bounds, view)).position()[2], 3 + 2);
  view.up = {2, false};
  EXPECT_LT(CameraModel(OrbitCamera(bounds, view)).position()[1], -2 - 2);
}

TEST(ViewCamera, OrbitFramesTheSphere) {
  const ObjectBounds bounds{{3, -2, 7}, 1.7};
  for (bool orthographic : {false, true}) {
    for (auto [w, h] : {std::pair{512u, 512u}, {640u, 360u}, {300u, 500u}}) {
      for (double az : {0.0, 30.0, 90.0, 200.0}) {
        for (double el : {-90.0, -45.0, 0.0, 20.0, 90.0}) {
          for (double distance : {1.2, 2.6, 10.0}) {
            SCOPED_TRACE(testing::Message() << orthographic << " " << w << "x" << h << " az " << az << " el "
                                            << el << " d " << distance);
            OrbitView view;
            view.azimuth_deg = az;
            view.elevation_deg = el;
            view.distance = distance;
            view.orthographic = orthographic;
            view.width = w;
            view.height = h;
            ASSERT_TRUE(CheckOrbitView(view).ok());
            ExpectSphereFits(OrbitCamera(bounds, view), bounds);
          }
        }
      }
    }
  }
}

TEST(ViewCamera, OrbitDirections) {
  const ObjectBounds bounds{{0, 0, 0}, 1};
  OrbitView view;
  view.azimuth_deg = 0;
  view.elevation_deg = 0;
  const CameraModel front(OrbitCamera(bounds, view));
  EXPECT_NEAR(front.position()[2], 2.6, 1e-6);
  EXPECT_NEAR(front.forward()[2], -1, 1e-6);
  EXPECT_NEAR(front.up()[1], 1, 1e-6);
  EXPECT_NEAR(front.right()[0], 1, 1e-6);

  view.azimuth_deg = 90;  // from +X
  const CameraModel side(OrbitCamera(bounds, view));
  EXPECT_NEAR(side.position()[0], 2.6, 1e-6);
  EXPECT_NEAR(side.forward()[0], -1, 1e-6);
  EXPECT_NEAR(side.up()[1], 1, 1e-6);

  view.azimuth_deg = 30;
  view.elevation_deg = 90;  // straight down: up is the orbit's tangent, not the (parallel) +Y
  const Camera top = OrbitCamera(bounds, view);
  for (float v : top.orientation) EXPECT_TRUE(std::isfinite(v));
  ASSERT_TRUE(CheckCamera(top).ok());
  const CameraModel above(top);
  EXPECT_NEAR(above.position()[1], 2.6, 1e-6);
  EXPECT_NEAR(above.forward()[1], -1, 1e-6);
  // Up points away from the camera's azimuth: -(sin 30, 0, cos 30).
  EXPECT_NEAR(above.up()[0], -0.5, 1e-6);
  EXPECT_NEAR(above.up()[2], -std::sqrt(0.75), 1e-6);

  view.elevation_deg = 20;
  view.fov_deg = 30;  // an explicit lens: the sphere overflows the frame at this distance
  const Camera narrow = OrbitCamera(bounds, view);
  EXPECT_NEAR(narrow.field_of_view[0], std::numbers::pi / 6, 1e-6);
  EXPECT_NEAR(narrow.field_of_view[1], std::numbers::pi / 6, 1e-6);
}

TEST(ViewCamera, OrbitRefusesBadViews) {
  OrbitView view;
  EXPECT_TRUE(CheckOrbitView(view).ok());
  view.distance = 1;
  EXPECT_FALSE(CheckOrbitView(view).ok());
  view = {};
  view.azimuth_deg = std::nan("");
  EXPECT_FALSE(CheckOrbitView(view).ok());
  view = {};
  view.fov_deg = 180;
  EXPECT_FALSE(CheckOrbitView(view).ok());
  view = {};
  view.height = 0;
  EXPECT_FALSE(CheckOrbitView(view).ok());
}

TEST(ViewCamera, PosedCameraBracketsTheSphere) {
  const ObjectBounds bounds{{0, 0, 0}, 1};
  const Camera c = PosedCamera({0, 0, 5}, {0, 0, 1, 0}, bounds, 45, false, 400, 200).value();
  EXPECT_NEAR(c.near_plane, 5 - 1.05, 1e-5);
  EXPECT_NEAR(c.far_plane, 5 + 1.05, 1e-5);
  EXPECT_NEAR(c.field_of_view[1], std::numbers::pi / 4, 1e-6);  // the smaller side
  EXPECT_GT(c.field_of_view[0], c.field_of_view[1]);
  const CameraModel model(c);
  EXPECT_NEAR(model.scale_x(), model.scale_y(), 1e-5 * model.scale_x());

  // Inside the sphere: near stays positive.
  const Camera inside = PosedCamera({0, 0, 0.5}, {0, 0, 1, 0}, bounds, 60, false, 64, 64).value();
  EXPECT_GT(inside.near_plane, 0);
  EXPECT_TRUE(CheckCamera(inside).ok());

  const Camera ortho =
      PosedCamera({0, 0, 5}, {0, 1, 0, std::numbers::pi / 2}, bounds, 45, true, 64, 64).value();
  ExpectSphereFits(PosedCamera({0, 0, 5}, {0, 0, 1, 0}, bounds, 45, true, 64, 64).value(), bounds);
  EXPECT_TRUE(CheckCamera(ortho).ok());  // looking along -X: the sphere is beside it, the planes still valid

  EXPECT_FALSE(
      PosedCamera({0, 0, 5}, {0, 1, 0, std::numbers::pi}, bounds, 45, false, 64, 64).ok());  // behind
  EXPECT_FALSE(PosedCamera({0, 0, 5}, {0, 0, 0, 1}, bounds, 45, false, 64, 64).ok());
  EXPECT_FALSE(PosedCamera({0, 0, 5}, {0, 0, 1, 0}, bounds, 0, false, 64, 64).ok());
  EXPECT_FALSE(PosedCamera({0, 0, 5}, {0, 0, 1, 0}, bounds, 45, false, 0, 64).ok());
}

TEST(ViewCamera, WithImageSizeKeepsPixelsSquare) {
  OrbitView view;
  view.width = view.height = 256;
  for (bool orthographic : {false, true}) {
    view.orthographic = orthographic;
    const Camera c = OrbitCamera({{0, 0, 0}, 1}, view);
    const Camera same = WithImageSize(c, 1024, 1024);
    EXPECT_EQ(same.field_of_view, c.field_of_view);
    EXPECT_EQ(same.width, 1024u);
    const Camera wide = WithImageSize(c, 800, 400);
    EXPECT_EQ(wide.field_of_view[1], c.field_of_view[1]);
    EXPECT_GT(wide.field_of_view[0], c.field_of_view[0]);
    const CameraModel model(wide);
    EXPECT_NEAR(model.scale_x(), model.scale_y(), 1e-5 * model.scale_x());
  }
}

}  // namespace
}  // namespace oic
