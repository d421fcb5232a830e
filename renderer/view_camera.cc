#include "renderer/view_camera.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace oic {
namespace {

constexpr int kBoundsLevel = 7;
constexpr double kPlaneMargin = 1.05;  // near and far sit this many radii from the centre

double Radians(double degrees) { return degrees * std::numbers::pi / 180; }

// The full angle of the side `ratio` times as long as one whose full angle is `angle`, at the same focal length.
double ScaledAngle(double angle, double ratio) { return 2 * std::atan(std::tan(angle / 2) * ratio); }

// Perspective field of view (the smaller side gets `smaller_angle`) or orthographic view area (the smaller side
// gets `smaller_extent`), with square pixels.
std::array<float, 2> FieldOfView(bool orthographic, double smaller, uint32_t width, uint32_t height) {
  const double w = width, h = height;
  double fx = smaller, fy = smaller;
  if (orthographic) {
    (w > h ? fx : fy) = smaller * std::max(w, h) / std::min(w, h);
  } else {
    (w > h ? fx : fy) = ScaledAngle(smaller, std::max(w, h) / std::min(w, h));
  }
  return {static_cast<float>(fx), static_cast<float>(fy)};
}

// The sphere's full angular size from `distance` radii, widened so that it fills kFitFill of the side.
double FittingAngle(double distance) {
  const double s = 1 / distance;  // sine of the silhouette cone's half angle
  return 2 * std::atan(s / std::sqrt(1 - s * s) / kFitFill);
}

// The bounds of occupied cells (minimum corners, in cells of `cell` voxels; the grid ends at `resolution`
// voxels): centred on their box, with the radius of the farthest cell corner, which for most shapes is well
// inside the box's half diagonal.
ObjectBounds CellBounds(const std::vector<std::array<uint32_t, 3>>& cells, double cell, uint32_t resolution,
                        const CubeMapping& mapping) {
  auto world = [&](uint32_t c, int a) {
    return mapping.origin[a] + std::min(c * cell, static_cast<double>(resolution)) * mapping.scale;
  };
  std::array<uint32_t, 3> lo = {UINT32_MAX, UINT32_MAX, UINT32_MAX}, hi = {0, 0, 0};
  for (const auto& c : cells) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a] + 1);
    }
  }
  ObjectBounds bounds;
  for (int a = 0; a < 3; ++a) bounds.centre[a] = 0.5 * (world(lo[a], a) + world(hi[a], a));
  double radius2 = 0;
  for (const auto& c : cells) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = std::max(std::abs(world(c[a], a) - bounds.centre[a]), std::abs(world(c[a] + 1, a) - bounds.centre[a]));
      d2 += d * d;
    }
    radius2 = std::max(radius2, d2);
  }
  bounds.radius = std::sqrt(radius2);
  return bounds;
}

}  // namespace

ObjectBounds BoundsOf(const Bvo& bvo) {
  if (bvo.empty()) return {};
  const int level = std::min(bvo.depth(), kBoundsLevel);
  std::vector<std::array<uint32_t, 3>> cells;
  for (const Voxel& v : bvo.CutToLevel(level).ToVoxels()) cells.push_back({v.x, v.y, v.z});
  return CellBounds(cells, static_cast<double>(uint64_t{1} << (bvo.depth() - level)), bvo.resolution(), bvo.mapping());
}

ObjectBounds BoundsOf(const RenderModel& model) {
  if (model.empty()) return {};
  // Depth-first to the coarse level, keeping each node's minimum corner in cells of that level.
  const int level = std::min(model.depth, kBoundsLevel);
  std::vector<std::array<uint32_t, 3>> cells;
  struct Node {
    uint64_t id;
    int level;
    std::array<uint32_t, 3> corner;
  };
  std::vector<Node> stack = {{0, 0, {0, 0, 0}}};
  while (!stack.empty()) {
    const Node node = stack.back();
    stack.pop_back();
    if (node.level == level) {
      cells.push_back(node.corner);
      continue;
    }
    const unsigned mask = model.child_mask[node.id];
    uint64_t child = model.first_child[node.id];
    for (unsigned c = 0; c < 8; ++c) {
      if (!(mask & (1u << c))) continue;
      stack.push_back({child++, node.level + 1,
                       {2 * node.corner[0] + (c & 1), 2 * node.corner[1] + ((c >> 1) & 1),
                        2 * node.corner[2] + ((c >> 2) & 1)}});
    }
  }
  return CellBounds(cells, static_cast<double>(uint64_t{1} << (model.depth - level)), model.resolution,
                    model.mapping);
}

