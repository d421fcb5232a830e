#include "codec/ingest/voxelizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <vector>

#include "codec/ingest/mesh.h"
#include "codec/ingest/procedural.h"
#include "codec/ingest/triangle_box.h"
#include "decoder/morton.h"

namespace oic {
namespace {

const CubeMapping kUnitGrid{{0.0, 0.0, 0.0}, 1.0};  // voxel i spans [i, i + 1]: grid coordinates = positions

Mesh Translated(Mesh mesh, float dx, float dy, float dz) {
  for (auto& p : mesh.positions) p = {p[0] + dx, p[1] + dy, p[2] + dz};
  return mesh;
}

VoxelSet MustVoxelize(const Mesh& mesh, uint32_t resolution, const CubeMapping& mapping, int threads = 0,
                      VoxelizeStats* stats = nullptr) {
  VoxelizeOptions options;
  options.threads = threads;
  StatusOr<VoxelSet> set = VoxelizeMesh(mesh, resolution, mapping, options, stats);
  EXPECT_TRUE(set.ok()) << set.status().ToString();
  return set.ok() ? std::move(set).value() : VoxelSet{};
}

// The reference: the exact test on every cell of the triangle's bounding box (clamped to the grid), or of the
// whole grid. Grid coordinates are the positions (kUnitGrid).
std::vector<uint64_t> BruteForce(const Mesh& mesh, uint32_t r, bool whole_grid = false) {
  std::set<uint64_t> codes;
  for (const auto& tri : mesh.triangles) {
    std::array<Vec3d, 3> v;
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) v[i][k] = mesh.positions[tri[i]][k];
    }
    std::array<int64_t, 3> lo{}, hi{};
    for (int k = 0; k < 3; ++k) {
      const double mn = std::min({v[0][k], v[1][k], v[2][k]}), mx = std::max({v[0][k], v[1][k], v[2][k]});
      lo[k] = whole_grid ? 0 : std::max<int64_t>(0, static_cast<int64_t>(std::ceil(mn)) - 1);
      hi[k] = whole_grid ? r - 1 : std::min<int64_t>(r - 1, static_cast<int64_t>(std::floor(mx)));
    }
    for (int64_t z = lo[2]; z <= hi[2]; ++z) {
      for (int64_t y = lo[1]; y <= hi[1]; ++y) {
        for (int64_t x = lo[0]; x <= hi[0]; ++x) {
          const Vec3d mn = {double(x), double(y), double(z)}, mx = {mn[0] + 1, mn[1] + 1, mn[2] + 1};
          if (TriangleBoxOverlap(mn, mx, v[0], v[1], v[2])) {
            codes.insert(MortonEncode(uint32_t(x), uint32_t(y), uint32_t(z)));
          }
        }
      }
    }
  }
  return {codes.begin(), codes.end()};
}

// ---- triangle / box -------------------------------------------------------------------------------------

const Vec3d kBoxMin = {0, 0, 0}, kBoxMax = {1, 1, 1};

TEST(TriangleBoxTest, ClearlyInsideAndClearlyOutside) {
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {0.2, 0.2, 0.5}, {0.8, 0.3, 0.5}, {0.4, 0.7, 0.6}));
  EXPECT_FALSE(TriangleBoxOverlap(kBoxMin, kBoxMax, {3, 3, 3}, {4, 3, 3}, {3, 4, 3}));
  EXPECT_FALSE(TriangleBoxOverlap(kBoxMin, kBoxMax, {-2, 0.5, 0.5}, {-1, 0.5, 0.5}, {-1.5, 0.7, 0.2}));
  // A big triangle cutting straight through the box, all vertices far outside.
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {-10, -10, 0.5}, {10, -10, 0.5}, {0, 20, 0.5}));
}

TEST(TriangleBoxTest, PlaneSeparates) {
  // Bounding boxes overlap, but the triangle's plane x + y + z = 3.3 passes beyond the corner (1, 1, 1).
  EXPECT_FALSE(TriangleBoxOverlap(kBoxMin, kBoxMax, {3.3, 0, 0}, {0, 3.3, 0}, {0, 0, 3.3}));
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {2.9, 0, 0}, {0, 2.9, 0}, {0, 0, 2.9}));
}

TEST(TriangleBoxTest, OnlyAnEdgeAxisSeparates) {
  // Seen along z the triangle lies beyond the line x + y = 2.5, past the box's edge at x = y = 1; its
  // bounding box overlaps the box on every axis and its plane cuts the box, so only an edge x z-axis cross
  // product separates them.
  const Vec3d a = {2.5, 0, 0}, b = {0, 2.5, 1}, c = {2.5, 2.5, 0.5};
  EXPECT_FALSE(TriangleBoxOverlap(kBoxMin, kBoxMax, a, b, c));
  // The same shape moved to x + y = 1.5 reaches the box.
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {1.5, 0, 0}, {0, 1.5, 1}, {1.5, 1.5, 0.5}));
}

