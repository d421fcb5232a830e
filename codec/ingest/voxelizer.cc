#include "codec/ingest/voxelizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <numeric>
#include <vector>

#include "codec/ingest/triangle_box.h"
#include "decoder/morton.h"
#include "decoder/parallel_for.h"

namespace oic {
namespace {

// Slack added to every conservative range, in voxels: far above the rounding of the range arithmetic for grid
// coordinates up to 2^16, far below a voxel. Extra candidates only cost a test; a missed one would be a bug.
constexpr double kMargin = 1e-6;

Vec3d Sub(const Vec3d& p, const Vec3d& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
double Dot(const Vec3d& p, const Vec3d& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; }

// The cells i whose closed span [i, i + 1] meets the closed interval [lo, hi] are ceil(lo) - 1 .. floor(hi).
// Inputs are clamped first so that far-away coordinates cannot overflow the conversion.
int64_t FirstCell(double lo) { return static_cast<int64_t>(std::ceil(std::clamp(lo, -4.0, 70000.0))) - 1; }
int64_t LastCell(double hi) { return static_cast<int64_t>(std::floor(std::clamp(hi, -4.0, 70000.0))); }

// An inclusive range of cells on each axis.
struct CellBox {
  std::array<int64_t, 3> lo, hi;
};

// Barycentric weights of the point of triangle (a, b, c) nearest p (Ericson, Real-Time Collision Detection
// 5.1.5), with guards so that degenerate triangles give their nearest edge point instead of dividing by zero.
std::array<float, 3> NearestBarycentric(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = Sub(b, a), ac = Sub(c, a), ap = Sub(p, a);
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vec3d bp = Sub(p, b);
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) {
    const double v = d1 / (d1 - d3);
    return {static_cast<float>(1 - v), static_cast<float>(v), 0};
  }
  const Vec3d cp = Sub(p, c);
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) {
    const double w = d2 / (d2 - d6);
    return {static_cast<float>(1 - w), 0, static_cast<float>(w)};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, static_cast<float>(1 - w), static_cast<float>(w)};
  }
  const double sum = va + vb + vc;
  if (sum > 0) {
    const double v = vb / sum, w = vc / sum;
    return {static_cast<float>(1 - v - w), static_cast<float>(v), static_cast<float>(w)};
  }
  // Degenerate: the nearest point of the three edges.
  std::array<float, 3> best = {1, 0, 0};
  double best_d2 = std::numeric_limits<double>::infinity();
  const std::array<const Vec3d*, 3> v = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const Vec3d& s = *v[e];
    const Vec3d& t = *v[(e + 1) % 3];
    const Vec3d st = Sub(t, s);
    const double len2 = Dot(st, st);
    const double u = len2 > 0 ? std::clamp(Dot(Sub(p, s), st) / len2, 0.0, 1.0) : 0.0;
    const Vec3d q = {s[0] + u * st[0], s[1] + u * st[1], s[2] + u * st[2]};
    const Vec3d pq = Sub(p, q);
    const double dist2 = Dot(pq, pq);
    if (dist2 < best_d2) {
      best_d2 = dist2;
      best = {0, 0, 0};
      best[e] = static_cast<float>(1 - u);
      best[(e + 1) % 3] = static_cast<float>(u);
    }
  }
  return best;
}

