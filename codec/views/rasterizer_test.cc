#include "codec/views/rasterizer.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "codec/ingest/procedural.h"
#include "decoder/test_rng.h"

namespace oic {
namespace {

Vec3 ToVec3(const std::array<float, 3>& p) { return {p[0], p[1], p[2]}; }
std::array<float, 3> ToFloat3(const Vec3& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

Camera LookingAlong(bool orthographic, const Vec3& position, const Vec3& forward, float fov, uint32_t size,
                    float near, float far) {
  Camera c;
  c.position = ToFloat3(position);
  c.orientation = OrientationLookingAlong(forward, {0, 1, 0});
  c.field_of_view = {fov, fov};
  c.near_plane = near;
  c.far_plane = far;
  c.orthographic = orthographic;
  c.width = c.height = size;
  return c;
}

bool Covered(const RenderedView& v, uint32_t i, uint32_t j) {
  return std::isfinite(v.depth[size_t{j} * v.colour.width + i]);
}
float DepthAt(const RenderedView& v, uint32_t i, uint32_t j) {
  return v.depth[size_t{j} * v.colour.width + i];
}
size_t CoveredCount(const RenderedView& v) {
  size_t n = 0;
  for (float d : v.depth) n += std::isfinite(d) ? 1 : 0;
  return n;
}

// The ray through the centre of pixel (i, j): the point at depth t is p0 + t * dir.
struct Ray {
  Vec3 p0, dir;
};
Ray PixelRay(const CameraModel& m, uint32_t i, uint32_t j) {
  const double x = i + 0.5, y = j + 0.5;
  const Vec3 p0 = m.Unproject({x, y, 0}), p1 = m.Unproject({x, y, 1});
  return {p0, Sub(p1, p0)};
}
// Smallest depth at which the ray meets the sphere (centre 0, radius r); NaN when it misses.
double RaySphere(const Ray& ray, double r) {
  const double a = Dot(ray.dir, ray.dir), b = Dot(ray.dir, ray.p0), c = Dot(ray.p0, ray.p0) - r * r;
  const double disc = b * b - a * c;
  if (disc < 0) return std::numeric_limits<double>::quiet_NaN();
  return (-b - std::sqrt(disc)) / a;
}

// A quad (a, b, c, d) as two triangles, one colour.
Mesh Quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, Rgba8 colour) {
  Mesh m;
  m.positions = {ToFloat3(a), ToFloat3(b), ToFloat3(c), ToFloat3(d)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.vertex_colours.assign(4, colour);
  return m;
}
// b's triangles after a's.
Mesh Concat(const Mesh& a, const Mesh& b) {
  Mesh m = a;
  const uint32_t offset = static_cast<uint32_t>(a.positions.size());
  m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
  m.vertex_colours.insert(m.vertex_colours.end(), b.vertex_colours.begin(), b.vertex_colours.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return m;
}
Mesh Reversed(Mesh m) {
  std::reverse(m.triangles.begin(), m.triangles.end());
  return m;
}

// The sphere's tessellation bound: every point of the mesh lies between radius r - h and r, where h is the
// largest gap between the unit sphere and a triangle's plane (its vertices are on the sphere).
double TessellationGap(const Mesh& mesh, double r) {
  double h = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = ToVec3(mesh.positions[t[0]]), b = ToVec3(mesh.positions[t[1]]),
               c = ToVec3(mesh.positions[t[2]]);
    const Vec3 n = Normalized(Cross(Sub(b, a), Sub(c, a)));
    h = std::max(h, r - std::abs(Dot(n, a)));
  }
  return h;
}

void CheckSphereView(const Camera& camera, double expected_disc_pixels) {
  const double r = 1.0;
  const Mesh mesh = MakeSphereMesh(256, static_cast<float>(r));
  const double h = TessellationGap(mesh, r) + 1e-6;  // + float rounding of the vertices
  ASSERT_GT(h, 1e-5);
  ASSERT_LT(h, 1e-3);
  const RenderedView view = RenderMesh(mesh, camera);
  const RenderedView again = RenderMesh(mesh, camera);
  EXPECT_EQ(view.colour, again.colour);  // deterministic
  EXPECT_EQ(view.depth, again.depth);
  ASSERT_EQ(view.colour.width, camera.width);
  ASSERT_EQ(view.depth.size(), size_t{camera.width} * camera.height);
  const CameraModel m(camera);
  size_t checked = 0;
  for (uint32_t j = 0; j < camera.height; ++j) {
    for (uint32_t i = 0; i < camera.width; ++i) {
      const Ray ray = PixelRay(m, i, j);
      const double outer = RaySphere(ray, r * 1.001), inner = RaySphere(ray, r - h);
      if (std::isnan(outer)) {
        EXPECT_FALSE(Covered(view, i, j)) << i << "," << j;
        continue;
      }
      if (std::isnan(inner)) continue;  // the rim, where the polygonal silhouette may or may not cover
      ASSERT_TRUE(Covered(view, i, j)) << i << "," << j;
      // Snapping moves vertices by up to 1/512 pixel per axis; on a surface tilted by theta that shifts depth
      // by up to that times tan(theta).
      const double t = RaySphere(ray, r);
      const Vec3 hit = {ray.p0[0] + t * ray.dir[0], ray.p0[1] + t * ray.dir[1], ray.p0[2] + t * ray.dir[2]};
      const double cos_theta = std::abs(Dot(Normalized(hit), Normalized(ray.dir)));
      const double tan_theta = std::sqrt(1 - cos_theta * cos_theta) / cos_theta;
      const double eps = std::sqrt(2.0) / 512 * m.PixelSize(t) * tan_theta + 1e-5;
      const double d = DepthAt(view, i, j);
      EXPECT_GE(d, t - eps) << i << "," << j;
      EXPECT_LE(d, inner + eps) << i << "," << j;
      ++checked;
    }
  }
  for (uint32_t j = 0; j < camera.height; ++j) {
    for (uint32_t i = 0; i < camera.width; ++i) {
      ASSERT_EQ(view.colour.at(i, j)[3], Covered(view, i, j) ? 255 : 0) << i << "," << j;
    }
  }
  EXPECT_GT(checked, expected_disc_pixels * 0.9);
  EXPECT_NEAR(static_cast<double>(CoveredCount(view)) / expected_disc_pixels, 1.0, 0.01);
}

TEST(RasterizerTest, SphereDepthMatchesRaySphereOrthographic) {
  const Vec3 dir = Normalized({0.3, 0.5, 0.8});
  const Camera camera =
      LookingAlong(true, {5 * dir[0], 5 * dir[1], 5 * dir[2]}, {-dir[0], -dir[1], -dir[2]}, 2.5f, 200, 0, 10);
  const double radius_pixels = 200 / 2.5;
  CheckSphereView(camera, std::numbers::pi * radius_pixels * radius_pixels);
}

TEST(RasterizerTest, SphereDepthMatchesRaySpherePerspective) {
  const Vec3 dir = Normalized({-0.6, 0.2, 0.7});
  const float fov = static_cast<float>(40 * std::numbers::pi / 180);
  const Camera camera =
      LookingAlong(false, {4 * dir[0], 4 * dir[1], 4 * dir[2]}, {-dir[0], -dir[1], -dir[2]}, fov, 256, 1, 10);
  // The silhouette of a sphere centred on the viewing axis is a circle of angular radius asin(r / D).
  const double radius_pixels = 128 / std::tan(fov * 0.5) * std::tan(std::asin(1.0 / 4));
  CheckSphereView(camera, std::numbers::pi * radius_pixels * radius_pixels);
}

// Axis-aligned box, orthographic view down -Z: covered pixels are exactly those whose centre lies inside the
// rectangle, and the depth is that of the front face.
TEST(RasterizerTest, BoxSilhouetteIsTheAnalyticRectangle) {
  const Mesh box = MakeBoxMesh({2, 1, 0.5});
  Camera camera = LookingAlong(true, {0.013, -0.021, 5}, {0, 0, -1}, 4, 100, 0, 10);
  const RenderedView view = RenderMesh(box, camera);
  const CameraModel m(camera);
  size_t expected = 0;
  for (uint32_t j = 0; j < 100; ++j) {
    for (uint32_t i = 0; i < 100; ++i) {
      const Vec3 p = m.Unproject({i + 0.5, j + 0.5, 0});
      const bool inside = std::abs(p[0]) < 1 && std::abs(p[1]) < 0.5;
      expected += inside;
      ASSERT_EQ(Covered(view, i, j), inside) << i << "," << j;
      if (inside) {
        EXPECT_NEAR(DepthAt(view, i, j), 4.75, 1e-5);
        EXPECT_EQ(view.colour.at(i, j)[3], 255);
      } else {
        EXPECT_EQ(view.colour.at(i, j)[3], 0);
      }
    }
  }
  EXPECT_EQ(expected, 50u * 25u);  // 2 x 1 units at 25 pixels per unit
}

// A fan whose vertices and shared edges pass through pixel centres: every centre inside is drawn, by exactly
// one triangle (the one the top-left rule gives it), so the image does not depend on the drawing order.
TEST(RasterizerTest, SharedEdgesDrawnExactlyOnce) {
  // 1 world unit = 1 pixel; world (x, y) = pixel centre (50 + x, 50 - y) for x, y in Z + 0.5.
  const Camera camera = LookingAlong(true, {0, 0, 10}, {0, 0, -1}, 100, 100, 0, 20);
  const std::array<std::array<double, 2>, 8> ring = {
      {{30, 12}, {12, 30}, {-12, 30}, {-30, 12}, {-30, -12}, {-12, -30}, {12, -30}, {30, -12}}};
  Mesh fan;
  for (size_t k = 0; k < ring.size(); ++k) {
    const auto& a = ring[k];
    const auto& b = ring[(k + 1) % ring.size()];
    const uint32_t base = static_cast<uint32_t>(fan.positions.size());
    fan.positions.push_back({0.5f, 0.5f, 0});
    fan.positions.push_back({static_cast<float>(a[0] + 0.5), static_cast<float>(a[1] + 0.5), 0});
    fan.positions.push_back({static_cast<float>(b[0] + 0.5), static_cast<float>(b[1] + 0.5), 0});
    fan.triangles.push_back({base, base + 1, base + 2});
    const Rgba8 colour = {static_cast<uint8_t>(30 * k), static_cast<uint8_t>(255 - 30 * k), 7, 255};
    fan.vertex_colours.insert(fan.vertex_colours.end(), 3, colour);
  }
  const RenderedView forward = RenderMesh(fan, camera), backward = RenderMesh(Reversed(fan), camera);
  EXPECT_EQ(forward.colour, backward.colour);
  EXPECT_EQ(forward.depth, backward.depth);
  // Every centre strictly inside the octagon |x|, |y| < 30, |x| + |y| < 42 (relative to the fan's centre) is
  // covered.
  size_t on_edges = 0;
  for (int y = -29; y <= 29; ++y) {
    for (int x = -29; x <= 29; ++x) {
      if (std::abs(x) + std::abs(y) >= 42) continue;
      EXPECT_TRUE(Covered(forward, static_cast<uint32_t>(50 + x), static_cast<uint32_t>(49 - y)))
          << x << "," << y;
      // Centres on the inner edges towards (30, 12) and (12, 30), and their opposites.
      if ((x * 12 == y * 30) || (x * 30 == y * 12)) ++on_edges;
    }
  }
  EXPECT_GT(on_edges, 10u);  // the test does put centres on shared edges
}

// A jittered grid seen in perspective: no cracks anywhere inside, depth on the plane, order-independent.
TEST(RasterizerTest, JitteredGridHasNoCracks) {
  const int n = 24;
  TestRng rng(7);
  std::vector<std::array<float, 3>> grid;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const bool border = i == 0 || j == 0 || i == n || j == n;
      const double x = -1 + 2.0 * i / n + (border ? 0 : rng.Uniform(-0.3, 0.3) / n);
      const double y = -1 + 2.0 * j / n + (border ? 0 : rng.Uniform(-0.3, 0.3) / n);
      grid.push_back({static_cast<float>(x), static_cast<float>(y), 0});
    }
  }
  Mesh mesh;
  mesh.positions = grid;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const uint32_t a = static_cast<uint32_t>(j * (n + 1) + i), b = a + 1,
                     c = a + static_cast<uint32_t>(n + 1), d = c + 1;
      mesh.triangles.push_back({a, b, d});
      mesh.triangles.push_back({a, d, c});
    }
  }
  const Vec3 eye = {0.3, -2.2, 1.6};
  const Camera camera = LookingAlong(false, eye, Sub({0, 0, 0}, eye), 0.9f, 160, 0.5f, 10);
  const RenderedView a = RenderMesh(mesh, camera), b = RenderMesh(Reversed(mesh), camera);
  EXPECT_EQ(a.depth, b.depth);
  const CameraModel m(camera);
  size_t inside = 0;
  for (uint32_t j = 0; j < camera.height; ++j) {
    for (uint32_t i = 0; i < camera.width; ++i) {
      const Ray ray = PixelRay(m, i, j);
      const double t = -ray.p0[2] / ray.dir[2];  // the plane z = 0
      const double x = ray.p0[0] + t * ray.dir[0], y = ray.p0[1] + t * ray.dir[1];
      if (std::abs(x) < 0.98 && std::abs(y) < 0.98) {
        ++inside;
        ASSERT_TRUE(Covered(a, i, j)) << i << "," << j;
        EXPECT_NEAR(DepthAt(a, i, j), t, 1e-4 * t);
      } else if (std::abs(x) > 1.02 || std::abs(y) > 1.02) {
        EXPECT_FALSE(Covered(a, i, j)) << i << "," << j;
      }
    }
  }
  EXPECT_GT(inside, 5000u);
}