TEST(TriangleBoxTest, TouchingCounts) {
  // Lying in the top face plane.
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {-1, -1, 1}, {3, -1, 1}, {-1, 3, 1}));
  EXPECT_FALSE(
      TriangleBoxOverlap(kBoxMin, kBoxMax, {-1, -1, 1.000001}, {3, -1, 1.000001}, {-1, 3, 1.000001}));
  // One vertex on the corner (1, 1, 1), pointing away.
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {1, 1, 1}, {2, 1, 3}, {3, 2, 1}));
  EXPECT_FALSE(TriangleBoxOverlap(kBoxMin, kBoxMax, {1.001, 1, 1}, {2, 1, 3}, {3, 2, 1}));
  // An edge along the box edge x = 1, y = 1, in the diagonal plane x = y.
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {1, 1, 0}, {1, 1, 1}, {2, 2, 0.5}));
  // An edge crossing the face x = 1 diagonally, the rest outside.
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {1, -0.5, 0.5}, {1, 1.5, 0.5}, {2, 0.5, 0.5}));
}

TEST(TriangleBoxTest, DegenerateTriangles) {
  // Points.
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}));
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {1, 1, 0}, {1, 1, 0}, {1, 1, 0}));
  EXPECT_FALSE(TriangleBoxOverlap(kBoxMin, kBoxMax, {1.5, 0.5, 0.5}, {1.5, 0.5, 0.5}, {1.5, 0.5, 0.5}));
  // Segments: through the box along the diagonal, past its edge, touching its corner.
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {-1, -1, -1}, {2, 2, 2}, {0.5, 0.5, 0.5}));
  EXPECT_FALSE(TriangleBoxOverlap(kBoxMin, kBoxMax, {2.5, 0, 0.5}, {0, 2.5, 0.5}, {1.25, 1.25, 0.5}));
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {2, 0, 0.5}, {0, 2, 0.5}, {2, 0, 0.5}));
  // Bounding boxes overlap on every axis, but the segment misses: only a segment x axis cross product tells.
  EXPECT_FALSE(TriangleBoxOverlap(kBoxMin, kBoxMax, {-1, 0.5, 3.5}, {3.5, 0.5, -1}, {-1, 0.5, 3.5}));
  EXPECT_TRUE(TriangleBoxOverlap(kBoxMin, kBoxMax, {-1, 0.5, 2.5}, {2.5, 0.5, -1}, {-1, 0.5, 2.5}));
}

// ---- FitCubeMapping -------------------------------------------------------------------------------------

std::array<int64_t, 3> VoxelOf(const CubeMapping& m, uint32_t r, const std::array<double, 3>& p) {
  std::array<int64_t, 3> v;
  for (int k = 0; k < 3; ++k) {
    v[k] = static_cast<int64_t>(std::floor((p[k] - m.origin[k]) / m.scale));
    EXPECT_GE(v[k], 0);
    EXPECT_LT(v[k], int64_t{r});
  }
  return v;
}

TEST(FitCubeMappingTest, BoundsMapIntoTheGridAndVerticesNearTheirVoxelCentre) {
  const Mesh mesh = Translated(MakeTorusMesh(40, 20, 3.1f, 0.7f), 11.3f, -4.2f, 100.0f);
  const auto bounds = Bounds(mesh);
  int longest = 0;
  for (int k = 1; k < 3; ++k) {
    if (bounds[1][k] - bounds[0][k] > bounds[1][longest] - bounds[0][longest]) longest = k;
  }
  const double extent = bounds[1][longest] - bounds[0][longest];
  for (const uint32_t r : {1u, 2u, 7u, 64u, 1000u, 1024u}) {
    const CubeMapping m = FitCubeMapping(bounds, r);
    // The longest side spans exactly R voxels (up to the few-ulp nudge).
    EXPECT_NEAR(m.scale * r, extent, 1e-9 * extent);
    for (int corner = 0; corner < 8; ++corner) {
      std::array<double, 3> p;
      for (int k = 0; k < 3; ++k) p[k] = bounds[(corner >> k) & 1][k];
      VoxelOf(m, r, p);
    }
    // The maximum of the longest side lands in voxel R - 1, its minimum in voxel 0.
    EXPECT_EQ(VoxelOf(m, r, bounds[1])[longest], int64_t{r} - 1);
    EXPECT_EQ(VoxelOf(m, r, bounds[0])[longest], 0);
    for (const auto& q : mesh.positions) {
      const std::array<double, 3> p = {q[0], q[1], q[2]};
      const std::array<int64_t, 3> v = VoxelOf(m, r, p);
      const auto centre = m.VoxelCentre(Voxel{uint32_t(v[0]), uint32_t(v[1]), uint32_t(v[2])});
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(p[k] - centre[k]), 0.5 * m.scale * (1 + 1e-9));
    }
    // The shorter sides are centred to within half a voxel; where there is a voxel of room, their middle
    // sits on a voxel centre (so a flat side never lies on a grid plane).
    for (int k = 0; k < 3; ++k) {
      if (k == longest) continue;
      const double below = bounds[0][k] - m.origin[k];
      const double above = m.origin[k] + r * m.scale - bounds[1][k];
      EXPECT_LE(std::abs(below - above), m.scale * (1 + 1e-9));
      if (below + above >= m.scale) {
        const double middle = ((bounds[0][k] + bounds[1][k]) / 2 - m.origin[k]) / m.scale;
        EXPECT_NEAR(middle - std::floor(middle), 0.5, 1e-6) << "axis " << k << " R " << r;
      }
    }
  }
}

