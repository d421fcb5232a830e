#include "decoder/voxel_views.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace oic {
namespace {

constexpr float kEmpty = std::numeric_limits<float>::infinity();

struct DepthMap {
  uint32_t width = 0, height = 0;
  std::vector<float> depth;
  float at(int64_t x, int64_t y) const {
    if (x < 0 || y < 0 || x >= width || y >= height) return kEmpty;
    return depth[static_cast<size_t>(y) * width + static_cast<size_t>(x)];
  }
};

// A voxel wider than this many pixels is splatted this wide: the work per voxel stays bounded however fine
// the image (such views are far finer than the octree, and visibility near their silhouettes becomes
// approximate).
constexpr double kMaxSplatHalfWidth = 8.0;

// Pixel columns (or rows) whose centres fall in [centre - half, centre + half); at least the pixel holding
// the centre, so a voxel smaller than a pixel still lands somewhere. Empty for a centre that is not finite;
// computed in double and clamped before any conversion, so far-off projections cannot overflow an integer.
std::pair<int64_t, int64_t> PixelSpan(double centre, double half, uint32_t size) {
  if (!std::isfinite(centre) || !(half >= 0)) return {0, 0};
  half = std::min(half, kMaxSplatHalfWidth);
  const double limit = static_cast<double>(size) + 1.0;
  const double lo_f = std::clamp(std::ceil(centre - half - 0.5), -1.0, limit);
  const double hi_f = std::clamp(std::ceil(centre + half - 0.5), -1.0, limit);
  int64_t lo = static_cast<int64_t>(lo_f), hi = static_cast<int64_t>(hi_f);
  if (hi <= lo) {
    lo = static_cast<int64_t>(std::clamp(std::floor(centre), -1.0, limit));
    hi = lo + 1;
  }
  return {std::max<int64_t>(lo, 0), std::min<int64_t>(hi, size)};
}

// The pixel holding an image point, or false when it is outside the image (or not finite).
bool PixelOf(const ImagePoint& p, uint32_t width, uint32_t height, int64_t* x, int64_t* y) {
  if (!(p.x >= 0 && p.x < width && p.y >= 0 && p.y < height)) return false;
  *x = static_cast<int64_t>(p.x);
  *y = static_cast<int64_t>(p.y);
  return true;
}

bool InDepthRange(const Camera& c, double depth) { return depth >= c.near_plane && depth <= c.far_plane; }

}  // namespace

void SplatVoxelCentres(const CameraModel& model, std::span<const Voxel> voxels, const CubeMapping& mapping,
                       std::vector<float>& depth) {
  const uint32_t width = model.width(), height = model.height();
  depth.assign(size_t{width} * height, kEmpty);
  for (const Voxel& v : voxels) {
    const auto p = model.Project(mapping.VoxelCentre(v));
    if (!p || !InDepthRange(model.camera(), p->depth)) continue;
    const double half = 0.5 * mapping.scale / model.PixelSize(p->depth);
    const auto [x0, x1] = PixelSpan(p->x, half, width);
    const auto [y0, y1] = PixelSpan(p->y, half, height);
    const float d = static_cast<float>(p->depth);
    for (int64_t y = y0; y < y1; ++y) {
      float* row = &depth[static_cast<size_t>(y) * width];
      for (int64_t x = x0; x < x1; ++x) row[x] = std::min(row[x], d);
    }
  }
}