// Calls visit(cell) for every cell of `clamp` that the triangle g may touch, a superset of the touched cells
// that stays within a few cells of the surface: O(area + perimeter) candidates, not O(bounding volume).
template <class Visit>
void ForEachCandidateCell(const std::array<Vec3d, 3>& g, const CellBox& clamp, Visit&& visit) {
  Vec3d mn, mx;
  CellBox box;
  for (int k = 0; k < 3; ++k) {
    mn[k] = std::min({g[0][k], g[1][k], g[2][k]});
    mx[k] = std::max({g[0][k], g[1][k], g[2][k]});
    box.lo[k] = std::max(FirstCell(mn[k]), clamp.lo[k]);
    box.hi[k] = std::min(LastCell(mx[k]), clamp.hi[k]);
    if (box.lo[k] > box.hi[k]) return;
  }
  const Vec3d e1 = Sub(g[1], g[0]), e2 = Sub(g[2], g[0]);
  const Vec3d n = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
  std::array<int64_t, 3> cell;

  if (n[0] == 0 && n[1] == 0 && n[2] == 0) {
    // A segment (or a point): walk the unit slabs along its dominant axis; inside one slab it moves by at
    // most one voxel on the other axes.
    int p = 0, q = 1;
    double longest = -1;
    for (int i = 0; i < 3; ++i) {
      const Vec3d edge = Sub(g[(i + 1) % 3], g[i]);
      if (Dot(edge, edge) > longest) {
        longest = Dot(edge, edge);
        p = i;
        q = (i + 1) % 3;
      }
    }
    const Vec3d s = Sub(g[q], g[p]);
    int d = 0;
    for (int k = 1; k < 3; ++k) {
      if (std::abs(s[k]) > std::abs(s[d])) d = k;
    }
    for (cell[d] = box.lo[d]; cell[d] <= box.hi[d]; ++cell[d]) {
      double t0 = 0, t1 = 1;
      if (s[d] != 0) {
        t0 = (std::max(static_cast<double>(cell[d]), mn[d]) - g[p][d]) / s[d];
        t1 = (std::min(static_cast<double>(cell[d] + 1), mx[d]) - g[p][d]) / s[d];
        if (t0 > t1) std::swap(t0, t1);
        t0 = std::clamp(t0, 0.0, 1.0);
        t1 = std::clamp(t1, 0.0, 1.0);
      }
      CellBox slab = box;
      for (int k = 0; k < 3; ++k) {
        if (k == d) continue;
        const double a0 = g[p][k] + t0 * s[k], a1 = g[p][k] + t1 * s[k];
        slab.lo[k] = std::max(FirstCell(std::min(a0, a1) - kMargin), box.lo[k]);
        slab.hi[k] = std::min(LastCell(std::max(a0, a1) + kMargin), box.hi[k]);
      }
      const int a = (d + 1) % 3, b = (d + 2) % 3;
      for (cell[a] = slab.lo[a]; cell[a] <= slab.hi[a]; ++cell[a]) {
        for (cell[b] = slab.lo[b]; cell[b] <= slab.hi[b]; ++cell[b]) visit(cell);
      }
    }
    return;
  }

  // The triangle's plane as a function of the two other axes: x_d = f0 + sa * x_a + sb * x_b. With d the
  // dominant normal axis, |sa|, |sb| <= 1, so a column meets the plane in at most a few cells.
  int d = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(n[k]) > std::abs(n[d])) d = k;
  }
  const int a = (d + 1) % 3, b = (d + 2) % 3;
  const double sa = -n[a] / n[d], sb = -n[b] / n[d];
  const double f0 = g[0][d] - sa * g[0][a] - sb * g[0][b];
  // How far the vertices sit off that plane through rounding (or a nearly degenerate, ill-conditioned
  // normal): the triangle is their convex hull, so no point of it is farther.
  double residual = 0;
  for (const Vec3d& v : g) residual = std::max(residual, std::abs(v[d] - (f0 + sa * v[a] + sb * v[b])));
  const double plane_margin = residual + kMargin;

  for (cell[a] = box.lo[a]; cell[a] <= box.hi[a]; ++cell[a]) {
    // The strip of this row, cut to the triangle's extent, and the triangle's b-extent inside it: from the
    // vertices in the strip and the edges' crossings of its two borders.
    const double a_lo = std::max(static_cast<double>(cell[a]), mn[a]);
    const double a_hi = std::min(static_cast<double>(cell[a] + 1), mx[a]);
    double b_lo = std::numeric_limits<double>::infinity(), b_hi = -b_lo;
    for (int i = 0; i < 3; ++i) {
      const Vec3d& p = g[i];
      const Vec3d& q = g[(i + 1) % 3];
      if (p[a] >= a_lo && p[a] <= a_hi) b_lo = std::min(b_lo, p[b]), b_hi = std::max(b_hi, p[b]);
      if (p[a] == q[a]) continue;
      for (const double x : {a_lo, a_hi}) {
        if ((p[a] - x) * (q[a] - x) > 0) continue;
        const double t = (x - p[a]) / (q[a] - p[a]);
        const double y = p[b] + t * (q[b] - p[b]);
        b_lo = std::min(b_lo, y);
        b_hi = std::max(b_hi, y);
      }
    }
    if (b_lo > b_hi) continue;  // only a rounding artefact could get here; the strip meets the triangle
    b_lo -= kMargin;
    b_hi += kMargin;
    const int64_t j0 = std::max(FirstCell(b_lo), box.lo[b]), j1 = std::min(LastCell(b_hi), box.hi[b]);
    const double fa_lo = std::min(sa * a_lo, sa * a_hi), fa_hi = std::max(sa * a_lo, sa * a_hi);
    for (cell[b] = j0; cell[b] <= j1; ++cell[b]) {
      const double c_lo = std::max(static_cast<double>(cell[b]), b_lo);
      const double c_hi = std::min(static_cast<double>(cell[b] + 1), b_hi);
      const double f_lo = f0 + fa_lo + std::min(sb * c_lo, sb * c_hi) - plane_margin;
      const double f_hi = f0 + fa_hi + std::max(sb * c_lo, sb * c_hi) + plane_margin;
      const int64_t k0 = std::max(FirstCell(f_lo), box.lo[d]), k1 = std::min(LastCell(f_hi), box.hi[d]);
      for (cell[d] = k0; cell[d] <= k1; ++cell[d]) visit(cell);
    }
  }
}