TEST(FitCubeMappingTest, ZeroExtents) {
  // Flat in z.
  CubeMapping m = FitCubeMapping({{{0, 0, 5}, {4, 2, 5}}}, 8);
  EXPECT_NEAR(m.scale, 0.5, 1e-12);
  // The plane sits in the middle of voxel layer 4 (grid z = 4.5), not on the grid plane z = 4 between layers.
  EXPECT_NEAR(m.origin[2] + 4.5 * m.scale, 5.0, 1e-12);
  EXPECT_EQ(VoxelOf(m, 8, {4, 2, 5})[0], 7);
  // One point: scale 1, the point in the middle voxel.
  m = FitCubeMapping({{{3, -2, 7}, {3, -2, 7}}}, 16);
  EXPECT_EQ(m.scale, 1.0);
  EXPECT_EQ(VoxelOf(m, 16, {3, -2, 7}), (std::array<int64_t, 3>{8, 8, 8}));
  m = FitCubeMapping({{{0, 0, 0}, {0, 0, 0}}}, 1);
  EXPECT_EQ(m.scale, 1.0);
  EXPECT_EQ(VoxelOf(m, 1, {0, 0, 0}), (std::array<int64_t, 3>{0, 0, 0}));
}

TEST(FitCubeMappingTest, AFlatModelFillsOneLayer) {
  // A square in a plane of constant z, fitted at an even R: one layer of R x R voxels, not two.
  Mesh quad;
  quad.positions = {{0, 0, 2}, {1, 0, 2}, {1, 1, 2}, {0, 1, 2}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  for (const uint32_t r : {8u, 64u}) {
    const CubeMapping m = FitCubeMapping(Bounds(quad), r);
    auto set = VoxelizeMesh(quad, r, m);
    ASSERT_TRUE(set.ok());
    EXPECT_EQ(set->codes.size(), uint64_t{r} * r) << r;
  }
}

TEST(FitCubeMappingTest, MaxFaceStaysInsideForAwkwardScales) {
  // Extents whose division by R rounds down would put the maximum at exactly R; the nudge prevents it.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-1000, 1000);
  for (int i = 0; i < 2000; ++i) {
    std::array<std::array<double, 3>, 2> b;
    for (int k = 0; k < 3; ++k) {
      const double x = coord(rng), y = coord(rng);
      b[0][k] = std::min(x, y);
      b[1][k] = std::max(x, y);
    }
    const uint32_t r = 1 + static_cast<uint32_t>(rng() % 4096);
    const CubeMapping m = FitCubeMapping(b, r);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT((b[1][k] - m.origin[k]) / m.scale, double(r));
      EXPECT_GE((b[0][k] - m.origin[k]) / m.scale, 0.0);
    }
  }
}

// ---- voxelization: exact counts -------------------------------------------------------------------------

TEST(VoxelizeTest, BoxInsideVoxelSlabs) {
  // Faces at 0.5 and 9.5: each face lies inside one layer of voxels, so the shell is the 10^3 cube minus its
  // 8^3 interior.
  const Mesh box = Translated(MakeBoxMesh({9, 9, 9}), 5, 5, 5);
  VoxelizeStats stats;
  const VoxelSet set = MustVoxelize(box, 16, kUnitGrid, 0, &stats);
  EXPECT_EQ(set.codes.size(), 1000u - 512u);
  EXPECT_EQ(set.codes, BruteForce(box, 16));
  EXPECT_EQ(stats.triangles, 12u);
  EXPECT_EQ(stats.clipped_triangles, 0u);
  EXPECT_EQ(set.colours.size(), set.codes.size());
  for (const uint64_t code : set.codes) {
    uint32_t x, y, z;
    MortonDecode(code, x, y, z);
    EXPECT_TRUE(x == 0 || x == 9 || y == 0 || y == 9 || z == 0 || z == 9) << x << " " << y << " " << z;
  }
}

