#include "renderer/voxel_geometry.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "decoder/camera.h"
#include "decoder/morton.h"
#include "decoder/parallel_for.h"
#include "decoder/voxel_views.h"

namespace oic {
namespace {

constexpr int kBrick = 8;
constexpr int kReach = 3;                     // the farthest a neighbour can be along an axis (>= radius)
constexpr int kWindow = kBrick + 2 * kReach;  // a brick and its margin, per axis
static_assert(kPlaneFitRadius <= kReach);
constexpr size_t kBrickChunk = 64;  // bricks per work unit (a fixed split: see FitPlanes)
constexpr size_t kVoxelChunk = size_t{1} << 14;

// v in [-1, 1] times kUnitScale, rounded half away from zero.
int16_t ToUnit(double v) {
  const double x = std::clamp(v, -1.0, 1.0) * kUnitScale;
  return static_cast<int16_t>(x >= 0 ? x + 0.5 : x - 0.5);
}

// Local coordinate `axis` (0 x, 1 y, 2 z) of the voxel with local Morton code m (9 bits).
constexpr int LocalCoordinate(uint32_t m, int axis) {
  return static_cast<int>(((m >> axis) & 1) | ((m >> (axis + 2)) & 2) | ((m >> (axis + 4)) & 4));
}

// The 512-bit brick masks of the voxels whose local coordinate along `axis` is < kReach (low) or >= kBrick -
// kReach (high): the only ones a neighbouring brick on that side can reach.
struct MarginMasks {
  std::array<uint64_t, 8> all{}, low[3]{}, high[3]{};
  constexpr MarginMasks() {
    for (uint32_t m = 0; m < 512; ++m) {
      all[m / 64] |= uint64_t{1} << (m % 64);
      for (int a = 0; a < 3; ++a) {
        if (LocalCoordinate(m, a) < kReach) low[a][m / 64] |= uint64_t{1} << (m % 64);
        if (LocalCoordinate(m, a) >= kBrick - kReach) high[a][m / 64] |= uint64_t{1} << (m % 64);
      }
    }
  }
};
constexpr MarginMasks kMargins;

// The ten sums a plane fit needs over a set of cells at offsets (x, y, z) from the centre: the count, the
// sums of x, y, z, and of x^2, y^2, z^2, xy, xz, yz, in 16-bit lanes (a ball holds at most 81 cells of
// offsets up to 3, so every sum fits), two vectors of eight so that SSE2 keeps both in registers.
using Lanes = int16_t __attribute__((vector_size(16)));
struct Sums {
  Lanes low, high;
};
enum SumLane { kCount, kX, kY, kZ, kXX, kYY, kZZ, kXY, kXZ = 8, kYZ };

// The ball as rows: row r holds the cells (-w..w, dy, dz); its table, indexed by the row's 2w + 1 occupancy
// bits, holds their Sums.
struct BallRow {
  int dy, dz, w;
  uint32_t mask;  // (1 << (2w + 1)) - 1
  size_t table;   // the offset of its table in Ball::sums
};
struct Ball {
  std::vector<BallRow> rows;
  std::vector<Sums> sums;
};
Ball MakeBall(double radius) {
  Ball ball;
  for (int dz = -kReach; dz <= kReach; ++dz) {
    for (int dy = -kReach; dy <= kReach; ++dy) {
      const double left = radius * radius - dy * dy - dz * dz;
      if (left < 0) continue;
      const int w = std::min(kReach, static_cast<int>(std::floor(std::sqrt(left))));
      const uint32_t entries = 1u << (2 * w + 1);
      ball.rows.push_back({dy, dz, w, entries - 1, ball.sums.size()});
      for (uint32_t m = 0; m < entries; ++m) {
        Sums t = {};
        for (int b = 0; b <= 2 * w; ++b) {
          if (!(m & (1u << b))) continue;
          const int x = b - w;
          const int v[10] = {1, x, dy, dz, x * x, dy * dy, dz * dz, x * dy, x * dz, dy * dz};
          for (int k = 0; k < 8; ++k) t.low[k] = static_cast<int16_t>(t.low[k] + v[k]);
          for (int k = 8; k < 10; ++k) t.high[k - 8] = static_cast<int16_t>(t.high[k - 8] + v[k]);
        }
        ball.sums.push_back(t);
      }
    }
  }
  return ball;
}

// The eigenvector of the symmetric positive semi-definite matrix {a00, a11, a22, a01, a02, a12} with the
// smallest eigenvalue λ0, and 1 - λ0 / λ1 (λ1 the middle one). The adjugate of a has the same eigenvectors
// with eigenvalues λ1 λ2 >= λ0 λ2 >= λ0 λ1, so power iteration on it converges to that eigenvector by a
// factor λ0 / λ1 per step, from its longest column (the cross product of two rows of a): fast where the cells
// are flat, and there is no plane to fit where they are not.
constexpr int kPowerSteps = 3;
struct Eigen {
  std::array<float, 3> vector{};
  float flatness = 0;
};
Eigen SmallestEigenvector(const std::array<float, 6>& a) {
  using V = std::array<float, 3>;
  // The adjugate (a symmetric matrix too): the cofactors of a.
  const float c00 = a[1] * a[2] - a[5] * a[5], c11 = a[0] * a[2] - a[4] * a[4],
              c22 = a[0] * a[1] - a[3] * a[3];
  const float c01 = a[4] * a[5] - a[3] * a[2], c02 = a[3] * a[5] - a[4] * a[1],
              c12 = a[3] * a[4] - a[0] * a[5];
  auto times = [&](const V& v) {
    return V{c00 * v[0] + c01 * v[1] + c02 * v[2], c01 * v[0] + c11 * v[1] + c12 * v[2],
             c02 * v[0] + c12 * v[1] + c22 * v[2]};
  };
  auto norm2 = [](const V& v) { return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]; };
  V v = {c00, c01, c02};
  for (const V& column : {V{c01, c11, c12}, V{c02, c12, c22}}) {
    if (norm2(column) > norm2(v)) v = column;
  }
  // The steps multiply the length by at most (trace^2)^3: far from overflow for a covariance of cells.
  for (int i = 0; i < kPowerSteps; ++i) v = times(v);
  const float n2 = norm2(v);
  if (!(n2 > 0) || !std::isfinite(n2)) return {};
  const float inv = 1 / std::sqrt(n2);
  for (float& x : v) x *= inv;
  // λ0 by the Rayleigh quotient; λ1 and λ2 the roots of x^2 - (trace - λ0) x + (minors - λ0 (trace - λ0)).
  const V av = {a[0] * v[0] + a[3] * v[1] + a[4] * v[2], a[3] * v[0] + a[1] * v[1] + a[5] * v[2],
                a[4] * v[0] + a[5] * v[1] + a[2] * v[2]};
  const float l0 = std::max(0.0f, v[0] * av[0] + v[1] * av[1] + v[2] * av[2]);
  const float rest = a[0] + a[1] + a[2] - l0, product = c00 + c11 + c22 - l0 * rest;
  const float l1 = (rest - std::sqrt(std::max(rest * rest - 4 * product, 0.0f))) / 2;
  if (!(l1 > 0)) return {};
  int major = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(v[k]) > std::abs(v[major])) major = k;
  }
  const float s = v[major] < 0 ? -1.0f : 1.0f;
  return {{v[0] * s, v[1] * s, v[2] * s}, 1 - l0 / l1};
}

