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

// The full angle of the side `ratio` times as long as one whose full angle is `angle`, at the same focal
// length.
double ScaledAngle(double angle, double ratio) { return 2 * std::atan(std::tan(angle / 2) * ratio); }

// Perspective field of view (the smaller side gets `smaller_angle`) or orthographic view area (the smaller
// side gets `smaller_extent`), with square pixels.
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

// Calls visit(cell) for every occupied cell of level `level` of a breadth-first octree (its minimum corner,
// in cells of that level, and the voxels below it), in Morton order. `masks(k)` gives the child masks of
// level k's nodes, in order. Depth first, which meets every level's nodes in their breadth-first order: the
// children of the next node met at level k start at next[k + 1]. Memory: a few words a level.
template <class LevelMasks, class Visit>
void ForEachOccupiedCell(int depth, int level, const LevelMasks& masks, Visit&& visit) {
  struct Node {
    std::array<uint32_t, 3> corner;
    int level;
    size_t index;  // in its level
  };
  std::array<size_t, 18> next{};
  std::array<Node, 17 * 8> stack;  // at most 8 siblings waiting per level
  size_t top = 0;
  stack[top++] = {{0, 0, 0}, 0, 0};
  CellVoxels cell{};
  bool open = false;
  while (top > 0) {
    const Node node = stack[--top];
    if (node.level == level) {
      if (open) visit(cell);
      cell = {node.corner, 0};
      open = true;
    }
    if (node.level == depth) {  // a voxel, and its own cell when level == depth
      ++cell.voxels;
      continue;
    }
    const uint8_t byte = masks(node.level)[node.index];
    if (node.level + 1 == depth && level < depth) {  // the children are voxels of this cell
      cell.voxels += static_cast<uint32_t>(std::popcount(byte));
      continue;
    }
    const int count = std::popcount(byte);
    const size_t first = next[static_cast<size_t>(node.level) + 1];
    next[static_cast<size_t>(node.level) + 1] += static_cast<size_t>(count);
    size_t i = 0;
    for (unsigned mask = byte; mask != 0; mask &= mask - 1, ++i) {
      const unsigned c = static_cast<unsigned>(std::countr_zero(mask));
      const std::array<uint32_t, 3>& p = node.corner;
      stack[top + static_cast<size_t>(count) - 1 - i] = {
          {2 * p[0] + (c & 1), 2 * p[1] + ((c >> 1) & 1), 2 * p[2] + (c >> 2)}, node.level + 1, first + i};
    }
    top += static_cast<size_t>(count);
  }
  if (open) visit(cell);
}

// Stray parts leave the framing: the cells are grouped into parts that touch (26-neighbours one level
// coarser, so a gap of a cell does not split a part), and parts that each hold under kStrayShare of the
// voxels are dropped, as long as all that is dropped holds no more than kStrayShare of them together. An
// object made of many small parts (a sparse scan) thus keeps them all; a body with a few stray voxels loses
// only those.
constexpr double kStrayShare = 0.01;

// The coarse grid (level - 1, at most 64 cells a side) of an octree's occupied cells: which coarse cells are
// stray. One occupancy word per row (z, y), each occupied cell's index in row order (the rows' popcounts
// before it, plus the cells before it in its row), and per occupied cell its voxels and part. Memory as the
// rows and the occupied coarse cells, never as the grid.
class StrayParts {
 public:
  template <class ForEachCoarseCell>
  StrayParts(int level, ForEachCoarseCell for_each)
      : side_(uint32_t{1} << std::max(level - 1, 0)),
        shift_(level > 0 ? 1 : 0),
        rows_(size_t{side_} * side_, 0) {
    std::vector<CellVoxels> coarse;
    for_each([&](const CellVoxels& c) { coarse.push_back(c); });
    for (const CellVoxels& c : coarse)
      rows_[size_t{c.corner[2]} * side_ + c.corner[1]] |= uint64_t{1} << c.corner[0];
    row_begin_.assign(rows_.size() + 1, 0);
    for (size_t r = 0; r < rows_.size(); ++r) {
      row_begin_[r + 1] = row_begin_[r] + static_cast<uint32_t>(std::popcount(rows_[r]));
    }
    std::vector<uint64_t> voxels_at(coarse.size(), 0);
    uint64_t total = 0;
    for (const CellVoxels& c : coarse) {
      voxels_at[Index(c.corner[0], c.corner[1], c.corner[2])] += c.voxels;
      total += c.voxels;
    }
    Label(coarse, voxels_at, total);
  }