TEST(VoxelizeTest, BoxOnGridPlanes) {
  // Faces on the planes 1 and 11: a face touches the voxel layers on both sides of its plane (0 and 1, 10 and
  // 11), and its rim touches the neighbours across the edges, so the shell is two voxels thick:
  // the 12^3 block [0, 11]^3 minus its 8^3 core [2, 9]^3 = 1728 - 512.
  const Mesh box = Translated(MakeBoxMesh({10, 10, 10}), 6, 6, 6);
  const VoxelSet set = MustVoxelize(box, 16, kUnitGrid);
  EXPECT_EQ(set.codes.size(), 1728u - 512u);
  EXPECT_EQ(set.codes, BruteForce(box, 16));
}

TEST(VoxelizeTest, BoxFillingTheGridExactly) {
  // [0, 10]^3 at R = 10: the layers beyond the faces (-1 and 10) are outside and dropped, leaving the
  // one-voxel shell of the grid. Touching the border is not clipping.
  const Mesh box = Translated(MakeBoxMesh({10, 10, 10}), 5, 5, 5);
  VoxelizeStats stats;
  const VoxelSet set = MustVoxelize(box, 10, kUnitGrid, 0, &stats);
  EXPECT_EQ(set.codes.size(), 1000u - 512u);
  EXPECT_EQ(stats.clipped_triangles, 0u);
}

TEST(VoxelizeTest, BoxHalfOutsideIsClipped) {
  // [-5, 5]^3 at R = 10: the faces at -5 are entirely outside; those at +5 touch layers 4 and 5 over [0, 5]
  // on the other axes, so the result is [0, 5]^3 minus [0, 3]^3 = 216 - 64.
  const Mesh box = MakeBoxMesh({10, 10, 10});
  VoxelizeStats stats;
  const VoxelSet set = MustVoxelize(box, 10, kUnitGrid, 0, &stats);
  EXPECT_EQ(set.codes.size(), 216u - 64u);
  EXPECT_EQ(set.codes, BruteForce(box, 10));
  EXPECT_EQ(stats.clipped_triangles, 12u);
}

TEST(VoxelizeTest, RightTriangleHandCount) {
  // Legs of n voxels from (1, 1) in the plane z = 0.5 (inside layer 0): {x >= 1, y >= 1, x + y <= n + 2}.
  // Voxel (i, j) touches it iff max(i, 1) + max(j, 1) <= n + 2 (its corner nearest the right angle is
  // inside), so columns i = 0 and i = 1 both map to a = 1 (likewise rows): count = #{a, b >= 1, a + b <= n +
  // 2} plus the doubled a = 1 and b = 1 lines: (n + 1)(n + 2) / 2 + 2 (n + 1) + 1. The hypotenuse passes
  // through voxel corners, and those voxels count (touching).
  for (const int n : {0, 1, 4, 6, 11}) {
    const float nf = static_cast<float>(n);
    const Mesh tri = MakeTriangleMesh({1, 1, 0.5f}, {1 + nf, 1, 0.5f}, {1, 1 + nf, 0.5f});
    const VoxelSet set = MustVoxelize(tri, 16, kUnitGrid);
    const size_t expected = size_t((n + 1) * (n + 2) / 2 + 2 * (n + 1) + 1);
    EXPECT_EQ(set.codes.size(), expected) << "n = " << n;
    EXPECT_EQ(set.codes, BruteForce(tri, 16, /*whole_grid=*/true)) << "n = " << n;
  }
}

// ---- voxelization against the brute-force reference ------------------------------------------------------

std::array<float, 3> RandomPoint(std::mt19937& rng, float lo, float hi) {
  std::uniform_real_distribution<float> d(lo, hi);
  return {d(rng), d(rng), d(rng)};
}

// Triangles of every awkward kind: big, small, slivers, exactly degenerate, on grid planes, partly outside.
std::vector<std::array<std::array<float, 3>, 3>> RandomTriangles(uint32_t seed, int count, float r) {
  std::mt19937 rng(seed);
  std::vector<std::array<std::array<float, 3>, 3>> out;
  for (int i = 0; i < count; ++i) {
    std::array<std::array<float, 3>, 3> t;
    const int kind = i % 7;
    if (kind == 0) {  // anywhere, also partly outside
      for (auto& v : t) v = RandomPoint(rng, -3, r + 3);
    } else if (kind == 1) {  // small
      const auto c = RandomPoint(rng, 0, r);
      for (auto& v : t) {
        const auto o = RandomPoint(rng, -1.5f, 1.5f);
        v = {c[0] + o[0], c[1] + o[1], c[2] + o[2]};
      }
    } else if (kind == 2) {  // sliver: the third vertex almost on the first edge
      t[0] = RandomPoint(rng, 0, r);
      t[1] = RandomPoint(rng, 0, r);
      const auto o = RandomPoint(rng, -1e-3f, 1e-3f);
      for (int k = 0; k < 3; ++k) t[2][k] = 0.5f * (t[0][k] + t[1][k]) + o[k];
    } else if (kind == 3) {  // a segment: a repeated vertex (exactly degenerate) or the midpoint (nearly)
      t[0] = RandomPoint(rng, 0, r);
      t[1] = RandomPoint(rng, 0, r);
      t[2] = i % 3 == 0 ? t[0] : t[1];
      if (i % 3 == 2) {
        for (int k = 0; k < 3; ++k) t[2][k] = 0.5f * (t[0][k] + t[1][k]);
      }
    } else if (kind == 4) {  // a point
      t[0] = t[1] = t[2] = RandomPoint(rng, 0, r);
    } else {  // integer and half-integer coordinates, often sharing a plane
      std::uniform_int_distribution<int> c(0, 2 * static_cast<int>(r));
      const int shared_axis = static_cast<int>(rng() % 3);
      const float plane = static_cast<float>(c(rng) / 2);
      for (auto& v : t) {
        for (int k = 0; k < 3; ++k) v[k] = static_cast<float>(c(rng)) * 0.5f;
        if (kind == 5) v[shared_axis] = plane;
      }
    }
    out.push_back(t);
  }
  return out;
}