// About how many cells of `clamp` the triangle touches, so that hit buffers are allocated once: its area
// projected across the dominant normal axis plus a band along its edges (a small overestimate for every
// shape), never more than its bounding box's cross-section. The cross-section alone would count a long sliver
// across the grid as R^2 cells where it touches about R: 10^7 such triangles once asked for terabytes.
size_t EstimateHits(const std::array<Vec3d, 3>& g, const CellBox& clamp) {
  std::array<double, 3> extent;
  for (int k = 0; k < 3; ++k) {
    const int64_t lo = std::max(FirstCell(std::min({g[0][k], g[1][k], g[2][k]})), clamp.lo[k]);
    const int64_t hi = std::min(LastCell(std::max({g[0][k], g[1][k], g[2][k]})), clamp.hi[k]);
    if (hi < lo) return 0;
    extent[k] = static_cast<double>(hi - lo + 1);
  }
  const Vec3d e1 = Sub(g[1], g[0]), e2 = Sub(g[2], g[0]);
  const Vec3d n = {std::abs(e1[1] * e2[2] - e1[2] * e2[1]), std::abs(e1[2] * e2[0] - e1[0] * e2[2]),
                   std::abs(e1[0] * e2[1] - e1[1] * e2[0])};
  const int d = n[0] >= n[1] && n[0] >= n[2] ? 0 : (n[1] >= n[2] ? 1 : 2);
  double edges = 0;  // the perimeter in cells, by each edge's longest axis
  for (int i = 0; i < 3; ++i) {
    const Vec3d e = Sub(g[(i + 1) % 3], g[i]);
    edges += std::max({std::abs(e[0]), std::abs(e[1]), std::abs(e[2])});
  }
  const double cross_section = extent[(d + 1) % 3] * extent[(d + 2) % 3];
  return static_cast<size_t>(std::min(cross_section, 0.5 * n[d] + 2 * edges + 4));
}

struct TaskStats {
  uint64_t candidates = 0, hits = 0;
};

// The cells of task `task`: the block of Morton code `task` at the top split levels.
CellBox BlockOf(size_t task, int shift, int64_t r) {
  uint32_t bx, by, bz;
  MortonDecode(task, bx, by, bz);
  CellBox block;
  const std::array<uint32_t, 3> b = {bx, by, bz};
  for (int k = 0; k < 3; ++k) {
    block.lo[k] = int64_t{b[k]} << shift;
    block.hi[k] = std::min(((int64_t{b[k]} + 1) << shift) - 1, r - 1);
  }
  return block;
}

Status OutOfMemoryFor(const std::string& need) {
  return LimitExceeded("voxelize: out of memory: the system refused an allocation; the mesh needs ", need);
}

}  // namespace

