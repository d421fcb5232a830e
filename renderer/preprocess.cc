#include "renderer/preprocess.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

#include "decoder/parallel_for.h"
#include "decoder/voxel_colours.h"
#include "decoder/voxel_views.h"
#include "renderer/voxel_geometry.h"

namespace oic {
namespace {

constexpr float kEmpty = std::numeric_limits<float>::infinity();

// Neighbouring depths that differ by this many sample spacings per pixel of distance (or more) lie across a
// real discontinuity: smoothing gives them no weight and derivatives do not reach across. A voxel staircase
// (steps of one spacing) and slopes up to about 70 degrees stay on the smooth side.
constexpr double kEdgeSpacings = 3.0;
// Significance of a view whose gradient is unknown (an isolated pixel, a slope steeper than an edge) or
// practically grazing: the sample stays (weights are > 0) but counts next to nothing beside a frontal one.
constexpr double kMinSignificance = 1e-3;
// Step 3's thresholds. The exterior probes tell a voxel's outer side where they are clear (exterior >=
// kClearExterior); where they are not (often on a captured point cloud's noisy shell), the reference cameras
// overrule them if they see the voxel from the other side kCamerasOneSided times more (by weight), and where
// the probes nearly tie (exterior < kProbesTie: an open sheet seen from both sides) if they see it from there
// more at all. The cameras' normal is trusted from a view 70 degrees off the plane's normal (not at all) to
// 45 (fully), and only as far as it agrees with the plane's: fully within 10 degrees, not at all beyond 25,
// so that the views refine the plane where both are right and neither a crease seen through a neighbouring
// face nor a grazing view's staircase can pull it away.
constexpr double kProbesTie = 0.1, kCamerasOneSided = 4;
const double kGrazingCos = std::cos(70 * std::numbers::pi / 180),
             kFrontalCos = std::cos(45 * std::numbers::pi / 180);
const double kDisagreeingCos = std::cos(25 * std::numbers::pi / 180),
             kAgreeingCos = std::cos(10 * std::numbers::pi / 180);
// What a child's normal counts for in its parent's besides its samples' weights: next to nothing, but a node
// no camera sees still gets the mean of its children's (geometric) normals.
constexpr double kUnseenNormalWeight = 1e-6;
// The colour of a node when no camera sees any part of the octree.
constexpr std::array<uint8_t, 4> kUnseenColour = {128, 128, 128, 255};
// Work units: fixed sizes, so that the split (and with it every floating-point sum) never depends on the
// number of threads.
constexpr size_t kVoxelChunk = size_t{1} << 14;
constexpr size_t kNodeChunk = size_t{1} << 12;

// Rounding half away from zero, as std::lround, without its library call (these run per sample). Both clamp
// first, so that any input (NaN aside, which gives 0) converts safely.
int32_t RoundClamped(double v, double limit) {
  v = std::clamp(v, -limit, limit);
  return v >= 0 ? static_cast<int32_t>(v + 0.5) : -static_cast<int32_t>(0.5 - v);
}
uint8_t RoundByte(double v) { return static_cast<uint8_t>(RoundClamped(std::max(v, 0.0), 255.0)); }
int16_t RoundUnit(double v) { return static_cast<int16_t>(RoundClamped(v * 32767.0, 32767.0)); }

// A quantized normal of (0, 0, 0): unknown (std::array's == calls memcmp, costly per sample).
bool IsZero(const std::array<int16_t, 3>& v) { return (v[0] | v[1] | v[2]) == 0; }

std::array<int16_t, 3> QuantizeUnit(const Vec3& v) {
  const Vec3 n = Normalized(v);
  return {RoundUnit(n[0]), RoundUnit(n[1]), RoundUnit(n[2])};
}

// δ(ρ) / δ(0), with the default kernel's (a = 2, c = 1) closed form spared two pow calls per sample.
double RelativeKernel(const Kernel& kernel, double rho) {
  if (kernel.a == 2.0 && kernel.c == 1.0) return kernel.b / (rho * rho + kernel.b);
  return kernel.Relative(rho);
}

// One pixel of a reference camera as the sample pass reads it: one 16-byte load per (voxel, camera) pair.
struct PixelData {
  float depth = kEmpty;             // the unsmoothed splat (visibility); +infinity: no voxel
  std::array<uint8_t, 4> rgba{};    // the reference image
  uint16_t k = 0;                   // significance k * 65535, at least 1 where depth is finite
  std::array<int16_t, 3> normal{};  // world unit normal * 1 / (2 + |g|) * 65534; 0: unknown
};
static_assert(sizeof(PixelData) == 16);
constexpr double kSignificanceScale = 65535.0;
constexpr double kNormalScale = 65534.0;  // the weighted normal is at most 1/2 long

// One reference camera prepared for the sample pass.
struct CameraView {
  CameraModel model;
  std::vector<PixelData> pixels;
};

// The sample spacing of a map: the voxel side, or the pixel side at the map's mean depth when a pixel is
// wider.
double MapStep(std::span<const float> depth, const CameraModel& model, double voxel_side) {
  double sum = 0;
  uint64_t count = 0;
  for (float d : depth) {
    if (d != kEmpty) {
      sum += d;
      ++count;
    }
  }
  const double mean = count > 0 ? sum / static_cast<double>(count) : 1.0;
  return std::max(voxel_side, model.PixelSize(mean));
}

// SmoothDepthMapAdaptively on a map with a one-pixel empty border (row stride w + 2), so that the 3x3 loop
// needs no bounds checks. The result ends in src; dst is scratch.
void SmoothPadded(std::vector<float>& src, std::vector<float>& dst, uint32_t w, uint32_t h, double step,
                  int iterations) {
  const size_t pw = size_t{w} + 2;
  dst.assign(src.size(), kEmpty);
  const float inv_edge = static_cast<float>(1.0 / (kEdgeSpacings * step));
  const float inv_diag = static_cast<float>(1.0 / (kEdgeSpacings * step * std::sqrt(2.0)));
  const ptrdiff_t stride = static_cast<ptrdiff_t>(pw);
  const ptrdiff_t lines[4] = {1, stride, stride + 1, stride - 1};  // q = d + offset, q' = d - offset
  const float spatial[4] = {2, 2, 1, 1};
  const float scale[4] = {inv_edge, inv_edge, inv_diag, inv_diag};
  for (int it = 0; it < iterations; ++it) {
    for (uint32_t y = 0; y < h; ++y) {
      const float* row = &src[(y + 1) * pw + 1];
      float* out = &dst[(y + 1) * pw + 1];
      for (uint32_t x = 0; x < w; ++x) {
        const float* centre = row + x;
        const float c = *centre;
        if (!std::isfinite(c)) {
          out[x] = c;
          continue;
        }
        float sum = 0, weight = 4;
        for (int n = 0; n < 4; ++n) {
          const float plus = centre[lines[n]] - c, minus = centre[-lines[n]] - c;
          const float t = std::max(std::abs(plus), std::abs(minus)) * scale[n];
          if (!(t < 1.0f)) continue;  // a discontinuity, or an empty (infinite) pixel on the line
          const float u = 1.0f - t * t;
          const float wn = spatial[n] * u * u;
          sum += wn * (plus + minus);
          weight += 2 * wn;
        }
        out[x] = c + sum / weight;
      }
    }
    src.swap(dst);
  }
}

// Per-thread buffers of PrepareCamera, reused from camera to camera.
struct CameraScratch {
  std::vector<float> raw, smooth, spare;
};

// Everything the sample pass needs of one camera. Normals and significance come from the smoothed map: the
// surface point of pixel (x, y) is the unprojection of its centre at its smoothed depth; the image-plane
// tangents are central differences of those points (one-sided where a neighbour is empty or across a
// discontinuity), and their cross product is the normal, exact for orthographic and perspective cameras
// alike. g = tan of the angle between that normal and the ray to the camera: for an orthographic camera
// exactly the depth change per pixel over the pixel side.
std::vector<PixelData> PrepareCamera(const CameraModel& model, const RgbaImage& image,
                                     std::span<const Voxel> voxels, const CubeMapping& mapping,
                                     const PreprocessOptions& options, CameraScratch& scratch) {
  const uint32_t w = model.width(), h = model.height();
  std::vector<float>& raw = scratch.raw;
  SplatVoxelCentres(model, voxels, mapping, raw);
  const double step = MapStep(raw, model, mapping.scale);
  const size_t pw = size_t{w} + 2;
  std::vector<float>& smooth = scratch.smooth;
  smooth.assign(pw * (h + 2), kEmpty);
  for (uint32_t y = 0; y < h; ++y) std::copy_n(&raw[size_t{y} * w], w, &smooth[(y + 1) * pw + 1]);
  SmoothPadded(smooth, scratch.spare, w, h, step, options.smoothing_iterations);

  std::vector<PixelData> out(raw.size());
  const double edge = kEdgeSpacings * step;
  auto point = [&](uint32_t x, uint32_t y, float d) { return model.Unproject({x + 0.5, y + 0.5, d}); };
  for (uint32_t y = 0; y < h; ++y) {
    const float* row = &smooth[(y + 1) * pw + 1];
    for (uint32_t x = 0; x < w; ++x) {
      const size_t i = size_t{y} * w + x;
      PixelData& px = out[i];
      px.depth = raw[i];
      std::copy_n(&image.rgba[4 * i], 4, px.rgba.begin());
      const float c = row[x];
      if (px.depth == kEmpty || !std::isfinite(c)) continue;
      px.k = static_cast<uint16_t>(RoundClamped(kMinSignificance * kSignificanceScale, kSignificanceScale));
      auto continuous = [&](float q) {
        return std::abs(static_cast<double>(q) - c) <= edge;
      };  // false for inf
      const float* at = row + x;
      const ptrdiff_t stride = static_cast<ptrdiff_t>(pw);
      const float xm = at[-1], xp = at[1], ym = at[-stride], yp = at[stride];
      const bool has_xm = continuous(xm), has_xp = continuous(xp), has_ym = continuous(ym),
                 has_yp = continuous(yp);
      if (!(has_xm || has_xp) || !(has_ym || has_yp)) continue;  // orientation unknown along one axis
      const Vec3 p = point(x, y, c);
      const Vec3 px1 = has_xp ? point(x + 1, y, xp) : p, mx1 = has_xm ? point(x - 1, y, xm) : p;
      const Vec3 py1 = has_yp ? point(x, y + 1, yp) : p, my1 = has_ym ? point(x, y - 1, ym) : p;
      // Image x runs along the camera's right and image y down, so ty x tx points back towards the camera.
      const Vec3 n = Normalized(Cross(Sub(py1, my1), Sub(px1, mx1)));
      const double cos_theta = Dot(n, model.DirectionToCamera(p));
      if (!(cos_theta > 1e-6)) continue;
      const double cos2 = std::min(cos_theta * cos_theta, 1.0);
      const double g = std::sqrt((1 - cos2) / cos2);
      const double weight = kNormalScale / (2.0 + g);
      px.k = static_cast<uint16_t>(
          RoundClamped(std::max(cos2, kMinSignificance) * kSignificanceScale, kSignificanceScale));
      for (int a = 0; a < 3; ++a) px.normal[a] = static_cast<int16_t>(RoundClamped(n[a] * weight, 32767.0));
    }
  }
  return out;
}

// The samples of one level. ends[i] is the level-local end of node i's samples (node i's are
// [ends[i - 1], ends[i]), from 0 for the first); ends lives in the model's sample_begin, one entry after the
// node's id. The samples are either one array (flat) or, when built in chunks of `chunk` nodes, chunk j's in
// parts[j].
struct LevelSamples {
  const uint64_t* ends = nullptr;
  const ViewSample* flat = nullptr;
  size_t chunk = 1;
  std::vector<std::vector<ViewSample>> parts;