// Where the cells are not flat (a crease, a corner), the plane through the voxel that most of them lie in:
// iteratively reweighted least squares, each cell weighted by 1 / (1 + (d / kCreaseScale)^2), d its
// distance from the current plane through the voxel's centre, so that the cells of the other side of a
// crease drop out.
constexpr float kCreaseScale = 0.5f;
constexpr int kCreaseSteps = 3;
// A plane patch of voxels has flatness 0.85 to 0.95 (their thickness against their spread); below 0.8 the
// cells bend.
constexpr double kCreaseFlatness = 0.8;
std::array<float, 3> RefinePlane(const uint32_t* rows, int x, int y, int z, const Ball& ball,
                                 std::array<float, 3> n) {
  int cells[81][3];
  int count = 0;
  for (const BallRow& row : ball.rows) {
    for (uint32_t bits = (rows[(z + row.dz) * kWindow + (y + row.dy)] >> (x - row.w)) & row.mask; bits != 0;
         bits &= bits - 1) {
      cells[count][0] = std::countr_zero(bits) - row.w;
      cells[count][1] = row.dy;
      cells[count][2] = row.dz;
      ++count;
    }
  }
  for (int step = 0; step < kCreaseSteps; ++step) {
    float w[81], total = 0, m[3] = {0, 0, 0};
    for (int i = 0; i < count; ++i) {
      const float d = (static_cast<float>(cells[i][0]) * n[0] + static_cast<float>(cells[i][1]) * n[1] +
                       static_cast<float>(cells[i][2]) * n[2]) /
                      kCreaseScale;
      w[i] = 1 / (1 + d * d);
      total += w[i];
      for (int k = 0; k < 3; ++k) m[k] += w[i] * static_cast<float>(cells[i][k]);
    }
    for (float& v : m) v /= total;
    std::array<float, 6> cov = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < count; ++i) {
      float d[3];
      for (int k = 0; k < 3; ++k) d[k] = static_cast<float>(cells[i][k]) - m[k];
      const float products[6] = {d[0] * d[0], d[1] * d[1], d[2] * d[2],
                                 d[0] * d[1], d[0] * d[2], d[1] * d[2]};
      for (int k = 0; k < 6; ++k) cov[k] += w[i] * products[k];
    }
    const Eigen e = SmallestEigenvector(cov);
    if (e.flatness == 0) break;
    n = e.vector;
  }
  return n;
}

