#include "codec/views/camera_rig.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace oic {
namespace {

double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Length(const Vec3& v) { return std::sqrt(Dot(v, v)); }

constexpr std::array<double, 3> kOrigin = {-1.3, 0.2, 5.0};
constexpr double kSide = 2.5;
constexpr Vec3 kCentre = {kOrigin[0] + kSide / 2, kOrigin[1] + kSide / 2, kOrigin[2] + kSide / 2};

std::array<Vec3, 8> Corners() {
  std::array<Vec3, 8> c;
  for (size_t i = 0; i < 8; ++i) {
    for (size_t k = 0; k < 3; ++k) c[i][k] = kOrigin[k] + (((i >> k) & 1) ? kSide : 0.0);
  }
  return c;
}

TEST(CameraRigTest, Box6CornersOnImageCornersCentreInTheMiddle) {
  const uint32_t size = 64;
  const std::vector<Camera> rig = Box6Rig(kOrigin, kSide, size);
  ASSERT_EQ(rig.size(), 6u);
  for (size_t c = 0; c < rig.size(); ++c) {
    SCOPED_TRACE(c);
    ASSERT_TRUE(CheckCamera(rig[c]).ok());
    EXPECT_TRUE(rig[c].orthographic);
    EXPECT_EQ(rig[c].width, size);
    EXPECT_EQ(rig[c].height, size);
    const CameraModel m(rig[c]);
    std::array<int, 4> hits = {0, 0, 0, 0};  // how many corners land on each image corner
    for (const Vec3& p : Corners()) {
      const ImagePoint q = *m.Project(p);
      const bool right = q.x > size / 2.0, bottom = q.y > size / 2.0;
      EXPECT_NEAR(q.x, right ? size : 0, 0.5);
      EXPECT_NEAR(q.y, bottom ? size : 0, 0.5);
      EXPECT_GT(q.depth, rig[c].near_plane);
      EXPECT_LT(q.depth, rig[c].far_plane);
      ++hits[(right ? 1 : 0) + (bottom ? 2 : 0)];
    }
    EXPECT_EQ(hits, (std::array<int, 4>{2, 2, 2, 2}));  // the near face and the far face, each on all four
    const ImagePoint centre = *m.Project(kCentre);
    EXPECT_NEAR(centre.x, size / 2.0, 1e-3);
    EXPECT_NEAR(centre.y, size / 2.0, 1e-3);
    // Order +X, -X, +Y, -Y, +Z, -Z: the camera stands on that side, just outside the face, looking at the
    // centre.
    const size_t axis = c / 2;
    const double sign = c % 2 == 0 ? 1.0 : -1.0;
    const Vec3 offset = Sub(m.position(), kCentre);
    EXPECT_NEAR(offset[axis] * sign, kSide / 2 + kSide / 1024, 1e-5);
    EXPECT_NEAR(Length(offset), kSide / 2 + kSide / 1024, 1e-5);
    EXPECT_NEAR(m.forward()[axis], -sign, 1e-6);
    // Up: +Z for the +-Y cameras, +Y for the others.
    EXPECT_NEAR(m.up()[axis == 1 ? 2 : 1], 1.0, 1e-6);
  }
  // The +Y camera sees +X on its left, the -Y camera on its right.
  const Vec3 plus_x = {kCentre[0] + 1, kCentre[1], kCentre[2]};
  EXPECT_LT(CameraModel(rig[2]).Project(plus_x)->x, size / 2.0);
  EXPECT_GT(CameraModel(rig[3]).Project(plus_x)->x, size / 2.0);
}

// Fibonacci layout: for 24 points the golden spiral keeps every pair 36.7 degrees apart or more, against 41.5
// for the side of 24 equal square patches (sqrt(4 pi / 24) radians); a clustered layout would fail this.
TEST(CameraRigTest, SphereRigSeesTheWholeCubeFromEvenlySpreadCameras) {
  for (const int n : {1, 2, 24, 1024}) {
    SCOPED_TRACE(n);
    const uint32_t size = 100;
    const std::vector<Camera> rig = SphereRig(n, kOrigin, kSide, size);
    ASSERT_EQ(rig.size(), static_cast<size_t>(n));
    const double radius = kSide * std::numbers::sqrt3 / 2;
    std::vector<Vec3> dirs;
    for (const Camera& camera : rig) {
      ASSERT_TRUE(CheckCamera(camera).ok());
      EXPECT_FALSE(camera.orthographic);
      EXPECT_EQ(camera.width, size);
      const CameraModel m(camera);
      const Vec3 offset = Sub(m.position(), kCentre);
      EXPECT_NEAR(Length(offset), 3 * radius, 1e-5);  // on the sphere
      dirs.push_back({offset[0] / Length(offset), offset[1] / Length(offset), offset[2] / Length(offset)});
      const ImagePoint centre = *m.Project(kCentre);
      EXPECT_NEAR(centre.x, size / 2.0, 1e-3);
      EXPECT_NEAR(centre.y, size / 2.0, 1e-3);
      for (const Vec3& p : Corners()) {
        const ImagePoint q = *m.Project(p);
        EXPECT_GT(q.x, 0);
        EXPECT_LT(q.x, size);
        EXPECT_GT(q.y, 0);
        EXPECT_LT(q.y, size);
        EXPECT_GT(q.depth, camera.near_plane);
        EXPECT_LT(q.depth, camera.far_plane);
      }
      // The bounding sphere fits, with no more than a few percent to spare: its silhouette's radius in
      // pixels.
      const double silhouette =
          size / 2.0 * std::tan(std::asin(1 / 3.0)) / std::tan(camera.field_of_view[0] / 2);
      EXPECT_LT(silhouette, size / 2.0);
      EXPECT_GT(silhouette, size / 2.0 * 0.97);
      EXPECT_LE(camera.near_plane, 2 * radius);
      EXPECT_GE(camera.far_plane, 4 * radius);
      // Up is +Y (right stays horizontal) unless the view is nearly vertical.
      if (std::abs(m.forward()[1]) < 0.99) {
        EXPECT_NEAR(m.right()[1], 0, 1e-6);
        EXPECT_GT(m.up()[1], 0);
      } else {
        EXPECT_NEAR(m.right()[2], 0, 1e-6);
        EXPECT_GT(m.up()[2], 0);
      }
    }
    if (n == 24) {
      double min_angle = std::numbers::pi;
      for (size_t a = 0; a < dirs.size(); ++a) {
        for (size_t b = a + 1; b < dirs.size(); ++b) {
          min_angle = std::min(min_angle, std::acos(std::clamp(Dot(dirs[a], dirs[b]), -1.0, 1.0)));
        }
      }
      EXPECT_GT(min_angle * 180 / std::numbers::pi, 35);
      // The mean direction of an even spread is near zero.
      Vec3 mean = {0, 0, 0};
      for (const Vec3& d : dirs) {
        for (size_t k = 0; k < 3; ++k) mean[k] += d[k] / n;
      }
      EXPECT_LT(Length(mean), 0.05);
    }
  }
}

TEST(CameraRigTest, ParseRigSpecAcceptsTheDocumentedForms) {
  auto box = ParseRigSpec("box6");
  ASSERT_TRUE(box.ok());
  EXPECT_EQ(box->kind, RigSpec::Kind::kBox6);
  EXPECT_EQ(box->count, 6);
  for (const auto& [text, count] :
       {std::pair{"sphere:1", 1}, {"sphere:24", 24}, {"sphere:1024", 1024}, {"sphere:0007", 7}}) {
    auto s = ParseRigSpec(text);
    ASSERT_TRUE(s.ok()) << text;
    EXPECT_EQ(s->kind, RigSpec::Kind::kSphere);
    EXPECT_EQ(s->count, count);
  }
  for (const char* path : {"cams.json", "dir/rig.JSON", "../a b.json"}) {
    auto f = ParseRigSpec(path);
    ASSERT_TRUE(f.ok()) << path;
    EXPECT_EQ(f->kind, RigSpec::Kind::kFile);
    EXPECT_EQ(f->path, path);
  }
}

TEST(CameraRigTest, ParseRigSpecRejectsOtherText) {
  for (const char* text : {"", "box", "Box6", "box6 ", "sphere", "sphere:", "sphere:0", "sphere:1025",
                           "sphere:-3", "sphere:+5", "sphere: 12", "sphere:12x",
                           "sphere:99999999999999999999", "sphere:1e2", ".json", "cams.jsonx", "cams.txt"}) {
    auto s = ParseRigSpec(text);
    ASSERT_FALSE(s.ok()) << text;
    EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.status().message().find("sphere:N"), std::string::npos) << s.status().message();
  }
}

}  // namespace
}  // namespace oic
