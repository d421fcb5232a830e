#include "renderer/preview_renderer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace oic {
namespace {

using Vec3 = std::array<double, 3>;

double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 Normalize(const Vec3& a) {
  const double n = std::sqrt(Dot(a, a));
  return n > 0 ? Vec3{a[0] / n, a[1] / n, a[2] / n} : Vec3{0, 0, 1};
}

// For each node, the index (in the whole node array) of its first child; children of a node are contiguous.
std::vector<uint64_t> FirstChildIndex(const Bvo& bvo) {
  std::vector<uint64_t> first(bvo.node_count());
  uint64_t next_level_start = 0, level_start = 0;
  for (int level = 0; level < bvo.depth(); ++level) {
    next_level_start = level_start + bvo.LevelNodeCount(level);
    uint64_t child = next_level_start;
    for (uint64_t j = level_start; j < next_level_start; ++j) {
      first[j] = child;
      child += std::popcount(bvo.nodes()[j]);
    }
    level_start = next_level_start;
  }
  return first;
}

class Splatter {
 public:
  static constexpr int kFramingLevel = 5;  // 32^3 cells: a tight enough box, a cheap pass

  Splatter(const Bvo& bvo, const PreviewOptions& options)
      : bvo_(bvo), options_(options), first_child_(FirstChildIndex(bvo)) {
    forward_ = Normalize(options.view_direction);
    right_ = Normalize(Cross(forward_, options.up));
    if (Dot(right_, right_) < 0.5 || std::abs(Dot(Normalize(options.up), forward_)) > 0.999) {
      right_ = Normalize(Cross(forward_, Vec3{0, 0, 1}));
    }
    up_ = Cross(right_, forward_);
    // Frame the occupied part of the cube: its bounding box at a coarse level, whose sphere fits the smaller
    // image side with a small margin.
    Vec3 lo{0, 0, 0}, hi{1, 1, 1};
    if (!bvo.empty()) {
      const int level = std::min(bvo.depth(), kFramingLevel);
      const double cell = static_cast<double>(uint64_t{1} << (bvo.depth() - level));
      lo = {1e300, 1e300, 1e300};
      hi = {-1e300, -1e300, -1e300};
      for (const Voxel& v : bvo.CutToLevel(level).ToVoxels()) {
        const Vec3 p{v.x * cell, v.y * cell, v.z * cell};
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], p[a]);
          hi[a] = std::max(hi[a], p[a] + cell);
        }
      }
    }
    centre_ = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    const Vec3 extent{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    pixels_per_voxel_ = 0.96 * std::min(options.width, options.height) / std::sqrt(Dot(extent, extent));
    const Vec3 abs_right{std::abs(right_[0]), std::abs(right_[1]), std::abs(right_[2])};
    const Vec3 abs_up{std::abs(up_[0]), std::abs(up_[1]), std::abs(up_[2])};
    // Half the screen extent of a unit cube along each screen axis: a square splat this size leaves no holes.
    half_extent_x_ = 0.5 * (abs_right[0] + abs_right[1] + abs_right[2]) * pixels_per_voxel_;
    half_extent_y_ = 0.5 * (abs_up[0] + abs_up[1] + abs_up[2]) * pixels_per_voxel_;
    far_mask_ = FarChildMask(forward_[0], forward_[1], forward_[2]);
    depth_.assign(static_cast<size_t>(options.width) * options.height, std::numeric_limits<double>::infinity());
  }

  void Run() {
    if (bvo_.empty()) return;
    if (bvo_.depth() == 0) {
      Splat({0, 0, 0}, 1.0);
      return;
    }
    Visit(0, 0, {0, 0, 0});
  }

  const std::vector<double>& depth() const { return depth_; }
  double pixels_per_voxel() const { return pixels_per_voxel_; }
  uint64_t splats() const { return splats_; }

 private:
  // Node `index` at `level`, minimum corner `corner` in voxels.
  void Visit(uint64_t index, int level, const Vec3& corner) {
    const double size = static_cast<double>(uint64_t{1} << (bvo_.depth() - level));
    if (size * pixels_per_voxel_ < 1.0) {  // under a pixel: draw the node as one splat (level of detail)
      Splat(corner, size);
      return;
    }
    const uint8_t byte = bvo_.nodes()[index];
    const bool children_are_leaves = level + 1 == bvo_.depth();
    const double half = size / 2;
    for (uint8_t c : FrontToBackChildOrder(far_mask_)) {
      if (!(byte & (1u << c))) continue;
      const Vec3 child_corner{corner[0] + (c & 1) * half, corner[1] + ((c >> 1) & 1) * half,
                              corner[2] + ((c >> 2) & 1) * half};
      const uint64_t child = first_child_[index] + std::popcount(static_cast<unsigned>(byte & ((1u << c) - 1)));
      if (children_are_leaves) {
        Splat(child_corner, half);
      } else {
        Visit(child, level + 1, child_corner);
      }
    }
  }

  void Splat(const Vec3& corner, double size) {
    ++splats_;
    const Vec3 p{corner[0] + size / 2 - centre_[0], corner[1] + size / 2 - centre_[1], corner[2] + size / 2 - centre_[2]};
    const double sx = options_.width / 2.0 + Dot(p, right_) * pixels_per_voxel_;
    const double sy = options_.height / 2.0 - Dot(p, up_) * pixels_per_voxel_;
    const double z = Dot(p, forward_);
    const double hx = half_extent_x_ * size, hy = half_extent_y_ * size;
    const int x0 = std::max(0, static_cast<int>(std::floor(sx - hx))),
              x1 = std::min(options_.width - 1, static_cast<int>(std::ceil(sx + hx)) - 1);
    const int y0 = std::max(0, static_cast<int>(std::floor(sy - hy))),
              y1 = std::min(options_.height - 1, static_cast<int>(std::ceil(sy + hy)) - 1);
    for (int y = y0; y <= y1; ++y) {
      double* row = &depth_[static_cast<size_t>(y) * options_.width];
      for (int x = x0; x <= x1; ++x) row[x] = std::min(row[x], z);
    }
  }

  const Bvo& bvo_;
  const PreviewOptions& options_;
  const std::vector<uint64_t> first_child_;
  Vec3 forward_, right_, up_, centre_;
  double pixels_per_voxel_ = 1, half_extent_x_ = 0, half_extent_y_ = 0;
  int far_mask_ = 0;
  std::vector<double> depth_;
  uint64_t splats_ = 0;
};

}  // namespace