TEST(RasterizerTest, NearerSurfaceWinsInEitherOrder) {
  const Mesh red = Quad({-1, -1, 0}, {0.5, -1, 0}, {0.5, 1, 0}, {-1, 1, 0}, {255, 0, 0, 255});
  const Mesh green = Quad({-0.5, -1, 0.5}, {1, -1, 0.5}, {1, 1, 0.5}, {-0.5, 1, 0.5}, {0, 255, 0, 128});
  for (const bool ortho : {true, false}) {
    const Camera camera =
        LookingAlong(ortho, {0, 0, 5}, {0, 0, -1}, ortho ? 4.0f : 0.8f, 64, ortho ? 0.0f : 1.0f, 10);
    const CameraModel m(camera);
    for (const Mesh& mesh : {Concat(red, green), Concat(green, red)}) {
      const RenderedView v = RenderMesh(mesh, camera);
      // World x = 0 on the green quad's plane, and on the red quad's: both under the overlap.
      const auto g = m.Project({0, 0, 0.5}), r = m.Project({-0.75, 0, 0}),
                 only_green = m.Project({0.75, 0, 0.5});
      const auto px = [](const std::optional<ImagePoint>& p) { return static_cast<uint32_t>(p->x); };
      const auto py = [](const std::optional<ImagePoint>& p) { return static_cast<uint32_t>(p->y); };
      EXPECT_EQ(v.colour.at(px(g), py(g))[1], 255);
      EXPECT_EQ(v.colour.at(px(g), py(g))[0], 0);
      EXPECT_EQ(v.colour.at(px(g), py(g))[3], 128);  // alpha of the nearest surface
      EXPECT_NEAR(DepthAt(v, px(g), py(g)), 4.5, 1e-5);
      EXPECT_EQ(v.colour.at(px(r), py(r))[0], 255);
      EXPECT_NEAR(DepthAt(v, px(r), py(r)), 5.0, 1e-5);
      EXPECT_EQ(v.colour.at(px(only_green), py(only_green))[1], 255);
    }
  }
}

