// What the bands of a frame share (FrameRenderer, renderer/band_renderer.h): the camera as an affine map from
// voxel coordinates, per-frame tables, the pixel planes the bands draw into, and a splat's footprint.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "decoder/camera.h"
#include "decoder/vec3.h"
#include "renderer/frame_renderer.h"
#include "renderer/lanes.h"
#include "renderer/render_model.h"

namespace oic::render_internal {

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
inline constexpr int kDirectionTableSize = 4096;  // δ_dir over cos(angle) in [-1, 1]: 4097 entries, 16 KiB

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
// (Per-row spans resolve fewer pixels, but cost more to keep than they save.)
struct WrittenBox {
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max(), x1 = -1, y1 = -1;
};
// Transparent mode: the composite of the layers in front of which the current one lies (premultiplied), and
// the current layer's weighted sums.
struct LayerPixel {
  float cr = 0, cg = 0, cb = 0, ca = 0;
  float r = 0, g = 0, b = 0, a = 0, w = 0, z = kInfinity;
};

struct Colour {
  float r, g, b, a;
};

inline Vec3 UnitFromInt16(const std::array<int16_t, 3>& v) {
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

  FrameSetup(const RenderModel& model, const RenderOptions& options);

  Vec3 CameraCoordinates(double vx, double vy, double vz) const {
    return {t[0] + m[0][0] * vx + m[0][1] * vy + m[0][2] * vz,
            t[1] + m[1][0] * vx + m[1][1] * vy + m[1][2] * vz,
            t[2] + m[2][0] * vx + m[2][1] * vy + m[2][2] * vz};
  }
  Vec3 World(double vx, double vy, double vz) const {
    const CubeMapping& map = model.mapping;
    return {map.origin[0] + vx * map.scale, map.origin[1] + vy * map.scale, map.origin[2] + vz * map.scale};
  }

  // x^shininess for x in (0, 1]: from a table with linear interpolation (std::pow is slow per pixel), or
  // std::pow for a shininess too high for the table's spacing (error under 1e-3 up to 256).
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
// The band's edges in double, for the traversal's tests (converting them node by node costs time).
struct BandEdges {
  double x0, y0, x1, y1;
  explicit BandEdges(const Band& band) : x0(band.x0), y0(band.y0), x1(band.x1), y1(band.y1) {}
};

// The layer's average colour and alpha go over the composite of what lies behind it.
inline void FlushLayer(LayerPixel& p) {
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

}  // namespace oic::render_internal
