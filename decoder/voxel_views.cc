#include "decoder/voxel_views.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "decoder/morton.h"
#include "decoder/parallel_for.h"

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

}  // namespace

void SplatVoxelCentres(const CameraModel& model, std::span<const Voxel> voxels, const CubeMapping& mapping,
                       std::vector<float>& depth, std::vector<int32_t>* winners) {
  const uint32_t width = model.width(), height = model.height();
  depth.assign(size_t{width} * height, kEmpty);
  if (winners != nullptr) winners->assign(depth.size(), -1);
  for (size_t i = 0; i < voxels.size(); ++i) {
    const auto p = model.Project(mapping.VoxelCentre(voxels[i]));
    if (!p || !InDepthRange(model.camera(), p->depth)) continue;
    const double half = 0.5 * mapping.scale / model.PixelSize(p->depth);
    const auto [x0, x1] = PixelSpan(p->x, half, width);
    const auto [y0, y1] = PixelSpan(p->y, half, height);
    const float d = static_cast<float>(p->depth);
    for (int64_t y = y0; y < y1; ++y) {
      const size_t row = static_cast<size_t>(y) * width;
      for (int64_t x = x0; x < x1; ++x) {
        float& keep = depth[row + static_cast<size_t>(x)];
        if (!(d < keep)) continue;  // of equal depths the first voxel keeps the pixel
        keep = d;
        if (winners != nullptr) (*winners)[row + static_cast<size_t>(x)] = static_cast<int32_t>(i);
      }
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

// The best view of every voxel among the cameras seen so far, and the preferred camera's slope.
struct PartialViews {
  std::vector<int32_t> best_camera;
  std::vector<float> best_slope;
  std::vector<float> preferred_slope;

  PartialViews(size_t voxels, bool prefer)
      : best_camera(voxels, -1),
        best_slope(voxels, std::numeric_limits<float>::infinity()),
        preferred_slope(prefer ? voxels : 0, std::numeric_limits<float>::infinity()) {}

  // Camera c sees voxel i with `slope`: the lowest slope wins, the lower camera index on a tie, so that the
  // result does not depend on the order in which cameras come.
  void Offer(size_t i, int32_t c, float slope) {
    if (best_camera[i] < 0 || slope < best_slope[i] || (slope == best_slope[i] && c < best_camera[i])) {
      best_slope[i] = slope;
      best_camera[i] = c;
    }
  }
  void Merge(const PartialViews& p) {
    for (size_t i = 0; i < best_camera.size(); ++i) {
      if (p.best_camera[i] >= 0) Offer(i, p.best_camera[i], p.best_slope[i]);
      if (!p.preferred_slope.empty()) preferred_slope[i] = std::min(preferred_slope[i], p.preferred_slope[i]);
    }
  }
};

// Camera c's views of the voxels, offered to `out`.
void FindBestViewsOf(std::span<const Voxel> voxels, const CubeMapping& mapping,
                     std::span<const Camera> cameras, std::span<const ReferenceImage> images,
                     const VoxelViewOptions& options, size_t c, PartialViews& out) {
  const bool prefer = !out.preferred_slope.empty();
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
    out.Offer(i, static_cast<int32_t>(c), slope);
    if (prefer && options.preferred[i] == static_cast<int32_t>(c)) out.preferred_slope[i] = slope;
  }
}

}  // namespace

StatusOr<VoxelViews> FindBestViews(std::span<const Voxel> voxels, const CubeMapping& mapping,
                                   std::span<const Camera> cameras, std::span<const ReferenceImage> images,
                                   const VoxelViewOptions& options) {
  // Cameras are split into groups, one task each, and every worker keeps its best views; merging by (slope,
  // camera index) gives exactly the one-thread result. A group holds at least kPairsPerTask (voxel, camera)
  // pairs, about 3 ms of work: below that a thread's start and its own memory arena cost more than it saves
  // (a small stream decodes on one thread). At most kMaxGroups, as each worker holds 12 bytes per voxel.
  constexpr uint64_t kPairsPerTask = uint64_t{1} << 17, kMaxGroups = 16;
  const uint64_t pairs = uint64_t{voxels.size()} * cameras.size();
  const size_t groups = std::min<uint64_t>({cameras.size(), 1 + pairs / kPairsPerTask, kMaxGroups});
  const bool prefer = options.preferred.size() == voxels.size();
  std::vector<PartialViews> parts(ParallelWorkers(groups, options.threads),
                                  PartialViews(voxels.size(), prefer));
  OIC_RETURN_IF_ERROR(ParallelFor(groups, options.threads, [&](size_t group, size_t worker) {
    for (size_t c = cameras.size() * group / groups; c < cameras.size() * (group + 1) / groups; ++c)
      FindBestViewsOf(voxels, mapping, cameras, images, options, c, parts[worker]);
  }));

  PartialViews& all = parts[0];
  for (size_t t = 1; t < parts.size(); ++t) all.Merge(parts[t]);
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

namespace {

// The owner of every voxel among the cameras seen so far (FindVoxelOwners' order: most pixels won, then the
// flattest view, then the lowest camera index).
struct PartialOwners {
  std::vector<int32_t> camera;
  std::vector<uint32_t> pixels;
  std::vector<float> slope;

  explicit PartialOwners(size_t voxels)
      : camera(voxels, -1), pixels(voxels, 0), slope(voxels, std::numeric_limits<float>::infinity()) {}

  void Offer(size_t i, int32_t c, uint32_t won, float s) {
    const bool better = camera[i] < 0 || won > pixels[i] ||
                        (won == pixels[i] && (s < slope[i] || (s == slope[i] && c < camera[i])));
    if (!better) return;
    camera[i] = c;
    pixels[i] = won;
    slope[i] = s;
  }
  void Merge(const PartialOwners& p) {
    for (size_t i = 0; i < camera.size(); ++i) {
      if (p.camera[i] >= 0) Offer(i, p.camera[i], p.pixels[i], p.slope[i]);
    }
  }
};

// Camera c's winners, offered to `out`; won[] is the worker's scratch of pixel counts (all 0 on entry and
// on return).
void FindOwnersOf(std::span<const Voxel> voxels, const CubeMapping& mapping, const Camera& camera, size_t c,
                  std::vector<uint32_t>& won, std::vector<int32_t>& winners, PartialOwners& out) {
  const CameraModel model(camera);
  DepthMap map{model.width(), model.height(), {}};
  SplatVoxelCentres(model, voxels, mapping, map.depth, &winners);
  for (const int32_t w : winners) {
    if (w >= 0) ++won[static_cast<size_t>(w)];
  }
  for (const int32_t w : winners) {
    if (w < 0 || won[static_cast<size_t>(w)] == 0) continue;
    const size_t i = static_cast<size_t>(w);
    float slope = std::numeric_limits<float>::infinity();
    const auto p = model.Project(mapping.VoxelCentre(voxels[i]));
    int64_t x = 0, y = 0;
    if (p && PixelOf(*p, map.width, map.height, &x, &y)) {
      const double raw = Slope(map, x, y, model.PixelSize(p->depth));
      slope = raw < 1e30 ? static_cast<float>(raw) : 1e30f;
    }
    out.Offer(i, static_cast<int32_t>(c), won[i], slope);
    won[i] = 0;  // offered once; also leaves the scratch clean
  }
}

}  // namespace

StatusOr<VoxelViews> FindVoxelOwners(std::span<const Voxel> voxels, const CubeMapping& mapping,
                                     std::span<const Camera> cameras, unsigned threads) {
  // As FindBestViews: camera groups, one worker's partial owners each, merged by the same order.
  constexpr uint64_t kPairsPerTask = uint64_t{1} << 17, kMaxGroups = 16;
  const uint64_t pairs = uint64_t{voxels.size()} * cameras.size();
  const size_t groups = std::min<uint64_t>({cameras.size(), 1 + pairs / kPairsPerTask, kMaxGroups});
  const size_t workers = ParallelWorkers(groups, threads);
  std::vector<PartialOwners> parts(workers, PartialOwners(voxels.size()));
  std::vector<std::vector<uint32_t>> won(workers, std::vector<uint32_t>(voxels.size(), 0));
  std::vector<std::vector<int32_t>> winners(workers);
  OIC_RETURN_IF_ERROR(ParallelFor(groups, threads, [&](size_t group, size_t worker) {
    for (size_t c = cameras.size() * group / groups; c < cameras.size() * (group + 1) / groups; ++c)
      FindOwnersOf(voxels, mapping, cameras[c], c, won[worker], winners[worker], parts[worker]);
  }));
  for (size_t t = 1; t < parts.size(); ++t) parts[0].Merge(parts[t]);
  VoxelViews views;
  views.best_camera = std::move(parts[0].camera);
  views.unseen = static_cast<uint64_t>(std::count(views.best_camera.begin(), views.best_camera.end(), -1));
  return views;
}

std::vector<uint8_t> OwnedPixels(const CameraModel& camera, size_t c, std::span<const Voxel> voxels,
                                 const CubeMapping& mapping, std::span<const int32_t> owner) {
  std::vector<float> depth;
  std::vector<int32_t> winners;
  SplatVoxelCentres(camera, voxels, mapping, depth, &winners);
  std::vector<uint8_t> owned(winners.size(), 0);
  for (size_t p = 0; p < winners.size(); ++p) {
    const int32_t w = winners[p];
    owned[p] = w >= 0 && static_cast<size_t>(w) < owner.size() && owner[static_cast<size_t>(w)] >= 0 &&
               static_cast<size_t>(owner[static_cast<size_t>(w)]) == c;
  }
  return owned;
}

std::vector<uint8_t> ColourVoxelsFromOwnedPixels(std::span<const Voxel> voxels, const CubeMapping& mapping,
                                                 std::span<const Camera> cameras,
                                                 std::span<const ReferenceImage> images,
                                                 std::span<const int32_t> owner, unsigned threads) {
  // Sums per voxel: a voxel has one owner, so the cameras' tasks write disjoint voxels.
  std::vector<std::array<uint32_t, 4>> sum(voxels.size(), {0, 0, 0, 0});
  std::vector<uint32_t> count(voxels.size(), 0);
  const size_t usable = std::min(cameras.size(), images.size());
  const Status done = ParallelFor(usable, threads, [&](size_t c, size_t) {
    const CameraModel model(cameras[c]);
    const RgbaImage& image = images[c].pixels;
    if (image.width != model.width() || image.height != model.height()) return;
    std::vector<float> depth;
    std::vector<int32_t> winners;
    SplatVoxelCentres(model, voxels, mapping, depth, &winners);
    for (size_t p = 0; p < winners.size(); ++p) {
      const int32_t w = winners[p];
      if (w < 0 || static_cast<size_t>(w) >= owner.size() ||
          owner[static_cast<size_t>(w)] != static_cast<int32_t>(c))
        continue;
      const size_t i = static_cast<size_t>(w);
      for (int k = 0; k < 4; ++k) sum[i][k] += image.rgba[4 * p + static_cast<size_t>(k)];
      ++count[i];
    }
  });
  std::vector<int32_t> centre_owner(voxels.size(), -1);
  std::vector<uint8_t> known(voxels.size(), 0);
  for (size_t i = 0; i < voxels.size(); ++i) {
    if (i < owner.size() && owner[i] >= 0 && (count[i] == 0 || !done.ok())) centre_owner[i] = owner[i];
  }
  // Voxels whose owner shows them nowhere: the pixel under the centre, as without voxel views.
  std::vector<uint8_t> rgba = ColourVoxelsFromImages(voxels, mapping, cameras, images, centre_owner);
  for (size_t i = 0; i < voxels.size(); ++i) {
    if (centre_owner[i] >= 0) {
      known[i] = 1;
    } else if (count[i] > 0 && done.ok()) {
      for (int k = 0; k < 4; ++k)
        rgba[4 * i + static_cast<size_t>(k)] = static_cast<uint8_t>((sum[i][k] + count[i] / 2) / count[i]);
      known[i] = 1;
    }
  }
  FillUnseenColours(voxels, known, rgba);
  return rgba;
}

void FillUnseenColours(std::span<const Voxel> voxels, std::vector<uint8_t>& known,
                       std::vector<uint8_t>& rgba) {
  std::vector<size_t> unknown;
  for (size_t i = 0; i < voxels.size(); ++i) {
    if (!known[i]) unknown.push_back(i);
  }
  if (unknown.empty() || unknown.size() > kMaxUnseenFill || unknown.size() == voxels.size()) return;
  std::vector<uint64_t> codes(voxels.size());
  for (size_t i = 0; i < voxels.size(); ++i) codes[i] = MortonEncode(voxels[i].x, voxels[i].y, voxels[i].z);
  auto find = [&](int64_t x, int64_t y, int64_t z) -> int64_t {
    if (x < 0 || y < 0 || z < 0 || x > 0xFFFF || y > 0xFFFF || z > 0xFFFF) return -1;
    const uint64_t code =
        MortonEncode(static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(z));
    const auto it = std::lower_bound(codes.begin(), codes.end(), code);
    return it != codes.end() && *it == code ? it - codes.begin() : -1;
  };
  // Ring by ring: a voxel takes the mean of the neighbours known before its ring, so the result does not
  // depend on the order within a ring.
  std::vector<std::pair<size_t, std::array<uint8_t, 4>>> ring;
  while (!unknown.empty()) {
    ring.clear();
    std::vector<size_t> still;
    for (const size_t i : unknown) {
      std::array<uint32_t, 4> total = {0, 0, 0, 0};
      uint32_t n = 0;
      const Voxel& v = voxels[i];
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0 && dz == 0) continue;
            const int64_t j = find(int64_t{v.x} + dx, int64_t{v.y} + dy, int64_t{v.z} + dz);
            if (j < 0 || !known[static_cast<size_t>(j)]) continue;
            for (int k = 0; k < 4; ++k) total[k] += rgba[4 * static_cast<size_t>(j) + static_cast<size_t>(k)];
            ++n;
          }
        }
      }
      if (n == 0) {
        still.push_back(i);
        continue;
      }
      std::array<uint8_t, 4> mean;
      for (int k = 0; k < 4; ++k) mean[k] = static_cast<uint8_t>((total[k] + n / 2) / n);
      ring.push_back({i, mean});
    }
    if (ring.empty()) return;  // the rest touch no known voxel: they keep their colour
    for (const auto& [i, mean] : ring) {
      std::copy(mean.begin(), mean.end(), rgba.begin() + static_cast<ptrdiff_t>(4 * i));
      known[i] = 1;
    }
    unknown.swap(still);
  }
}

}  // namespace oic