Mesh MeshOf(const std::vector<std::array<std::array<float, 3>, 3>>& triangles) {
  Mesh mesh;
  for (const auto& t : triangles) {
    const uint32_t first = static_cast<uint32_t>(mesh.positions.size());
    for (const auto& v : t) mesh.positions.push_back(v);
    mesh.triangles.push_back({first, first + 1, first + 2});
  }
  return mesh;
}

TEST(VoxelizeTest, EachRandomTriangleMatchesBruteForce) {
  for (const uint32_t r : {32u, 37u}) {
    const auto triangles = RandomTriangles(r, 700, static_cast<float>(r));
    for (size_t i = 0; i < triangles.size(); ++i) {
      const Mesh mesh = MeshOf({triangles[i]});
      const VoxelSet set = MustVoxelize(mesh, r, kUnitGrid, 1);
      ASSERT_EQ(set.codes, BruteForce(mesh, r)) << "R " << r << " triangle " << i << " kind " << i % 7;
    }
  }
}

TEST(VoxelizeTest, SmallTrianglesMatchWholeGridBruteForce) {
  // The reference over the whole grid, so the bounding-box clamp of the other reference is checked too.
  const auto triangles = RandomTriangles(99, 60, 12.0f);
  for (size_t i = 0; i < triangles.size(); ++i) {
    const Mesh mesh = MeshOf({triangles[i]});
    ASSERT_EQ(MustVoxelize(mesh, 12, kUnitGrid, 1).codes, BruteForce(mesh, 12, true)) << "triangle " << i;
  }
}

TEST(VoxelizeTest, RandomSoupMatchesBruteForceWithAnyThreadCount) {
  const Mesh mesh = MeshOf(RandomTriangles(5, 400, 64.0f));
  const std::vector<uint64_t> expected = BruteForce(mesh, 64);
  for (const int threads : {1, 2, 3, 8}) {
    VoxelizeStats stats;
    const VoxelSet set = MustVoxelize(mesh, 64, kUnitGrid, threads, &stats);
    EXPECT_EQ(set.codes, expected) << threads << " threads";
    EXPECT_GT(stats.degenerate_triangles, 0u);
    EXPECT_GT(stats.clipped_triangles, 0u);
    EXPECT_GE(stats.hits, expected.size());
    EXPECT_GE(stats.candidates, stats.hits);
  }
}

TEST(VoxelizeTest, TwoThreadsGiveTheSameVoxelsAndColours) {
  const Mesh sphere = MakeSphereMesh(48, 1.0f);
  const CubeMapping m = FitCubeMapping(Bounds(sphere), 100);
  const VoxelSet one = MustVoxelize(sphere, 100, m, 1);
  const VoxelSet two = MustVoxelize(sphere, 100, m, 2);
  EXPECT_EQ(one.codes, two.codes);
  EXPECT_EQ(one.colours, two.colours);
  EXPECT_EQ(one.mapping, m);
  EXPECT_EQ(one.resolution, 100u);
  EXPECT_TRUE(std::is_sorted(one.codes.begin(), one.codes.end()));
  EXPECT_EQ(std::adjacent_find(one.codes.begin(), one.codes.end()), one.codes.end());
}

TEST(VoxelizeTest, EveryVertexVoxelIsOccupiedAndTheCostIsSurfaceNotVolume) {
  const Mesh sphere = MakeSphereMesh(64, 1.0f);
  const uint32_t r = 256;
  const CubeMapping m = FitCubeMapping(Bounds(sphere), r);
  VoxelizeStats stats;
  const VoxelSet set = MustVoxelize(sphere, r, m, 0, &stats);
  for (const auto& q : sphere.positions) {
    std::array<uint32_t, 3> v;
    for (int k = 0; k < 3; ++k) {
      v[k] = std::min<uint32_t>(r - 1, static_cast<uint32_t>(std::floor((q[k] - m.origin[k]) / m.scale)));
    }
    EXPECT_TRUE(std::binary_search(set.codes.begin(), set.codes.end(), MortonEncode(v[0], v[1], v[2])));
  }
  // A sphere of diameter 256 voxels has area 4 pi 128^2 ~ 206000 voxel faces; the shell holds a small
  // multiple of that, and the candidates stay within a small factor of the hits (a volume scan would be 16.7
  // M).
  EXPECT_GT(set.codes.size(), 150000u);
  EXPECT_LT(set.codes.size(), 800000u);
  EXPECT_LT(stats.candidates, 3 * stats.hits);
}

