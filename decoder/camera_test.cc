#include "decoder/camera.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "decoder/test_rng.h"

namespace oic {
namespace {

constexpr double kEps = 1e-9;

Camera Ortho(float width, float height, uint32_t w, uint32_t h) {
  Camera c;
  c.position = {0, 0, 10};
  c.field_of_view = {width, height};
  c.near_plane = 0;
  c.far_plane = 20;
  c.width = w;
  c.height = h;
  return c;
}

// Worked by hand: a 4 x 2 view area on an 8 x 4 image is 2 pixels per unit; the image centre is (4, 2).
TEST(CameraTest, OrthographicDefaultFrameByHand) {
  const CameraModel m(Ortho(4, 2, 8, 4));
  const auto p = m.Project({1, 0.5, 7});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 6.0, kEps);
  EXPECT_NEAR(p->y, 1.0, kEps);  // y grows downwards
  EXPECT_NEAR(p->depth, 3.0, kEps);
  // The corners of the view area are the corners of the image.
  const auto corner = m.Project({-2, 1, 0});
  EXPECT_NEAR(corner->x, 0.0, kEps);
  EXPECT_NEAR(corner->y, 0.0, kEps);
  EXPECT_NEAR(m.PixelSize(123.0), 0.5, kEps);
}

// 90 degrees both ways: tan(45) = 1, so x = 50 + 50 * cx / depth and y = 25 - 25 * cy / depth.
TEST(CameraTest, PerspectiveByHand) {
  Camera c;
  c.orthographic = false;
  c.position = {0, 0, 0};
  c.field_of_view = {static_cast<float>(std::numbers::pi / 2), static_cast<float>(std::numbers::pi / 2)};
  c.near_plane = 0.1f;
  c.width = 100;
  c.height = 50;
  const CameraModel m(c);
  const auto p = m.Project({1, 0.5, -2});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 75.0, 1e-5);  // pi / 2 rounded to float
  EXPECT_NEAR(p->y, 18.75, 1e-5);
  EXPECT_NEAR(p->depth, 2.0, 1e-6);
  EXPECT_FALSE(m.Project({0, 0, 1}));         // behind the camera
  EXPECT_FALSE(m.Project({0, 0, 0}));         // at the eye
  EXPECT_NEAR(m.PixelSize(2.0), 0.04, 1e-6);  // 2 * depth * tan(45) / 100
}

// A quarter turn about +Y turns the default -Z view into a -X view: right is -Z, up stays +Y.
TEST(CameraTest, RotatedCameraByHand) {
  Camera c = Ortho(2, 2, 2, 2);
  c.position = {10, 0, 0};
  c.orientation = {0, 1, 0, static_cast<float>(std::numbers::pi / 2)};
  const CameraModel m(c);
  EXPECT_NEAR(m.forward()[0], -1.0, 1e-7);
  EXPECT_NEAR(m.right()[2], -1.0, 1e-7);
  const auto p = m.Project({0, 0.5, -0.5});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 1.5, 1e-6);
  EXPECT_NEAR(p->y, 0.5, 1e-6);
  EXPECT_NEAR(p->depth, 10.0, 1e-6);
  const Vec3 to_camera = m.DirectionToCamera({0, 0, 0});
  EXPECT_NEAR(to_camera[0], 1.0, 1e-7);
}

TEST(CameraTest, UnprojectInvertsProjectForBothProjections) {
  TestRng rng(7);
  for (int i = 0; i < 200; ++i) {
    Camera c;
    c.orthographic = (i % 2) == 0;
    c.position = {static_cast<float>(rng.Uniform(-5, 5)), static_cast<float>(rng.Uniform(-5, 5)),
                  static_cast<float>(rng.Uniform(-5, 5))};
    c.orientation = {static_cast<float>(rng.Uniform(-1, 1)), static_cast<float>(rng.Uniform(-1, 1)),
                     static_cast<float>(rng.Uniform(-1, 1)), static_cast<float>(rng.Uniform(-3, 3))};
    c.field_of_view = {static_cast<float>(rng.Uniform(0.2, 2.5)), static_cast<float>(rng.Uniform(0.2, 2.5))};
    c.near_plane = 0.5f;
    c.width = 64 + static_cast<uint32_t>(i);
    c.height = 32 + static_cast<uint32_t>(i);
    const CameraModel m(c);
    const ImagePoint p{rng.Uniform(0, c.width), rng.Uniform(0, c.height), rng.Uniform(0.5, 30)};
    const Vec3 w = m.Unproject(p);
    const auto back = m.Project(w);
    ASSERT_TRUE(back);
    EXPECT_NEAR(back->x, p.x, 1e-6);
    EXPECT_NEAR(back->y, p.y, 1e-6);
    EXPECT_NEAR(back->depth, p.depth, 1e-6);
  }
}

