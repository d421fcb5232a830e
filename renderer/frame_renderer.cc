#include "renderer/frame_renderer.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <thread>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "decoder/bvo.h"

namespace oic {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr int kDirectionTableSize = 4096;  // δ_dir over cos(angle) in [-1, 1]: 4097 entries, 16 KiB

// Four pixels of a row at once (GCC/Clang vector extensions: SSE2 on x86-64, NEON on Arm): a splat's rows are
// a few pixels wide; in lanes, a frame of the 10^6-voxel bunny at 1024^2 runs 13 % fewer instructions
// (callgrind).
constexpr int kLanes = 4;
using Lanes = float __attribute__((vector_size(16)));
using Mask = int32_t __attribute__((vector_size(16)));  // a comparison's result: -1 (true) or 0 per lane
static_assert(sizeof(Lanes) == kLanes * sizeof(float) && sizeof(Mask) == sizeof(Lanes));

inline Lanes LoadLanes(const float* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline Mask LoadLanes(const int32_t* p) {
  Mask v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void StoreLanes(float* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
inline void StoreLanes(int32_t* p, Mask v) { std::memcpy(p, &v, sizeof v); }
// Lane by lane m ? a : b.
inline Lanes Select(Mask m, Lanes a, Lanes b) {
  return reinterpret_cast<Lanes>((m & reinterpret_cast<Mask>(a)) | (~m & reinterpret_cast<Mask>(b)));
}
// Lane by lane m ? 0 : x.
inline Lanes Cleared(Lanes x, Mask m) { return reinterpret_cast<Lanes>(reinterpret_cast<Mask>(x) & ~m); }
inline Lanes AbsLanes(Lanes x) { return reinterpret_cast<Lanes>(reinterpret_cast<Mask>(x) & 0x7FFFFFFF); }
#if defined(__SSE2__)
inline bool AllLanes(Mask m) { return _mm_movemask_ps(reinterpret_cast<__m128>(m)) == 0xF; }
#else
inline bool AllLanes(Mask m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
#endif

// Opaque modes, per pixel: the nearest surface's weighted sums (w * colour, w * normal when lit), weight and
// depth, and `core`: some splat covered the pixel with its node's projected box itself, not only with the
// widening that blends zoomed-in neighbours; only such pixels are drawn, so the widening never grows the
// silhouette. One plane per quantity, rows `stride` apart: the width plus kLanes - 1 pixels of padding, so
// that four lanes starting at a row's last pixel stay in the row (lanes past a footprint write back what they
// read).
struct SurfacePlanes {
  size_t stride = 0;
  float *r = nullptr, *g = nullptr, *b = nullptr, *w = nullptr, *z = nullptr;
  int32_t* core = nullptr;                            // -1 or 0
  float *nx = nullptr, *ny = nullptr, *nz = nullptr;  // lit frames only
};
// The pixels a band's splats wrote, [x0, x1] x [y0, y1]: only they need resolving and cleaning after the
// frame (the rest is clean, and becomes background), which keeps a frame's passes over memory to the object.
// (Per-row spans resolve fewer pixels, but keeping them cost 1 % more of a frame's instructions than that
// saved.)
struct WrittenBox {
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max(), x1 = -1, y1 = -1;
};
// Transparent mode: the composite of the layers in front of which the current one lies (premultiplied), and
// the current layer's weighted sums.
struct LayerPixel {
  float cr = 0, cg = 0, cb = 0, ca = 0;
  float r = 0, g = 0, b = 0, a = 0, w = 0, z = kInfinity;
};

// Set bits of a byte (std::popcount compiles to a library call on the baseline x86-64 target).
constexpr std::array<uint8_t, 256> kBitCount = [] {
  std::array<uint8_t, 256> table{};
  for (int i = 0; i < 256; ++i) table[i] = static_cast<uint8_t>(std::popcount(static_cast<unsigned>(i)));
  return table;
}();

// floor and ceil to int for |x| < 2^31 (std::floor is a library call on the baseline x86-64 target).
template <typename T>
inline int Floor(T x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<T>(i) ? 1 : 0);
}
template <typename T>
inline int Ceil(T x) {
  const int i = static_cast<int>(x);
  return i + (x > static_cast<T>(i) ? 1 : 0);
}

// The child visiting orders (decoder/bvo.h): key far_mask (+ 8 for back to front), entry i the i-th child to
// visit; and, per key and child mask, the mask of the positions i whose child is occupied, so that a loop
// over its set bits visits exactly the occupied children in order (no branch per absent child).
constexpr std::array<std::array<uint8_t, 8>, 16> kChildOrder = [] {
  std::array<std::array<uint8_t, 8>, 16> table{};
  for (int key = 0; key < 16; ++key)
    table[key] = key < 8 ? FrontToBackChildOrder(key) : BackToFrontChildOrder(key - 8);
  return table;
}();
constexpr int ChildAt(int key, int i) { return kChildOrder[key][i]; }
constexpr std::array<std::array<uint8_t, 256>, 16> kOccupiedPositions = [] {
  std::array<std::array<uint8_t, 256>, 16> table{};
  for (int key = 0; key < 16; ++key) {
    for (int mask = 0; mask < 256; ++mask) {
      int positions = 0;
      for (int i = 0; i < 8; ++i) {
        if (mask & (1 << ChildAt(key, i))) positions |= 1 << i;
      }
      table[key][mask] = static_cast<uint8_t>(positions);
    }
  }
  return table;
}();

struct Colour {
  float r, g, b, a;
};

Vec3 UnitFromInt16(const std::array<int16_t, 3>& v) {
  constexpr double kScale = 1.0 / 32767.0;
  return {v[0] * kScale, v[1] * kScale, v[2] * kScale};
}

// The footprint: pixel ranges and tent weights of a splat (see the header).
// A splat's size and weights (FootprintShape), then where it lands (PlaceFootprint). Sizes are in pixels.
struct Footprint {
  float rx, ry;          // half-extents of the drawn square, widening included
  float ex, ey;          // max(r, 0.5): under a pixel, the pixel holding the centre is drawn
  float inv_rx, inv_ry;  // tent slopes: 1 / (r + 0.5)
  float core_x, core_y;  // the node's projected box (at least half a pixel)
  int i0, i1, j0, j1;    // pixels drawn, clipped to the band
  float fpx, fpy;        // centre - 0.5: pixel i's centre lies |i - fpx| away
};

// In float: the per-splat arithmetic is a good part of a frame's time, and pixel coordinates need no more.
inline Footprint FootprintShape(float hx, float hy, float side) {
  Footprint f;
  // Zoomed in past 2 pixels a node: reach at least a node side from the centre, to the neighbours' centres,
  // so that neighbours overlap and the tents blend them (no more: the pixels drawn grow with its square).
  f.rx = side > 2 ? std::max(hx, side) : hx;
  f.ry = side > 2 ? std::max(hy, side) : hy;
  f.ex = std::max(f.rx, 0.5f);
  f.ey = std::max(f.ry, 0.5f);
  // 1 / (rx + 0.5) and 1 / (ry + 0.5) with one division.
  const float tx = f.rx + 0.5f, ty = f.ry + 0.5f;
  const float inv = 1.0f / (tx * ty);
  f.inv_rx = inv * ty;
  f.inv_ry = inv * tx;
  f.core_x = std::max(hx, 0.5f);
  f.core_y = std::max(hy, 0.5f);
  return f;
}

// Everything a frame's bands share: the camera as an affine map from voxel coordinates, per-frame tables.
struct FrameSetup {
  const RenderModel& model;
  const RenderOptions& options;
  CameraModel camera;
  bool orthographic;
  double fx, fy, half_width, half_height, near_plane, far_plane;
  // Camera coordinates (right, up, depth) of the voxel-coordinate point v: t[k] + Σ_a m[k][a] v_a.
  double t[3], m[3][3];
  double half_extent[3];  // half the extent along right, up, depth of a one-voxel cube, world units
  double half_diagonal;   // of a one-voxel cube, world units
  double voxel_side;      // world units
  Vec3 eye_voxel;         // the eye in voxel coordinates (perspective)
  Vec3 to_eye;            // orthographic: unit direction towards the viewer
  int far_mask_orthographic;
  Kernel direction_kernel;
  std::vector<float> direction_table;  // δ_dir(acos(cos)) relative to δ_dir(0), by cos
  std::vector<Vec3> light_vectors;     // directional: unit vector towards the light
  static constexpr int kSpecularTableSize = 4096;
  std::vector<double> specular_table;  // (i / size)^shininess, lit frames only
  // For the voxels (BandRenderer::ProjectLeaves), in float: the camera offsets from their parent's centre (by
  // axis, then child), the projection, a voxel's half-extents and side in pixels (over depth under
  // perspective), its depth tolerance, and its footprint's shape in an orthographic frame.
  std::array<std::array<float, 8>, 3> leaf_offsets{};
  float half_width_f, half_height_f, fx_f, fy_f, near_plane_f, far_plane_f, leaf_half_x, leaf_half_y,
      leaf_side, leaf_eps;
  Footprint leaf_shape_orthographic;
  double leaf_side_px;  // a voxel's side in pixels (over depth under perspective)
  double lod_widening;  // the widest widening of a node drawn whole (under lod_pixels)
  // For the nodes just above the voxels (BandRenderer::VisitLeafParents), in float: half_extent, the radius
  // of such a node, its projected half-extents when orthographic, lod_pixels and lod_widening.
  float half_extent_f[3], leaf_parent_radius_f, leaf_parent_ex_f, leaf_parent_ey_f, lod_pixels_f,
      lod_widening_f;

  FrameSetup(const RenderModel& m_, const RenderOptions& o)
      : model(m_), options(o), camera(o.camera), orthographic(o.camera.orthographic) {
    fx = camera.scale_x();
    fy = camera.scale_y();
    half_width = camera.half_width();
    half_height = camera.half_height();
    near_plane = o.camera.near_plane;
    far_plane = o.camera.far_plane;
    const CubeMapping& map = model.mapping;
    voxel_side = map.scale;
    const Vec3 pos = camera.position();
    for (int k = 0; k < 3; ++k) {
      const Vec3& axis = camera.axis(k);
      const double sign = k == 2 ? -1.0 : 1.0;  // depth = -z
      double offset = 0;
      for (int a = 0; a < 3; ++a) {
        m[k][a] = sign * axis[a] * map.scale;
        offset += sign * axis[a] * (map.origin[a] - pos[a]);
      }
      t[k] = offset;
      half_extent[k] = 0.5 * map.scale * (std::abs(axis[0]) + std::abs(axis[1]) + std::abs(axis[2]));
    }
    half_diagonal = 0.5 * std::sqrt(3.0) * map.scale;
    for (int a = 0; a < 3; ++a) eye_voxel[a] = (pos[a] - map.origin[a]) / map.scale;
    to_eye = camera.axis(2);
    const Vec3 forward = camera.forward();
    far_mask_orthographic = FarChildMask(forward[0], forward[1], forward[2]);
    direction_kernel =
        o.direction_kernel.a == 0 ? DefaultDirectionKernel(model.cameras.size()) : o.direction_kernel;
    if (o.mode.view_dependent) {
      direction_table.resize(kDirectionTableSize + 1);
      for (int i = 0; i <= kDirectionTableSize; ++i) {
        const double cosine = std::clamp(2.0 * i / kDirectionTableSize - 1.0, -1.0, 1.0);
        direction_table[i] = static_cast<float>(direction_kernel.Relative(std::acos(cosine)));
      }
    }
    for (const Light& light : o.lights)
      light_vectors.push_back(light.point ? light.vector : Normalized(light.vector));
    if (o.mode.lit && o.material.shininess <= 256) {
      specular_table.resize(kSpecularTableSize + 1);
      for (int i = 0; i <= kSpecularTableSize; ++i) {
        specular_table[i] = std::pow(static_cast<double>(i) / kSpecularTableSize, o.material.shininess);
      }
    }
    for (int c = 0; c < 8; ++c) {
      // A voxel's centre lies half a voxel from its parent's on each axis.
      const Vec3 v{(c & 1) ? 0.5 : -0.5, (c & 2) ? 0.5 : -0.5, (c & 4) ? 0.5 : -0.5};
      for (int k = 0; k < 3; ++k)
        leaf_offsets[k][c] = static_cast<float>(m[k][0] * v[0] + m[k][1] * v[1] + m[k][2] * v[2]);
    }
    half_width_f = static_cast<float>(half_width);
    half_height_f = static_cast<float>(half_height);
    fx_f = static_cast<float>(fx);
    fy_f = static_cast<float>(fy);
    near_plane_f = static_cast<float>(near_plane);
    far_plane_f = static_cast<float>(far_plane);
    leaf_half_x = static_cast<float>(half_extent[0] * fx);
    leaf_half_y = static_cast<float>(half_extent[1] * fy);
    leaf_side = static_cast<float>(voxel_side * std::max(fx, fy));
    leaf_eps = static_cast<float>(o.depth_tolerance * voxel_side);
    leaf_shape_orthographic = FootprintShape(leaf_half_x, leaf_half_y, leaf_side);
    leaf_side_px = voxel_side * std::max(fx, fy);
    lod_widening = o.lod_pixels > 2 ? 0.5 * o.lod_pixels : 0.0;
    for (int k = 0; k < 3; ++k) half_extent_f[k] = static_cast<float>(half_extent[k]);
    leaf_parent_radius_f = static_cast<float>(2 * half_diagonal);
    leaf_parent_ex_f = static_cast<float>(half_extent[0] * 2 * fx);
    leaf_parent_ey_f = static_cast<float>(half_extent[1] * 2 * fy);
    lod_pixels_f = static_cast<float>(std::min(o.lod_pixels, 1e30));
    lod_widening_f = static_cast<float>(std::min(lod_widening, 1e30));
  }

  Vec3 CameraCoordinates(double vx, double vy, double vz) const {
    return {t[0] + m[0][0] * vx + m[0][1] * vy + m[0][2] * vz,
            t[1] + m[1][0] * vx + m[1][1] * vy + m[1][2] * vz,
            t[2] + m[2][0] * vx + m[2][1] * vy + m[2][2] * vz};
  }
  Vec3 World(double vx, double vy, double vz) const {
    const CubeMapping& map = model.mapping;
    return {map.origin[0] + vx * map.scale, map.origin[1] + vy * map.scale, map.origin[2] + vz * map.scale};
  }

  // x^shininess for x in (0, 1]: from a table with linear interpolation (std::pow was a third of a lit
  // frame), or std::pow for a shininess too high for the table's spacing (error under 1e-3 up to 256).
  double SpecularPower(double x) const {
    if (specular_table.empty()) return std::pow(x, options.material.shininess);
    const double at = std::min(x, 1.0) * kSpecularTableSize;
    const int i = std::min(static_cast<int>(at), kSpecularTableSize - 1);
    const double f = at - i;
    return specular_table[i] + f * (specular_table[i + 1] - specular_table[i]);
  }

  // Phong: ambient + Σ lights (diffuse + specular); n and v unit vectors (v towards the eye).
  Colour Shade(const Colour& albedo, const Vec3& n, const Vec3& position, const Vec3& v) const {
    const Material& mat = options.material;
    double r = mat.ambient * albedo.r, g = mat.ambient * albedo.g, b = mat.ambient * albedo.b;
    for (size_t i = 0; i < light_vectors.size(); ++i) {
      const Light& light = options.lights[i];
      const Vec3 l = light.point ? Normalized(Sub(light_vectors[i], position)) : light_vectors[i];
      const double n_dot_l = Dot(n, l);
      if (n_dot_l <= 0) continue;
      const double spec_base = 2 * n_dot_l * Dot(n, v) - Dot(l, v);  // r . v with r = 2 (n.l) n - l
      const double spec = spec_base > 0 ? mat.specular * SpecularPower(spec_base) : 0.0;
      const double d = mat.diffuse * n_dot_l;
      r += (d * albedo.r + spec) * light.colour[0];
      g += (d * albedo.g + spec) * light.colour[1];
      b += (d * albedo.b + spec) * light.colour[2];
    }
    return {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b), albedo.a};
  }
};

struct Band {
  int x0, y0, x1, y1;  // pixels [x0, x1) x [y0, y1)
};

// A node on the traversal's stack: its id, level and centre in voxel and in camera coordinates (children are
// reached by adding per-level offsets, so the camera transform runs once per frame, not once per node).
struct NodeRef {
  uint64_t id;
  int level;
  Vec3 voxel;   // centre, voxel coordinates
  Vec3 camera;  // centre, camera coordinates (right, up, depth)
};

// The layer's average colour and alpha go over the composite of what lies behind it.
void FlushLayer(LayerPixel& p) {
  if (!(p.w > 0)) return;
  const float inv = 1.0f / p.w;
  const float alpha = std::clamp(p.a * inv, 0.0f, 1.0f);
  const float keep = 1.0f - alpha;
  p.cr = p.r * inv * alpha + p.cr * keep;
  p.cg = p.g * inv * alpha + p.cg * keep;
  p.cb = p.b * inv * alpha + p.cb * keep;
  p.ca = alpha + p.ca * keep;
  p.r = p.g = p.b = p.a = p.w = 0;
}

// Draws one band of rows: its own traversal, clipped to the band, writing only the band's pixels. The modes
// are template parameters: with the other modes' code compiled out of the voxel loop, a diffuse frame
// took 6.5 % fewer instructions.
template <bool kTransparent, bool kViewDependent, bool kLit>
class BandRenderer {
 public:
  BandRenderer(const FrameSetup& setup, const Band& band, const SurfacePlanes& surface, LayerPixel* layers)
      : s_(setup),
        m_(setup.model),
        band_(band),
        surface_(surface),
        layers_(layers),
        width_(static_cast<int>(setup.options.camera.width)),
        depth_(setup.model.depth) {
    // Child centre = parent centre + a quarter of the parent's side on each axis, signed by the child's bits.
    child_offsets_.resize(static_cast<size_t>(depth_));
    for (int level = 0; level < depth_; ++level) {
      const double quarter = static_cast<double>(uint64_t{1} << (depth_ - level)) / 4;
      for (int c = 0; c < 8; ++c) {
        const Vec3 v{(c & 1) ? quarter : -quarter, (c & 2) ? quarter : -quarter,
                     (c & 4) ? quarter : -quarter};
        child_offsets_[level][c] = {v,
                                    {s_.m[0][0] * v[0] + s_.m[0][1] * v[1] + s_.m[0][2] * v[2],
                                     s_.m[1][0] * v[0] + s_.m[1][1] * v[1] + s_.m[1][2] * v[2],
                                     s_.m[2][0] * v[0] + s_.m[2][1] * v[1] + s_.m[2][2] * v[2]}};
      }
    }
    if (depth_ >= 2) {
      for (int c = 0; c < 8; ++c) {
        for (int k = 0; k < 3; ++k)
          leaf_parent_offsets_[k][c] = static_cast<float>(child_offsets_[depth_ - 2][c].second[k]);
      }
    }
  }

  void Run() {
    if (m_.empty()) return;
    const double half = static_cast<double>(uint64_t{1} << depth_) / 2;
    Visit({0, 0, {half, half, half}, s_.CameraCoordinates(half, half, half)});
  }
  const RenderStats& stats() const { return stats_; }
  const WrittenBox& written() const { return written_; }

 private:
  void Visit(const NodeRef& node) {
    ++stats_.nodes_visited;
    const double size = static_cast<double>(uint64_t{1} << (depth_ - node.level));
    const Vec3& c = node.camera;
    const double d = c[2];
    const bool leaf = node.level == depth_;
    double px, py, hx, hy, ex, ey, side_px;
    if (s_.orthographic) {
      const double reach = s_.half_extent[2] * size;
      if (d + reach < s_.near_plane || d - reach > s_.far_plane) return;
      if (leaf && (d < s_.near_plane || d > s_.far_plane)) return;
      px = s_.half_width + c[0] * s_.fx;
      py = s_.half_height - c[1] * s_.fy;
      hx = ex = s_.half_extent[0] * size * s_.fx;
      hy = ey = s_.half_extent[1] * size * s_.fy;
      side_px = s_.voxel_side * size * std::max(s_.fx, s_.fy);
    } else {
      const double radius = s_.half_diagonal * size;
      if (d + radius <= s_.near_plane || d - radius > s_.far_plane) return;
      if (d - radius <= s_.near_plane) {
        // The node reaches the near plane: its projection is unbounded, so look at its children instead.
        if (!leaf) {
          VisitChildren(node, Children::kNodes);
        } else if (d > s_.near_plane) {
          ProjectPerspective(c, size, d, px, py, hx, hy, side_px);
          Splat(node, size, px, py, hx, hy, side_px);
        }
        return;
      }
      const double inv = ProjectPerspective(c, size, d, px, py, hx, hy, side_px);
      // A conservative bound of the perspective projection of the cube around the projected centre.
      const double scale = size / (d - radius);
      const double reach = s_.half_extent[2] * inv;
      ex = s_.fx * scale * (s_.half_extent[0] + std::abs(c[0]) * reach);
      ey = s_.fy * scale * (s_.half_extent[1] + std::abs(c[1]) * reach);
    }
    // Culling allows for the widest footprint the splats it stands for may draw: the widening (under half a
    // side, as the box is at least half a side) and a pixel of rounding. Drawn whole, the node's own; else
    // its descendants', which is none at all when they are under 2 pixels (the bulk of a zoomed-out frame:
    // the occlusion test's boxes then shrink to the nodes' own).
    const bool draw_whole = leaf || side_px < s_.options.lod_pixels;
    const double own_widening = side_px > 2 ? 0.5 * side_px : 0.0;
    const double widen =
        draw_whole
            ? own_widening
            : std::min(own_widening, WideningBelow(s_.orthographic ? 1.0 : d - s_.half_diagonal * size));
    // (Written so that a NaN position, from an extreme camera, is culled too.)
    if (!(px + ex + widen + 1 >= edge_x0_ && px - ex - widen - 1 <= edge_x1_ &&
          py + ey + widen + 1 >= edge_y0_ && py - ey - widen - 1 <= edge_y1_)) {
      return;
    }
    if (draw_whole) {
      Splat(node, size, px, py, hx, hy, side_px);
      return;
    }
    // (Not for the nodes just above the voxels: their voxels' own tests (Hidden) cost less than it saved.)
    if (!kTransparent && node.level + 1 < depth_ && ex + widen <= kOcclusionTestPixels &&
        ey + widen <= kOcclusionTestPixels &&
        Occluded(px, py, ex + widen, ey + widen,
                 d - (s_.orthographic ? s_.half_extent[2] : s_.half_diagonal) * size,
                 static_cast<float>(s_.options.depth_tolerance * size * s_.voxel_side))) {
      ++stats_.occluded;
      return;
    }
    // (Where its children may be drawn whole, Visit decides for each.)
    if (node.level + 2 == depth_ && side_px >= 2.2 * s_.options.lod_pixels) {
      VisitLeafParents(node);
      return;
    }
    if (node.level + 1 < depth_) {
      VisitChildren(node, Children::kNodes);
      return;
    }
    // The pixels its voxels' splats may write: marked once here rather than by each splat (a pixel of margin
    // for their rounding; marking a clean pixel only has it resolved to the background).
    MarkWritten(px - ex - widen - 1, px + ex + widen + 1, py - ey - widen - 1, py + ey + widen + 1);
    if (!kTransparent && px - ex - widen - 2 >= edge_x0_ && px + ex + widen + 2 <= edge_x1_ &&
        py - ey - widen - 2 >= edge_y0_ && py + ey + widen + 2 <= edge_y1_) {
      VisitChildren(node, Children::kVoxelsInsideBand);
    } else {
      VisitChildren(node, Children::kVoxels);
    }
  }

  // The widest widening of the splats drawn below a node that the traversal descends into, whose nearest
  // point lies at depth `nearest` (1 when orthographic): those of its voxels, at most as wide as at that
  // depth, and of its descendants drawn whole, under lod_pixels wide.
  double WideningBelow(double nearest) const {
    const double voxel_side = s_.leaf_side_px / nearest;
    return std::max(s_.lod_widening, voxel_side > 2 ? 0.5 * voxel_side : 0.0);
  }

  // The children of a node two levels above the voxels (lying wholly beyond the near plane): Visit's tests
  // for them, four at a time and in float. Their projected boxes, culling against the band and whether their
  // splats all land inside it only choose how their voxels are drawn, with a pixel or more of margin, so
  // float's rounding cannot change the picture; a child near the level-of-detail threshold takes Visit
  // itself, which decides exactly. (Visit one by one, three divisions each: 215.2 M instructions per
  // 10^6-voxel frame at 1024^2 against 204.7 M, and the divisions' waits.)
  void VisitLeafParents(const NodeRef& node) {
    const FrameSetup& s = s_;
    alignas(16) int32_t cull[8], inside[8], exact[8];
    alignas(16) float box_x0[8], box_x1[8], box_y0[8], box_y1[8];
    const float gx = static_cast<float>(node.camera[0]), gy = static_cast<float>(node.camera[1]),
                gz = static_cast<float>(node.camera[2]);
    const Lanes band_x0 = Lanes{} + static_cast<float>(edge_x0_),
                band_x1 = Lanes{} + static_cast<float>(edge_x1_);
    const Lanes band_y0 = Lanes{} + static_cast<float>(edge_y0_),
                band_y1 = Lanes{} + static_cast<float>(edge_y1_);
    for (int c = 0; c < 8; c += kLanes) {
      const Lanes x = gx + LoadLanes(&leaf_parent_offsets_[0][c]),
                  y = gy + LoadLanes(&leaf_parent_offsets_[1][c]);
      const Lanes z = gz + LoadLanes(&leaf_parent_offsets_[2][c]);
      Lanes px, py, ex, ey, side_px, inv_nearest;
      if (s.orthographic) {
        px = s.half_width_f + x * s.fx_f;
        py = s.half_height_f - y * s.fy_f;
        ex = Lanes{} + s.leaf_parent_ex_f;
        ey = Lanes{} + s.leaf_parent_ey_f;
        side_px = Lanes{} + 2.0f * s.leaf_side;
        inv_nearest = Lanes{} + 1.0f;
      } else {
        const Lanes inv = 1.0f / z;
        px = s.half_width_f + x * (s.fx_f * inv);
        py = s.half_height_f - y * (s.fy_f * inv);
        side_px = (2.0f * s.leaf_side) * inv;
        inv_nearest = 1.0f / (z - s.leaf_parent_radius_f);
        const Lanes reach = s.half_extent_f[2] * inv;
        ex = (2.0f * s.fx_f) * inv_nearest * (s.half_extent_f[0] + AbsLanes(x) * reach);
        ey = (2.0f * s.fy_f) * inv_nearest * (s.half_extent_f[1] + AbsLanes(y) * reach);
      }
      // Visit's widening: the voxels' (none under 2 pixels) or that of descendants drawn whole.
      const Lanes voxel_side = s.leaf_side * inv_nearest;
      const Lanes below = Select(voxel_side > 2.0f, 0.5f * voxel_side, Lanes{});
      const Lanes own = Select(side_px > 2.0f, 0.5f * side_px, Lanes{});
      const Lanes lod_widening = Lanes{} + s.lod_widening_f;
      const Lanes widest = Select(below > lod_widening, below, lod_widening);
      const Lanes widen = Select(own < widest, own, widest);
      const Lanes x0 = px - ex - widen, x1 = px + ex + widen, y0 = py - ey - widen, y1 = py + ey + widen;
      // (Written so that NaN culls.)
      StoreLanes(&cull[c], ~((x1 + 1.0f >= band_x0) & (x0 - 1.0f <= band_x1) & (y1 + 1.0f >= band_y0) &
                             (y0 - 1.0f <= band_y1)));
      StoreLanes(&inside[c], (x0 - 2.0f >= band_x0) & (x1 + 2.0f <= band_x1) & (y0 - 2.0f >= band_y0) &
                                 (y1 + 2.0f <= band_y1));
      // Near the level-of-detail threshold (drawn whole), Visit decides.
      StoreLanes(&exact[c], side_px < s.lod_pixels_f * 1.001f + 1e-3f);
      StoreLanes(&box_x0[c], x0 - 1.0f);
      StoreLanes(&box_x1[c], x1 + 1.0f);
      StoreLanes(&box_y0[c], y0 - 1.0f);
      StoreLanes(&box_y1[c], y1 + 1.0f);
    }
    const Vec3& v = node.voxel;
    const int key = ChildOrderKey(v);
    const unsigned mask = m_.child_mask[node.id];
    const uint64_t first = m_.first_child[node.id];
    const auto& offsets = child_offsets_[node.level];
    float written_x0 = kInfinity, written_x1 = -kInfinity, written_y0 = kInfinity, written_y1 = -kInfinity;
    for (unsigned positions = kOccupiedPositions[key][mask]; positions; positions &= positions - 1) {
      const int child = ChildAt(key, std::countr_zero(positions));
      if (cull[child]) {
        ++stats_.nodes_visited;
        continue;
      }
      const auto& [ov, oc] = offsets[child];
      const NodeRef leaf_parent{first + kBitCount[mask & ((1u << child) - 1)],
                                node.level + 1,
                                {v[0] + ov[0], v[1] + ov[1], v[2] + ov[2]},
                                {node.camera[0] + oc[0], node.camera[1] + oc[1], node.camera[2] + oc[2]}};
      if (exact[child]) {
        Visit(leaf_parent);
        continue;
      }
      ++stats_.nodes_visited;
      written_x0 = std::min(written_x0, box_x0[child]);
      written_x1 = std::max(written_x1, box_x1[child]);
      written_y0 = std::min(written_y0, box_y0[child]);
      written_y1 = std::max(written_y1, box_y1[child]);
      VisitChildren(leaf_parent,
                    !kTransparent && inside[child] ? Children::kVoxelsInsideBand : Children::kVoxels);
    }
    if (written_x0 <= written_x1) MarkWritten(written_x0, written_x1, written_y0, written_y1);
  }

  // Front to back, a node is hidden when every pixel its splats could reach (its projected box, widened as
  // Splat widens) already shows a surface (a core) nearer than the node's nearest point by more than the
  // depth tolerance: nothing below it can then pass the depth test, so the traversal skips it (the opaque
  // modes' early-out). Half-extent limit: a visible node fails the test at its first uncovered pixels, a
  // hidden one reads its box four pixels at a time; larger nodes are hardly ever hidden whole.
  static constexpr double kOcclusionTestPixels = 64;
  // The box tested is every pixel the node's box overlaps: a descendant drawn under a pixel draws the pixel
  // holding its centre, which lies in the box but may be the neighbour of the one a centre test would pick.
  // The skip is then exact (the image is the same as without it), so it cannot depend on the bands.
  bool Occluded(double px, double py, double ex, double ey, double nearest, float eps) const {
    if (!(px - ex >= edge_x0_ && px + ex < edge_x1_ && py - ey >= edge_y0_ && py + ey < edge_y1_))
      return false;
    // (Inside the band the ends are >= 0, so truncation is the floor.)
    return AllNearer(static_cast<int>(px - ex), static_cast<int>(px + ex), static_cast<int>(py - ey),
                     static_cast<int>(py + ey), static_cast<float>(nearest) - eps);
  }

  // Every pixel of [i0, i1] x [j0, j1] (inside the band) shows a core nearer than `limit`.
  bool AllNearer(int i0, int i1, int j0, int j1, float limit) const {
    const Mask lane = {0, 1, 2, 3};
    const size_t stride = surface_.stride;
    const float* const z = surface_.z;
    const int32_t* const core = surface_.core;
    for (int i = i0; i <= i1; i += kLanes) {
      const Mask outside = (i + lane) > i1;  // the lanes past the box pass
      const size_t end = static_cast<size_t>(j1) * stride + i;
      for (size_t q = static_cast<size_t>(j0) * stride + i; q <= end; q += stride) {
        if (!AllLanes(outside | ((LoadLanes(z + q) < limit) & LoadLanes(core + q)))) return false;
      }
    }
    return true;
  }

  // Returns 1 / d.
  double ProjectPerspective(const Vec3& c, double size, double d, double& px, double& py, double& hx,
                            double& hy, double& side_px) const {
    const double inv = 1.0 / d;
    px = s_.half_width + c[0] * s_.fx * inv;
    py = s_.half_height - c[1] * s_.fy * inv;
    hx = s_.half_extent[0] * size * s_.fx * inv;
    hy = s_.half_extent[1] * size * s_.fy * inv;
    side_px = s_.voxel_side * size * std::max(s_.fx, s_.fy) * inv;
    return inv;
  }

  // A node one level above the voxels, lying wholly beyond the near plane: its centre in camera coordinates
  // in float, from which its voxels are projected (ProjectLeaves). Unless its voxels may be widened, they
  // share one footprint shape, the one at its centre's depth (under 2 pixels, the few thousandths it differs
  // from theirs do not show; 2 % fewer instructions per frame).
  struct LeafParent {
    float x, y, z;
    bool shared_shape;
    Footprint shape;
    LeafParent(const FrameSetup& s, const NodeRef& node, bool widening)
        : x(static_cast<float>(node.camera[0])),
          y(static_cast<float>(node.camera[1])),
          z(static_cast<float>(node.camera[2])),
          shared_shape(!widening || s.orthographic) {
      if (s.orthographic) {
        shape = s.leaf_shape_orthographic;
      } else if (shared_shape) {
        const float inv = 1.0f / z;
        shape = FootprintShape(s.leaf_half_x * inv, s.leaf_half_y * inv, s.leaf_side * inv);
      }
    }
  };

  // A LeafParent's eight voxels, projected (ProjectLeaves), by child.
  struct LeafProjections {
    float px[8], py[8], z[8];  // centre in pixels, depth
    float inv[8];              // 1 / depth (perspective), 1 (orthographic)
    int32_t in_depth[8];       // non-zero: between the near and far planes
    // The pixels a shared footprint shape covers (unclipped, for the nodes whose splats land inside the
    // band).
    int32_t i0[8], i1[8], j0[8], j1[8];
  };

  // The voxels' centres, in pixels, and depths, in float and four at a time: the per-voxel arithmetic is a
  // good part of a frame, and pixel coordinates need no more. All eight children are projected, occupied or
  // not, which costs less than projecting the occupied ones (about four) one by one, and spares each voxel
  // its wait for a division. Every band projects a voxel this way, whether its footprint needs clipping or
  // not, so the image does not depend on the bands. kRanges: also the pixels of the parent's shared footprint
  // shape.
  template <bool kRanges>
  void ProjectLeaves(const LeafParent& parent, LeafProjections& out) const {
    const auto& offsets = s_.leaf_offsets;
    for (int c = 0; c < 8; c += kLanes) {
      const Lanes x = parent.x + LoadLanes(&offsets[0][c]), y = parent.y + LoadLanes(&offsets[1][c]);
      const Lanes z = parent.z + LoadLanes(&offsets[2][c]);
      Lanes inv;
      Mask in_depth;
      if (s_.orthographic) {
        inv = Lanes{} + 1.0f;
        in_depth = (z >= s_.near_plane_f) & (z <= s_.far_plane_f);
      } else {
        inv = 1.0f / z;
        in_depth = ~(z > s_.far_plane_f);  // (the node lies beyond the near plane)
      }
      const Lanes px = s_.half_width_f + x * (s_.fx_f * inv), py = s_.half_height_f - y * (s_.fy_f * inv);
      StoreLanes(&out.px[c], px);
      StoreLanes(&out.py[c], py);
      StoreLanes(&out.z[c], z);
      StoreLanes(&out.inv[c], inv);
      StoreLanes(&out.in_depth[c], in_depth);
      if constexpr (kRanges) {
        // Pixel centres within the footprint: |i + 0.5 - px| <= ex. Inside the band the ends are positive, so
        // truncation is the floor, and ceil(a) = trunc(a) + (a > trunc(a)).
        const Footprint& f = parent.shape;
        const Lanes left = px - f.ex - 0.5f, top = py - f.ey - 0.5f;
        const Mask left_t = __builtin_convertvector(left, Mask), top_t = __builtin_convertvector(top, Mask);
        StoreLanes(&out.i0[c], left_t - (left > __builtin_convertvector(left_t, Lanes)));
        StoreLanes(&out.j0[c], top_t - (top > __builtin_convertvector(top_t, Lanes)));
        StoreLanes(&out.i1[c], __builtin_convertvector(px + f.ex - 0.5f, Mask));
        StoreLanes(&out.j1[c], __builtin_convertvector(py + f.ey - 0.5f, Mask));
      }
    }
  }

  // The voxels of a node one level above them, once the node passed the near-plane and culling tests (so its
  // voxels lie in front of the near plane): each is splatted straight away, the footprint's clipping to the
  // band doing the culling. kInsideBand: an opaque frame's node whose splats all land inside the band (its
  // widened box lies two pixels inside), the bulk of a frame, whose footprints need no clipping. (Out of
  // line: inlined into VisitChildren, the loop took 7 % more instructions per frame.)
  template <bool kWidening, bool kInsideBand>
  [[gnu::noinline]] void DrawLeaves(const NodeRef& node, int key, unsigned mask, uint64_t first) {
    const Vec3& v = node.voxel;
    const LeafParent parent(s_, node, kWidening);
    // Inside the band, a shared shape's pixels come with the projections.
    constexpr bool kRanges = kInsideBand && !kWidening;
    LeafProjections leaves;
    ProjectLeaves<kRanges>(parent, leaves);
    // The direction towards the eye from the node's centre stands in for its voxels' (they differ by under a
    // voxel over the viewing distance: thousandths of a radian, where the direction kernel spans tenths).
    const EyeDirection eye = TableDirection(v);
    for (unsigned positions = kOccupiedPositions[key][mask]; positions; positions &= positions - 1) {
      const int child = ChildAt(key, std::countr_zero(positions));
      ++stats_.nodes_visited;
      if (!leaves.in_depth[child]) continue;
      const float px = leaves.px[child], py = leaves.py[child], z = leaves.z[child];
      Footprint f = parent.shared_shape ? parent.shape
                                        : FootprintShape(s_.leaf_half_x * leaves.inv[child],
                                                         s_.leaf_half_y * leaves.inv[child],
                                                         s_.leaf_side * leaves.inv[child]);
      if constexpr (kInsideBand) {
        // PlaceFootprint's clipping, which this footprint cannot need: the same pixels and weights. (The ends
        // are positive here, so truncation is the floor.)
        if constexpr (kRanges) {
          f.i0 = leaves.i0[child];
          f.i1 = leaves.i1[child];
          f.j0 = leaves.j0[child];
          f.j1 = leaves.j1[child];
        } else {
          f.i0 = Ceil(px - f.ex - 0.5f);
          f.i1 = static_cast<int>(px + f.ex - 0.5f);
          f.j0 = Ceil(py - f.ey - 0.5f);
          f.j1 = static_cast<int>(py + f.ey - 0.5f);
        }
        f.fpx = px - 0.5f;
        f.fpy = py - 0.5f;
        if (f.i0 > f.i1 || f.j0 > f.j1) continue;
      } else if (!PlaceFootprint(px, py, f)) {
        continue;
      }
      // The voxel's centre is read by lit transparent shading only: else the parent's stands in for it.
      Vec3 centre;
      const Vec3* voxel = &v;
      if (kTransparent && kLit) {
        const auto& ov = child_offsets_[depth_ - 1][child].first;
        centre = {v[0] + ov[0], v[1] + ov[1], v[2] + ov[2]};
        voxel = &centre;
      }
      const uint64_t id = first + kBitCount[mask & ((1u << child) - 1)];
      if constexpr (kInsideBand) {
        DrawSurface<kWidening>(id, eye, z, s_.leaf_eps, f);
      } else {
        Draw<kWidening>(id, *voxel, eye, z, s_.leaf_eps, f);
      }
    }
  }

  // The key of the order in which to visit the children of the node centred at voxel coordinates v
  // (kChildOrder): front to back, or back to front when transparent.
  int ChildOrderKey(const Vec3& v) const {
    const int far_mask = s_.orthographic ? s_.far_mask_orthographic
                                         : FarChildMask(v[0] - s_.eye_voxel[0], v[1] - s_.eye_voxel[1],
                                                        v[2] - s_.eye_voxel[2]);
    return far_mask + (kTransparent ? 8 : 0);
  }

  // kVoxels*: the children are voxels, and the node lies wholly beyond the near plane.
  enum class Children { kNodes, kVoxels, kVoxelsInsideBand };
  void VisitChildren(const NodeRef& node, Children children) {
    const Vec3& v = node.voxel;
    const int key = ChildOrderKey(v);
    const unsigned mask = m_.child_mask[node.id];
    const uint64_t first = m_.first_child[node.id];
    if (children != Children::kNodes) {
      const bool widening = LeavesMayWiden(node.camera[2]), inside = children == Children::kVoxelsInsideBand;
      if (inside) {
        widening ? DrawLeaves<true, true>(node, key, mask, first)
                 : DrawLeaves<false, true>(node, key, mask, first);
      } else {
        widening ? DrawLeaves<true, false>(node, key, mask, first)
                 : DrawLeaves<false, false>(node, key, mask, first);
      }
      return;
    }
    const auto& offsets = child_offsets_[node.level];
    for (unsigned positions = kOccupiedPositions[key][mask]; positions; positions &= positions - 1) {
      const int child = ChildAt(key, std::countr_zero(positions));
      const auto& [ov, oc] = offsets[child];
      Visit({first + kBitCount[mask & ((1u << child) - 1)],
             node.level + 1,
             {v[0] + ov[0], v[1] + ov[1], v[2] + ov[2]},
             {node.camera[0] + oc[0], node.camera[1] + oc[1], node.camera[2] + oc[2]}});
    }
  }

  Vec3 DirectionToEye(const Vec3& v) const {
    if (s_.orthographic) return s_.to_eye;
    return Normalized({s_.eye_voxel[0] - v[0], s_.eye_voxel[1] - v[1], s_.eye_voxel[2] - v[2]});
  }

  // View-dependent colour: the unit direction towards the eye, in the direction table's units (cos(angle) =
  // (sample direction . v) / 32767 -> table index (cos + 1) * size / 2).
  struct EyeDirection {
    float x = 0, y = 0, z = 0;
  };
  EyeDirection TableDirection(const Vec3& voxel) const {
    if (!kViewDependent) return {};
    const Vec3 v = DirectionToEye(voxel);
    const float scale = static_cast<float>(kDirectionTableSize / 2.0 / 32767.0);
    return {static_cast<float>(v[0]) * scale, static_cast<float>(v[1]) * scale,
            static_cast<float>(v[2]) * scale};
  }

  // `eye`: towards the eye from the node (read by view-dependent frames only).
  Colour NodeColour(uint64_t id, const EyeDirection& eye) const {
    const NodeShade& shade = m_.shade[id];
    constexpr float kInv255 = 1.0f / 255.0f;
    Colour colour{shade.rgba[0] * kInv255, shade.rgba[1] * kInv255, shade.rgba[2] * kInv255,
                  shade.rgba[3] * kInv255};
    if (!kViewDependent) return colour;
    const uint64_t begin = m_.sample_begin[id], end = m_.sample_begin[id + 1];
    if (begin == end) return colour;
    const float* table = s_.direction_table.data();
    float r = 0, g = 0, b = 0, sum = 0;
    for (uint64_t i = begin; i < end; ++i) {
      const ViewSample& sample = m_.samples[i];
      const float index = sample.direction[0] * eye.x + sample.direction[1] * eye.y +
                          sample.direction[2] * eye.z + kDirectionTableSize / 2.0f + 0.5f;
      const int k = std::clamp(static_cast<int>(index), 0, kDirectionTableSize);
      const float weight = sample.weight * table[k];
      r += weight * sample.rgba[0];
      g += weight * sample.rgba[1];
      b += weight * sample.rgba[2];
      sum += weight;
    }
    if (!(sum > 0)) return colour;
    const float inv = 1.0f / (255.0f * sum);
    return {r * inv, g * inv, b * inv, colour.a};
  }

  // Pixel centres within the footprint: |i + 0.5 - px| <= ex. False when none lies in the band.
  bool PlaceFootprint(double px_d, double py_d, Footprint& f) const {
    const float px = static_cast<float>(px_d), py = static_cast<float>(py_d);
    // Written so that NaN fails too: such a splat (an extreme camera) is dropped.
    if (!(px + f.rx >= band_lo_x_ && px - f.rx <= band_hi_x_ && py + f.ry >= band_lo_y_ &&
          py - f.ry <= band_hi_y_)) {
      return false;
    }
    // Clamped to the band (widened by a pixel) before converting, so that a huge footprint stays in int
    // range.
    f.i0 = std::max(Ceil(std::max(px - f.ex - 0.5f, band_lo_x_)), band_.x0);
    f.i1 = std::min(Floor(std::min(px + f.ex - 0.5f, band_hi_x_)), band_.x1 - 1);
    f.j0 = std::max(Ceil(std::max(py - f.ey - 0.5f, band_lo_y_)), band_.y0);
    f.j1 = std::min(Floor(std::min(py + f.ey - 0.5f, band_hi_y_)), band_.y1 - 1);
    f.fpx = px - 0.5f;
    f.fpy = py - 0.5f;
    return f.i0 <= f.i1 && f.j0 <= f.j1;
  }

  void Splat(const NodeRef& node, double size, double px, double py, double hx, double hy, double side_px) {
    Footprint f = FootprintShape(static_cast<float>(hx), static_cast<float>(hy), static_cast<float>(side_px));
    if (PlaceFootprint(px, py, f)) {
      MarkWritten(f.i0, f.i1, f.j0, f.j1);
      Draw<true>(node.id, node.voxel, TableDirection(node.voxel), static_cast<float>(node.camera[2]),
                 static_cast<float>(s_.options.depth_tolerance * size * s_.voxel_side), f);
    }
  }

  // Whether a voxel of a node at depth d (one level above the voxels, beyond the near plane) may project
  // wider than 2 pixels, its splat then widened (FootprintShape). (With a margin for the rounding of float.)
  bool LeavesMayWiden(double d) const {
    constexpr double kWidestUnwidened = 1.99;
    return s_.orthographic ? s_.leaf_side > kWidestUnwidened
                           : s_.leaf_side > kWidestUnwidened * (d - s_.half_extent[2]);
  }

  // Colours node `id` (centre `voxel`, read by lit transparent frames only; the eye towards `eye`) and draws
  // it at depth z (tolerance eps) over the placed footprint. Not kWidening: the footprint is not widened (its
  // every pixel is in the core).
  template <bool kWidening>
  void Draw(uint64_t id, const Vec3& voxel, const EyeDirection& eye, float z, float eps, const Footprint& f) {
    if constexpr (!kTransparent) {
      DrawSurface<kWidening>(id, eye, z, eps, f);
      return;
    }
    ++stats_.splats;
    Colour colour = NodeColour(id, eye);
    if constexpr (kLit) {
      Vec3 normal = UnitFromInt16(m_.shade[id].normal);
      const Vec3 v = DirectionToEye(voxel);
      if (Dot(normal, normal) == 0) normal = v;
      colour = s_.Shade(colour, normal, s_.World(voxel[0], voxel[1], voxel[2]), v);
    }
    SplatLayer(f, colour, z, eps);
  }

  // Opaque modes: node `id` at depth z over the placed footprint, unless hidden there.
  template <bool kWidening>
  [[gnu::always_inline]] void DrawSurface(uint64_t id, const EyeDirection& eye, float z, float eps,
                                          const Footprint& f) {
    if (Hidden(f, z - eps)) {
      ++stats_.occluded;
      return;
    }
    ++stats_.splats;
    const Colour colour = NodeColour(id, eye);
    SplatSurface<kWidening>(f, colour, kLit ? UnitFromInt16(m_.shade[id].normal) : Vec3{}, z, eps);
  }

  // True when every pixel of the footprint shows a core nearer than `limit`: each of them would drop the
  // splat (SplatSurface's rules), so skipping it, and its colouring, changes nothing. Reading is cheaper than
  // the update, and about half of a surface's voxels are hidden behind its front layer.
  bool Hidden(const Footprint& f, float limit) const { return AllNearer(f.i0, f.i1, f.j0, f.j1, limit); }

  // Not kWidened (the splats of voxels under 2 pixels): every pixel drawn is in the core, a simpler update
  // (5 % fewer instructions per frame). The choice is made per node above the voxels, the same in every band.
  template <bool kWidened>
  void SplatSurface(const Footprint& f, const Colour& colour, const Vec3& normal, float z, float eps) {
    // Local copies: the lanes' stores (memcpy) may alias anything, so members would be reloaded after each.
    const SurfacePlanes planes = surface_;
    const Lanes lane = {0, 1, 2, 3};
    const Mask lane_index = {0, 1, 2, 3};
    for (int i = f.i0; i <= f.i1; i += kLanes) {
      // What depends on the column only: inside the footprint, the tent's horizontal factor, inside the core.
      const Mask inside = (i + lane_index) <= f.i1;
      const Lanes dx = AbsLanes(static_cast<float>(i) + lane - f.fpx);
      const Lanes tent = 1.0f - dx * f.inv_rx;
      const Lanes wx = Select(tent > 0.0f, tent, Lanes{});
      const Mask core_x = inside & (dx <= f.core_x);
      for (int j = f.j0; j <= f.j1; ++j) {
        const float dy = std::abs(static_cast<float>(j) - f.fpy);
        const Mask core = !kWidened ? inside : dy <= f.core_y ? core_x : Mask{};
        // (Rows within the footprint have dy <= ey <= ry + 0.5: a weight >= 0.)
        UpdateSurface<kWidened>(planes, static_cast<size_t>(j) * planes.stride + i, inside, core,
                                wx * std::max(1.0f - dy * f.inv_ry, 0.0f), colour, normal, z, eps);
      }
    }
  }

  // Extends the written box by the pixels [x0, x1] x [y0, y1] (those of the band, rounded outwards).
  void MarkWritten(double x0, double x1, double y0, double y1) {
    // Clamped to the band first, so that the conversions stay in range and truncation is the floor.
    written_.x0 = std::min(written_.x0, static_cast<int>(std::max(x0, edge_x0_)));
    written_.x1 = std::max(written_.x1, static_cast<int>(std::min(x1 + 1, edge_x1_ - 1)));
    written_.y0 = std::min(written_.y0, static_cast<int>(std::max(y0, edge_y0_)));
    written_.y1 = std::max(written_.y1, static_cast<int>(std::min(y1 + 1, edge_y1_ - 1)));
  }

  // Four pixels from `at` take a splat at depth z with weights w (lanes outside `inside` keep what they
  // hold). Not kWidened: core == inside.
  template <bool kWidened>
  static void UpdateSurface(const SurfacePlanes& p, size_t at, Mask inside, Mask core, Lanes w,
                            const Colour& colour, const Vec3& normal, float z, float eps) {
    const Lanes splat_z = Lanes{} + z;
    const Lanes pz = LoadLanes(p.z + at);
    const Mask pcore = LoadLanes(p.core + at);
    const Mask nearer = splat_z + eps<pz, farther = splat_z - eps> pz;
    // A core splat replaces a pixel only widening reached, wherever it lies; widening never hides a core.
    // Branch-free: which case applies is data-dependent and mispredicts (measured: 25 % of a frame).
    const Mask blend = inside & ~nearer & ~farther;
    Mask replace, new_core;
    if constexpr (kWidened) {
      replace = (core & (nearer | (farther & ~pcore))) | (inside & ~core & nearer & ~pcore);
      new_core = (replace & core) | (~replace & (pcore | (blend & core)));
    } else {
      replace = inside & (nearer | (farther & ~pcore));
      new_core = pcore | replace | blend;
    }
    // Replaced sums restart from zero; the splat adds its weighted share where it replaces or blends.
    const auto restart = [&](const float* plane) { return Cleared(LoadLanes(plane + at), replace); };
    const Lanes add = Cleared(w, ~(replace | blend));
    StoreLanes(p.r + at, restart(p.r) + add * colour.r);
    StoreLanes(p.g + at, restart(p.g) + add * colour.g);
    StoreLanes(p.b + at, restart(p.b) + add * colour.b);
    StoreLanes(p.w + at, restart(p.w) + add);
    StoreLanes(p.z + at, Select(replace | (blend & (splat_z < pz)), splat_z, pz));
    StoreLanes(p.core + at, new_core);
    if constexpr (kLit) {
      StoreLanes(p.nx + at, restart(p.nx) + add * static_cast<float>(normal[0]));
      StoreLanes(p.ny + at, restart(p.ny) + add * static_cast<float>(normal[1]));
      StoreLanes(p.nz + at, restart(p.nz) + add * static_cast<float>(normal[2]));
    }
  }

  // Back to front: a splat within the tolerance of the pixel's current layer blends into it; a nearer one
  // first puts that layer over the composite and starts the next. Only the core is drawn (no widening: the
  // layers' weights must not spill past the silhouette).
  void SplatLayer(const Footprint& f, const Colour& colour, float z, float eps) {
    for (int j = f.j0; j <= f.j1; ++j) {
      const float dy = std::abs(static_cast<float>(j) - f.fpy);
      if (dy > f.core_y) continue;
      const float wy = std::max(0.0f, 1.0f - dy * f.inv_ry);
      const size_t row = static_cast<size_t>(j) * width_;
      for (int i = f.i0; i <= f.i1; ++i) {
        const float dx = std::abs(static_cast<float>(i) - f.fpx);
        if (dx > f.core_x) continue;
        const float w = wy * std::max(0.0f, 1.0f - dx * f.inv_rx);
        LayerPixel& p = layers_[row + i];
        if (z < p.z - eps) FlushLayer(p);  // a nearer surface: the current layer goes under the composite
        p.r += w * colour.r;
        p.g += w * colour.g;
        p.b += w * colour.b;
        p.a += w * colour.a;
        p.w += w;
        p.z = std::min(p.z, z);
      }
    }
  }

 private:
  const FrameSetup& s_;
  const RenderModel& m_;
  const Band band_;
  // The band widened by a pixel, in float, for PlaceFootprint's quick rejection.
  const float band_lo_x_ = static_cast<float>(band_.x0 - 1), band_hi_x_ = static_cast<float>(band_.x1 + 1);
  const float band_lo_y_ = static_cast<float>(band_.y0 - 1), band_hi_y_ = static_cast<float>(band_.y1 + 1);
  // Its edges in double, for Visit's tests (converting them node by node cost about 1 % of a frame's
  // instructions).
  const double edge_x0_ = band_.x0, edge_x1_ = band_.x1, edge_y0_ = band_.y0, edge_y1_ = band_.y1;
  const SurfacePlanes surface_;
  WrittenBox written_;
  LayerPixel* layers_;
  const int width_;
  const int depth_;
  std::vector<std::array<std::pair<Vec3, Vec3>, 8>> child_offsets_;  // per level, per child: voxel, camera
  // The camera offsets of the nodes just above the voxels from their parent's centre, in float, by axis.
  std::array<std::array<float, 8>, 3> leaf_parent_offsets_{};
  RenderStats stats_;
};

Status CheckOptions(const RenderOptions& o) {
  if (const Status camera = CheckCamera(o.camera); !camera.ok()) {
    return InvalidArgument("viewing camera: ", camera.message());
  }
  if (o.direction_kernel.a != 0 && !o.direction_kernel.valid()) {
    return InvalidArgument("direction kernel: a, b and c must be finite and > 0");
  }
  const Material& mat = o.material;
  for (double v : {mat.ambient, mat.diffuse, mat.specular, mat.shininess}) {
    if (!std::isfinite(v) || v < 0)
      return InvalidArgument("material: ambient, diffuse, specular and shininess must be finite and >= 0");
  }
  for (const Light& light : o.lights) {
    for (double v : light.vector) {
      if (!std::isfinite(v)) return InvalidArgument("light: the vector must be finite");
    }
    for (double v : light.colour) {
      if (!std::isfinite(v) || v < 0) return InvalidArgument("light: the colour must be finite and >= 0");
    }
    if (!light.point && Dot(light.vector, light.vector) == 0)
      return InvalidArgument("light: a directional light needs a non-zero direction");
  }
  for (double v : o.background) {
    if (!std::isfinite(v) || v < 0 || v > 1)
      return InvalidArgument("background: components must lie in [0, 1]");
  }
  if (!std::isfinite(o.lod_pixels) || o.lod_pixels < 0)
    return InvalidArgument("lod_pixels must be finite and >= 0");
  if (!std::isfinite(o.depth_tolerance) || o.depth_tolerance < 0)
    return InvalidArgument("depth_tolerance must be finite and >= 0");
  return Status::Ok();
}

}  // namespace

Kernel DefaultDirectionKernel(size_t camera_count) {
  // The cameras' typical angular spacing; the kernel halves (c = 2, a = 2: (b / (x^2 + b))^2 = 1/2) at about
  // a quarter of it, so the nearest camera dominates and its neighbours blend in between.
  const double n = static_cast<double>(std::max<size_t>(camera_count, 1));
  const double spacing = std::sqrt(4 * std::numbers::pi / n);
  const double half_width = 0.25 * spacing;
  return Kernel{2.0, half_width * half_width / (std::sqrt(2.0) - 1.0), 2.0};
}

namespace {

// Transparent: each pixel's composite over the background. Returns how many pixels the object covered.
uint64_t ResolveLayerBand(const FrameSetup& setup, const Band& band, std::span<LayerPixel> layers,
                          Frame& frame) {
  const auto& bg = setup.options.background;
  const size_t width = frame.width;
  uint64_t covered = 0;
  for (size_t p = band.y0 * width; p < band.y1 * width; ++p) {
    float* out = &frame.rgba[p * 4];
    LayerPixel& px = layers[p];
    frame.depth[p] = kInfinity;
    if (px.w > 0 || px.ca > 0) {
      ++covered;
      frame.depth[p] = px.z;
    }
    FlushLayer(px);
    // The composite (premultiplied) over the background (straight alpha).
    const double keep = 1.0 - px.ca;
    const double a = px.ca + bg[3] * keep;
    out[3] = static_cast<float>(a);
    if (a > 0) {
      out[0] = static_cast<float>((px.cr + bg[0] * bg[3] * keep) / a);
      out[1] = static_cast<float>((px.cg + bg[1] * bg[3] * keep) / a);
      out[2] = static_cast<float>((px.cb + bg[2] * bg[3] * keep) / a);
    } else {
      out[0] = out[1] = out[2] = 0;
    }
  }
  return covered;
}

// Unlit opaque pixels [first, last] of a row, four at a time while four remain: what ResolveSurfaceBand does
// pixel by pixel, to the same bits (a third of the resolve's instructions). `rgba` and `depth` are the frame
// row's. Returns the first pixel left.
int ResolveUnlitLanes(const SurfacePlanes& surface, size_t plane_row, int first, int last,
                      const std::array<float, 4>& bg, float* rgba, float* depth, uint64_t& covered) {
  const Lanes bg_r = Lanes{} + bg[0], bg_g = Lanes{} + bg[1], bg_b = Lanes{} + bg[2], bg_a = Lanes{} + bg[3];
  const Lanes one = Lanes{} + 1.0f, infinity = Lanes{} + kInfinity;
  int x = first;
  Mask drawn_lanes{};  // pixels drawn, by lane
  for (; x + kLanes - 1 <= last; x += kLanes) {
    const size_t q = plane_row + x;
    const Lanes w = LoadLanes(surface.w + q);
    const Mask drawn = (LoadLanes(surface.core + q) != 0) & (w > 0.0f);
    const Lanes z = LoadLanes(surface.z + q);
    StoreLanes(surface.z + q, infinity);
    StoreLanes(surface.core + q, Mask{});
    const Lanes inv = one / w;
    const Lanes r = Select(drawn, LoadLanes(surface.r + q) * inv, bg_r);
    const Lanes g = Select(drawn, LoadLanes(surface.g + q) * inv, bg_g);
    const Lanes b = Select(drawn, LoadLanes(surface.b + q) * inv, bg_b);
    const Lanes a = Select(drawn, one, bg_a);
    // Planes to RGBA pixels (a 4 x 4 transpose).
    const Lanes rg_low = __builtin_shufflevector(r, g, 0, 4, 1, 5),
                ba_low = __builtin_shufflevector(b, a, 0, 4, 1, 5);
    const Lanes rg_high = __builtin_shufflevector(r, g, 2, 6, 3, 7),
                ba_high = __builtin_shufflevector(b, a, 2, 6, 3, 7);
    float* out = rgba + static_cast<size_t>(x) * 4;
    StoreLanes(out, __builtin_shufflevector(rg_low, ba_low, 0, 1, 4, 5));
    StoreLanes(out + 4, __builtin_shufflevector(rg_low, ba_low, 2, 3, 6, 7));
    StoreLanes(out + 8, __builtin_shufflevector(rg_high, ba_high, 0, 1, 4, 5));
    StoreLanes(out + 12, __builtin_shufflevector(rg_high, ba_high, 2, 3, 6, 7));
    StoreLanes(depth + x, Select(drawn, z, infinity));
    drawn_lanes -= drawn;  // (true is -1)
  }
  for (int k = 0; k < kLanes; ++k) covered += static_cast<uint64_t>(drawn_lanes[k]);
  return x;
}

// Opaque: the pixels splats wrote resolve to their surface (Phong-shaded when lit) and are cleaned for the
// next frame; the rest of the band is background. Returns how many pixels the object covered.
uint64_t ResolveSurfaceBand(const FrameSetup& setup, const Band& band, const SurfacePlanes& surface,
                            const WrittenBox& written, Frame& frame) {
  const bool lit = setup.options.mode.lit;
  const std::array<float, 4> bg{
      static_cast<float>(setup.options.background[0]), static_cast<float>(setup.options.background[1]),
      static_cast<float>(setup.options.background[2]), static_cast<float>(setup.options.background[3])};
  const Lanes bg_lanes = {bg[0], bg[1], bg[2], bg[3]};
  const int width = static_cast<int>(frame.width);
  uint64_t covered = 0;
  for (int y = band.y0; y < band.y1; ++y) {
    const size_t row = static_cast<size_t>(y) * width, plane_row = static_cast<size_t>(y) * surface.stride;
    const auto background = [&](int x0, int x1) {
      float* const out = frame.rgba.data() + row * 4;
      for (int x = x0; x < x1; ++x) StoreLanes(out + static_cast<size_t>(x) * 4, bg_lanes);
      std::fill(frame.depth.begin() + static_cast<ptrdiff_t>(row + x0),
                frame.depth.begin() + static_cast<ptrdiff_t>(row + x1), kInfinity);
    };
    const bool row_written = y >= written.y0 && y <= written.y1;
    const int first = row_written ? written.x0 : width, last = row_written ? written.x1 : width - 1;
    background(0, first);
    int x = first;
    if (!lit)
      x = ResolveUnlitLanes(surface, plane_row, first, last, bg, &frame.rgba[row * 4], &frame.depth[row],
                            covered);
    for (; x <= last; ++x) {
      const size_t p = row + x, q = plane_row + x;
      float* out = &frame.rgba[p * 4];
      const float w = surface.w[q], z = surface.z[q];
      const bool core = surface.core[q] != 0;
      const Colour sum{surface.r[q], surface.g[q], surface.b[q], 1.0f};
      // Clean for the next frame: a clean pixel's sums are never read (the first splat replaces them).
      surface.z[q] = kInfinity;
      surface.core[q] = 0;
      if (!core || !(w > 0)) {
        background(x, x + 1);
        continue;
      }
      ++covered;
      frame.depth[p] = z;
      const float inv = 1.0f / w;
      Colour colour{sum.r * inv, sum.g * inv, sum.b * inv, 1.0f};
      if (lit) {
        const Vec3 position = setup.camera.Unproject({x + 0.5, y + 0.5, z});
        const Vec3 v = setup.camera.DirectionToCamera(position);
        Vec3 n = Normalized({surface.nx[q], surface.ny[q], surface.nz[q]});
        if (Dot(n, n) == 0) n = v;
        colour = setup.Shade(colour, n, position, v);
      }
      out[0] = colour.r;
      out[1] = colour.g;
      out[2] = colour.b;
      out[3] = 1.0f;
    }
    background(last + 1, width);
  }
  return covered;
}

// A band drawn (BandRenderer) in the frame's modes: what its traversal counted and the pixels it wrote.
struct DrawnBand {
  RenderStats stats;
  WrittenBox written;
};
template <bool kTransparent, bool kViewDependent, bool kLit>
DrawnBand DrawBand(const FrameSetup& setup, const Band& band, const SurfacePlanes& surface,
                   LayerPixel* layers) {
  BandRenderer<kTransparent, kViewDependent, kLit> renderer(setup, band, surface, layers);
  renderer.Run();
  return {renderer.stats(), renderer.written()};
}
using DrawBandFunction = DrawnBand (*)(const FrameSetup&, const Band&, const SurfacePlanes&, LayerPixel*);
// By mode: transparent * 4 + view-dependent * 2 + lit.
constexpr std::array<DrawBandFunction, 8> kDrawBand = {
    DrawBand<false, false, false>, DrawBand<false, false, true>, DrawBand<false, true, false>,
    DrawBand<false, true, true>,   DrawBand<true, false, false>, DrawBand<true, false, true>,
    DrawBand<true, true, false>,   DrawBand<true, true, true>};

}  // namespace

// Between frames the surface buffer is clean (each band cleans what it wrote as it resolves it), so an opaque
// frame needs no clearing pass.
struct FrameRenderer::Buffers {
  size_t stride = 0;
  std::vector<float> r, g, b, w, z, nx, ny, nz;
  std::vector<int32_t> core;
  std::vector<LayerPixel> layers;

  // Keeps what is there (clean) when the rows keep their stride; a new stride starts from clean planes.
  SurfacePlanes Surface(size_t width, size_t height, bool lit) {
    const size_t new_stride = width + kLanes - 1, size = new_stride * height;
    if (new_stride != stride) {
      for (auto* plane : {&r, &g, &b, &w, &nx, &ny, &nz}) plane->clear();
      z.clear();
      core.clear();
      stride = new_stride;
    }
    for (auto* plane : {&r, &g, &b, &w}) plane->resize(size);
    z.resize(size, kInfinity);
    core.resize(size);
    for (auto* plane : {&nx, &ny, &nz}) plane->resize(lit ? size : 0);
    return {stride,
            r.data(),
            g.data(),
            b.data(),
            w.data(),
            z.data(),
            core.data(),
            lit ? nx.data() : nullptr,
            lit ? ny.data() : nullptr,
            lit ? nz.data() : nullptr};
  }
};

FrameRenderer::FrameRenderer() : buffers_(std::make_unique<Buffers>()) {}
FrameRenderer::~FrameRenderer() = default;
FrameRenderer::FrameRenderer(FrameRenderer&&) noexcept = default;
FrameRenderer& FrameRenderer::operator=(FrameRenderer&&) noexcept = default;

// The array sizes render_model.h promises (PreprocessOctreeImage always meets them); a hand-made model that
// does not is refused rather than read out of bounds. Indices inside the arrays are trusted.
Status CheckModel(const RenderModel& m) {
  if (m.depth < 0 || m.depth > 16 || m.level_begin.size() != static_cast<size_t>(m.depth) + 2) {
    return InvalidArgument("render model: level_begin must have depth + 2 entries (depth 0 to 16)");
  }
  const uint64_t nodes = m.shade.size();
  if (m.level_begin.back() != nodes || m.sample_begin.size() != nodes + 1 ||
      (nodes > 0 &&
       (m.child_mask.size() != m.level_begin[m.depth] || m.first_child.size() != m.level_begin[m.depth] ||
        m.level_begin[1] != 1 || m.sample_begin.back() != m.samples.size()))) {
    return InvalidArgument("render model: inconsistent array sizes (see renderer/render_model.h)");
  }
  return Status::Ok();
}

Status FrameRenderer::Render(const RenderModel& model, const RenderOptions& options, Frame& frame,
                             RenderStats* stats) {
  OIC_RETURN_IF_ERROR(CheckOptions(options));
  OIC_RETURN_IF_ERROR(CheckModel(model));
  const FrameSetup setup(model, options);
  const int width = static_cast<int>(options.camera.width), height = static_cast<int>(options.camera.height);
  const size_t pixels = static_cast<size_t>(width) * height;
  const bool transparent = options.mode.transparent, lit = options.mode.lit && !transparent;
  // The buffers keep their memory from frame to frame; each band clears its own rows.
  Buffers& b = *buffers_;
  const SurfacePlanes surface = transparent ? SurfacePlanes{} : b.Surface(width, height, lit);
  b.layers.resize(transparent ? pixels : 0);
  frame.width = options.camera.width;
  frame.height = options.camera.height;
  frame.rgba.resize(pixels * 4);
  frame.depth.resize(pixels);

  const unsigned threads = options.threads == 0 ? std::max(1u, std::thread::hardware_concurrency())
                                                : std::min(options.threads, 64u);
  // Bands of rows, handed out in order. Each band traverses the octree on its own, culling what falls outside
  // it, so the nodes across a band's edge are visited twice: as few bands as keep the threads busy. On the
  // 10^6-voxel bunny at 1024^2 diffuse, one thread: one band visits 0.67 M nodes in 35.8 ms, eight 0.84 M in
  // 39.6 ms (the pixels a traversal splats into stay in the cache either way: it walks the surface in octree
  // order); two threads: four bands took 23.0-23.7 ms, eight 23.9-25.9 ms, sixteen 26.5 ms.
  const int band_count = std::min(height, threads == 1 ? 1 : static_cast<int>(threads) * 2);
  const DrawBandFunction draw_band =
      kDrawBand[(options.mode.transparent ? 4 : 0) + (options.mode.view_dependent ? 2 : 0) +
                (options.mode.lit ? 1 : 0)];
  std::atomic<int> next_band{0};
  std::vector<RenderStats> thread_stats(threads);
  auto work = [&](unsigned t) {
    for (int i = next_band++; i < band_count; i = next_band++) {
      const Band band{0, static_cast<int>(int64_t{height} * i / band_count), width,
                      static_cast<int>(int64_t{height} * (i + 1) / band_count)};
      const size_t first = static_cast<size_t>(band.y0) * width, last = static_cast<size_t>(band.y1) * width;
      if (transparent) std::fill(b.layers.begin() + first, b.layers.begin() + last, LayerPixel{});
      const DrawnBand drawn = draw_band(setup, band, surface, b.layers.data());
      thread_stats[t].nodes_visited += drawn.stats.nodes_visited;
      thread_stats[t].splats += drawn.stats.splats;
      thread_stats[t].occluded += drawn.stats.occluded;
      thread_stats[t].covered_pixels += transparent
                                            ? ResolveLayerBand(setup, band, b.layers, frame)
                                            : ResolveSurfaceBand(setup, band, surface, drawn.written, frame);
    }
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work, t);
    for (std::thread& th : pool) th.join();
  }
  if (stats) {
    *stats = {};
    for (const RenderStats& s : thread_stats) {
      stats->nodes_visited += s.nodes_visited;
      stats->splats += s.splats;
      stats->occluded += s.occluded;
      stats->covered_pixels += s.covered_pixels;
    }
  }
  return Status::Ok();
}

StatusOr<Frame> RenderFrame(const RenderModel& model, const RenderOptions& options, RenderStats* stats) {
  Frame frame;
  FrameRenderer renderer;
  OIC_RETURN_IF_ERROR(renderer.Render(model, options, frame, stats));
  return frame;
}

RgbaImage FrameToRgba8(const Frame& frame) {
  RgbaImage image(frame.width, frame.height);
  for (size_t i = 0; i < frame.rgba.size(); ++i) {
    image.rgba[i] = static_cast<uint8_t>(std::lround(std::clamp(frame.rgba[i], 0.0f, 1.0f) * 255.0f));
  }
  return image;
}

}  // namespace oic