// Issue 15 item 5: the memory is estimated before the work, close to what is used, and a limit refuses it
// with the figures. Long slivers across the grid once reserved their bounding boxes' cross-sections (R^2
// each).
TEST(VoxelizeTest, MemoryIsEstimatedAndLimited) {
  const uint32_t r = 4096;
  Mesh slivers;
  for (uint32_t i = 0; i < 64; ++i) {
    const float t = static_cast<float>(i) / 64;
    const uint32_t base = static_cast<uint32_t>(slivers.positions.size());
    slivers.positions.push_back({0, t, 0});
    slivers.positions.push_back({1, t + 0.0001f, 1});
    slivers.positions.push_back({1, t, 0.9999f});
    slivers.triangles.push_back({base, base + 1, base + 2});
  }
  const Mesh sphere = MakeSphereMesh(64, 1.0f);
  for (const auto& [mesh, resolution] : {std::pair<const Mesh*, uint32_t>{&slivers, r}, {&sphere, 256u}}) {
    const CubeMapping m = FitCubeMapping({{{-1, -1, -1}, {1.5f, 1.5f, 1.5f}}}, resolution);
    VoxelizeStats stats;
    const VoxelSet set = MustVoxelize(*mesh, resolution, m, 2, &stats);
    SCOPED_TRACE(testing::Message() << "R=" << resolution << " hits " << stats.hits << " estimated "
                                    << stats.estimate.hits);
    EXPECT_GE(stats.estimate.hits, stats.hits / 2);
    EXPECT_LE(stats.estimate.hits, 4 * stats.hits + 64 * 8);
    EXPECT_GE(stats.estimate.peak_bytes, 24 * set.codes.size());

    VoxelizeOptions tight;
    tight.max_memory_bytes = stats.estimate.peak_bytes - 1;
    const auto refused = VoxelizeMesh(*mesh, resolution, m, tight, nullptr);
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.status().code(), StatusCode::kLimitExceeded);
    EXPECT_NE(refused.status().message().find(StrCat("triangles at R = ", resolution)), std::string::npos)
        << refused.status().message();
    EXPECT_NE(refused.status().message().find("over the memory limit of"), std::string::npos);
    VoxelizeOptions enough;
    enough.max_memory_bytes = stats.estimate.peak_bytes;
    EXPECT_TRUE(VoxelizeMesh(*mesh, resolution, m, enough, nullptr).ok());
  }
}

// ---- colour ---------------------------------------------------------------------------------------------

TEST(VoxelizeTest, GradientBoxColoursFollowPosition) {
  // Red ~ x, green ~ y, blue ~ z over the bounds. The short sides (22.4 and 14.4 voxels, centred) put their
  // faces inside voxel slabs, so the voxel set is as symmetric as the gradient.
  const Mesh box = MakeBoxMesh({2.0f, 1.4f, 0.9f});
  const uint32_t r = 32;
  const auto bounds = Bounds(box);
  const CubeMapping m = FitCubeMapping(bounds, r);
  const VoxelSet set = MustVoxelize(box, r, m);
  ASSERT_EQ(set.colours.size(), set.codes.size());
  ASSERT_FALSE(set.codes.empty());
  std::array<double, 3> mean = {0, 0, 0};
  for (size_t i = 0; i < set.codes.size(); ++i) {
    uint32_t x, y, z;
    MortonDecode(set.codes[i], x, y, z);
    const auto centre = m.VoxelCentre({x, y, z});
    for (int k = 0; k < 3; ++k) {
      const double extent = bounds[1][k] - bounds[0][k];
      const double f = std::clamp((centre[k] - bounds[0][k]) / extent, 0.0, 1.0);
      // The nearest surface point is within about a voxel of the centre: one voxel's worth of gradient.
      const double tolerance = 255.0 * m.scale / extent + 2.0;
      EXPECT_NEAR(set.colours[i][k], 255.0 * f, tolerance)
          << "voxel " << x << " " << y << " " << z << " ch " << k;
      mean[k] += set.colours[i][k];
    }
    EXPECT_EQ(set.colours[i][3], 255);
  }
  // The box is centred in the cube and its gradient is symmetric: every channel averages to mid-grey.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mean[k] / double(set.codes.size()), 127.5, 3.0) << "channel " << k;
}