// A floor crossing the near plane and passing behind the camera: its visible part is drawn, with the right
// depth; what lies nearer than the near plane is not.
TEST(RasterizerTest, NearPlaneClipsTriangles) {
  const Mesh floor = Quad({-10, -1, 5}, {10, -1, 5}, {10, -1, -50}, {-10, -1, -50}, {200, 100, 50, 255});
  const float near = 1.5f;
  const Camera camera =
      LookingAlong(false, {0, 0, 0}, {0, 0, -1}, static_cast<float>(std::numbers::pi / 2), 64, near, 100);
  const RenderedView v = RenderMesh(floor, camera);
  const CameraModel m(camera);
  size_t drawn = 0, clipped = 0;
  for (uint32_t j = 0; j < 64; ++j) {
    for (uint32_t i = 0; i < 64; ++i) {
      const Ray ray = PixelRay(m, i, j);
      if (!(ray.dir[1] < 0)) {
        EXPECT_FALSE(Covered(v, i, j));
        continue;
      }
      const double t = 1 / -ray.dir[1], x = t * ray.dir[0];
      if (t > near + 0.01 && t < 49.9 && std::abs(x) < 9.9) {
        ASSERT_TRUE(Covered(v, i, j)) << i << "," << j;
        // 1/depth is affine on screen with slope 1 / sy = 1/32 per pixel along y here, and snapping moves
        // vertices by up to sqrt(2)/512 pixel: 1/depth is off by at most that product, depth by t^2 times it.
        EXPECT_NEAR(DepthAt(v, i, j), t, t * t / 32 * std::sqrt(2.0) / 512 + 1e-6 * t);
        ++drawn;
      } else if (t < near - 0.01) {
        EXPECT_FALSE(Covered(v, i, j)) << i << "," << j;
        ++clipped;
      }
    }
  }
  EXPECT_GT(drawn, 500u);
  EXPECT_GT(clipped, 100u);  // a band at the bottom is nearer than the near plane
}