// The plane through the occupied cells of `rows` (kWindow x kWindow rows of kWindow bits: cell (x, y, z) of
// the window is bit x of rows[z * kWindow + y]) within the ball around window cell (x, y, z).
PlaneFit FitAt(const uint32_t* rows, int x, int y, int z, const Ball& ball) {
  Lanes low = {}, high = {};
  for (const BallRow& row : ball.rows) {
    const uint32_t bits = (rows[(z + row.dz) * kWindow + (y + row.dy)] >> (x - row.w)) & row.mask;
    const Sums& s = ball.sums[row.table + bits];
    low += s.low;
    high += s.high;
  }
  PlaneFit fit;
  const int count = low[kCount];
  if (count < 3) return fit;
  // The covariance: count^2 times it exactly in integers (at most 81 * 81 * 9), then scaled.
  const float scale = 1.0f / static_cast<float>(count * count);
  auto moment = [&](int square, int a, int b) { return static_cast<float>(count * square - a * b) * scale; };
  const std::array<float, 6> cov = {
      moment(low[kXX], low[kX], low[kX]),      moment(low[kYY], low[kY], low[kY]),
      moment(low[kZZ], low[kZ], low[kZ]),      moment(low[kXY], low[kX], low[kY]),
      moment(high[kXZ - 8], low[kX], low[kZ]), moment(high[kYZ - 8], low[kY], low[kZ])};
  const Eigen e = SmallestEigenvector(cov);
  if (!(e.flatness >= kMinFlatness)) return fit;
  fit.normal = e.flatness < kCreaseFlatness ? RefinePlane(rows, x, y, z, ball, e.vector) : e.vector;
  fit.flatness = e.flatness;
  return fit;
}