VoxelizeMemory EstimateVoxelizeMemory(size_t vertices, size_t triangle_block_pairs, size_t hits,
                                      std::span<const size_t> task_hits, size_t threads) {
  VoxelizeMemory memory;
  memory.hits = hits;
  std::vector<size_t> largest(task_hits.begin(), task_hits.end());
  std::sort(largest.begin(), largest.end(), std::greater<>());
  uint64_t running = 0;
  for (size_t i = 0; i < largest.size() && i < std::max<size_t>(threads, 1); ++i) running += largest[i];
  running = std::min<uint64_t>(running, hits);
  memory.peak_bytes =
      24 * uint64_t{vertices} + 4 * uint64_t{triangle_block_pairs} + 32 * running + 24 * uint64_t{hits};
  return memory;
}

CubeMapping FitCubeMapping(const std::array<std::array<double, 3>, 2>& bounds, uint32_t resolution) {
  const double r = std::max<uint32_t>(resolution, 1);
  std::array<double, 3> extent;
  double longest = 0;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(bounds[0][k]) || !std::isfinite(bounds[1][k])) return CubeMapping{};
    extent[k] = std::max(0.0, bounds[1][k] - bounds[0][k]);
    longest = std::max(longest, extent[k]);
  }
  CubeMapping mapping;
  mapping.scale = longest > 0 ? longest / r : 1.0;
  for (int attempt = 0;; ++attempt) {
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      // Centre the shorter sides; origin <= min keeps the minimum at a grid coordinate >= 0.
      const double slack = std::max(0.0, r * mapping.scale - extent[k]);
      mapping.origin[k] = bounds[0][k] - slack / 2;
      // Where there is a voxel of room, move the side's middle onto a voxel centre: a flat model would
      // otherwise lie exactly on a grid plane (at R / 2 for even R) and mark the voxels on both sides of it.
      if (slack >= mapping.scale) {
        const double middle = (bounds[0][k] + extent[k] / 2 - mapping.origin[k]) / mapping.scale;
        mapping.origin[k] -= (std::floor(middle) + 0.5 - middle) * mapping.scale;
      }
      if ((bounds[1][k] - mapping.origin[k]) / mapping.scale >= r || bounds[0][k] < mapping.origin[k]) {
        inside = false;
      }
    }
    if (inside || attempt == 200) break;
    mapping.scale = attempt < 100 ? std::nextafter(mapping.scale, std::numeric_limits<double>::infinity())
                                  : mapping.scale * (1 + 1e-12);
  }
  return mapping;
}

namespace {

// The arrays of the mesh agree with each other and the mapping can place a grid.
Status CheckVoxelizeInput(const Mesh& mesh, uint32_t resolution, const CubeMapping& mapping) {
  OIC_RETURN_IF_ERROR(CheckResolution(resolution));
  if (!(mapping.scale > 0) || !std::isfinite(mapping.scale) || !std::isfinite(mapping.origin[0]) ||
      !std::isfinite(mapping.origin[1]) || !std::isfinite(mapping.origin[2])) {
    return InvalidArgument("voxelize: cube mapping must have a finite origin and a positive finite scale");
  }
  const size_t vertex_count = mesh.positions.size();
  if (!mesh.vertex_colours.empty() && mesh.vertex_colours.size() != vertex_count) {
    return InvalidArgument("voxelize: ", mesh.vertex_colours.size(), " vertex colours for ", vertex_count,
                           " vertices");
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != vertex_count) {
    return InvalidArgument("voxelize: ", mesh.uvs.size(), " uvs for ", vertex_count, " vertices");
  }
  if (!mesh.triangle_textures.empty() && mesh.triangle_textures.size() != mesh.triangles.size()) {
    return InvalidArgument("voxelize: ", mesh.triangle_textures.size(), " triangle texture indices for ",
                           mesh.triangles.size(), " triangles");
  }
  for (const Texture& texture : mesh.textures) {
    if (!texture.empty() &&
        texture.pixels.size() != static_cast<size_t>(texture.width) * static_cast<size_t>(texture.height)) {
      return InvalidArgument("voxelize: texture of ", texture.width, "x", texture.height, " has ",
                             texture.pixels.size(), " pixels");
    }
  }
  if (mesh.triangles.size() > std::numeric_limits<uint32_t>::max()) {
    return LimitExceeded("voxelize: more than 2^32 - 1 triangles");
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const uint32_t i : mesh.triangles[t]) {
      if (i >= vertex_count) {
        return InvalidArgument("voxelize: triangle ", t, " uses vertex ", i, " of ", vertex_count);
      }
    }
  }
  return Status::Ok();
}

