#include "renderer/view_camera.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

namespace oic {
namespace {

constexpr int kBoundsLevel = 7;

struct CellVoxels {
  std::array<uint32_t, 3> corner;
  uint32_t voxels;  // at most 2^27: a level-7 cell of a 16-level octree
};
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

// The occupied cells of level `level` of a breadth-first octree (minimum corners, in cells of that level) and
// the voxels below each. `masks(k)` gives the child masks of level k's nodes, in order.
template <class LevelMasks>
std::vector<CellVoxels> OccupiedCells(int depth, int level, const LevelMasks& masks) {
  std::vector<CellVoxels> cells = {{{0, 0, 0}, 1}}, next;
  for (int k = 0; k < level; ++k) {
    const std::span<const uint8_t> bytes = masks(k);
    size_t children = 0;
    for (uint8_t b : bytes) children += static_cast<size_t>(std::popcount(b));
    next.clear();
    next.reserve(children);
    for (size_t i = 0; i < bytes.size(); ++i) {
      const std::array<uint32_t, 3>& c = cells[i].corner;
      for (unsigned mask = bytes[i]; mask != 0; mask &= mask - 1) {
        const unsigned child = static_cast<unsigned>(std::countr_zero(mask));
        next.push_back({{2 * c[0] + (child & 1), 2 * c[1] + ((child >> 1) & 1), 2 * c[2] + (child >> 2)}, 1});
      }
    }
    cells.swap(next);
  }
  std::vector<CellVoxels>().swap(next);
  // Voxels below each node, from the bottom level up: a node's children are the next run of its level's nodes.
  if (level < depth) {
    std::span<const uint8_t> bytes = masks(depth - 1);
    std::vector<uint32_t> below(bytes.size());
    for (size_t i = 0; i < bytes.size(); ++i) below[i] = static_cast<uint32_t>(std::popcount(bytes[i]));
    for (int k = depth - 2; k >= level; --k) {
      bytes = masks(k);
      std::vector<uint32_t> up(bytes.size(), 0);
      size_t child = 0;
      for (size_t i = 0; i < bytes.size(); ++i) {
        for (int n = std::popcount(bytes[i]); n > 0; --n) up[i] += below[child++];
      }
      below = std::move(up);
    }
    for (size_t i = 0; i < cells.size(); ++i) cells[i].voxels = below[i];
  }
  return cells;
}

// Stray parts leave the framing: the cells are grouped into parts that touch (26-neighbours one level coarser,
// so a gap of a cell does not split a part), and parts that each hold under kStrayShare of the voxels are
// dropped, as long as all that is dropped holds no more than kStrayShare of them together. An object made of
// many small parts (a sparse scan) thus keeps them all; a body with a few stray voxels loses only those.
constexpr double kStrayShare = 0.01;

std::vector<CellVoxels> WithoutStrayParts(std::vector<CellVoxels> cells, int level) {
  const int grid_level = std::max(level - 1, 0);
  const uint32_t side = uint32_t{1} << grid_level;  // at most 64: one bit a cell in a row's word
  const int shift = level - grid_level;
  // The coarse grid as one occupancy word per row (z, y), and each occupied cell's index in row order: the
  // rows' popcounts before it, plus the cells before it in its row. Memory as the rows and the occupied cells.
  std::vector<uint64_t> rows(size_t{side} * side, 0);
  for (const CellVoxels& c : cells) {
    rows[size_t{c.corner[2] >> shift} * side + (c.corner[1] >> shift)] |= uint64_t{1} << (c.corner[0] >> shift);
  }
  std::vector<uint32_t> row_begin(rows.size() + 1, 0);
  for (size_t r = 0; r < rows.size(); ++r) row_begin[r + 1] = row_begin[r] + static_cast<uint32_t>(std::popcount(rows[r]));
  auto index = [&](uint32_t x, uint32_t y, uint32_t z) -> size_t {
    const size_t r = size_t{z} * side + y;
    const uint64_t bit = uint64_t{1} << x;
    if ((rows[r] & bit) == 0) return SIZE_MAX;
    return row_begin[r] + static_cast<size_t>(std::popcount(rows[r] & (bit - 1)));
  };
  auto index_of = [&](const CellVoxels& c) {
    return index(c.corner[0] >> shift, c.corner[1] >> shift, c.corner[2] >> shift);
  };
  std::vector<uint64_t> voxels_at(row_begin.back(), 0);
  uint64_t total = 0;
  for (const CellVoxels& c : cells) {
    voxels_at[index_of(c)] += c.voxels;
    total += c.voxels;
  }
  // Parts by flood fill over 26-neighbours; part[i] is 1 + the part's number.
  std::vector<uint32_t> part(voxels_at.size(), 0);
  std::vector<uint64_t> part_voxels;
  std::vector<std::array<uint32_t, 3>> stack;
  const int n = static_cast<int>(side);
  for (size_t r = 0; r < rows.size(); ++r) {
    for (uint64_t bits = rows[r]; bits != 0; bits &= bits - 1) {
      const std::array<uint32_t, 3> start = {static_cast<uint32_t>(std::countr_zero(bits)),
                                             static_cast<uint32_t>(r % side), static_cast<uint32_t>(r / side)};
      const size_t first = index(start[0], start[1], start[2]);
      if (part[first] != 0) continue;
      const uint32_t label = static_cast<uint32_t>(part_voxels.size()) + 1;
      part_voxels.push_back(0);
      part[first] = label;
      stack.push_back(start);
      while (!stack.empty()) {
        const std::array<uint32_t, 3> g = stack.back();
        stack.pop_back();
        part_voxels.back() += voxels_at[index(g[0], g[1], g[2])];
        for (int dz = -1; dz <= 1; ++dz) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const int nx = static_cast<int>(g[0]) + dx, ny = static_cast<int>(g[1]) + dy, nz = static_cast<int>(g[2]) + dz;
              if (nx < 0 || ny < 0 || nz < 0 || nx >= n || ny >= n || nz >= n) continue;
              const std::array<uint32_t, 3> h = {static_cast<uint32_t>(nx), static_cast<uint32_t>(ny), static_cast<uint32_t>(nz)};
              const size_t k = index(h[0], h[1], h[2]);
              if (k != SIZE_MAX && part[k] == 0) {
                part[k] = label;
                stack.push_back(h);
              }
            }
          }
        }
      }
    }
  }
  const double limit = kStrayShare * static_cast<double>(total);
  std::vector<bool> stray(part_voxels.size() + 1, false);
  double dropped = 0;
  for (size_t k = 0; k < part_voxels.size(); ++k) {
    if (static_cast<double>(part_voxels[k]) < limit) {
      stray[k + 1] = true;
      dropped += static_cast<double>(part_voxels[k]);
    }
  }
  if (dropped > limit || dropped == static_cast<double>(total)) return cells;
  std::erase_if(cells, [&](const CellVoxels& c) { return stray[part[index_of(c)]]; });
  return cells;
}