// Sets the window rows of brick `b` (its cells and kReach around them) from its neighbouring bricks.
void GatherWindow(const VoxelBricks& bricks, size_t b, uint32_t* rows) {
  std::fill_n(rows, kWindow * kWindow, 0u);
  const std::span<const VoxelBricks::Brick> all = bricks.bricks();
  uint32_t bx, by, bz;
  MortonDecode(all[b].key, bx, by, bz);
  for (int ez = -1; ez <= 1; ++ez) {
    for (int ey = -1; ey <= 1; ++ey) {
      for (int ex = -1; ex <= 1; ++ex) {
        const int64_t nx = int64_t{bx} + ex, ny = int64_t{by} + ey, nz = int64_t{bz} + ez;
        if (nx < 0 || ny < 0 || nz < 0 || nx > 0xFFFF || ny > 0xFFFF || nz > 0xFFFF) continue;
        const int64_t n =
            (ex | ey | ez) == 0
                ? static_cast<int64_t>(b)
                : bricks.FindBrick(MortonEncode(static_cast<uint32_t>(nx), static_cast<uint32_t>(ny),
                                                static_cast<uint32_t>(nz)));
        if (n < 0) continue;
        const int e[3] = {ex, ey, ez};
        for (int w = 0; w < 8; ++w) {
          uint64_t word = all[static_cast<size_t>(n)].mask[w];
          for (int a = 0; a < 3; ++a) {
            word &= e[a] < 0 ? kMargins.high[a][w] : e[a] > 0 ? kMargins.low[a][w] : kMargins.all[w];
          }
          for (; word != 0; word &= word - 1) {
            const uint32_t m = static_cast<uint32_t>(w * 64 + std::countr_zero(word));
            const int x = ex * kBrick + LocalCoordinate(m, 0) + kReach,
                      y = ey * kBrick + LocalCoordinate(m, 1) + kReach,
                      z = ez * kBrick + LocalCoordinate(m, 2) + kReach;
            if (x < 0 || y < 0 || z < 0 || x >= kWindow || y >= kWindow || z >= kWindow) continue;
            rows[z * kWindow + y] |= 1u << x;
          }
        }
      }
    }
  }
}

// The hash slot of a brick key among 2^bits (Fibonacci hashing).
size_t Slot(uint64_t key, int bits) {
  return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
}

}  // namespace

VoxelBricks::VoxelBricks(std::span<const Voxel> voxels) {
  for (size_t i = 0; i < voxels.size(); ++i) {
    const Voxel& v = voxels[i];
    const uint64_t code = MortonEncode(v.x, v.y, v.z);
    const uint64_t key = code >> 9;
    if (bricks_.empty() || bricks_.back().key != key) bricks_.push_back(Brick{key, i, {}});
    const uint32_t m = static_cast<uint32_t>(code & 511);
    bricks_.back().mask[m / 64] |= uint64_t{1} << (m % 64);
  }
  voxel_count_ = voxels.size();
  // An open-addressing table at most half full, for FindBrick.
  while ((size_t{1} << slot_bits_) < 2 * bricks_.size()) ++slot_bits_;
  slots_.assign(size_t{1} << slot_bits_, UINT32_MAX);
  for (size_t b = 0; b < bricks_.size(); ++b) {
    size_t s = Slot(bricks_[b].key, slot_bits_);
    while (slots_[s] != UINT32_MAX) s = (s + 1) & (slots_.size() - 1);
    slots_[s] = static_cast<uint32_t>(b);
  }
}

int64_t VoxelBricks::FindBrick(uint64_t key) const {
  const size_t mask = slots_.size() - 1;
  for (size_t s = Slot(key, slot_bits_);; s = (s + 1) & mask) {
    const uint32_t b = slots_[s];
    if (b == UINT32_MAX) return -1;
    if (bricks_[b].key == key) return b;
  }
}

namespace {

// Runs fn(i, fit) with the plane fit of every voxel i, in parallel over fixed chunks of bricks.
template <class F>
Status ForEachPlane(const VoxelBricks& bricks, unsigned threads, const F& fn) {
  const Ball ball = MakeBall(kPlaneFitRadius);
  const std::span<const VoxelBricks::Brick> all = bricks.bricks();
  return ParallelFor((all.size() + kBrickChunk - 1) / kBrickChunk, threads, [&](size_t chunk, size_t) {
    uint32_t rows[kWindow * kWindow];
    const size_t end = std::min(all.size(), (chunk + 1) * kBrickChunk);
    for (size_t b = chunk * kBrickChunk; b < end; ++b) {
      GatherWindow(bricks, b, rows);
      uint64_t index = all[b].first;
      for (int w = 0; w < 8; ++w) {
        for (uint64_t word = all[b].mask[w]; word != 0; word &= word - 1) {
          const uint32_t m = static_cast<uint32_t>(w * 64 + std::countr_zero(word));
          fn(index++, FitAt(rows, LocalCoordinate(m, 0) + kReach, LocalCoordinate(m, 1) + kReach,
                            LocalCoordinate(m, 2) + kReach, ball));
        }
      }
    }
  });
}

}  // namespace

