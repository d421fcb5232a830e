#include "renderer/band_renderer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "decoder/bvo.h"
#include "renderer/lanes.h"
#include "renderer/leaf_projection.h"
#include "renderer/occlusion.h"

namespace oic::render_internal {
namespace {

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

// A node on the traversal's stack: its id, level and centre in voxel and in camera coordinates (children are
// reached by adding per-level offsets, so the camera transform runs once per frame, not once per node).
struct NodeRef {
  uint64_t id;
  int level;
  Vec3 voxel;   // centre, voxel coordinates
  Vec3 camera;  // centre, camera coordinates (right, up, depth)
};

// Draws one band of rows: its own traversal, clipped to the band, writing only the band's pixels. The modes
// are template parameters: with the other modes' code compiled out of the voxel loop, a frame runs fewer
// instructions.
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
    if (!(px + ex + widen + 1 >= edges_.x0 && px - ex - widen - 1 <= edges_.x1 &&
          py + ey + widen + 1 >= edges_.y0 && py - ey - widen - 1 <= edges_.y1)) {
      return;
    }
    if (draw_whole) {
      Splat(node, size, px, py, hx, hy, side_px);
      return;
    }
    // (Not for the nodes just above the voxels: their voxels' own tests (Hidden) cost less than it saved.)
    if (!kTransparent && node.level + 1 < depth_ && ex + widen <= kOcclusionTestPixels &&
        ey + widen <= kOcclusionTestPixels &&
        NodeOccluded(surface_, edges_, px, py, ex + widen, ey + widen,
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
    if (!kTransparent && px - ex - widen - 2 >= edges_.x0 && px + ex + widen + 2 <= edges_.x1 &&
        py - ey - widen - 2 >= edges_.y0 && py + ey + widen + 2 <= edges_.y1) {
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
  // itself, which decides exactly. (Cheaper than Visit one by one, three divisions each, and their waits.)
  void VisitLeafParents(const NodeRef& node) {
    const FrameSetup& s = s_;
    alignas(16) int32_t cull[8], inside[8], exact[8];
    alignas(16) float box_x0[8], box_x1[8], box_y0[8], box_y1[8];
    const float gx = static_cast<float>(node.camera[0]), gy = static_cast<float>(node.camera[1]),
                gz = static_cast<float>(node.camera[2]);
    const Lanes band_x0 = Lanes{} + static_cast<float>(edges_.x0),
                band_x1 = Lanes{} + static_cast<float>(edges_.x1);
    const Lanes band_y0 = Lanes{} + static_cast<float>(edges_.y0),
                band_y1 = Lanes{} + static_cast<float>(edges_.y1);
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

  // The voxels of a node one level above them, once the node passed the near-plane and culling tests (so its
  // voxels lie in front of the near plane): each is splatted straight away, the footprint's clipping to the
  // band doing the culling. kInsideBand: an opaque frame's node whose splats all land inside the band (its
  // widened box lies two pixels inside), the bulk of a frame, whose footprints need no clipping. (Out of
  // line: inlined into VisitChildren, the loop runs more instructions.)
  template <bool kWidening, bool kInsideBand>
  [[gnu::noinline]] void DrawLeaves(const NodeRef& node, int key, unsigned mask, uint64_t first) {
    const Vec3& v = node.voxel;
    const LeafParent parent(s_, node.camera, kWidening);
    // Inside the band, a shared shape's pixels come with the projections.
    constexpr bool kRanges = kInsideBand && !kWidening;
    LeafProjections leaves;
    ProjectLeaves<kRanges>(s_, parent, leaves);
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
  [[gnu::always_inline]] bool Hidden(const Footprint& f, float limit) const {
    return AllNearer(surface_, f.i0, f.i1, f.j0, f.j1, limit);
  }

  // Not kWidened (the splats of voxels under 2 pixels): every pixel drawn is in the core, a simpler update.
  // The choice is made per node above the voxels, the same in every band.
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
    written_.x0 = std::min(written_.x0, static_cast<int>(std::max(x0, edges_.x0)));
    written_.x1 = std::max(written_.x1, static_cast<int>(std::min(x1 + 1, edges_.x1 - 1)));
    written_.y0 = std::min(written_.y0, static_cast<int>(std::max(y0, edges_.y0)));
    written_.y1 = std::max(written_.y1, static_cast<int>(std::min(y1 + 1, edges_.y1 - 1)));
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
    // Branch-free: which case applies is data-dependent and mispredicts.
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
  const BandEdges edges_{band_};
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

template <bool kTransparent, bool kViewDependent, bool kLit>
DrawnBand DrawBand(const FrameSetup& setup, const Band& band, const SurfacePlanes& surface,
                   LayerPixel* layers) {
  BandRenderer<kTransparent, kViewDependent, kLit> renderer(setup, band, surface, layers);
  renderer.Run();
  return {renderer.stats(), renderer.written()};
}
// By mode: transparent * 4 + view-dependent * 2 + lit.
constexpr std::array<DrawBandFunction, 8> kDrawBand = {
    DrawBand<false, false, false>, DrawBand<false, false, true>, DrawBand<false, true, false>,
    DrawBand<false, true, true>,   DrawBand<true, false, false>, DrawBand<true, false, true>,
    DrawBand<true, true, false>,   DrawBand<true, true, true>};

}  // namespace

DrawBandFunction DrawBandIn(const RenderMode& mode) {
  return kDrawBand[(mode.transparent ? 4 : 0) + (mode.view_dependent ? 2 : 0) + (mode.lit ? 1 : 0)];
}

}  // namespace oic::render_internal