// Triangles far larger than the view are clipped to the guard band: every pixel drawn, at the right depth.
TEST(RasterizerTest, HugeTrianglesCoverTheWholeView) {
  Mesh huge = MakeTriangleMesh({-1e6f, -1e6f, 0}, {1e6f, -1e6f, 0}, {0, 1e6f, 0});
  huge.vertex_colours.assign(3, {50, 60, 70, 255});
  for (const bool ortho : {true, false}) {
    const Camera camera = LookingAlong(ortho, {0.3, 0.2, 5}, {0, 0, -1}, ortho ? 4.0f : 1.0f, 32, 1, 10);
    const RenderedView v = RenderMesh(huge, camera);
    EXPECT_EQ(CoveredCount(v), 32u * 32u);
    for (float d : v.depth) EXPECT_NEAR(d, 5, 1e-5);
    EXPECT_EQ(v.colour.at(0, 31)[2], 70);
  }
}

TEST(RasterizerTest, DepthOutsideNearFarIsDropped) {
  const Mesh mesh = Concat(Quad({-1, -1, -3}, {1, -1, -3}, {1, 1, -3}, {-1, 1, -3}, {255, 0, 0, 255}),
                           Quad({-2, -2, -30}, {2, -2, -30}, {2, 2, -30}, {-2, 2, -30}, {0, 0, 255, 255}));
  const Camera camera = LookingAlong(true, {0, 0, 0}, {0, 0, -1}, 8, 32, 5, 20);
  EXPECT_EQ(CoveredCount(RenderMesh(mesh, camera)), 0u);
  // A quad from depth 3 to 30 (depth = 16.5 + 6.75 y): only the part with depth in [5, 20] is drawn.
  const Mesh slope = Quad({-2, -2, -3}, {2, -2, -3}, {2, 2, -30}, {-2, 2, -30}, {255, 0, 0, 255});
  const Camera wide = LookingAlong(true, {0, 0, 0}, {0, 0, -1}, 4, 64, 5, 20);
  const RenderedView v = RenderMesh(slope, wide);
  const CameraModel m(wide);
  size_t inside = 0;
  for (uint32_t j = 0; j < 64; ++j) {
    for (uint32_t i = 0; i < 64; ++i) {
      const double y = m.Unproject({i + 0.5, j + 0.5, 0})[1], depth = 16.5 + 6.75 * y;
      if (depth > 5.01 && depth < 19.99) {
        ASSERT_TRUE(Covered(v, i, j)) << i << "," << j;
        // Depth changes by 6.75 / 16 per pixel; snapping moves vertices by up to sqrt(2) / 512 pixel.
        EXPECT_NEAR(DepthAt(v, i, j), depth, 6.75 / 16 * std::sqrt(2.0) / 512 + 1e-5);
        ++inside;
      } else if (depth < 4.99 || depth > 20.01) {
        EXPECT_FALSE(Covered(v, i, j)) << i << "," << j;
      }
    }
  }
  EXPECT_GT(inside, 1000u);
  EXPECT_LT(inside, 64u * 60);
}

