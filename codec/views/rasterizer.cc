#include "codec/views/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace oic {
namespace {

constexpr double kSubpixel = 256.0;  // fixed-point steps per pixel of the snapped screen coordinates
constexpr int64_t kHalfPixel = 128;
constexpr uint32_t kNoTriangle = std::numeric_limits<uint32_t>::max();
constexpr float kInfinity = std::numeric_limits<float>::infinity();

Vec3 ToVec3(const std::array<float, 3>& p) { return {p[0], p[1], p[2]}; }

// A vertex of a (possibly clipped) triangle in camera space, with its weights in the original triangle.
struct ClipVertex {
  double cx, cy, d;  // along the camera's right and up axes, and depth along the viewing axis
  double b1, b2;     // weights of the original triangle's vertices 1 and 2 (vertex 0 has 1 - b1 - b2)
};

// The camera's projection in camera space, and the planes a triangle is clipped against: near, then the four
// sides of a guard band that extends the image by its own width and height on every side. The guard band only
// bounds the fixed-point coordinates (|x| <= 3 width, |y| <= 3 height, so edge functions fit in int64 for any
// image CheckCamera accepts); what lies outside the image is never drawn anyway.
class Projection {
 public:
  static constexpr int kPlanes = 5;

  explicit Projection(const Camera& c)
      : orthographic_(c.orthographic),
        half_width_(c.width * 0.5),
        half_height_(c.height * 0.5),
        near_(c.near_plane),
        guard_x_(half_width_ + c.width),
        guard_y_(half_height_ + c.height) {
    // The same scale factors as CameraModel, so that RenderMesh and CameraModel::Project agree.
    const std::array<double, 2> scale = ProjectionScale(c);
    sx_ = scale[0];
    sy_ = scale[1];
  }

  // >= 0 on the kept side of plane k.
  double Plane(int k, const ClipVertex& v) const {
    const double w = orthographic_ ? 1.0 : v.d;
    switch (k) {
      case 0:
        return v.d - near_;
      case 1:
        return guard_x_ * w + sx_ * v.cx;  // x >= -width
      case 2:
        return guard_x_ * w - sx_ * v.cx;  // x <= 2 width
      case 3:
        return guard_y_ * w - sy_ * v.cy;  // y >= -height
      default:
        return guard_y_ * w + sy_ * v.cy;  // y <= 2 height
    }
  }

  // Pixel coordinates of a vertex that passed the near plane (d > 0 for a perspective camera).
  double X(const ClipVertex& v) const { return half_width_ + sx_ * v.cx / (orthographic_ ? 1.0 : v.d); }
  double Y(const ClipVertex& v) const { return half_height_ - sy_ * v.cy / (orthographic_ ? 1.0 : v.d); }
  bool orthographic() const { return orthographic_; }