RgbaImage RenderPreview(const Bvo& bvo, const PreviewOptions& options, PreviewStats* stats) {
  Splatter splatter(bvo, options);
  splatter.Run();
  const std::vector<double>& depth = splatter.depth();
  const int w = options.width, h = options.height;
  RgbaImage image(static_cast<uint32_t>(w), static_cast<uint32_t>(h));
  const Vec3 light = Normalize({-0.4, 0.6, -1.0});  // view space: from the upper left, towards the viewer
  uint64_t covered = 0;
  auto at = [&](int x, int y) { return depth[static_cast<size_t>(y) * w + x]; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint8_t* out = &image.rgba[(static_cast<size_t>(y) * w + x) * 4];
      const double d = at(x, y);
      if (!std::isfinite(d)) {
        std::copy(options.background.begin(), options.background.end(), out);
        continue;
      }
      ++covered;
      // Depth slope per pixel from the neighbours that are surface too (one-sided at silhouettes).
      auto slope = [&](int x0, int y0, int x1, int y1) {
        const bool a = x0 >= 0 && y0 >= 0 && std::isfinite(at(x0, y0));
        const bool b = x1 < w && y1 < h && std::isfinite(at(x1, y1));
        if (a && b) return (at(x1, y1) - at(x0, y0)) / 2;
        if (b) return at(x1, y1) - d;
        if (a) return d - at(x0, y0);
        return 0.0;
      };
      const double ppv = splatter.pixels_per_voxel();
      const double gx = slope(x - 1, y, x + 1, y) * ppv, gy = -slope(x, y - 1, x, y + 1) * ppv;
      // The surface depth = D(right, up) has the eye-facing normal (dD/dright, dD/dup, -1).
      const Vec3 normal = Normalize({gx, gy, -1.0});
      const double lambert = std::max(0.0, Dot(normal, light));
      const double shade = 0.25 + 0.75 * lambert;
      for (int c = 0; c < 3; ++c) out[c] = static_cast<uint8_t>(std::clamp(options.colour[c] * shade, 0.0, 255.0));
      out[3] = 255;
    }
  }
  if (stats) *stats = {splatter.splats(), covered};
  return image;
}

}  // namespace oic