// The bounds of occupied cells (minimum corners, in cells of `cell` voxels; the grid ends at `resolution`
// voxels), stray parts left out: centred on their box, with the radius of the farthest cell corner, which for
// most shapes is well inside the box's half diagonal.
ObjectBounds CellBounds(std::vector<CellVoxels> all_cells, int level, double cell, uint32_t resolution,
                        const CubeMapping& mapping) {
  const std::vector<CellVoxels> cells = WithoutStrayParts(std::move(all_cells), level);
  auto world = [&](uint32_t c, int a) {
    return mapping.origin[a] + std::min(c * cell, static_cast<double>(resolution)) * mapping.scale;
  };
  std::array<uint32_t, 3> lo = {UINT32_MAX, UINT32_MAX, UINT32_MAX}, hi = {0, 0, 0};
  for (const CellVoxels& c : cells) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c.corner[a]);
      hi[a] = std::max(hi[a], c.corner[a] + 1);
    }
  }
  ObjectBounds bounds;
  for (int a = 0; a < 3; ++a) {
    bounds.centre[a] = 0.5 * (world(lo[a], a) + world(hi[a], a));
    bounds.extent[a] = world(hi[a], a) - world(lo[a], a);
  }
  double radius2 = 0;
  for (const CellVoxels& c : cells) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = std::max(std::abs(world(c.corner[a], a) - bounds.centre[a]),
                                std::abs(world(c.corner[a] + 1, a) - bounds.centre[a]));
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
  auto cells = OccupiedCells(bvo.depth(), level, [&](int k) { return bvo.LevelBytes(k); });
  return CellBounds(std::move(cells), level, static_cast<double>(uint64_t{1} << (bvo.depth() - level)), bvo.resolution(),
                    bvo.mapping());
}

ObjectBounds BoundsOf(const RenderModel& model) {
  if (model.empty()) return {};
  const int level = std::min(model.depth, kBoundsLevel);
  auto cells = OccupiedCells(model.depth, level, [&](int k) {
    return std::span<const uint8_t>(model.child_mask).subspan(model.level_begin[k],
                                                              model.level_begin[k + 1] - model.level_begin[k]);
  });
  return CellBounds(std::move(cells), level, static_cast<double>(uint64_t{1} << (model.depth - level)), model.resolution,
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

// The frame (right, up, front) of an up axis: +Y's is (+X, +Y, +Z), the others that frame turned (OrbitView).
std::array<Vec3, 3> UpFrame(const UpAxis& up) {
  const double s = up.negative ? -1 : 1;
  switch (up.axis) {
    case 0: return {{{0, -s, 0}, {s, 0, 0}, {0, 0, 1}}};
    case 2: return {{{1, 0, 0}, {0, 0, s}, {0, -s, 0}}};
    default: return {{{1, 0, 0}, {0, s, 0}, {0, 0, s}}};
  }
}

int LongestAxis(const ObjectBounds& bounds) {
  const Vec3& e = bounds.extent;
  for (int a = 0; a < 3; ++a) {
    if (e[a] >= 1.25 * e[(a + 1) % 3] && e[a] >= 1.25 * e[(a + 2) % 3]) return a;
  }
  return -1;
}

Camera OrbitCamera(const ObjectBounds& bounds, const OrbitView& view) {
  const double az = Radians(view.azimuth_deg), el = Radians(view.elevation_deg);
  const auto [right, axis, front] = UpFrame(view.up);
  Vec3 out, up;
  for (int a = 0; a < 3; ++a) {
    const double level = std::sin(az) * right[a] + std::cos(az) * front[a];
    out[a] = std::cos(el) * level + std::sin(el) * axis[a];
    up[a] = -std::sin(el) * level + std::cos(el) * axis[a];
  }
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