int64_t VoxelBricks::Find(int64_t x, int64_t y, int64_t z) const {
  if (x < 0 || y < 0 || z < 0 || x > 0xFFFF || y > 0xFFFF || z > 0xFFFF) return -1;
  const uint64_t code =
      MortonEncode(static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(z));
  const int64_t b = FindBrick(code >> 9);
  if (b < 0) return -1;
  const Brick& brick = bricks_[static_cast<size_t>(b)];
  const uint32_t m = static_cast<uint32_t>(code & 511), w = m / 64;
  const uint64_t bit = uint64_t{1} << (m % 64);
  if (!(brick.mask[w] & bit)) return -1;
  uint64_t rank = static_cast<uint64_t>(std::popcount(brick.mask[w] & (bit - 1)));
  for (uint32_t k = 0; k < w; ++k) rank += static_cast<uint64_t>(std::popcount(brick.mask[k]));
  return static_cast<int64_t>(brick.first + rank);
}

StatusOr<std::vector<PlaneFit>> FitPlanes(const VoxelBricks& bricks, unsigned threads) {
  std::vector<PlaneFit> out(bricks.voxel_count());
  OIC_RETURN_IF_ERROR(ForEachPlane(bricks, threads, [&](uint64_t i, const PlaneFit& fit) { out[i] = fit; }));
  return out;
}

std::array<Vec3, kExteriorProbes> ExteriorProbeDirections() {
  std::array<Vec3, kExteriorProbes> out;
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < kExteriorProbes; ++i) {
    const double y = 1 - (2.0 * i + 1) / kExteriorProbes, r = std::sqrt(1 - y * y), phi = golden * i;
    out[static_cast<size_t>(i)] = {r * std::cos(phi), y, r * std::sin(phi)};
  }
  return out;
}

namespace {

// An orthographic camera looking along -a at the whole cube [origin, origin + side]^3, `size` pixels across
// its bounding sphere's diameter.
Camera ProbeCamera(const Vec3& a, const CubeMapping& mapping, double side, uint32_t size) {
  const double diameter = side * std::sqrt(3.0), margin = side / 64;
  Camera c;
  for (int k = 0; k < 3; ++k) {
    c.position[k] = static_cast<float>(mapping.origin[k] + side / 2 + a[k] * (diameter / 2 + margin));
  }
  c.orientation =
      OrientationLookingAlong({-a[0], -a[1], -a[2]}, std::abs(a[1]) > 0.9 ? Vec3{0, 0, 1} : Vec3{0, 1, 0});
  c.field_of_view = {static_cast<float>(diameter), static_cast<float>(diameter)};
  c.near_plane = 0.0f;
  c.far_plane = static_cast<float>(diameter + 2 * margin);
  c.orthographic = true;
  c.width = c.height = size;
  return c;
}

}  // namespace