  // Whether the cell of the octree's level (not the coarse one) lies in a stray part.
  bool Stray(const std::array<uint32_t, 3>& corner) const {
    if (!any_stray_) return false;
    return stray_[part_[Index(corner[0] >> shift_, corner[1] >> shift_, corner[2] >> shift_)]];
  }

 private:
  size_t Index(uint32_t x, uint32_t y, uint32_t z) const {
    const size_t r = size_t{z} * side_ + y;
    const uint64_t bit = uint64_t{1} << x;
    if ((rows_[r] & bit) == 0) return SIZE_MAX;
    return row_begin_[r] + static_cast<size_t>(std::popcount(rows_[r] & (bit - 1)));
  }

  // Parts by flood fill over 26-neighbours (part_[i] is 1 + the part's number), then which are stray.
  void Label(const std::vector<CellVoxels>& coarse, const std::vector<uint64_t>& voxels_at, uint64_t total) {
    part_.assign(coarse.size(), 0);
    std::vector<uint64_t> part_voxels;
    std::vector<std::array<uint32_t, 3>> stack;
    const int n = static_cast<int>(side_);
    for (const CellVoxels& c : coarse) {
      const size_t first = Index(c.corner[0], c.corner[1], c.corner[2]);
      if (part_[first] != 0) continue;
      const uint32_t label = static_cast<uint32_t>(part_voxels.size()) + 1;
      part_voxels.push_back(0);
      part_[first] = label;
      stack.push_back(c.corner);
      while (!stack.empty()) {
        const std::array<uint32_t, 3> g = stack.back();
        stack.pop_back();
        part_voxels.back() += voxels_at[Index(g[0], g[1], g[2])];
        for (int dz = -1; dz <= 1; ++dz) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const int nx = static_cast<int>(g[0]) + dx, ny = static_cast<int>(g[1]) + dy,
                        nz = static_cast<int>(g[2]) + dz;
              if (nx < 0 || ny < 0 || nz < 0 || nx >= n || ny >= n || nz >= n) continue;
              const std::array<uint32_t, 3> h = {static_cast<uint32_t>(nx), static_cast<uint32_t>(ny),
                                                 static_cast<uint32_t>(nz)};
              const size_t k = Index(h[0], h[1], h[2]);
              if (k != SIZE_MAX && part_[k] == 0) {
                part_[k] = label;
                stack.push_back(h);
              }
            }
          }
        }
      }
    }
    const double limit = kStrayShare * static_cast<double>(total);
    stray_.assign(part_voxels.size() + 1, false);
    double dropped = 0;
    for (size_t k = 0; k < part_voxels.size(); ++k) {
      if (static_cast<double>(part_voxels[k]) < limit) {
        stray_[k + 1] = true;
        dropped += static_cast<double>(part_voxels[k]);
      }
    }
    any_stray_ = dropped > 0 && dropped <= limit && dropped < static_cast<double>(total);
  }

  uint32_t side_;
  int shift_;
  std::vector<uint64_t> rows_;
  std::vector<uint32_t> row_begin_, part_;
  std::vector<bool> stray_;
  bool any_stray_ = false;
};

