// A reference camera: the fields of one DepthImage node (../shared/spec, VRML conventions) plus the size of
// its image, and the projection between world points and pixels.
//
// Conventions (docs/bitstream.md, "Cameras"):
// - The camera sits at `position`. `orientation` (axis x y z, angle in radians, right-handed) rotates the
//   default frame, in which the camera looks down -Z with +Y up and +X to the right.
// - depth = distance along the viewing axis: -z in the camera frame, positive in front of the camera.
// - Perspective: fieldOfView = the full horizontal and vertical angles. Orthographic: fieldOfView = the width
//   and height of the view area in world units.
// - Pixels: x grows to the right, y downwards, row 0 at the top; pixel (i, j) covers [i, i+1) x [j, j+1), so
// its
//   centre is (i + 0.5, j + 0.5). The view area maps exactly onto [0, width) x [0, height).
// - The fields are SFFloat in the node and float here; all arithmetic is in double, so encoder and decoder
// agree.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "decoder/limits.h"
#include "decoder/status.h"
#include "decoder/vec3.h"

namespace oic {

struct Camera {
  std::array<float, 3> position = {0.0f, 0.0f, 10.0f};
  std::array<float, 4> orientation = {0.0f, 0.0f, 1.0f, 0.0f};  // axis x y z, angle
  std::array<float, 2> field_of_view = {0.785398f, 0.785398f};
  float near_plane = 10.0f;
  float far_plane = 100.0f;
  bool orthographic = true;
  uint32_t width = 256;
  uint32_t height = 256;

  friend bool operator==(const Camera&, const Camera&) = default;
};

// Finite fields, a usable rotation axis (or angle 0), fieldOfView > 0 (and < pi for a perspective camera),
// 0 <= near < far (near > 0 for perspective), 1 <= width, height and width * height <= max_image_pixels.
Status CheckCamera(const Camera& camera, const DecodeLimits& limits = {});

// A point on the image plane: pixel coordinates (continuous, see above) and depth along the viewing axis.
struct ImagePoint {
  double x = 0, y = 0, depth = 0;
};

// Pixels per world unit (orthographic) or per unit of x / depth (perspective), across and down: what every
// projection of the camera's image scales by.
std::array<double, 2> ProjectionScale(const Camera& camera);

// A Camera prepared for projecting many points: the rotation as a matrix and the scale factors precomputed.
class CameraModel {
 public:
  explicit CameraModel(const Camera& camera);

  const Camera& camera() const { return camera_; }
  uint32_t width() const { return camera_.width; }
  uint32_t height() const { return camera_.height; }
  bool orthographic() const { return camera_.orthographic; }

  // The camera frame in world coordinates: right (+X), up (+Y), and forward (the viewing direction, -Z).
  const Vec3& right() const { return axes_[0]; }
  const Vec3& up() const { return axes_[1]; }
  Vec3 forward() const { return {-axes_[2][0], -axes_[2][1], -axes_[2][2]}; }
  Vec3 position() const { return position_; }

  // World point -> image point. For a perspective camera a point with depth <= 0 has no image: nullopt.
  // Points outside the image or the near/far range are projected all the same; callers clip.
  std::optional<ImagePoint> Project(const Vec3& world) const {
    const Vec3 d = {world[0] - position_[0], world[1] - position_[1], world[2] - position_[2]};
    const double cx = Dot(axes_[0], d), cy = Dot(axes_[1], d), depth = -Dot(axes_[2], d);
    if (camera_.orthographic) return ImagePoint{half_width_ + cx * sx_, half_height_ - cy * sy_, depth};
    if (!(depth > 0)) return std::nullopt;
    return ImagePoint{half_width_ + cx * sx_ / depth, half_height_ - cy * sy_ / depth, depth};
  }
  // Image point -> world point: the inverse of Project for every point Project accepts.
  Vec3 Unproject(const ImagePoint& p) const;

  // Unit direction from a world point towards the camera (constant for an orthographic camera).
  Vec3 DirectionToCamera(const Vec3& world) const;
  // The side of one pixel, in world units, at a given depth.
  double PixelSize(double depth) const { return camera_.orthographic ? 1.0 / sx_ : depth / sx_; }
  // The projection's constants: pixels per world unit (orthographic) or per unit of x / depth (perspective),
  // and the image centre in pixels. Project is x = half_width + cx * scale_x (/ depth), y likewise,
  // downwards.
  double scale_x() const { return sx_; }
  double scale_y() const { return sy_; }
  double half_width() const { return half_width_; }
  double half_height() const { return half_height_; }
  // Camera-frame axis k (0 right, 1 up, 2 backwards: towards the viewer) in world coordinates.
  const Vec3& axis(int k) const { return axes_[k]; }

 private:
  Camera camera_;
  Vec3 position_;
  std::array<Vec3, 3> axes_;  // camera X, Y, Z in world coordinates (rows of the world->camera rotation)
  double half_width_, half_height_;
  double sx_, sy_;  // pixels per world unit (orthographic) or per unit of x/depth (perspective)
};

// Rotation (axis, angle) that turns the default camera (looking down -Z, +Y up) to look along `forward` with
// `up` as close to the given up vector as possible; the VRML orientation field for such a camera.
std::array<float, 4> OrientationLookingAlong(const Vec3& forward, const Vec3& up);

// A square camera of `size` pixels at `position`, on the side `outward` points to and looking back along
// -outward (a unit vector); up is +Y, or +Z when `outward` is nearly vertical. The rigs' cameras (Box6Rig,
// the sphere rig of codec/views/camera_rig.h).
Camera CameraLookingInwards(const std::array<float, 3>& position, const Vec3& outward, float field_of_view,
                            float near_plane, float far_plane, bool orthographic, uint32_t size);

// Six orthographic cameras, one per face, in the order +X, -X, +Y, -Y, +Z, -Z (the side of the cube the
// camera stands on; it looks at the centre, along the opposite axis). Each view area is exactly the face
// (fieldOfView = side x side), so the cube's silhouette fills the image and every corner projects onto an
// image corner. The camera stands side / 1024 outside its face; near = 0, far = side + 2 side / 1024 (the far
// face with the same margin). Up: +Y for the +-X and +-Z cameras, +Z for the +-Y cameras (so the +Y camera's
// image has +X on its left, the -Y camera's on its right). Square images of image_size.
std::vector<Camera> Box6Rig(const std::array<double, 3>& cube_origin, double cube_side, uint32_t image_size);

}  // namespace oic