  uint64_t begin(size_t i) const { return i == 0 ? 0 : ends[i - 1]; }
  std::span<const ViewSample> Of(size_t i) const {
    const size_t count = ends[i] - begin(i);
    // The voxel level is flat (model.samples itself, whose data() is null when no voxel has a sample).
    if (parts.empty())
      return count == 0 ? std::span<const ViewSample>() : std::span<const ViewSample>(flat + begin(i), count);
    const size_t part = i / chunk;
    return std::span<const ViewSample>(parts[part]).subspan(begin(i) - begin(part * chunk), count);
  }
};

// Runs fill(node, out) for every node of a level; fill appends the node's samples to out and writes its
// shade. reserve: samples per node to reserve (address space only: pages are touched as they fill).
template <class Fill>
StatusOr<LevelSamples> CollectSamples(size_t nodes, size_t chunk, size_t reserve, unsigned threads,
                                      uint64_t* ends, const Fill& fill) {
  LevelSamples level;
  level.chunk = chunk;
  level.ends = ends;
  level.parts.resize((nodes + chunk - 1) / chunk);
  OIC_RETURN_IF_ERROR(ParallelFor(level.parts.size(), threads, [&](size_t c, size_t) {
    std::vector<ViewSample>& out = level.parts[c];
    const size_t begin = c * chunk, end = std::min(nodes, begin + chunk);
    out.reserve((end - begin) * reserve);
    for (size_t i = begin; i < end; ++i) {
      const size_t before = out.size();
      fill(i, out);
      ends[i] = out.size() - before;
    }
  }));
  for (size_t i = 1; i < nodes; ++i) ends[i] += ends[i - 1];
  return level;
}

// The pixel a voxel centre falls in and its distance ρ_coord (in sample spacings) from the surface the camera
// saw there, or nullptr outside the image or the depth range.
struct PixelHit {
  const PixelData* pixel = nullptr;
  double rho = 0;
};

PixelHit HitOf(const Vec3& centre, const CameraView& view, const CubeMapping& mapping) {
  const auto p = view.model.Project(centre);
  if (!p || !InDepthRange(view.model.camera(), p->depth)) return {};
  if (!(p->x >= 0 && p->x < view.model.width() && p->y >= 0 && p->y < view.model.height())) return {};
  const PixelData& px =
      view.pixels[static_cast<size_t>(p->y) * view.model.width() + static_cast<size_t>(p->x)];
  const double spacing = std::max(mapping.scale, view.model.PixelSize(p->depth));
  return {&px, std::abs(p->depth - static_cast<double>(px.depth)) / spacing};
}

// Appends to `seen` the cameras that see the voxel at `centre`, in camera order.
void FindViews(const Vec3& centre, std::span<const CameraView> views, const CubeMapping& mapping,
               double max_distance, std::vector<uint16_t>& seen) {
  for (size_t c = 0; c < views.size(); ++c) {
    const PixelHit hit = HitOf(centre, views[c], mapping);
    if (hit.pixel != nullptr && hit.pixel->rgba[3] != 0 && hit.rho <= max_distance) {
      seen.push_back(static_cast<uint16_t>(c));
    }
  }
}

// What the cameras that see a voxel from one side of its geometric plane say about its normal.
struct SideViews {
  Vec3 normal = {0, 0, 0};  // the sum of their pixel normals (each weighted by 1 / (2 + |g|))
  double best_cos = 0;      // the largest cos between the plane's normal and the direction to one of them
  double vote = 0;          // Σ weight * cos over them
};

// The unit normal of a voxel's plane (0 when it has none), to the quantization's 2^-15.
Vec3 PlaneNormal(const SurfaceNormal& geometry) {
  return {geometry.normal[0] / kUnitScale, geometry.normal[1] / kUnitScale, geometry.normal[2] / kUnitScale};
}

// 0 at or below `from`, 1 at or above `to`, linear between.
double Ramp(double x, double from, double to) { return std::clamp((x - from) / (to - from), 0.0, 1.0); }

// Step 3's rule for a voxel with a geometric plane: the plane's normal on the side the exterior probes vote
// for, unless they are unclear and the reference cameras see the other side (far) more; blended towards the
// normal the cameras on that side give, by how frontally one of them sees the plane and how well the two
// normals agree.
Vec3 BlendNormal(const SurfaceNormal& geometry, const Vec3& plane, const SideViews& front,
                 const SideViews& back) {
  const double exterior = geometry.exterior / kUnitScale;
  const bool flip = (exterior < kProbesTie && back.vote > front.vote) ||
                    (exterior < kClearExterior && back.vote > kCamerasOneSided * front.vote);
  const SideViews& side = flip ? back : front;
  const Vec3 g = flip ? Vec3{-plane[0], -plane[1], -plane[2]} : plane;
  const Vec3 v = Normalized(side.normal);
  const double t =
      Ramp(side.best_cos, kGrazingCos, kFrontalCos) * Ramp(Dot(v, g), kDisagreeingCos, kAgreeingCos);
  return {t * v[0] + (1 - t) * g[0], t * v[1] + (1 - t) * g[1], t * v[2] + (1 - t) * g[2]};
}

// The voxel's samples from the cameras FindViews found, written from `out` on, and its shade.
void FillVoxel(const Vec3& centre, const SurfaceNormal& geometry, std::span<const CameraView> views,
               std::span<const uint16_t> seen, const CubeMapping& mapping, const Kernel& kernel,
               ViewSample* out, NodeShade& shade) {
  double weight_sum = 0, colour[4] = {0, 0, 0, 0};
  Vec3 normal = {0, 0, 0};
  SideViews sides[2];  // the cameras on the side the geometric normal points to, and the others
  const Vec3 g = PlaneNormal(geometry);
  for (const uint16_t c : seen) {
    const CameraView& view = views[c];
    const PixelHit hit = HitOf(centre, view, mapping);  // the same computation that found the camera
    const PixelData& px = hit.pixel != nullptr ? *hit.pixel : view.pixels[0];
    const double k = px.k / kSignificanceScale;
    const float weight =
        std::max(static_cast<float>(k * RelativeKernel(kernel, hit.rho)), std::numeric_limits<float>::min());
    const Vec3 direction = view.model.DirectionToCamera(centre);
    *out++ = ViewSample{
        px.rgba, {RoundUnit(direction[0]), RoundUnit(direction[1]), RoundUnit(direction[2])}, c, weight};
    weight_sum += weight;
    for (int a = 0; a < 4; ++a) colour[a] += weight * px.rgba[a];
    for (int a = 0; a < 3; ++a) normal[a] += px.normal[a];
    const double cos = Dot(direction, g);
    SideViews& side = sides[cos >= 0 ? 0 : 1];
    side.vote += weight * std::abs(cos);
    if (!IsZero(px.normal)) {
      for (int a = 0; a < 3; ++a) side.normal[a] += px.normal[a];
      side.best_cos = std::max(side.best_cos, std::abs(cos));
    }
  }
  shade = NodeShade{};
  if (weight_sum > 0) {
    shade.flags = kShadeSeen;
    for (int a = 0; a < 4; ++a) shade.rgba[a] = RoundByte(colour[a] / weight_sum);
  }
  if (Dot(g, g) == 0) {
    shade.normal = QuantizeUnit(normal);
  } else if (geometry.exterior > 0 || sides[0].vote > 0 || sides[1].vote > 0) {
    shade.normal = QuantizeUnit(BlendNormal(geometry, g, sides[0], sides[1]));
  }  // else nothing tells the plane's outer side: the top-down pass turns it towards the parent's normal
}

// The normal of a voxel that nothing orients: its plane's normal (if it has one) turned towards its parent's.
std::array<int16_t, 3> OrientTowards(const SurfaceNormal& geometry, const std::array<int16_t, 3>& parent) {
  const Vec3 g = PlaneNormal(geometry);
  if (Dot(g, g) == 0) return parent;
  const double side = g[0] * parent[0] + g[1] * parent[1] + g[2] * parent[2];
  return QuantizeUnit(side < 0 ? Vec3{-g[0], -g[1], -g[2]} : g);
}

// An inner node: its children's samples merged per camera, its shade blended from theirs.
void FillInner(uint8_t mask, uint64_t first_child, const LevelSamples& children,
               std::span<const NodeShade> child_shade, std::vector<ViewSample>& out, NodeShade& shade) {
  const int count = std::popcount(mask);
  std::span<const ViewSample> lists[8];
  size_t head[8];
  double child_weight[8];
  for (int c = 0; c < count; ++c) {
    lists[c] = children.Of(first_child + c);
    head[c] = 0;
    child_weight[c] = 0;
  }
  double weight_sum = 0, colour_sum[4] = {0, 0, 0, 0};
  for (;;) {
    // Each child's list is sorted by camera: merge on the lowest camera still pending.
    uint32_t camera = UINT32_MAX;
    for (int c = 0; c < count; ++c) {
      if (head[c] < lists[c].size()) camera = std::min<uint32_t>(camera, lists[c][head[c]].camera);
    }
    if (camera == UINT32_MAX) break;
    double weight = 0, colour[4] = {0, 0, 0, 0};
    Vec3 direction = {0, 0, 0};
    for (int c = 0; c < count; ++c) {
      if (head[c] >= lists[c].size() || lists[c][head[c]].camera != camera) continue;
      const ViewSample& s = lists[c][head[c]++];
      weight += s.weight;
      child_weight[c] += s.weight;
      for (int a = 0; a < 4; ++a) colour[a] += s.weight * s.rgba[a];
      for (int a = 0; a < 3; ++a) direction[a] += s.weight * s.direction[a];
    }
    ViewSample merged;
    for (int a = 0; a < 4; ++a) merged.rgba[a] = RoundByte(colour[a] / weight);
    merged.direction = QuantizeUnit(direction);
    merged.camera = static_cast<uint16_t>(camera);
    merged.weight = static_cast<float>(weight);
    out.push_back(merged);
    weight_sum += weight;
    for (int a = 0; a < 4; ++a) colour_sum[a] += colour[a];
  }
  shade = NodeShade{};
  if (weight_sum > 0) {
    shade.flags = kShadeSeen;
    for (int a = 0; a < 4; ++a) shade.rgba[a] = RoundByte(colour_sum[a] / weight_sum);
  }
  Vec3 normal = {0, 0, 0};
  for (int c = 0; c < count; ++c) {
    const NodeShade& s = child_shade[first_child + c];
    const double weight = child_weight[c] + kUnseenNormalWeight;
    for (int a = 0; a < 3; ++a) normal[a] += weight * s.normal[a];
  }
  shade.normal = QuantizeUnit(normal);
}

// The voxels in Bvo::ToVoxels (Morton) order, expanded level by level from the node bytes.
std::vector<Voxel> ExpandVoxels(const Bvo& bvo) {
  std::vector<Voxel> level = {Voxel{}}, next;
  for (int k = 0; k < bvo.depth(); ++k) {
    const std::span<const uint8_t> bytes = bvo.LevelBytes(k);
    next.clear();
    next.reserve(bvo.LevelNodeCount(k + 1));
    for (size_t i = 0; i < bytes.size(); ++i) {
      const Voxel v = level[i];
      for (uint32_t c = 0; c < 8; ++c) {
        if (bytes[i] & (1u << c))
          next.push_back({2 * v.x + (c & 1), 2 * v.y + ((c >> 1) & 1), 2 * v.z + (c >> 2)});
      }
    }
    level.swap(next);
  }
  return level;
}

Status CheckInput(const OctreeImage& object, const PreprocessOptions& options) {
  if (!options.position_kernel.valid()) {
    return InvalidArgument("position kernel (a ", options.position_kernel.a, ", b ",
                           options.position_kernel.b, ", c ", options.position_kernel.c,
                           ") needs finite a, b, c > 0");
  }
  if (!(options.max_position_distance >= 0) || !std::isfinite(options.max_position_distance)) {
    return InvalidArgument("max_position_distance ", options.max_position_distance,
                           " is not a finite value >= 0");
  }
  if (options.smoothing_iterations < 0) {
    return InvalidArgument("smoothing_iterations ", options.smoothing_iterations, " is negative");
  }
  const size_t cameras = object.cameras.size();
  if (cameras != object.images.size()) {
    return InvalidArgument("octree image has ", cameras, " cameras but ", object.images.size(),
                           " reference images; they must be one per camera");
  }
  if (cameras > size_t{UINT16_MAX} + 1) {
    return InvalidArgument(cameras, " reference cameras; samples index at most ", size_t{UINT16_MAX} + 1);
  }
  if (cameras > 0 && object.bvo.voxel_count() > kMaxViewPairs / cameras) {
    return LimitExceeded(object.bvo.voxel_count(), " voxels seen from ", cameras,
                         " cameras is over the limit of ", kMaxViewPairs, " (voxel, camera) pairs");
  }
  for (size_t i = 0; i < cameras; ++i) {
    const Camera& c = object.cameras[i];
    const RgbaImage& image = object.images[i].pixels;
    if (Status s = CheckCamera(c); !s.ok()) return InvalidArgument("camera ", i, ": ", s.message());
    if (image.width != c.width || image.height != c.height ||
        image.rgba.size() != size_t{c.width} * c.height * 4) {
      return InvalidArgument("reference image ", i, " is ", image.width, "x", image.height, " (",
                             image.rgba.size(), " bytes) but its camera is ", c.width, "x", c.height);
    }
  }
  return Status::Ok();
}

}  // namespace

DepthMap SplatVoxelDepth(std::span<const Voxel> voxels, const CubeMapping& mapping, const Camera& camera) {
  DepthMap map{camera.width, camera.height, {}};
  SplatVoxelCentres(CameraModel(camera), voxels, mapping, map.depth);
  return map;
}

// Each pass moves a depth by a weighted mean of the second differences through it, over the four lines of its
// 3x3 neighbourhood (horizontal, vertical, two diagonals): d += Σ s w (d_q + d_q' - 2 d) / (4 + 2 Σ s w),
// with binomial spatial weights s (2 along the axes, 1 on the diagonals; with every w = 1 that is the 1-2-1
// box blur) and an edge-stopping weight w = (1 - t^2)^2 for t < 1, 0 beyond (Tukey's biweight), t the larger
// depth difference from d to q or q' per pixel of distance, in units of kEdgeSpacings * step. Steps of a
// voxel staircase (t = 1/3) keep about 0.8 of their weight; a line that crosses a jump of 3 spacings or more,
// or an empty pixel, gets none. Weighting both sides of a line alike leaves every plane where it is, however
// many lines are cut: a pixel beside a silhouette or a step is smoothed along it but never pulled across or
// towards it. Empty pixels neither change nor contribute.
void SmoothDepthMapAdaptively(DepthMap& map, double step, int iterations) {
  const uint32_t w = map.width, h = map.height;
  if (iterations <= 0 || !(step > 0) || w == 0 || h == 0 || map.depth.size() != size_t{w} * h) return;
  const size_t pw = size_t{w} + 2;
  std::vector<float> src(pw * (h + 2), kEmpty), scratch;
  for (uint32_t y = 0; y < h; ++y) std::copy_n(&map.depth[size_t{y} * w], w, &src[(y + 1) * pw + 1]);
  SmoothPadded(src, scratch, w, h, step, iterations);
  for (uint32_t y = 0; y < h; ++y) std::copy_n(&src[(y + 1) * pw + 1], w, &map.depth[size_t{y} * w]);
}

namespace {

// A geometry-only stream has no cameras to find normals with: six orthographic cameras on the faces of the
// cube, with plain grey images of about one pixel per voxel, stand in for them. Their depth maps give the
// normals (so `lit` shades the shape); the colour is that grey.
OctreeImage WithFaceCameras(const OctreeImage& object) {
  OctreeImage out;
  out.profile = object.profile;
  out.bvo = object.bvo;
  const CubeMapping& map = object.bvo.mapping();
  const uint32_t size = std::clamp<uint32_t>(object.bvo.resolution(), 64, 512);
  out.cameras = Box6Rig(map.origin, map.scale * object.bvo.resolution(), size);
  for (size_t i = 0; i < out.cameras.size(); ++i) {
    ReferenceImage image;
    image.pixels = RgbaImage(size, size);
    for (size_t k = 0; k < image.pixels.rgba.size(); k += 4) {
      image.pixels.rgba[k] = image.pixels.rgba[k + 1] = image.pixels.rgba[k + 2] = 200;
      image.pixels.rgba[k + 3] = 255;
    }
    out.images.push_back(std::move(image));
  }
  return out;
}

}  // namespace

uint64_t EstimatePreprocessBytes(const OctreeImage& object, unsigned threads) {
  const Bvo& bvo = object.bvo;
  if (bvo.empty()) return 0;
  const uint64_t voxels = bvo.voxel_count(), inner = bvo.node_count();
  uint64_t cameras = object.cameras.size(), pixels = 0, largest = 0;
  for (const Camera& c : object.cameras) {
    pixels += uint64_t{c.width} * c.height;
    largest = std::max(largest, uint64_t{c.width} * c.height);
  }
  if (cameras == 0) {  // WithFaceCameras
    const uint64_t side = std::clamp<uint32_t>(bvo.resolution(), 64, 512);
    cameras = 6;
    largest = side * side;
    pixels = 6 * largest;
  }
  const uint64_t seen = std::max<uint64_t>(1, cameras / 2);
  const uint64_t samples = voxels * seen + voxels * seen / 3;
  const uint64_t workers = std::min<uint64_t>(std::max(threads, 1u), cameras);
  return 20 * (inner + voxels) + 9 * inner + 20 * voxels + 18 * samples + 16 * pixels +
         12 * largest * workers;
}

namespace {

// The model's octree: level ranges, child masks, first children; shade and sample_begin sized, empty.
RenderModel ModelTopology(const Bvo& bvo, const std::vector<Camera>& cameras) {
  const int depth = bvo.depth();
  RenderModel model;
  model.resolution = bvo.resolution();
  model.depth = depth;
  model.mapping = bvo.mapping();
  model.cameras = cameras;
  model.level_begin.assign(static_cast<size_t>(depth) + 2, 0);
  if (bvo.empty()) {
    model.sample_begin.assign(1, 0);
    return model;
  }
  for (int k = 0; k <= depth; ++k) model.level_begin[k + 1] = model.level_begin[k] + bvo.LevelNodeCount(k);
  const uint64_t nodes = model.level_begin.back();
  const uint64_t inner = model.level_begin[static_cast<size_t>(depth)];
  model.child_mask.assign(bvo.nodes().begin(), bvo.nodes().end());
  model.first_child.resize(inner);
  for (int k = 0; k < depth; ++k) {
    uint64_t next = model.level_begin[k + 1];
    for (uint64_t id = model.level_begin[k]; id < model.level_begin[k + 1]; ++id) {
      model.first_child[id] = next;
      next += static_cast<uint64_t>(std::popcount(model.child_mask[id]));
    }
  }
  model.shade.resize(nodes);
  model.sample_begin.assign(nodes + 1, 0);
  return model;
}

// Steps 1 and 3 per camera: the visibility splat, its smoothed copy, normals and significance per pixel.
StatusOr<std::vector<CameraView>> PrepareCameras(const OctreeImage& object, std::span<const Voxel> voxels,
                                                 const PreprocessOptions& options) {
  const size_t camera_count = object.cameras.size();
  std::vector<CameraView> views;
  views.reserve(camera_count);
  for (const Camera& camera : object.cameras) views.push_back(CameraView{CameraModel(camera), {}});
  std::vector<CameraScratch> scratch(ParallelWorkers(camera_count, options.threads));
  OIC_RETURN_IF_ERROR(ParallelFor(camera_count, options.threads, [&](size_t c, size_t worker) {
    views[c].pixels = PrepareCamera(views[c].model, object.images[c].pixels, voxels, object.bvo.mapping(),
                                    options, scratch[worker]);
  }));
  return views;
}

// Step 2 and the voxels' shade, straight into the model: a pass finding the cameras that see each voxel
// (which sizes the voxels' sample lists), then one writing the samples. The voxels' samples come last in the
// model; they are moved there once the inner levels' are known, within capacity reserved now for an upper
// bound of those (a node has at most one sample per camera, and no more than its children together).
Status FillVoxelSamples(const Bvo& bvo, std::span<const Voxel> voxels,
                        std::span<const SurfaceNormal> geometry, std::span<const CameraView> views,
                        const PreprocessOptions& options, size_t reserve, RenderModel& model) {
  const CubeMapping& mapping = bvo.mapping();
  const int depth = bvo.depth();
  const uint64_t voxel_begin = model.level_begin[static_cast<size_t>(depth)];
  uint64_t* const voxel_ends = &model.sample_begin[voxel_begin + 1];
  const size_t voxel_chunks = (voxels.size() + kVoxelChunk - 1) / kVoxelChunk;
  std::vector<std::vector<uint16_t>> seen(voxel_chunks);
  OIC_RETURN_IF_ERROR(ParallelFor(voxel_chunks, options.threads, [&](size_t chunk, size_t) {
    const size_t begin = chunk * kVoxelChunk, end = std::min(voxels.size(), begin + kVoxelChunk);
    seen[chunk].reserve((end - begin) * reserve);
    for (size_t i = begin; i < end; ++i) {
      const size_t before = seen[chunk].size();
      FindViews(mapping.VoxelCentre(voxels[i]), views, mapping, options.max_position_distance, seen[chunk]);
      voxel_ends[i] = seen[chunk].size() - before;
    }
  }));
  for (size_t i = 1; i < voxels.size(); ++i) voxel_ends[i] += voxel_ends[i - 1];
  const uint64_t voxel_samples = voxel_ends[voxels.size() - 1];
  uint64_t inner_bound = 0;
  for (uint64_t k = static_cast<uint64_t>(depth), bound = voxel_samples; k-- > 0;) {
    bound = std::min<uint64_t>(bound, bvo.LevelNodeCount(static_cast<int>(k)) * views.size());
    inner_bound += bound;
  }
  model.samples.reserve(voxel_samples + inner_bound);
  model.samples.resize(voxel_samples);
  NodeShade* const voxel_shade = &model.shade[voxel_begin];
  return ParallelFor(voxel_chunks, options.threads, [&](size_t chunk, size_t) {
    const size_t begin = chunk * kVoxelChunk, end = std::min(voxels.size(), begin + kVoxelChunk);
    const uint16_t* cameras = seen[chunk].data();
    for (size_t i = begin; i < end; ++i) {
      const uint64_t first = i == 0 ? 0 : voxel_ends[i - 1], count = voxel_ends[i] - first;
      FillVoxel(mapping.VoxelCentre(voxels[i]), geometry[i], views, {cameras, count}, mapping,
                options.position_kernel, model.samples.data() + first, voxel_shade[i]);
      cameras += count;
    }
    std::vector<uint16_t>().swap(seen[chunk]);
  });
}

// Voxel views (docs/bitstream.md §5): a voxel has one colour, its own, whichever camera looks; every sample
// and the shade take the colour the decoder gives it (decoder/voxel_colours.h), so a rendered voxel shows
// exactly the decoded colour. Visibility, weights and normals stay the cameras'.
Status ApplyVoxelViewColours(const OctreeImage& object, std::span<const Voxel> voxels, RenderModel& model) {
  const Bvo& bvo = object.bvo;
  OIC_ASSIGN_OR_RETURN(const std::vector<int32_t> owners,
                       ChooseVoxelImages(object, bvo.depth(), voxels, bvo.mapping()));
  const std::vector<uint8_t> rgba = ColourVoxels(object, bvo.depth(), voxels, bvo.mapping(), owners);
  const uint64_t voxel_begin = model.level_begin[static_cast<size_t>(bvo.depth())];
  for (size_t i = 0; i < voxels.size(); ++i) {
    const std::array<uint8_t, 4> colour = {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]};
    NodeShade& shade = model.shade[voxel_begin + i];
    shade.rgba = colour;
    shade.flags |= kShadeSeen;
    // The voxels' sample_begin is still level-local here (PlaceInnerSamples makes it global).
    const uint64_t first = i == 0 ? 0 : model.sample_begin[voxel_begin + i],
                   end = model.sample_begin[voxel_begin + i + 1];
    for (uint64_t s = first; s < end; ++s) model.samples[s].rgba = colour;
  }
  return Status::Ok();
}

// Step 4, bottom up: the inner levels' samples (level k's in levels[k]) and shade, from their children's.
// levels[depth] is the voxels' (in the model already).
StatusOr<std::vector<LevelSamples>> MergeInnerLevels(RenderModel& model, size_t reserve, unsigned threads) {
  const int depth = model.depth;
  std::vector<LevelSamples> levels(static_cast<size_t>(depth) + 1);
  levels[static_cast<size_t>(depth)].ends = &model.sample_begin[model.level_begin[depth] + 1];
  levels[static_cast<size_t>(depth)].flat = model.samples.data();
  for (int k = depth - 1; k >= 0; --k) {
    const uint64_t begin = model.level_begin[k], child_begin = model.level_begin[k + 1];
    const LevelSamples& children = levels[static_cast<size_t>(k) + 1];
    const std::span<const NodeShade> child_shade(&model.shade[child_begin],
                                                 model.level_begin[k + 2] - child_begin);
    OIC_ASSIGN_OR_RETURN(
        levels[static_cast<size_t>(k)],
        CollectSamples(child_begin - begin, kNodeChunk, reserve, threads, &model.sample_begin[begin + 1],
                       [&](size_t i, std::vector<ViewSample>& out) {
                         const uint64_t id = begin + i;
                         FillInner(model.child_mask[id], model.first_child[id] - child_begin, children,
                                   child_shade, out, model.shade[id]);
                       }));
  }
  return levels;
}

// Top down: a node no camera saw takes the colour of its nearest seen ancestor, and any node without a normal
// takes its nearest ancestor's (a voxel with a plane nothing orients: that plane's normal turned towards it).
void InheritFromAncestors(std::span<const SurfaceNormal> geometry, RenderModel& model) {
  const uint64_t inner = model.level_begin[static_cast<size_t>(model.depth)], voxel_begin = inner;
  NodeShade& root = model.shade[0];
  if (!(root.flags & kShadeSeen)) root.rgba = kUnseenColour;
  for (uint64_t id = 0; id < inner; ++id) {
    const NodeShade& parent = model.shade[id];
    const uint64_t first = model.first_child[id],
                   count = static_cast<uint64_t>(std::popcount(model.child_mask[id]));
    for (uint64_t c = first; c < first + count; ++c) {
      NodeShade& child = model.shade[c];
      if (!(child.flags & kShadeSeen)) child.rgba = parent.rgba;
      if (!IsZero(child.normal)) continue;
      child.normal =
          c >= voxel_begin ? OrientTowards(geometry[c - voxel_begin], parent.normal) : parent.normal;
    }
  }
}

// The inner levels' samples in front of the voxels' (no reallocation: within the capacity reserved), and
// sample_begin from level-local to global offsets.
void PlaceInnerSamples(std::vector<LevelSamples>& levels, RenderModel& model) {
  const int depth = model.depth;
  uint64_t inner_samples = 0;
  for (int k = 0; k < depth; ++k) inner_samples += model.sample_begin[model.level_begin[k + 1]];
  model.samples.insert(model.samples.begin(), inner_samples, ViewSample{});
  uint64_t offset = 0;
  for (int k = 0; k <= depth; ++k) {
    for (uint64_t id = model.level_begin[k] + 1; id <= model.level_begin[k + 1]; ++id) {
      model.sample_begin[id] += offset;
    }
    for (std::vector<ViewSample>& part : levels[static_cast<size_t>(k)].parts) {
      std::copy(part.begin(), part.end(), model.samples.begin() + static_cast<ptrdiff_t>(offset));
      offset += part.size();
      std::vector<ViewSample>().swap(part);
    }
  }
}

}  // namespace