// The bounds of an octree's occupied cells of level `level` (minimum corners, in cells of `cell` voxels; the
// grid ends at `resolution` voxels), stray parts left out: centred on their box, with the radius of the
// farthest cell corner, which for most shapes is well inside the box's half diagonal. Three walks over the
// octree (the coarse cells, the box, the radius) instead of holding its cells.
template <class LevelMasks>
ObjectBounds TreeBounds(int depth, const LevelMasks& level_masks, uint32_t resolution,
                        const CubeMapping& mapping) {
  std::array<std::span<const uint8_t>, 17> spans;  // each level's masks found once, not per node
  for (int k = 0; k < depth; ++k) spans[static_cast<size_t>(k)] = level_masks(k);
  auto masks = [&](int k) { return spans[static_cast<size_t>(k)]; };
  const int level = std::min(depth, kBoundsLevel);
  const double cell = static_cast<double>(uint64_t{1} << (depth - level));
  const StrayParts stray(level,
                         [&](auto&& add) { ForEachOccupiedCell(depth, std::max(level - 1, 0), masks, add); });
  auto world = [&](uint32_t c, int a) {
    return mapping.origin[a] + std::min(c * cell, static_cast<double>(resolution)) * mapping.scale;
  };
  std::array<uint32_t, 3> lo = {UINT32_MAX, UINT32_MAX, UINT32_MAX}, hi = {0, 0, 0};
  ForEachOccupiedCell(depth, level, masks, [&](const CellVoxels& c) {
    if (stray.Stray(c.corner)) return;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c.corner[a]);
      hi[a] = std::max(hi[a], c.corner[a] + 1);
    }
  });
  ObjectBounds bounds;
  for (int a = 0; a < 3; ++a) {
    bounds.centre[a] = 0.5 * (world(lo[a], a) + world(hi[a], a));
    bounds.extent[a] = world(hi[a], a) - world(lo[a], a);
  }
  double radius2 = 0;
  ForEachOccupiedCell(depth, level, masks, [&](const CellVoxels& c) {
    if (stray.Stray(c.corner)) return;
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = std::max(std::abs(world(c.corner[a], a) - bounds.centre[a]),
                                std::abs(world(c.corner[a] + 1, a) - bounds.centre[a]));
      d2 += d * d;
    }
    radius2 = std::max(radius2, d2);
  });
  bounds.radius = std::sqrt(radius2);
  return bounds;
}

}  // namespace

ObjectBounds BoundsOf(const Bvo& bvo) {
  if (bvo.empty()) return {};
  return TreeBounds(
      bvo.depth(), [&](int k) { return bvo.LevelBytes(k); }, bvo.resolution(), bvo.mapping());
}

ObjectBounds BoundsOf(const RenderModel& model) {
  if (model.empty()) return {};
  return TreeBounds(
      model.depth,
      [&](int k) {
        return std::span<const uint8_t>(model.child_mask)
            .subspan(model.level_begin[k], model.level_begin[k + 1] - model.level_begin[k]);
      },
      model.resolution, model.mapping);
}

Status CheckOrbitView(const OrbitView& view) {
  if (!std::isfinite(view.azimuth_deg) || !std::isfinite(view.elevation_deg)) {
    return InvalidArgument("orbit azimuth and elevation must be finite");
  }
  if (!(view.distance > 1) || !std::isfinite(view.distance)) {
    return InvalidArgument("orbit distance ", view.distance,
                           " must be a finite number of bounding radii above 1");
  }
  if (view.fov_deg != 0 && !(view.fov_deg > 0 && view.fov_deg < 180)) {
    return InvalidArgument("field of view ", view.fov_deg, " degrees is not in (0, 180)");
  }
  if (view.width == 0 || view.height == 0)
    return InvalidArgument("image size ", view.width, "x", view.height);
  return Status::Ok();
}

// The frame (right, up, front) of an up axis: +Y's is (+X, +Y, +Z), the others that frame turned (OrbitView).
std::array<Vec3, 3> UpFrame(const UpAxis& up) {
  const double s = up.negative ? -1 : 1;
  switch (up.axis) {
    case 0:
      return {{{0, -s, 0}, {s, 0, 0}, {0, 0, 1}}};
    case 2:
      return {{{1, 0, 0}, {0, 0, s}, {0, -s, 0}}};
    default:
      return {{{1, 0, 0}, {0, s, 0}, {0, 0, s}}};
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