 private:
  bool orthographic_;
  double half_width_, half_height_, near_, guard_x_, guard_y_;
  double sx_, sy_;
};

// The point of segment (in, out) on plane k. Always computed from the kept end towards the dropped one, so
// that two triangles sharing an edge get bit-identical clipped points (no crack along the clip line).
ClipVertex Intersect(const Projection& p, int k, const ClipVertex& in, const ClipVertex& out) {
  const double f_in = p.Plane(k, in), f_out = p.Plane(k, out);
  const double t = f_in / (f_in - f_out);
  return {in.cx + t * (out.cx - in.cx), in.cy + t * (out.cy - in.cy), in.d + t * (out.d - in.d),
          in.b1 + t * (out.b1 - in.b1), in.b2 + t * (out.b2 - in.b2)};
}

// Vertex outcodes: bits 0-4 are the clip planes.
constexpr uint8_t kOutsidePlanes = (1 << Projection::kPlanes) - 1;
constexpr uint8_t kBeyondFar = 1 << 5;  // wholly beyond far is dropped; partly, per pixel
constexpr uint8_t kNotFinite = 1 << 6;

// Sutherland-Hodgman against every plane. A convex polygon gains at most one vertex per plane; rounding can
// make a sliver look non-convex, so there is room to spare, and a polygon that would still overflow (a sliver
// of no visible area) is dropped.
struct Polygon {
  static constexpr int kCapacity = 16;
  std::array<ClipVertex, kCapacity> v;
  int n = 0;
};

void Clip(const Projection& p, Polygon& poly) {
  for (int k = 0; k < Projection::kPlanes && poly.n > 0; ++k) {
    Polygon out;
    for (int i = 0; i < poly.n; ++i) {
      if (out.n + 2 > Polygon::kCapacity) {
        poly.n = 0;
        return;
      }
      const ClipVertex& a = poly.v[static_cast<size_t>(i)];
      const ClipVertex& b = poly.v[static_cast<size_t>((i + 1) % poly.n)];
      const bool a_in = p.Plane(k, a) >= 0, b_in = p.Plane(k, b) >= 0;
      if (a_in) out.v[static_cast<size_t>(out.n++)] = a;
      if (a_in != b_in)
        out.v[static_cast<size_t>(out.n++)] = a_in ? Intersect(p, k, a, b) : Intersect(p, k, b, a);
    }
    poly = out;
  }
}

// One triangle on screen, ready to scan: snapped vertices (1/256 pixel), ordered so that area > 0 (see
// EdgeFunction), attributes that are affine in screen space, and the pixel box to scan.
struct ScreenTriangle {
  std::array<int64_t, 3> x, y;
  // Ortho: depth, b1, b2 per vertex. Perspective: 1/depth, b1/depth, b2/depth (affine in screen space).
  std::array<double, 3> z, b1, b2;
  int64_t area;
  int32_t i0, i1, j0, j1;  // inclusive pixel box, already inside the image
};

// (b - a) x (p - a): twice the signed area of (a, b, p); exact in int64 inside the guard band.
int64_t EdgeFunction(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t px, int64_t py) {
  return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

// Top-left rule for area > 0 in y-down pixel coordinates: the interior lies below a top edge (dy == 0 and
// dx > 0) and right of a left edge (dy < 0). Centres exactly on such an edge are in; on other edges, out.
int64_t EdgeBias(int64_t ax, int64_t ay, int64_t bx, int64_t by) {
  const int64_t dx = bx - ax, dy = by - ay;
  return (dy < 0 || (dy == 0 && dx > 0)) ? 0 : -1;
}

// Nearest fixed-point step (halves round up); v is bounded by the guard band, so the conversion is safe.
int64_t Snap(double pixels) {
  const double v = pixels * kSubpixel + 0.5;
  const int64_t i = static_cast<int64_t>(v);
  return i - (static_cast<double>(i) > v ? 1 : 0);
}

// First and last pixel index whose centre (256 i + 128 in fixed point) lies in [lo, hi], clamped to [0, n).
void PixelRange(int64_t lo, int64_t hi, uint32_t n, int32_t* first, int32_t* last) {
  // Floor division that is right for negative numerators too.
  auto floor_div = [](int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
  const int64_t f = -floor_div(-(lo - kHalfPixel), 256);  // ceil((lo - 128) / 256)
  const int64_t l = floor_div(hi - kHalfPixel, 256);
  *first = static_cast<int32_t>(std::max<int64_t>(f, 0));
  *last = static_cast<int32_t>(std::min<int64_t>(l, int64_t{n} - 1));
}

// A vertex on screen: snapped position and the attributes that are affine in screen space.
struct ScreenVertex {
  int64_t x, y;
  double z, b1, b2;  // ortho: depth, b1, b2; perspective: 1/depth, b1/depth, b2/depth
};

ScreenVertex ToScreen(const Projection& p, const ClipVertex& v) {
  const double inv = p.orthographic() ? 1.0 : 1.0 / v.d;
  return {Snap(p.X(v)), Snap(p.Y(v)), p.orthographic() ? v.d : inv, v.b1 * inv, v.b2 * inv};
}

// The screen triangle (a, b, c); false when it has no area or covers no pixel centre of the image.
bool MakeScreenTriangle(const Camera& camera, const ScreenVertex& a, const ScreenVertex& b,
                        const ScreenVertex& c, ScreenTriangle& s) {
  s.area = EdgeFunction(a.x, a.y, b.x, b.y, c.x, c.y);
  if (s.area == 0) return false;
  PixelRange(std::min({a.x, b.x, c.x}), std::max({a.x, b.x, c.x}), camera.width, &s.i0, &s.i1);
  PixelRange(std::min({a.y, b.y, c.y}), std::max({a.y, b.y, c.y}), camera.height, &s.j0, &s.j1);
  if (s.i0 > s.i1 || s.j0 > s.j1) return false;
  const bool flip = s.area < 0;  // make the area positive by swapping the last two vertices
  const std::array<const ScreenVertex*, 3> v = {&a, flip ? &c : &b, flip ? &b : &c};
  for (size_t k = 0; k < 3; ++k) {
    s.x[k] = v[k]->x;
    s.y[k] = v[k]->y;
    s.z[k] = v[k]->z;
    s.b1[k] = v[k]->b1;
    s.b2[k] = v[k]->b2;
  }
  if (flip) s.area = -s.area;
  return true;
}

// What the scan leaves per pixel: the nearest triangle and the point on it; shading happens afterwards, once.
struct Fragments {
  std::vector<float> depth;
  std::vector<uint32_t> triangle;
  std::vector<std::array<float, 2>> weights;  // b1, b2 of the original triangle
};

// Scans the triangle's pixel box: z-test, and note triangle and weights where it is nearest.
void Scan(const ScreenTriangle& s, uint32_t triangle, const Camera& camera, Fragments& f) {
  const bool ortho = camera.orthographic;
  const double near = camera.near_plane, far = camera.far_plane;
  const double inv_area = 1.0 / static_cast<double>(s.area);
  // Edge k is opposite vertex k; its function, divided by the area, is vertex k's screen-space weight.
  const std::array<size_t, 3> from = {1, 2, 0}, to = {2, 0, 1};
  std::array<int64_t, 3> row_start, step_x, step_y, bias;
  const int64_t px0 = int64_t{s.i0} * 256 + kHalfPixel, py0 = int64_t{s.j0} * 256 + kHalfPixel;
  for (size_t k = 0; k < 3; ++k) {
    const int64_t ax = s.x[from[k]], ay = s.y[from[k]], bx = s.x[to[k]], by = s.y[to[k]];
    row_start[k] = EdgeFunction(ax, ay, bx, by, px0, py0);
    step_x[k] = -(by - ay) * 256;
    step_y[k] = (bx - ax) * 256;
    bias[k] = EdgeBias(ax, ay, bx, by);
  }
  const double dz1 = s.z[1] - s.z[0], dz2 = s.z[2] - s.z[0];
  const double db11 = s.b1[1] - s.b1[0], db12 = s.b1[2] - s.b1[0];
  const double db21 = s.b2[1] - s.b2[0], db22 = s.b2[2] - s.b2[0];
  for (int32_t j = s.j0; j <= s.j1; ++j) {
    std::array<int64_t, 3> e = row_start;
    const size_t row = size_t{static_cast<uint32_t>(j)} * camera.width;
    for (int32_t i = s.i0; i <= s.i1; ++i, e[0] += step_x[0], e[1] += step_x[1], e[2] += step_x[2]) {
      if (((e[0] + bias[0]) | (e[1] + bias[1]) | (e[2] + bias[2])) < 0) continue;
      const double l1 = static_cast<double>(e[1]) * inv_area, l2 = static_cast<double>(e[2]) * inv_area;
      const double z = s.z[0] + l1 * dz1 + l2 * dz2;
      const double depth = ortho ? z : 1.0 / z;
      if (!(depth >= near && depth <= far)) continue;
      const size_t index = row + static_cast<uint32_t>(i);
      const float fd = static_cast<float>(depth);
      if (!(fd < f.depth[index])) continue;
      const double scale = ortho ? 1.0 : depth;
      f.depth[index] = fd;
      f.triangle[index] = triangle;
      f.weights[index] = {static_cast<float>((s.b1[0] + l1 * db11 + l2 * db12) * scale),
                          static_cast<float>((s.b2[0] + l1 * db21 + l2 * db22) * scale)};
    }
    for (size_t k = 0; k < 3; ++k) row_start[k] += step_y[k];
  }
}

uint8_t ToByte(double c) { return static_cast<uint8_t>(std::clamp(c * 255.0 + 0.5, 0.0, 255.0)); }

// The mesh prepared for one camera.
struct MeshJob {
  const Mesh& mesh;
  const Camera& camera;
  const Shading& shading;
  CameraModel model;
  Projection projection;
  std::vector<ClipVertex> vertices;  // every mesh vertex in camera space
  std::vector<ScreenVertex> screen;  // and on screen, where its outcode is 0
  std::vector<uint8_t> outcodes;     // bit k: outside plane k; kBeyondFar; kNotFinite
  size_t triangle_count;             // triangles [0, triangle_count) are drawn (see the header)
};

// Clips, snaps and scans every triangle, in mesh order.
void Rasterize(const MeshJob& job, Fragments& f) {
  const Camera& camera = job.camera;
  const size_t n = job.vertices.size();
  for (size_t t = 0; t < job.triangle_count; ++t) {
    const std::array<uint32_t, 3>& tri = job.mesh.triangles[t];
    if (tri[0] >= n || tri[1] >= n || tri[2] >= n) continue;
    const uint8_t o0 = job.outcodes[tri[0]], o1 = job.outcodes[tri[1]], o2 = job.outcodes[tri[2]];
    if (((o0 | o1 | o2) & kNotFinite) || (o0 & o1 & o2)) continue;  // broken, or wholly outside one plane
    ScreenTriangle s;
    if (((o0 | o1 | o2) & kOutsidePlanes) ==
        0) {  // the common case: nothing to clip, vertices projected once
      std::array<ScreenVertex, 3> v = {job.screen[tri[0]], job.screen[tri[1]], job.screen[tri[2]]};
      // Weight 1 for its own vertex, premultiplied like ToScreen does.
      v[1].b1 = camera.orthographic ? 1.0 : v[1].z;
      v[2].b2 = camera.orthographic ? 1.0 : v[2].z;
      if (MakeScreenTriangle(camera, v[0], v[1], v[2], s)) {
        Scan(s, static_cast<uint32_t>(t), camera, f);
      }
      continue;
    }
    Polygon poly;
    poly.n = 3;
    for (size_t k = 0; k < 3; ++k) {
      poly.v[k] = job.vertices[tri[k]];
      poly.v[k].b1 = k == 1 ? 1 : 0;
      poly.v[k].b2 = k == 2 ? 1 : 0;
    }
    Clip(job.projection, poly);
    if (poly.n < 3) continue;
    std::array<ScreenVertex, Polygon::kCapacity> v;
    const size_t count = static_cast<size_t>(poly.n);
    for (size_t k = 0; k < count; ++k) v[k] = ToScreen(job.projection, poly.v[k]);
    for (size_t k = 1; k + 1 < count; ++k) {
      if (MakeScreenTriangle(camera, v[0], v[k], v[k + 1], s)) {
        Scan(s, static_cast<uint32_t>(t), camera, f);
      }
    }
  }
}

// Colours the covered pixels, once each.
void Shade(const MeshJob& job, const Fragments& f, RgbaImage& image) {
  const Mesh& mesh = job.mesh;
  const Shading& shading = job.shading;
  const Vec3 light = Normalized(shading.light_direction);
  for (uint32_t j = 0; j < job.camera.height; ++j) {
    for (uint32_t i = 0; i < job.camera.width; ++i) {
      const size_t index = size_t{j} * job.camera.width + i;
      const uint32_t t = f.triangle[index];
      if (t == kNoTriangle) continue;
      const std::array<float, 2>& b = f.weights[index];
      const std::array<float, 3> w = {1.0f - b[0] - b[1], b[0], b[1]};
      const Rgba8 albedo = SurfaceColour(mesh, t, w);
      uint8_t* out = image.at(i, j);
      out[3] = albedo[3];
      if (!shading.specular) {
        out[0] = albedo[0], out[1] = albedo[1], out[2] = albedo[2];
        continue;
      }
      const std::array<uint32_t, 3>& tri = mesh.triangles[t];
      const Vec3 p0 = ToVec3(mesh.positions[tri[0]]), p1 = ToVec3(mesh.positions[tri[1]]),
                 p2 = ToVec3(mesh.positions[tri[2]]);
      Vec3 point;
      for (size_t k = 0; k < 3; ++k) point[k] = w[0] * p0[k] + w[1] * p1[k] + w[2] * p2[k];
      const Vec3 v = job.model.DirectionToCamera(point);
      Vec3 n = Normalized(Cross(Sub(p1, p0), Sub(p2, p0)));
      if (Dot(n, v) < 0) n = {-n[0], -n[1], -n[2]};
      const double nl = Dot(n, light);
      double highlight = 0;
      if (nl > 0) {
        const Vec3 r = {2 * nl * n[0] - light[0], 2 * nl * n[1] - light[1], 2 * nl * n[2] - light[2]};
        const double rv = Dot(r, v);
        if (rv > 0) highlight = shading.specular_strength * std::pow(rv, shading.shininess);
      }
      const double lit = shading.ambient + shading.diffuse * std::max(0.0, nl);
      for (size_t k = 0; k < 3; ++k) out[k] = ToByte(albedo[k] / 255.0 * lit + highlight);
    }
  }
}

}  // namespace

RenderedView RenderMesh(const Mesh& mesh, const Camera& camera, const Shading& shading) {
  RenderedView view;
  if (!CheckCamera(camera).ok()) return view;
  MeshJob job{mesh, camera, shading, CameraModel(camera), Projection(camera), {}, {}, {}, 0};
  const Vec3 origin = job.model.position(), right = job.model.right(), up = job.model.up(),
             forward = job.model.forward();
  job.vertices.resize(mesh.positions.size());
  job.screen.resize(mesh.positions.size());
  job.outcodes.resize(mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3 d = Sub(ToVec3(mesh.positions[i]), origin);
    const ClipVertex v = {Dot(right, d), Dot(up, d), Dot(forward, d), 0, 0};
    job.vertices[i] = v;
    uint8_t outcode = 0;
    if (!std::isfinite(v.cx) || !std::isfinite(v.cy) || !std::isfinite(v.d)) {
      outcode = kNotFinite;
    } else {
      for (int k = 0; k < Projection::kPlanes; ++k) {
        if (job.projection.Plane(k, v) < 0) outcode = static_cast<uint8_t>(outcode | 1 << k);
      }
      if (v.d > camera.far_plane) outcode = static_cast<uint8_t>(outcode | kBeyondFar);
      if (outcode == 0 || outcode == kBeyondFar) job.screen[i] = ToScreen(job.projection, v);
    }
    job.outcodes[i] = outcode;
  }
  job.triangle_count = std::min<size_t>(mesh.triangles.size(), kNoTriangle);
  if (!mesh.triangle_textures.empty() && !mesh.textures.empty()) {
    job.triangle_count = std::min(job.triangle_count, mesh.triangle_textures.size());
  }

  const size_t pixels = size_t{camera.width} * camera.height;
  Fragments fragments;
  fragments.depth.assign(pixels, kInfinity);
  fragments.triangle.assign(pixels, kNoTriangle);
  fragments.weights.resize(pixels);
  view.colour = RgbaImage(camera.width, camera.height);
  Rasterize(job, fragments);
  Shade(job, fragments, view.colour);
  view.depth = std::move(fragments.depth);
  return view;
}

RenderedView RenderPointCloud(const PointCloud& cloud, const Camera& camera, double point_size) {
  RenderedView view;
  if (!CheckCamera(camera).ok()) return view;
  const CameraModel model(camera);
  view.colour = RgbaImage(camera.width, camera.height);
  view.depth.assign(size_t{camera.width} * camera.height, kInfinity);
  const bool coloured = cloud.colours.size() == cloud.positions.size();
  const double w = camera.width, h = camera.height;
  for (size_t p = 0; p < cloud.positions.size(); ++p) {
    const std::optional<ImagePoint> q = model.Project(cloud.positions[p]);
    if (!q || !std::isfinite(q->x) || !std::isfinite(q->y)) continue;
    if (!(q->depth >= camera.near_plane && q->depth <= camera.far_plane)) continue;
    const double side = point_size / model.PixelSize(q->depth);
    // Capped at twice the image's larger side: a bigger splat covers nothing more.
    const double n = std::clamp(std::round(side), 1.0, std::max(w, h) * 2 + 2);
    const double x0 = std::floor(q->x - n * 0.5 + 0.5), y0 = std::floor(q->y - n * 0.5 + 0.5);
    if (x0 >= w || y0 >= h || x0 + n <= 0 || y0 + n <= 0) continue;
    const uint32_t i0 = static_cast<uint32_t>(std::max(x0, 0.0)),
                   i1 = static_cast<uint32_t>(std::min(x0 + n, w));
    const uint32_t j0 = static_cast<uint32_t>(std::max(y0, 0.0)),
                   j1 = static_cast<uint32_t>(std::min(y0 + n, h));
    const float depth = static_cast<float>(q->depth);
    const Rgba8 colour = coloured ? cloud.colours[p] : Rgba8{255, 255, 255, 255};
    for (uint32_t j = j0; j < j1; ++j) {
      for (uint32_t i = i0; i < i1; ++i) {
        float& z = view.depth[size_t{j} * camera.width + i];
        if (!(depth < z)) continue;
        z = depth;
        std::copy(colour.begin(), colour.end(), view.colour.at(i, j));
      }
    }
  }
  return view;
}

}  // namespace oic