namespace {

DepthMap SplatDepth(const CameraModel& model, std::span<const Voxel> voxels, const CubeMapping& mapping) {
  DepthMap map{model.width(), model.height(), {}};
  SplatVoxelCentres(model, voxels, mapping, map.depth);
  return map;
}

// |gradient| of the depth map at (x, y) in depth units per world unit across the image: tan of the angle
// between the viewing ray and the surface normal. One-sided at a silhouette; large where both sides are
// empty.
double Slope(const DepthMap& map, int64_t x, int64_t y, double pixel_size) {
  auto derivative = [&](float minus, float centre, float plus) {
    const bool has_minus = minus != kEmpty, has_plus = plus != kEmpty;
    if (has_minus && has_plus) return (static_cast<double>(plus) - minus) * 0.5;
    if (has_plus) return static_cast<double>(plus) - centre;
    if (has_minus) return static_cast<double>(centre) - minus;
    return 1e3 * pixel_size;
  };
  const float c = map.at(x, y);
  const double gx = derivative(map.at(x - 1, y), c, map.at(x + 1, y)) / pixel_size;
  const double gy = derivative(map.at(x, y - 1), c, map.at(x, y + 1)) / pixel_size;
  return std::sqrt(gx * gx + gy * gy);
}

}  // namespace

namespace {

// The best view among the cameras first, first + step, ... of every voxel, and the preferred camera's slope.
struct PartialViews {
  std::vector<int32_t> best_camera;
  std::vector<float> best_slope;
  std::vector<float> preferred_slope;
};

void FindBestViewsOf(std::span<const Voxel> voxels, const CubeMapping& mapping,
                     std::span<const Camera> cameras, std::span<const ReferenceImage> images,
                     const VoxelViewOptions& options, size_t first, size_t step, PartialViews& out) {
  constexpr float kNone = std::numeric_limits<float>::infinity();
  out.best_camera.assign(voxels.size(), -1);
  out.best_slope.assign(voxels.size(), kNone);
  const bool prefer = options.preferred.size() == voxels.size();
  out.preferred_slope.assign(prefer ? voxels.size() : 0, kNone);
  for (size_t c = first; c < cameras.size(); c += step) {
    const CameraModel model(cameras[c]);
    const DepthMap map = SplatDepth(model, voxels, mapping);
    const RgbaImage* image = c < images.size() ? &images[c].pixels : nullptr;
    for (size_t i = 0; i < voxels.size(); ++i) {
      const auto p = model.Project(mapping.VoxelCentre(voxels[i]));
      if (!p || !InDepthRange(cameras[c], p->depth)) continue;
      int64_t x = 0, y = 0;
      if (!PixelOf(*p, map.width, map.height, &x, &y)) continue;
      // Within tolerance of the nearest depth in its pixel; a pixel wider than a voxel holds a span of depths
      // on a slanted surface, so the tolerance grows with the pixel.
      const double tolerance = options.depth_tolerance * std::max(mapping.scale, model.PixelSize(p->depth));
      if (p->depth > static_cast<double>(map.at(x, y)) + tolerance) continue;  // hidden
      if (image != nullptr && image->width == map.width && image->height == map.height &&
          image->at(static_cast<uint32_t>(x), static_cast<uint32_t>(y))[3] == 0) {
        continue;  // the image shows background there
      }
      // Clamped: a slope past float's range (or NaN) is still a visible voxel, just the worst view of it.
      const double raw = Slope(map, x, y, model.PixelSize(p->depth));
      const float slope = raw < 1e30 ? static_cast<float>(raw) : 1e30f;
      if (slope < out.best_slope[i]) {  // strict: the lower camera index keeps a tie
        out.best_slope[i] = slope;
        out.best_camera[i] = static_cast<int32_t>(c);
      }
      if (prefer && options.preferred[i] == static_cast<int32_t>(c)) out.preferred_slope[i] = slope;
    }
  }
}

}  // namespace