TEST(VoxelizeTest, TriangleCornersTakeTheirVertexColour) {
  const Mesh tri = MakeTriangleMesh({0.5f, 0.5f, 0.5f}, {20.5f, 0.5f, 0.5f}, {0.5f, 20.5f, 0.5f});
  const VoxelSet set = MustVoxelize(tri, 32, kUnitGrid);
  auto colour_at = [&](uint32_t x, uint32_t y) {
    const auto it = std::lower_bound(set.codes.begin(), set.codes.end(), MortonEncode(x, y, 0));
    EXPECT_TRUE(it != set.codes.end() && *it == MortonEncode(x, y, 0));
    return set.colours[size_t(it - set.codes.begin())];
  };
  const Rgba8 red = colour_at(0, 0), green = colour_at(20, 0), blue = colour_at(0, 20);
  EXPECT_GT(red[0], 240);
  EXPECT_LT(red[1] + red[2], 15);
  EXPECT_GT(green[1], 240);
  EXPECT_GT(blue[2], 240);
  // Voxel (7, 7) near the centroid: its centre (7.5, 7.5) has weights 0.3, 0.35, 0.35.
  const Rgba8 mid = colour_at(7, 7);
  EXPECT_NEAR(mid[0], 0.30 * 255, 1.0);
  EXPECT_NEAR(mid[1], 0.35 * 255, 1.0);
  EXPECT_NEAR(mid[2], 0.35 * 255, 1.0);
}

TEST(VoxelizeTest, UniformAndMissingColour) {
  Mesh box = Translated(MakeBoxMesh({6, 6, 6}), 4, 4, 4);
  box.vertex_colours.clear();
  const VoxelSet white = MustVoxelize(box, 8, kUnitGrid);
  ASSERT_FALSE(white.codes.empty());
  for (const Rgba8& c : white.colours) EXPECT_EQ(c, (Rgba8{255, 255, 255, 255}));
  box.base_colour = {10, 20, 30, 200};
  const VoxelSet tinted = MustVoxelize(box, 8, kUnitGrid);
  EXPECT_EQ(tinted.codes, white.codes);
  for (const Rgba8& c : tinted.colours) EXPECT_EQ(c, (Rgba8{10, 20, 30, 200}));
}

TEST(VoxelizeTest, TexturedTriangleSamplesTheTexture) {
  // A quad over [0, 16]^2 at z = 0.5 with uv = position / 16; the texture's top four rows (v > 0.5) are red,
  // the bottom four blue. Bilinear filtering with wrapping blends the colours only within half a texel of the
  // middle and of the top / bottom edges, so voxels with y in [9, 14] are pure red and [1, 6] pure blue.
  Mesh quad;
  quad.positions = {{0, 0, 0.5f}, {16, 0, 0.5f}, {16, 16, 0.5f}, {0, 16, 0.5f}};
  quad.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  Texture texture;
  texture.width = 2;
  texture.height = 8;
  texture.pixels.assign(8, {255, 0, 0, 255});
  texture.pixels.resize(16, {0, 0, 255, 255});
  quad.textures.push_back(texture);
  const VoxelSet set = MustVoxelize(quad, 16, kUnitGrid);
  ASSERT_EQ(set.codes.size(), 256u);
  for (size_t i = 0; i < set.codes.size(); ++i) {
    uint32_t x, y, z;
    MortonDecode(set.codes[i], x, y, z);
    if (y >= 9 && y <= 14) {
      EXPECT_EQ(set.colours[i], (Rgba8{255, 0, 0, 255})) << x << " " << y;
    } else if (y >= 1 && y <= 6) {
      EXPECT_EQ(set.colours[i], (Rgba8{0, 0, 255, 255})) << x << " " << y;
    }
  }
  // Per-triangle textures: -1 turns the texture off for the second triangle (y > x), leaving white.
  quad.triangle_textures = {0, -1};
  const VoxelSet mixed = MustVoxelize(quad, 16, kUnitGrid);
  const auto it = std::lower_bound(mixed.codes.begin(), mixed.codes.end(), MortonEncode(2, 13, 0));
  ASSERT_TRUE(it != mixed.codes.end());
  EXPECT_EQ(mixed.colours[size_t(it - mixed.codes.begin())], (Rgba8{255, 255, 255, 255}));
}

// ---- errors ---------------------------------------------------------------------------------------------