// Grid coordinates of every vertex, once.
StatusOr<std::vector<Vec3d>> GridCoordinates(const Mesh& mesh, const CubeMapping& mapping) {
  std::vector<Vec3d> grid(mesh.positions.size());
  for (size_t i = 0; i < grid.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double p = mesh.positions[i][k];
      if (!std::isfinite(p)) return InvalidArgument("voxelize: vertex ", i, " has a non-finite coordinate");
      grid[i][k] = (p - mapping.origin[k]) / mapping.scale;
    }
  }
  return grid;
}

// Work is split by the top Morton levels of the grid: each task is one block of cells whose codes form a
// contiguous range, so the tasks' voxel sets concatenate in task order into the sorted result, whatever the
// number of threads. A triangle goes to every block its cell range reaches.
struct BlockSplit {
  int64_t r;          // the grid's side
  int shift;          // log2 of a block's side
  size_t task_count;  // blocks
};
BlockSplit SplitIntoBlocks(uint32_t resolution) {
  const int depth = DepthForResolution(resolution);
  const int split_levels = std::min(depth, 2);
  return {resolution, depth - split_levels, size_t{1} << (3 * split_levels)};
}

std::array<Vec3d, 3> TriangleGrid(const std::vector<Vec3d>& grid, const std::array<uint32_t, 3>& tri) {
  return {grid[tri[0]], grid[tri[1]], grid[tri[2]]};
}

// VoxelizeStats' counts of degenerate triangles and of triangles reaching outside the grid.
void CountDegenerateAndClipped(const Mesh& mesh, const std::vector<Vec3d>& grid, int64_t r,
                               VoxelizeStats& total) {
  for (const std::array<uint32_t, 3>& tri : mesh.triangles) {
    const Vec3d e1 = Sub(grid[tri[1]], grid[tri[0]]), e2 = Sub(grid[tri[2]], grid[tri[0]]);
    if (e1[1] * e2[2] == e1[2] * e2[1] && e1[2] * e2[0] == e1[0] * e2[2] && e1[0] * e2[1] == e1[1] * e2[0]) {
      ++total.degenerate_triangles;
    }
    for (int k = 0; k < 3; ++k) {
      const double mn = std::min({grid[tri[0]][k], grid[tri[1]][k], grid[tri[2]][k]});
      const double mx = std::max({grid[tri[0]][k], grid[tri[1]][k], grid[tri[2]][k]});
      if (mn < 0 || mx > static_cast<double>(r)) {
        ++total.clipped_triangles;
        break;
      }
    }
  }
}

// The triangles of each block: bucket b is items[start[b], start[b + 1]).
struct BlockBuckets {
  std::vector<size_t> start;
  std::vector<uint32_t> items;
  size_t size(size_t block) const { return start[block + 1] - start[block]; }
};

// The blocks a triangle's cell range reaches, inclusive per axis; false when it misses the grid.
bool BlockRange(const std::array<Vec3d, 3>& g, const BlockSplit& split, std::array<int64_t, 3>& lo,
                std::array<int64_t, 3>& hi) {
  for (int k = 0; k < 3; ++k) {
    const int64_t first = std::max<int64_t>(FirstCell(std::min({g[0][k], g[1][k], g[2][k]})), 0);
    const int64_t last = std::min<int64_t>(LastCell(std::max({g[0][k], g[1][k], g[2][k]})), split.r - 1);
    if (first > last) return false;
    lo[k] = first >> split.shift;
    hi[k] = last >> split.shift;
  }
  return true;
}