TEST(RasterizerTest, VertexColoursInterpolate) {
  const Mesh tri = MakeTriangleMesh({-1, -1, 0}, {1, -1, 0}, {-1, 1, 0});
  const Camera camera = LookingAlong(true, {0, 0, 2}, {0, 0, -1}, 2.2f, 50, 0, 5);
  const RenderedView v = RenderMesh(tri, camera);
  const CameraModel m(camera);
  size_t checked = 0;
  for (uint32_t j = 0; j < 50; ++j) {
    for (uint32_t i = 0; i < 50; ++i) {
      const Vec3 p = m.Unproject({i + 0.5, j + 0.5, 0});
      const double w1 = (p[0] + 1) / 2, w2 = (p[1] + 1) / 2, w0 = 1 - w1 - w2;
      if (w0 < 0.01 || w1 < 0.01 || w2 < 0.01) continue;
      ASSERT_TRUE(Covered(v, i, j));
      EXPECT_NEAR(v.colour.at(i, j)[0], 255 * w0, 1.01);
      EXPECT_NEAR(v.colour.at(i, j)[1], 255 * w1, 1.01);
      EXPECT_NEAR(v.colour.at(i, j)[2], 255 * w2, 1.01);
      ++checked;
    }
  }
  EXPECT_GT(checked, 800u);
}