TEST(VoxelizeTest, RejectsBadInput) {
  Mesh tri = MakeTriangleMesh({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_EQ(VoxelizeMesh(tri, 0, kUnitGrid).status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(VoxelizeMesh(tri, 70000, kUnitGrid).ok());
  EXPECT_EQ(VoxelizeMesh(tri, 8, CubeMapping{{0, 0, 0}, 0.0}).status().code(), StatusCode::kInvalidArgument);
  Mesh bad_index = tri;
  bad_index.triangles[0][2] = 3;
  EXPECT_EQ(VoxelizeMesh(bad_index, 8, kUnitGrid).status().code(), StatusCode::kInvalidArgument);
  Mesh nan = tri;
  nan.positions[1][1] = std::nanf("");
  EXPECT_EQ(VoxelizeMesh(nan, 8, kUnitGrid).status().code(), StatusCode::kInvalidArgument);
  Mesh colours = tri;
  colours.vertex_colours.pop_back();
  EXPECT_EQ(VoxelizeMesh(colours, 8, kUnitGrid).status().code(), StatusCode::kInvalidArgument);
  Mesh empty;
  StatusOr<VoxelSet> none = VoxelizeMesh(empty, 8, kUnitGrid);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->codes.empty());
}

// ---- procedural meshes and textures ---------------------------------------------------------------------

double SignedVolume(const Mesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.positions[t[0]];
    const auto& b = mesh.positions[t[1]];
    const auto& c = mesh.positions[t[2]];
    v += (double(a[0]) * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
          double(a[1]) * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
          double(a[2]) * (double(b[0]) * c[1] - double(b[1]) * c[0])) /
         6.0;
  }
  return v;
}

TEST(ProceduralTest, ShapesCountsAndOrientation) {
  const Mesh box = MakeBoxMesh({2, 3, 4});
  EXPECT_EQ(box.positions.size(), 8u);
  EXPECT_EQ(box.triangles.size(), 12u);
  EXPECT_NEAR(SignedVolume(box), 24.0, 1e-9);
  EXPECT_EQ(box.vertex_colours.size(), 8u);
  EXPECT_EQ(box.vertex_colours[0], (Rgba8{0, 0, 0, 255}));
  EXPECT_EQ(box.vertex_colours[7], (Rgba8{255, 255, 255, 255}));

  const Mesh sphere = MakeSphereMesh(32, 2.0f);
  EXPECT_EQ(sphere.triangles.size(), size_t(2 * 32 * (16 - 1)));
  EXPECT_EQ(sphere.positions.size(), size_t(2 + 32 * 15));
  EXPECT_NEAR(SignedVolume(sphere), 4.0 / 3.0 * std::numbers::pi * 8.0,
              0.05 * 4.0 / 3.0 * std::numbers::pi * 8.0);
  for (const auto& p : sphere.positions) EXPECT_NEAR(std::hypot(p[0], p[1], p[2]), 2.0, 1e-5);

  const Mesh torus = MakeTorusMesh(24, 12, 2.0f, 0.5f);
  EXPECT_EQ(torus.positions.size(), 24u * 12u);
  EXPECT_EQ(torus.triangles.size(), 2u * 24u * 12u);
  EXPECT_EQ(torus.vertex_colours.size(), torus.positions.size());
  const auto b = Bounds(torus);
  EXPECT_NEAR(b[1][0], 2.5, 1e-5);
  EXPECT_NEAR(b[1][2], 0.5, 1e-5);

  const Mesh clamped = MakeSphereMesh(1, 1.0f);  // raised to 3 segments, 2 stacks
  EXPECT_EQ(clamped.triangles.size(), 6u);
}

TEST(ProceduralTest, NamedModels) {
  for (const char* name : {"sphere", "torus", "box"}) {
    StatusOr<Mesh> mesh = MakeProceduralModel(name);
    ASSERT_TRUE(mesh.ok()) << name;
    EXPECT_FALSE(mesh->triangles.empty());
    EXPECT_NE(ProceduralModelNames().find(name), std::string::npos);
  }
  StatusOr<Mesh> unknown = MakeProceduralModel("teapot");
  EXPECT_EQ(unknown.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(unknown.status().message().find("sphere"), std::string::npos);
}

TEST(TextureTest, SampleConventionAndWrap) {
  Texture t;
  t.width = 2;
  t.height = 2;
  // Row 0 (top): red, green. Row 1 (bottom): blue, white.
  t.pixels = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 255}};
  EXPECT_EQ(t.Sample(0.25f, 0.75f), (Rgba8{255, 0, 0, 255}));   // top left
  EXPECT_EQ(t.Sample(0.75f, 0.75f), (Rgba8{0, 255, 0, 255}));   // top right
  EXPECT_EQ(t.Sample(0.25f, 0.25f), (Rgba8{0, 0, 255, 255}));   // bottom left: v = 0 is the bottom
  EXPECT_EQ(t.Sample(1.25f, -0.75f), (Rgba8{0, 0, 255, 255}));  // repeats
  EXPECT_EQ(t.Sample(0.5f, 0.75f), (Rgba8{128, 128, 0, 255}));  // halfway between red and green
  EXPECT_EQ(t.Sample(0.0f, 0.75f), (Rgba8{128, 128, 0, 255}));  // wraps across the left edge
  EXPECT_EQ(Texture{}.Sample(0.3f, 0.3f), (Rgba8{255, 255, 255, 255}));
}

}  // namespace
}  // namespace oic