StatusOr<ExteriorCells> ExteriorVisibility(std::span<const Voxel> voxels, const CubeMapping& mapping,
                                           uint32_t resolution, unsigned threads) {
  ExteriorCells out;
  while ((resolution - 1) >> out.shift >= kProbeGrid) ++out.shift;
  for (const Voxel& v : voxels) {
    const Voxel c = out.CellOf(v);
    if (out.cells.empty() || !(out.cells.back() == c)) out.cells.push_back(c);
  }
  const CubeMapping coarse{mapping.origin, mapping.scale * static_cast<double>(uint32_t{1} << out.shift)};
  const uint32_t size =
      static_cast<uint32_t>(std::ceil(std::sqrt(3.0) * resolution / (uint32_t{1} << out.shift)));
  const std::array<Vec3, kExteriorProbes> directions = ExteriorProbeDirections();
  std::vector<std::vector<bool>> seen(kExteriorProbes);
  OIC_RETURN_IF_ERROR(ParallelFor(kExteriorProbes, threads, [&](size_t p, size_t) {
    const CameraModel model(ProbeCamera(directions[p], mapping, mapping.scale * resolution, size));
    std::vector<float> depth;
    SplatVoxelCentres(model, out.cells, coarse, depth);
    seen[p].assign(out.cells.size(), false);
    for (size_t i = 0; i < out.cells.size(); ++i) {
      const auto at = model.Project(coarse.VoxelCentre(out.cells[i]));
      if (!at || !(at->x >= 0 && at->x < size && at->y >= 0 && at->y < size)) continue;
      const float nearest = depth[static_cast<size_t>(at->y) * size + static_cast<size_t>(at->x)];
      seen[p][i] = std::abs(at->depth - nearest) <= 1.5 * coarse.scale;
    }
  }));
  out.seen.assign(out.cells.size(), 0);
  for (size_t p = 0; p < kExteriorProbes; ++p) {
    for (size_t i = 0; i < out.cells.size(); ++i) out.seen[i] |= static_cast<uint32_t>(seen[p][i]) << p;
  }
  return out;
}

namespace {

// Σ a·n / Σ |a·n| over the probes a of a visibility mask, times kUnitScale (0 for no probe): the probes'
// directions in lanes of four, every one of them weighed, the mask's bits selecting which count.
class ProbeVoter {
 public:
  ProbeVoter() {
    const std::array<Vec3, kExteriorProbes> directions = ExteriorProbeDirections();
    for (int p = 0; p < kExteriorProbes; ++p) {
      for (int k = 0; k < 3; ++k)
        axis_[k][p / 4][p % 4] = static_cast<float>(directions[static_cast<size_t>(p)][k]);
    }
    for (uint32_t m = 0; m < 16; ++m) {
      for (int b = 0; b < 4; ++b) select_[m][b] = (m >> b) & 1 ? -1 : 0;
    }
  }

  int16_t Vote(uint32_t mask, const std::array<float, 3>& n) const {
    Floats vote = {}, total = {};
    for (int g = 0; g < kExteriorProbes / 4; ++g, mask >>= 4) {
      const Floats c = axis_[0][g] * n[0] + axis_[1][g] * n[1] + axis_[2][g] * n[2];
      const Bits keep = select_[mask & 15];
      vote += Select(keep, c);
      total += Select(keep, c < 0 ? -c : c);
    }
    const float v = vote[0] + vote[1] + vote[2] + vote[3], t = total[0] + total[1] + total[2] + total[3];
    return t > 0 ? ToUnit(v / t) : 0;
  }

 private:
  using Floats = float __attribute__((vector_size(16)));
  using Bits = int32_t __attribute__((vector_size(16)));
  static Floats Select(Bits keep, Floats x) {
    return reinterpret_cast<Floats>(keep & reinterpret_cast<Bits>(x));
  }

  Floats axis_[3][kExteriorProbes / 4];  // the directions' x, y and z, four probes a lane group
  Bits select_[16];                      // a nibble of the mask as lane masks
};

// Whether a vote (Σ a·n / Σ |a·n| times kUnitScale) tells a side clearly.
bool Clear(int16_t vote) { return std::abs(vote) >= kClearExterior * kUnitScale; }

// The vote of a voxel with an unclear one: the mean of its own and its 26 neighbours' that have a plane, each
// neighbour's counted for the side of its plane that faces the same way as the voxel's.
int16_t PooledVote(const VoxelBricks& bricks, std::span<const Voxel> voxels,
                   std::span<const SurfaceNormal> fitted, size_t i) {
  const Voxel& v = voxels[i];
  const std::array<int16_t, 3>& n = fitted[i].normal;
  int64_t sum = fitted[i].exterior, count = 1;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx | dy | dz) == 0) continue;
        const int64_t u = bricks.Find(int64_t{v.x} + dx, int64_t{v.y} + dy, int64_t{v.z} + dz);
        if (u < 0) continue;
        const SurfaceNormal& w = fitted[static_cast<size_t>(u)];
        const int64_t side =
            int64_t{n[0]} * w.normal[0] + int64_t{n[1]} * w.normal[1] + int64_t{n[2]} * w.normal[2];
        if (side == 0) continue;
        sum += side > 0 ? w.exterior : -w.exterior;
        ++count;
      }
    }
  }
  return static_cast<int16_t>(sum / count);
}

}  // namespace