VoxelViews FindBestViews(std::span<const Voxel> voxels, const CubeMapping& mapping,
                         std::span<const Camera> cameras, std::span<const ReferenceImage> images,
                         const VoxelViewOptions& options) {
  // Cameras are split over threads; merging by (slope, camera index) gives exactly the one-thread result. A
  // thread takes a share of at least kPairsPerThread (voxel, camera) pairs, about 3 ms of work: below that
  // its start and its own memory arena cost more than it saves (a small stream decodes on one thread).
  constexpr uint64_t kPairsPerThread = uint64_t{1} << 17;
  const uint64_t pairs = uint64_t{voxels.size()} * cameras.size();
  const size_t threads = std::clamp<size_t>(
      std::min<uint64_t>({options.threads, cameras.size(), 1 + pairs / kPairsPerThread}), 1, 16);
  std::vector<PartialViews> parts(threads);
  std::vector<std::thread> workers;
  for (size_t t = 1; t < threads; ++t) {
    workers.emplace_back(
        [&, t] { FindBestViewsOf(voxels, mapping, cameras, images, options, t, threads, parts[t]); });
  }
  FindBestViewsOf(voxels, mapping, cameras, images, options, 0, threads, parts[0]);
  for (std::thread& w : workers) w.join();

  PartialViews& all = parts[0];
  for (size_t t = 1; t < threads; ++t) {
    for (size_t i = 0; i < voxels.size(); ++i) {
      const PartialViews& p = parts[t];
      if (p.best_camera[i] >= 0 &&
          (all.best_camera[i] < 0 || p.best_slope[i] < all.best_slope[i] ||
           (p.best_slope[i] == all.best_slope[i] && p.best_camera[i] < all.best_camera[i]))) {
        all.best_slope[i] = p.best_slope[i];
        all.best_camera[i] = p.best_camera[i];
      }
      if (!p.preferred_slope.empty())
        all.preferred_slope[i] = std::min(all.preferred_slope[i], p.preferred_slope[i]);
    }
  }
  VoxelViews views;
  views.best_camera = std::move(all.best_camera);
  for (size_t i = 0; i < all.preferred_slope.size(); ++i) {
    const bool seen = all.preferred_slope[i] != std::numeric_limits<float>::infinity();
    if (seen &&
        all.preferred_slope[i] <= all.best_slope[i] * (1 + options.relative_slack) + options.absolute_slack) {
      views.best_camera[i] = options.preferred[i];
    }
  }
  views.unseen = static_cast<uint64_t>(std::count(views.best_camera.begin(), views.best_camera.end(), -1));
  return views;
}

void FillUnseenFromNeighbours(std::vector<int32_t>& camera_per_voxel) {
  const auto first =
      std::find_if(camera_per_voxel.begin(), camera_per_voxel.end(), [](int32_t c) { return c >= 0; });
  if (first == camera_per_voxel.end()) return;
  int32_t previous = *first;
  for (int32_t& c : camera_per_voxel) {
    if (c < 0) c = previous;
    previous = c;
  }
}

std::vector<uint8_t> ColourVoxelsFromImages(std::span<const Voxel> voxels, const CubeMapping& mapping,
                                            std::span<const Camera> cameras,
                                            std::span<const ReferenceImage> images,
                                            std::span<const int32_t> camera_per_voxel,
                                            std::array<uint8_t, 4> fallback) {
  std::vector<CameraModel> models;
  models.reserve(cameras.size());
  for (const Camera& c : cameras) models.emplace_back(c);
  std::vector<uint8_t> rgba(voxels.size() * 4);
  for (size_t i = 0; i < voxels.size(); ++i) {
    std::array<uint8_t, 4> colour = fallback;
    const int32_t c = i < camera_per_voxel.size() ? camera_per_voxel[i] : -1;
    if (c >= 0 && static_cast<size_t>(c) < models.size() && static_cast<size_t>(c) < images.size()) {
      const RgbaImage& image = images[static_cast<size_t>(c)].pixels;
      const auto p = models[static_cast<size_t>(c)].Project(mapping.VoxelCentre(voxels[i]));
      if (p && p->x >= 0 && p->y >= 0 && p->x < image.width && p->y < image.height) {
        const uint8_t* px = image.at(static_cast<uint32_t>(p->x), static_cast<uint32_t>(p->y));
        colour = {px[0], px[1], px[2], px[3]};
      }
    }
    std::copy(colour.begin(), colour.end(), rgba.begin() + static_cast<ptrdiff_t>(4 * i));
  }
  return rgba;
}

}  // namespace oic
