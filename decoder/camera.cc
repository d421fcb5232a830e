#include "decoder/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace oic {
namespace {

// Columns of the rotation matrix of (axis, angle): the images of the unit vectors X, Y, Z (Rodrigues).
std::array<Vec3, 3> RotationColumns(const std::array<float, 4>& orientation) {
  const Vec3 axis = Normalized({orientation[0], orientation[1], orientation[2]});
  const double angle = orientation[3];
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  const double x = axis[0], y = axis[1], z = axis[2];
  if (x == 0 && y == 0 && z == 0) return {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  return {Vec3{t * x * x + c, t * x * y + s * z, t * x * z - s * y},
          Vec3{t * x * y - s * z, t * y * y + c, t * y * z + s * x},
          Vec3{t * x * z + s * y, t * y * z - s * x, t * z * z + c}};
}

}  // namespace

Status CheckCamera(const Camera& c, const DecodeLimits& limits) {
  auto finite = [](auto values) {
    for (float v : values) {
      if (!std::isfinite(v)) return false;
    }
    return true;
  };
  if (!finite(c.position) || !finite(c.orientation) || !finite(c.field_of_view) ||
      !std::isfinite(c.near_plane) || !std::isfinite(c.far_plane)) {
    return Corrupt("camera has a field that is not finite");
  }
  if (c.orientation[3] != 0 && c.orientation[0] == 0 && c.orientation[1] == 0 && c.orientation[2] == 0) {
    return Corrupt("camera orientation turns by ", c.orientation[3], " about a zero axis");
  }
  for (float f : c.field_of_view) {
    if (!(f > 0) || (!c.orthographic && !(f < std::numbers::pi_v<float>))) {
      return Corrupt("camera fieldOfView ", f, c.orthographic ? " is not positive" : " is not in (0, pi)");
    }
  }
  if (!(c.near_plane < c.far_plane) || c.near_plane < 0 || (!c.orthographic && !(c.near_plane > 0))) {
    return Corrupt("camera planes near ", c.near_plane, ", far ", c.far_plane, " are not ",
                   c.orthographic ? "0 <= near < far" : "0 < near < far");
  }
  if (c.width == 0 || c.height == 0) return Corrupt("camera image is ", c.width, "x", c.height);
  if (uint64_t{c.width} * c.height > limits.max_image_pixels) {
    return LimitExceeded("camera image ", c.width, "x", c.height, " exceeds the limit of ",
                         limits.max_image_pixels, " pixels");
  }
  return Status::Ok();
}

std::array<double, 2> ProjectionScale(const Camera& camera) {
  if (camera.orthographic) {
    return {camera.width / static_cast<double>(camera.field_of_view[0]),
            camera.height / static_cast<double>(camera.field_of_view[1])};
  }
  return {camera.width * 0.5 / std::tan(camera.field_of_view[0] * 0.5),
          camera.height * 0.5 / std::tan(camera.field_of_view[1] * 0.5)};
}

CameraModel::CameraModel(const Camera& camera)
    : camera_(camera),
      position_{camera.position[0], camera.position[1], camera.position[2]},
      axes_(RotationColumns(camera.orientation)),
      half_width_(camera.width * 0.5),
      half_height_(camera.height * 0.5) {
  const std::array<double, 2> scale = ProjectionScale(camera);
  sx_ = scale[0];
  sy_ = scale[1];
}

Vec3 CameraModel::Unproject(const ImagePoint& p) const {
  double cx = (p.x - half_width_) / sx_, cy = (half_height_ - p.y) / sy_;
  if (!camera_.orthographic) {
    cx *= p.depth;
    cy *= p.depth;
  }
  Vec3 out;
  for (int k = 0; k < 3; ++k)
    out[k] = position_[k] + cx * axes_[0][k] + cy * axes_[1][k] - p.depth * axes_[2][k];
  return out;
}

Vec3 CameraModel::DirectionToCamera(const Vec3& world) const {
  if (camera_.orthographic) return axes_[2];
  return Normalized({position_[0] - world[0], position_[1] - world[1], position_[2] - world[2]});
}

std::array<float, 4> OrientationLookingAlong(const Vec3& forward, const Vec3& up) {
  const Vec3 f = Normalized(forward);
  Vec3 r = Normalized(Cross(f, up));
  if (r == Vec3{0, 0, 0}) {  // up parallel to forward: any perpendicular will do
    r = Normalized(Cross(f, std::abs(f[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
  }
  const Vec3 u = Cross(r, f);
  const Vec3 b = {-f[0], -f[1], -f[2]};
  // Rotation matrix M with columns r, u, b; M[i][j] = column j, row i.
  const double m00 = r[0], m01 = u[0], m02 = b[0];
  const double m10 = r[1], m11 = u[1], m12 = b[1];
  const double m20 = r[2], m21 = u[2], m22 = b[2];
  const double trace = m00 + m11 + m22;
  const double angle = std::acos(std::clamp((trace - 1) * 0.5, -1.0, 1.0));
  Vec3 axis;
  if (angle < 1e-9) return {0.0f, 0.0f, 1.0f, 0.0f};
  if (std::numbers::pi - angle > 1e-6) {
    axis = Normalized({m21 - m12, m02 - m20, m10 - m01});
  } else {
    // Near a half turn the antisymmetric part vanishes; take the axis from the symmetric part's largest
    // column.
    const double xx = (m00 + 1) * 0.5, yy = (m11 + 1) * 0.5, zz = (m22 + 1) * 0.5;
    if (xx >= yy && xx >= zz) {
      axis = Normalized({xx, (m01 + m10) * 0.25, (m02 + m20) * 0.25});
    } else if (yy >= zz) {
      axis = Normalized({(m01 + m10) * 0.25, yy, (m12 + m21) * 0.25});
    } else {
      axis = Normalized({(m02 + m20) * 0.25, (m12 + m21) * 0.25, zz});
    }
  }
  return {static_cast<float>(axis[0]), static_cast<float>(axis[1]), static_cast<float>(axis[2]),
          static_cast<float>(angle)};
}

Camera CameraLookingInwards(const std::array<float, 3>& position, const Vec3& outward, float field_of_view,
                            float near_plane, float far_plane, bool orthographic, uint32_t size) {
  Camera c;
  c.position = position;
  c.orientation = OrientationLookingAlong({-outward[0], -outward[1], -outward[2]},
                                          std::abs(outward[1]) > 0.99 ? Vec3{0, 0, 1} : Vec3{0, 1, 0});
  c.field_of_view = {field_of_view, field_of_view};
  c.near_plane = near_plane;
  c.far_plane = far_plane;
  c.orthographic = orthographic;
  c.width = c.height = size;
  return c;
}

std::vector<Camera> Box6Rig(const std::array<double, 3>& cube_origin, double cube_side, uint32_t image_size) {
  const double half = cube_side * 0.5, margin = cube_side / 1024;
  std::vector<Camera> cameras;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      Vec3 side_dir = {0, 0, 0};
      side_dir[static_cast<size_t>(axis)] = sign;
      std::array<float, 3> position;
      for (int k = 0; k < 3; ++k) {
        position[k] = static_cast<float>(cube_origin[k] + half + side_dir[k] * (half + margin));
      }
      cameras.push_back(CameraLookingInwards(position, side_dir, static_cast<float>(cube_side), 0.0f,
                                             static_cast<float>(cube_side + 2 * margin), true, image_size));
    }
  }
  return cameras;
}

}  // namespace oic