StatusOr<std::vector<SurfaceNormal>> GeometricNormals(std::span<const Voxel> voxels,
                                                      const CubeMapping& mapping, uint32_t resolution,
                                                      unsigned threads) {
  const VoxelBricks bricks(voxels);
  // The fitted normals, then each with its own vote in `exterior` (signed: negative for the other side).
  std::vector<SurfaceNormal> out(voxels.size());
  OIC_RETURN_IF_ERROR(ForEachPlane(bricks, threads, [&](uint64_t i, const PlaneFit& fit) {
    for (int k = 0; k < 3; ++k) out[i].normal[k] = ToUnit(fit.normal[k]);
  }));
  OIC_ASSIGN_OR_RETURN(const ExteriorCells exterior,
                       ExteriorVisibility(voxels, mapping, resolution, threads));
  const ProbeVoter voter;
  const size_t chunks = (voxels.size() + kVoxelChunk - 1) / kVoxelChunk;
  OIC_RETURN_IF_ERROR(ParallelFor(chunks, threads, [&](size_t chunk, size_t) {
    const size_t begin = chunk * kVoxelChunk, end = std::min(voxels.size(), begin + kVoxelChunk);
    // The cells follow the voxels' order: find the chunk's first, then walk.
    auto code = [](const Voxel& c) { return MortonEncode(c.x, c.y, c.z); };
    const uint64_t first = code(exterior.CellOf(voxels[begin]));
    size_t cell =
        static_cast<size_t>(std::lower_bound(exterior.cells.begin(), exterior.cells.end(), first,
                                             [&](const Voxel& c, uint64_t key) { return code(c) < key; }) -
                            exterior.cells.begin());
    for (size_t i = begin; i < end; ++i) {
      while (!(exterior.cells[cell] == exterior.CellOf(voxels[i]))) ++cell;
      const std::array<int16_t, 3>& n = out[i].normal;
      if ((n[0] | n[1] | n[2]) == 0) continue;
      out[i].exterior = voter.Vote(
          exterior.seen[cell], {n[0] / static_cast<float>(kUnitScale), n[1] / static_cast<float>(kUnitScale),
                                n[2] / static_cast<float>(kUnitScale)});
    }
  }));
  // Unclear votes pooled with their neighbours' (all read before any is replaced), then each normal turned.
  std::vector<std::vector<std::pair<size_t, int16_t>>> pooled(chunks);
  OIC_RETURN_IF_ERROR(ParallelFor(chunks, threads, [&](size_t chunk, size_t) {
    const size_t end = std::min(voxels.size(), (chunk + 1) * kVoxelChunk);
    for (size_t i = chunk * kVoxelChunk; i < end; ++i) {
      const std::array<int16_t, 3>& n = out[i].normal;
      if ((n[0] | n[1] | n[2]) != 0 && !Clear(out[i].exterior)) {
        pooled[chunk].emplace_back(i, PooledVote(bricks, voxels, out, i));
      }
    }
  }));
  for (const auto& chunk : pooled) {
    for (const auto& [i, vote] : chunk) out[i].exterior = vote;
  }
  for (SurfaceNormal& s : out) {
    if (s.exterior >= 0) continue;
    for (int16_t& c : s.normal) c = static_cast<int16_t>(-c);
    s.exterior = static_cast<int16_t>(-s.exterior);
  }
  return out;
}

}  // namespace oic