// A counting pass, then a filling pass.
BlockBuckets BucketTrianglesByBlock(const Mesh& mesh, const std::vector<Vec3d>& grid,
                                    const BlockSplit& split) {
  BlockBuckets buckets;
  buckets.start.assign(split.task_count + 1, 0);
  std::vector<size_t> fill;
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      std::partial_sum(buckets.start.begin(), buckets.start.end(), buckets.start.begin());
      buckets.items.resize(buckets.start[split.task_count]);
      fill.assign(buckets.start.begin(), buckets.start.end() - 1);
    }
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      std::array<int64_t, 3> lo, hi;
      if (!BlockRange(TriangleGrid(grid, mesh.triangles[t]), split, lo, hi)) continue;
      for (int64_t z = lo[2]; z <= hi[2]; ++z) {
        for (int64_t y = lo[1]; y <= hi[1]; ++y) {
          for (int64_t x = lo[0]; x <= hi[0]; ++x) {
            const uint64_t block =
                MortonEncode(static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(z));
            if (pass == 0) {
              ++buckets.start[block + 1];
            } else {
              buckets.items[fill[block]++] = static_cast<uint32_t>(t);
            }
          }
        }
      }
    }
  }
  return buckets;
}

// The hits (triangle-voxel contacts) expected in all and per block, for the memory estimate and the blocks'
// reservations.
struct HitEstimate {
  size_t hits = 0;  // each triangle once: a block's share of a triangle is estimated from all of it
  std::vector<size_t> task_hits;
};
HitEstimate EstimateBlockHits(const Mesh& mesh, const std::vector<Vec3d>& grid, const BlockSplit& split,
                              const BlockBuckets& buckets) {
  CellBox whole;
  for (int k = 0; k < 3; ++k) whole.lo[k] = 0, whole.hi[k] = split.r - 1;
  HitEstimate estimate;
  for (const std::array<uint32_t, 3>& tri : mesh.triangles)
    estimate.hits += EstimateHits(TriangleGrid(grid, tri), whole);
  estimate.task_hits.assign(split.task_count, 0);
  for (size_t task = 0; task < split.task_count; ++task) {
    const CellBox block = BlockOf(task, split.shift, split.r);
    for (size_t i = buckets.start[task]; i < buckets.start[task + 1]; ++i) {
      estimate.task_hits[task] += EstimateHits(TriangleGrid(grid, mesh.triangles[buckets.items[i]]), block);
    }
  }
  return estimate;
}

// The voxels of one block, from the triangles of its bucket, and what it counted.
VoxelSet VoxelizeBlock(const Mesh& mesh, const std::vector<Vec3d>& grid, uint32_t resolution,
                       const CubeMapping& mapping, const BlockSplit& split, const BlockBuckets& buckets,
                       size_t task, size_t reserve, bool uniform, TaskStats& ts) {
  const CellBox block = BlockOf(task, split.shift, split.r);
  VoxelSetBuilder builder(resolution, mapping);
  builder.Reserve(reserve);
  for (size_t i = buckets.start[task]; i < buckets.start[task + 1]; ++i) {
    const uint32_t t = buckets.items[i];
    const std::array<Vec3d, 3> g = TriangleGrid(grid, mesh.triangles[t]);
    const TriangleBoxTester tester(g[0], g[1], g[2], {0.5, 0.5, 0.5});
    ForEachCandidateCell(g, block, [&](const std::array<int64_t, 3>& cell) {
      ++ts.candidates;
      const Vec3d centre = {static_cast<double>(cell[0]) + 0.5, static_cast<double>(cell[1]) + 0.5,
                            static_cast<double>(cell[2]) + 0.5};
      if (!tester.Overlaps(centre)) return;
      ++ts.hits;
      const uint64_t code = MortonEncode(static_cast<uint32_t>(cell[0]), static_cast<uint32_t>(cell[1]),
                                         static_cast<uint32_t>(cell[2]));
      builder.Add(code, uniform ? mesh.base_colour
                                : SurfaceColour(mesh, t, NearestBarycentric(centre, g[0], g[1], g[2])));
    });
  }
  return builder.Finish();
}

// The blocks with triangles, biggest first, so that the last one to finish is small.
std::vector<size_t> BiggestBlocksFirst(const BlockBuckets& buckets, size_t task_count) {
  std::vector<size_t> order;
  for (size_t task = 0; task < task_count; ++task) {
    if (buckets.size(task) > 0) order.push_back(task);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t x, size_t y) { return buckets.size(x) > buckets.size(y); });
  return order;
}