TEST(CameraTest, OrientationLookingAlongPointsTheCamera) {
  const Vec3 forwards[] = {{1, 0, 0}, {-1, 0, 0}, {0, 0, -1}, {0, 0, 1}, {0, 1, 0}, {0, -1, 0}, {1, 2, -3}};
  for (const Vec3& f : forwards) {
    const Vec3 up = std::abs(f[1]) > 0.9 ? Vec3{0, 0, 1} : Vec3{0, 1, 0};
    Camera c;
    c.orientation = OrientationLookingAlong(f, up);
    const CameraModel m(c);
    const double n = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(m.forward()[k], f[k] / n, 1e-6) << k;
    // up is the given up vector made perpendicular to forward: no sideways tilt.
    EXPECT_NEAR(m.right()[0] * up[0] + m.right()[1] * up[1] + m.right()[2] * up[2], 0.0, 1e-6);
    EXPECT_GT(m.up()[0] * up[0] + m.up()[1] * up[1] + m.up()[2] * up[2], 0.0);
  }
}

TEST(CameraTest, CheckCameraRejectsBadFields) {
  EXPECT_TRUE(CheckCamera(Camera{}).ok());
  Camera c;
  c.far_plane = c.near_plane;
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kCorrupt);
  c = Camera{};
  c.orthographic = false;
  c.near_plane = 0;
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kCorrupt);
  c = Camera{};
  c.orthographic = false;
  c.field_of_view[1] = 3.5f;
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kCorrupt);
  c = Camera{};
  c.position[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kCorrupt);
  c = Camera{};
  c.orientation = {0, 0, 0, 1};
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kCorrupt);
  c = Camera{};
  c.width = 0;
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kCorrupt);
  c = Camera{};
  c.width = c.height = 1u << 16;
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kLimitExceeded);
}

// docs/bitstream.md §4: the checks in their order (the first that fails is reported), the zero-axis rule and
// the float bound of a perspective field of view.
TEST(CameraTest, CheckCameraOrderAndEdges) {
  auto message = [](const Camera& c) { return CheckCamera(c).message(); };
  auto has = [](const std::string& text, const char* fragment) {
    return text.find(fragment) != std::string::npos;
  };
  Camera c;
  // A zero axis is the identity when the angle is 0 (or -0); any other angle about it is corrupt.
  c.orientation = {0, 0, 0, 0};
  EXPECT_TRUE(CheckCamera(c).ok());
  c.orientation = {0, 0, 0, -0.0f};
  EXPECT_TRUE(CheckCamera(c).ok());
  c.orientation = {0, 0, 0, std::numeric_limits<float>::denorm_min()};
  EXPECT_TRUE(has(message(c), "zero axis"));
  c.orientation = {std::numeric_limits<float>::denorm_min(), 0, 0, 1};  // tiny but not zero: an axis
  EXPECT_TRUE(CheckCamera(c).ok());

  // Perspective angles are below pi as a float32: 3.14159274 is refused, the float below it accepted.
  c = Camera{};
  c.orthographic = false;
  c.near_plane = 1;
  c.field_of_view = {std::numbers::pi_v<float>, 1};
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kCorrupt);
  c.field_of_view[0] = std::nextafter(std::numbers::pi_v<float>, 0.0f);
  EXPECT_TRUE(CheckCamera(c).ok());
  c.near_plane = -0.0f;  // perspective needs near > 0
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kCorrupt);
  c = Camera{};
  c.near_plane = -0.0f;  // orthographic allows near = 0
  c.field_of_view = {1e30f, 1e30f};
  EXPECT_TRUE(CheckCamera(c).ok());

  // The order: finite fields, the axis, fieldOfView, the planes, the image size, then the pixel limit.
  c = Camera{};
  c.far_plane = std::numeric_limits<float>::infinity();
  c.orientation = {0, 0, 0, 1};
  EXPECT_TRUE(has(message(c), "not finite"));
  c.far_plane = 100;
  c.field_of_view[0] = 0;
  EXPECT_TRUE(has(message(c), "zero axis"));
  c.orientation = {0, 0, 1, 0};
  c.near_plane = 200;
  EXPECT_TRUE(has(message(c), "fieldOfView"));
  c.field_of_view[0] = 1;
  c.width = 0;
  EXPECT_TRUE(has(message(c), "planes"));
  c.near_plane = 10;
  c.height = 1u << 30;
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kCorrupt) << "a zero width before the pixel limit";
  c.width = 1u << 30;
  EXPECT_EQ(CheckCamera(c).code(), StatusCode::kLimitExceeded);
}

}  // namespace
}  // namespace oic