Status CheckOrbitView(const OrbitView& view) {
  if (!std::isfinite(view.azimuth_deg) || !std::isfinite(view.elevation_deg)) {
    return InvalidArgument("orbit azimuth and elevation must be finite");
  }
  if (!(view.distance > 1) || !std::isfinite(view.distance)) {
    return InvalidArgument("orbit distance ", view.distance, " must be a finite number of bounding radii above 1");
  }
  if (view.fov_deg != 0 && !(view.fov_deg > 0 && view.fov_deg < 180)) {
    return InvalidArgument("field of view ", view.fov_deg, " degrees is not in (0, 180)");
  }
  if (view.width == 0 || view.height == 0) return InvalidArgument("image size ", view.width, "x", view.height);
  return Status::Ok();
}

Camera OrbitCamera(const ObjectBounds& bounds, const OrbitView& view) {
  const double az = Radians(view.azimuth_deg), el = Radians(view.elevation_deg);
  const Vec3 out = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
  const Vec3 up = {-std::sin(el) * std::sin(az), std::cos(el), -std::sin(el) * std::cos(az)};
  const double r = bounds.radius, d = view.distance * r;
  Camera camera;
  for (int a = 0; a < 3; ++a) camera.position[a] = static_cast<float>(bounds.centre[a] + d * out[a]);
  camera.orientation = OrientationLookingAlong({-out[0], -out[1], -out[2]}, up);
  camera.orthographic = view.orthographic;
  camera.width = view.width;
  camera.height = view.height;
  if (view.orthographic) {
    camera.field_of_view = FieldOfView(true, 2 * r / kFitFill, view.width, view.height);
  } else {
    const double angle = view.fov_deg > 0 ? Radians(view.fov_deg) : FittingAngle(view.distance);
    camera.field_of_view = FieldOfView(false, angle, view.width, view.height);
  }
  camera.near_plane = static_cast<float>(std::max(1e-3, view.distance - kPlaneMargin) * r);
  camera.far_plane = static_cast<float>((view.distance + kPlaneMargin) * r);
  return camera;
}

StatusOr<Camera> PosedCamera(const Vec3& position, const std::array<double, 4>& orientation,
                             const ObjectBounds& bounds, double fov_deg, bool orthographic, uint32_t width,
                             uint32_t height) {
  for (double v : position) {
    if (!std::isfinite(v)) return InvalidArgument("camera position must be finite");
  }
  for (double v : orientation) {
    if (!std::isfinite(v)) return InvalidArgument("camera orientation must be finite");
  }
  if (orientation[3] != 0 && orientation[0] == 0 && orientation[1] == 0 && orientation[2] == 0) {
    return InvalidArgument("camera orientation turns by ", orientation[3], " about a zero axis");
  }
  if (!orthographic && !(fov_deg > 0 && fov_deg < 180)) {
    return InvalidArgument("field of view ", fov_deg, " degrees is not in (0, 180)");
  }
  if (width == 0 || height == 0) return InvalidArgument("image size ", width, "x", height);
  Camera camera;
  for (int a = 0; a < 3; ++a) camera.position[a] = static_cast<float>(position[a]);
  for (int a = 0; a < 4; ++a) camera.orientation[a] = static_cast<float>(orientation[a]);
  camera.orthographic = orthographic;
  camera.width = width;
  camera.height = height;
  const double r = bounds.radius;
  camera.field_of_view = orthographic ? FieldOfView(true, 2 * r / kFitFill, width, height)
                                      : FieldOfView(false, Radians(fov_deg), width, height);
  // Depth of the sphere's centre along the viewing axis.
  const CameraModel model(camera);
  const Vec3 forward = model.forward();
  const double centre_depth = Dot(Sub(bounds.centre, model.position()), forward);
  const double far = centre_depth + kPlaneMargin * r;
  const double near = orthographic ? 0.0 : 1e-3 * r;
  if (!(far > near)) return InvalidArgument("the object is behind the camera");
  camera.near_plane = static_cast<float>(std::max(near, centre_depth - kPlaneMargin * r));
  camera.far_plane = static_cast<float>(far);
  return camera;
}

Camera WithImageSize(Camera camera, uint32_t width, uint32_t height) {
  const bool same_aspect = uint64_t{camera.width} * height == uint64_t{camera.height} * width;
  if (!same_aspect) {
    // The vertical stays; the horizontal pixel size changes as the vertical one does.
    const double ratio = static_cast<double>(width) / height * camera.height / camera.width;
    const double fx = camera.field_of_view[0];
    camera.field_of_view[0] = static_cast<float>(camera.orthographic ? fx * ratio : ScaledAngle(fx, ratio));
  }
  camera.width = width;
  camera.height = height;
  return camera;
}

}  // namespace oic