// The blocks' voxel sets in block order (so in Morton order), each freed once copied.
VoxelSet ConcatenateBlocks(std::vector<VoxelSet>& results, uint32_t resolution, const CubeMapping& mapping) {
  VoxelSet set;
  set.resolution = resolution;
  set.mapping = mapping;
  size_t voxel_count = 0;
  for (const VoxelSet& part : results) voxel_count += part.codes.size();
  set.codes.reserve(voxel_count);
  set.colours.reserve(voxel_count);
  for (VoxelSet& part : results) {
    set.codes.insert(set.codes.end(), part.codes.begin(), part.codes.end());
    set.colours.insert(set.colours.end(), part.colours.begin(), part.colours.end());
    part = {};
  }
  return set;
}

StatusOr<VoxelSet> VoxelizeMeshUnguarded(const Mesh& mesh, uint32_t resolution, const CubeMapping& mapping,
                                         const VoxelizeOptions& options, VoxelizeStats* stats) {
  OIC_RETURN_IF_ERROR(CheckVoxelizeInput(mesh, resolution, mapping));
  OIC_ASSIGN_OR_RETURN(const std::vector<Vec3d> grid, GridCoordinates(mesh, mapping));
  const BlockSplit split = SplitIntoBlocks(resolution);
  VoxelizeStats total;
  total.triangles = mesh.triangles.size();
  CountDegenerateAndClipped(mesh, grid, split.r, total);
  const BlockBuckets buckets = BucketTrianglesByBlock(mesh, grid, split);

  // The peak memory (voxelizer.h): refused up front when it is over the caller's limit, named when the system
  // refuses it anyway.
  const HitEstimate estimate = EstimateBlockHits(mesh, grid, split, buckets);
  const unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads) : 0;
  const VoxelizeMemory memory =
      EstimateVoxelizeMemory(mesh.positions.size(), buckets.items.size(), estimate.hits, estimate.task_hits,
                             ResolveThreads(threads));
  total.estimate = memory;
  const std::string need =
      StrCat("about ", memory.peak_bytes >> 20, " MiB (", mesh.triangles.size(),
             " triangles at R = ", resolution, ", about ", memory.hits, " triangle-voxel contacts)");
  if (options.max_memory_bytes > 0 && memory.peak_bytes > options.max_memory_bytes) {
    return LimitExceeded("voxelize: the mesh needs ", need, ", over the memory limit of ",
                         options.max_memory_bytes >> 20, " MiB");
  }

  const bool uniform = HasUniformColour(mesh);
  std::vector<VoxelSet> results(split.task_count);
  std::vector<TaskStats> task_stats(split.task_count);
  const std::vector<size_t> order = BiggestBlocksFirst(buckets, split.task_count);
  const Status run = ParallelFor(order.size(), threads, [&](size_t i, size_t) {
    const size_t task = order[i];
    results[task] =
        VoxelizeBlock(mesh, grid, resolution, mapping, split, buckets, task,
                      std::min(estimate.task_hits[task], estimate.hits), uniform, task_stats[task]);
  });
  if (run.code() == StatusCode::kOutOfMemory) return OutOfMemoryFor(need);
  OIC_RETURN_IF_ERROR(run);

  for (const TaskStats& ts : task_stats) {
    total.candidates += ts.candidates;
    total.hits += ts.hits;
  }
  VoxelSet set = ConcatenateBlocks(results, resolution, mapping);
  if (stats != nullptr) *stats = total;
  return set;
}

}  // namespace

StatusOr<VoxelSet> VoxelizeMesh(const Mesh& mesh, uint32_t resolution, const CubeMapping& mapping,
                                const VoxelizeOptions& options, VoxelizeStats* stats) {
  try {
    return VoxelizeMeshUnguarded(mesh, resolution, mapping, options, stats);
  } catch (const std::bad_alloc&) {
    return OutOfMemory("voxelize: the system refused an allocation for ", mesh.triangles.size(),
                       " triangles and ", mesh.positions.size(), " vertices at R = ", resolution);
  }
}

}  // namespace oic