StatusOr<RenderModel> PreprocessOctreeImage(const OctreeImage& object, const PreprocessOptions& options) {
  if (object.cameras.empty() && object.images.empty() && !object.bvo.empty()) {
    return PreprocessOctreeImage(WithFaceCameras(object), options);
  }
  OIC_RETURN_IF_ERROR(CheckInput(object, options));
  const Bvo& bvo = object.bvo;
  RenderModel model = ModelTopology(bvo, object.cameras);
  if (bvo.empty()) return model;
  const std::vector<Voxel> voxels = ExpandVoxels(bvo);
  OIC_ASSIGN_OR_RETURN(const std::vector<SurfaceNormal> geometry,
                       GeometricNormals(voxels, bvo.mapping(), bvo.resolution(), options.threads));
  const size_t reserve = std::min<size_t>(object.cameras.size(), 8);  // samples per node, to start with
  {
    OIC_ASSIGN_OR_RETURN(const std::vector<CameraView> views, PrepareCameras(object, voxels, options));
    OIC_RETURN_IF_ERROR(FillVoxelSamples(bvo, voxels, geometry, views, options, reserve, model));
  }
  if (object.voxel_views) OIC_RETURN_IF_ERROR(ApplyVoxelViewColours(object, voxels, model));
  OIC_ASSIGN_OR_RETURN(std::vector<LevelSamples> levels, MergeInnerLevels(model, reserve, options.threads));
  InheritFromAncestors(geometry, model);
  PlaceInnerSamples(levels, model);
  return model;
}

}  // namespace oic