// A checker texture on a quad receding from depth 2 to 8: at every pixel whose true uv lies well inside a
// checker cell, the colour is that cell's. Screen-space (affine) interpolation would miss by over a cell.
TEST(RasterizerTest, TextureIsPerspectiveCorrect) {
  const int cells = 8, texels = 64, per_cell = texels / cells;
  Texture texture;
  texture.width = texture.height = texels;
  for (int ty = 0; ty < texels; ++ty) {
    for (int tx = 0; tx < texels; ++tx) {
      const int cu = tx / per_cell, cv = (texels - 1 - ty) / per_cell;  // row 0 is v = 1
      texture.pixels.push_back(
          {static_cast<uint8_t>(cu * 32 + 16), static_cast<uint8_t>(cv * 32 + 16), 200, 255});
    }
  }
  const Vec3 a = {-1, -1, -2}, u_axis = {2, 0, 0}, v_axis = {0, 1.2, -6};
  auto corner = [&](double u, double v) {
    return Vec3{a[0] + u * u_axis[0] + v * v_axis[0], a[1] + u * u_axis[1] + v * v_axis[1],
                a[2] + u * u_axis[2] + v * v_axis[2]};
  };
  Mesh quad = Quad(corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1), {255, 255, 255, 255});
  quad.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  quad.textures = {texture};
  const Camera camera = LookingAlong(false, {0, 0, 0}, {0, 0, -1}, 1.2f, 128, 0.5f, 20);
  const RenderedView view = RenderMesh(quad, camera);
  const CameraModel m(camera);

  // Screen positions of the corners, for the affine comparison.
  std::array<ImagePoint, 4> s;
  const std::array<std::array<double, 2>, 4> uv = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  for (size_t k = 0; k < 4; ++k) s[k] = *m.Project(corner(uv[k][0], uv[k][1]));
  auto affine_uv = [&](double x, double y, std::array<double, 2>* out) {
    for (const std::array<size_t, 3> t : {std::array<size_t, 3>{0, 1, 2}, std::array<size_t, 3>{0, 2, 3}}) {
      const ImagePoint &p0 = s[t[0]], &p1 = s[t[1]], &p2 = s[t[2]];
      const double det = (p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y);
      const double l1 = ((x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (y - p0.y)) / det;
      const double l2 = ((p1.x - p0.x) * (y - p0.y) - (x - p0.x) * (p1.y - p0.y)) / det;
      if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
      for (size_t c = 0; c < 2; ++c)
        (*out)[c] = uv[t[0]][c] + l1 * (uv[t[1]][c] - uv[t[0]][c]) + l2 * (uv[t[2]][c] - uv[t[0]][c]);
      return true;
    }
    return false;
  };

  size_t checked = 0;
  double worst_affine_error = 0;
  for (uint32_t j = 0; j < 128; ++j) {
    for (uint32_t i = 0; i < 128; ++i) {
      // Solve p0 + t dir = a + u U + v V for (t, u, v) by Cramer's rule.
      const Ray ray = PixelRay(m, i, j);
      const Vec3 rhs = Sub(ray.p0, a), neg_dir = {-ray.dir[0], -ray.dir[1], -ray.dir[2]};
      const double det = Dot(u_axis, Cross(v_axis, neg_dir));
      const double u = Dot(rhs, Cross(v_axis, neg_dir)) / det;
      const double v = Dot(u_axis, Cross(rhs, neg_dir)) / det;
      if (!(u > 0.001 && u < 0.999 && v > 0.001 && v < 0.999)) continue;
      ASSERT_TRUE(Covered(view, i, j)) << i << "," << j;
      std::array<double, 2> affine;
      if (affine_uv(i + 0.5, j + 0.5, &affine)) {
        worst_affine_error = std::max({worst_affine_error, std::abs(affine[0] - u), std::abs(affine[1] - v)});
      }
      const double fu = u * cells - std::floor(u * cells), fv = v * cells - std::floor(v * cells);
      if (fu < 0.15 || fu > 0.85 || fv < 0.15 || fv > 0.85) continue;
      const int cu = static_cast<int>(u * cells), cv = static_cast<int>(v * cells);
      EXPECT_NEAR(view.colour.at(i, j)[0], cu * 32 + 16, 1) << i << "," << j;
      EXPECT_NEAR(view.colour.at(i, j)[1], cv * 32 + 16, 1) << i << "," << j;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_GT(worst_affine_error, 1.0 / cells);
}

// Phong on a grey sphere seen from +Z: the highlight sits where the normal bisects light and view directions.
TEST(RasterizerTest, SpecularHighlightWhereReflectionPredicts) {
  Mesh sphere = MakeSphereMesh(256, 1.0f);
  sphere.vertex_colours.clear();
  sphere.base_colour = {100, 100, 100, 255};
  const Camera camera = LookingAlong(true, {0, 0, 5}, {0, 0, -1}, 2.5f, 200, 0, 10);
  const CameraModel m(camera);
  Shading shading;
  shading.specular = true;
  const RenderedView lit = RenderMesh(sphere, camera, shading), unlit = RenderMesh(sphere, camera);
  const Vec3 l = Normalized(shading.light_direction), view_dir = {0, 0, 1};
  auto expected = [&](const Vec3& n) {
    const double nl = Dot(n, l);
    const Vec3 r = {2 * nl * n[0] - l[0], 2 * nl * n[1] - l[1], 2 * nl * n[2] - l[2]};
    const double spec = nl > 0 ? 0.6 * std::pow(std::max(0.0, Dot(r, view_dir)), 32) : 0;
    return 255 * (100 / 255.0 * (0.25 + 0.75 * std::max(0.0, nl)) + spec);
  };
  // The highlight: n = (l + v) / |l + v|; on the unit sphere that normal is the point.
  const Vec3 h = Normalized({l[0] + view_dir[0], l[1] + view_dir[1], l[2] + view_dir[2]});
  const ImagePoint hp = *m.Project(h);
  const uint32_t hi = static_cast<uint32_t>(hp.x), hj = static_cast<uint32_t>(hp.y);
  EXPECT_NEAR(lit.colour.at(hi, hj)[0], expected(h), 6);
  EXPECT_GT(lit.colour.at(hi, hj)[0], 230);
  EXPECT_EQ(unlit.colour.at(hi, hj)[0], 100);
  // The brightest pixel is within 3 pixels (a facet or so) of the prediction.
  uint32_t bi = 0, bj = 0;
  for (uint32_t j = 0; j < 200; ++j) {
    for (uint32_t i = 0; i < 200; ++i) {
      if (lit.colour.at(i, j)[0] > lit.colour.at(bi, bj)[0]) bi = i, bj = j;
      if (Covered(unlit, i, j)) {
        EXPECT_EQ(unlit.colour.at(i, j)[0], 100);  // unlit = the surface colour
      }
    }
  }
  EXPECT_LE(std::abs(static_cast<double>(bi) - hi), 3);
  EXPECT_LE(std::abs(static_cast<double>(bj) - hj), 3);
  // Away from the highlight the diffuse term rules; and a point facing away from the light gets the ambient.
  for (const Vec3& n : {Normalized({-0.3, 0.2, 0.93}), Normalized({-0.5, -0.6, 0.62})}) {
    const ImagePoint p = *m.Project(n);
    EXPECT_NEAR(lit.colour.at(static_cast<uint32_t>(p.x), static_cast<uint32_t>(p.y))[1], expected(n), 3);
  }
  EXPECT_NEAR(expected(Normalized({-0.5, -0.6, 0.62})), 25, 1);
}

// Two-sided: a quad seen from its back is drawn, and lit as from the front (the normal turns to the viewer).
TEST(RasterizerTest, BackFacesDrawnAndLitTowardsTheViewer) {
  const Mesh front = Quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {180, 180, 180, 255});
  Mesh back = front;
  for (auto& t : back.triangles) std::swap(t[1], t[2]);
  const Camera camera = LookingAlong(false, {0.2, 0.1, 3}, {-0.1, 0, -1}, 0.8f, 64, 0.5f, 10);
  Shading shading;
  shading.specular = true;
  shading.light_direction = {0.3, 0.2, 1};
  const RenderedView a = RenderMesh(front, camera, shading), b = RenderMesh(back, camera, shading);
  EXPECT_GT(CoveredCount(a), 2000u);
  EXPECT_EQ(a.depth, b.depth);
  // Lit from the front: 180 * (0.25 + 0.75 n.l) with n.l = 0.94, far above the ambient 45, on both sides.
  for (uint32_t j = 0; j < 64; ++j) {
    for (uint32_t i = 0; i < 64; ++i) {
      if (!Covered(a, i, j)) continue;
      EXPECT_GT(a.colour.at(i, j)[0], 165);
      // The same up to the rounding of the interpolated point (the weights come in another order).
      EXPECT_NEAR(a.colour.at(i, j)[0], b.colour.at(i, j)[0], 1);
    }
  }
}

TEST(RasterizerTest, BadTrianglesAreSkipped) {
  Mesh mesh = Quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {10, 20, 30, 255});
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  mesh.positions.push_back({nan, 0, 0});
  mesh.positions.push_back({0, inf, 0});
  mesh.vertex_colours.resize(mesh.positions.size(), {255, 0, 0, 255});
  mesh.triangles.insert(mesh.triangles.begin(),
                        {{0, 1, 99}, {4, 1, 2}, {5, 2, 3}, {0, 0, 2}, {0, 2, 0xFFFFFFFFu}});
  const Camera camera = LookingAlong(true, {0, 0, 5}, {0, 0, -1}, 4, 40, 0, 10);
  const RenderedView v = RenderMesh(mesh, camera);
  EXPECT_EQ(CoveredCount(v), 20u * 20u);
  EXPECT_EQ(v.colour.at(20, 20)[2], 30);
  // Per-triangle textures listed for fewer triangles than there are: the unlisted ones are skipped.
  Mesh textured = Quad({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {255, 255, 255, 255});
  textured.uvs.assign(4, {0.5f, 0.5f});
  textured.textures.push_back(Texture{1, 1, {{9, 8, 7, 255}}});
  textured.triangle_textures = {0};
  const RenderedView t = RenderMesh(textured, camera);
  EXPECT_GT(CoveredCount(t), 150u);
  EXPECT_LT(CoveredCount(t), 250u);
  // An invalid camera renders nothing.
  Camera bad = camera;
  bad.width = 0;
  EXPECT_EQ(RenderMesh(mesh, bad).colour.width, 0u);
  EXPECT_TRUE(RenderMesh(mesh, bad).depth.empty());
}

TEST(RasterizerTest, SplatsLandWhereProjectedNearestWins) {
  // 10 pixels per unit, so PixelSize is 0.1 at any depth.
  const Camera camera = LookingAlong(true, {0, 0, 5}, {0, 0, -1}, 10, 100, 0, 10);
  PointCloud cloud;
  cloud.positions = {{0.03, 0.02, 0}};
  cloud.colours = {{255, 0, 0, 255}};
  RenderedView v = RenderPointCloud(cloud, camera, 0.1);
  ASSERT_EQ(CoveredCount(v), 1u);
  EXPECT_TRUE(Covered(v, 50, 49));  // (50.3, 49.8)
  EXPECT_NEAR(DepthAt(v, 50, 49), 5, 1e-6);
  EXPECT_EQ(v.colour.at(50, 49)[0], 255);
  // 3 x 3 pixels: the centres within 1.5 pixels of (50.3, 49.8).
  v = RenderPointCloud(cloud, camera, 0.3);
  EXPECT_EQ(CoveredCount(v), 9u);
  for (uint32_t j = 48; j <= 50; ++j) {
    for (uint32_t i = 49; i <= 51; ++i) EXPECT_TRUE(Covered(v, i, j)) << i << "," << j;
  }
  // A nearer point on the same pixel wins whichever comes first.
  PointCloud two;
  two.positions = {{0.03, 0.02, 0}, {0.04, 0.01, 1}};
  two.colours = {{255, 0, 0, 255}, {0, 255, 0, 200}};
  for (int order = 0; order < 2; ++order) {
    v = RenderPointCloud(two, camera, 0.1);
    EXPECT_EQ(v.colour.at(50, 49)[1], 255);
    EXPECT_EQ(v.colour.at(50, 49)[3], 200);
    EXPECT_NEAR(DepthAt(v, 50, 49), 4, 1e-6);
    std::swap(two.positions[0], two.positions[1]);
    std::swap(two.colours[0], two.colours[1]);
  }
  // No colours: white. Outside [near, far]: dropped.
  PointCloud plain;
  plain.positions = {{0, 0, 0}, {1, 1, 6}, {1, 1, -6}};
  v = RenderPointCloud(plain, camera, 0.1);
  EXPECT_EQ(CoveredCount(v), 1u);
  EXPECT_EQ(v.colour.at(50, 50)[0], 255);
  EXPECT_EQ(v.colour.at(50, 50)[3], 255);
}

TEST(RasterizerTest, SplatFootprintFollowsPerspectiveDepth) {
  const Camera camera =
      LookingAlong(false, {0, 0, 0}, {0, 0, -1}, static_cast<float>(std::numbers::pi / 3), 101, 1, 100);
  const CameraModel m(camera);
  PointCloud cloud;
  cloud.positions = {{0.2, -0.1, -10}, {-0.5, 0.3, -40}};
  const RenderedView v = RenderPointCloud(cloud, camera, 0.5);
  const double near_side = std::round(0.5 / m.PixelSize(10)),
               far_side = std::max(1.0, std::round(0.5 / m.PixelSize(40)));
  ASSERT_EQ(near_side, 4.0);
  ASSERT_EQ(far_side, 1.0);
  EXPECT_EQ(CoveredCount(v), 16u + 1u);
  const ImagePoint p = *m.Project(cloud.positions[0]);
  const uint32_t i0 = static_cast<uint32_t>(std::floor(p.x - 1.5)),
                 j0 = static_cast<uint32_t>(std::floor(p.y - 1.5));
  for (uint32_t j = j0; j < j0 + 4; ++j) {
    for (uint32_t i = i0; i < i0 + 4; ++i) EXPECT_NEAR(DepthAt(v, i, j), 10, 1e-5) << i << "," << j;
  }
}

}  // namespace
}  // namespace oic
