// The octree's own geometry, for the normals the reference views cannot give (renderer/preprocess.h, step
// 3): the plane the occupied voxels around each voxel lie in, and which side of it is outside.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/status.h"
#include "decoder/vec3.h"

namespace oic {

// The voxels of an octree in bricks of 8 x 8 x 8 (voxels that share their Morton code above the low 9 bits),
// for finding a voxel by its coordinates. The voxels must be in Morton order (Bvo::ToVoxels).
class VoxelBricks {
 public:
  explicit VoxelBricks(std::span<const Voxel> voxels);

  // The index of voxel (x, y, z) in the list, or -1 when that cell is empty or outside the grid.
  int64_t Find(int64_t x, int64_t y, int64_t z) const;

  struct Brick {
    uint64_t key = 0;                // Morton code of the brick's coordinates (voxel coordinates / 8)
    uint64_t first = 0;              // index of its first voxel
    std::array<uint64_t, 8> mask{};  // bit m: the voxel with local Morton code m is occupied
  };
  std::span<const Brick> bricks() const { return bricks_; }
  uint64_t voxel_count() const { return voxel_count_; }
  // The index of the brick with Morton key `key`, or -1.
  int64_t FindBrick(uint64_t key) const;

 private:
  std::vector<Brick> bricks_;  // in Morton order
  uint64_t voxel_count_ = 0;
  int slot_bits_ = 1;
  std::vector<uint32_t> slots_;  // hash of the keys: brick indices, UINT32_MAX where empty
};

// The plane fitted to a voxel's neighbourhood.
struct PlaneFit {
  std::array<float, 3> normal{};  // unit, its sign arbitrary (but deterministic); 0 when there is no plane
  // 1 - λ_min / λ_mid of the neighbourhood's covariance: near 1 for a surface, 0 for a solid block or a line.
  float flatness = 0;
};

// Neighbourhood of the plane fit: the voxel centres within this many voxel sides of the voxel's (a ball of
// 81 cells).
inline constexpr double kPlaneFitRadius = 2.5;
// Below this flatness the neighbourhood fits no plane (PlaneFit::normal is 0).
inline constexpr float kMinFlatness = 0.5f;

// Per voxel (in the order of the list `bricks` was built from): the normal of the least-squares plane through
// the occupied voxel centres within kPlaneFitRadius of its centre (the eigenvector of their covariance with
// the smallest eigenvalue). Where the cells bend (flatness under 0.8: a crease, a corner) the plane is
// refitted with the cells weighted by their distance from it, so that it settles on the side the voxel lies
// on rather than between the two. The result does not depend on `threads`.
StatusOr<std::vector<PlaneFit>> FitPlanes(const VoxelBricks& bricks, unsigned threads);

// Exterior probes: orthographic z-buffers of the octree from kExteriorProbes directions spread evenly over
// the sphere (a Fibonacci spiral), on a coarse grid of at most kProbeGrid cells across (cells of 2^k
// voxels). A voxel is visible from direction a when its coarse cell lies within 1.5 cells of the nearest
// occupied cell along a's ray: it is the first surface seen from outside along a. A closed surface is seen
// from its outer side only; one with holes from inside too, but only through the holes, so from fewer
// directions. The coarse cells close gaps narrower than a cell.
inline constexpr int kExteriorProbes = 32;
inline constexpr uint32_t kProbeGrid = 128;
std::array<Vec3, kExteriorProbes> ExteriorProbeDirections();
struct ExteriorCells {
  int shift = 0;               // cells of 2^shift voxels
  std::vector<Voxel> cells;    // the occupied cells, in Morton order
  std::vector<uint32_t> seen;  // per cell: bit p set when probe p sees it
  Voxel CellOf(const Voxel& v) const { return {v.x >> shift, v.y >> shift, v.z >> shift}; }
};
StatusOr<ExteriorCells> ExteriorVisibility(std::span<const Voxel> voxels, const CubeMapping& mapping,
                                           uint32_t resolution, unsigned threads);

// A voxel's normal from the geometry alone.
inline constexpr double kUnitScale = 32767;
struct SurfaceNormal {
  // The fitted plane's unit normal times kUnitScale, turned to the side the probes vote for; 0: no plane.
  std::array<int16_t, 3> normal{};
  // How clearly the vote tells that side, times kUnitScale: |Σ a·n| / Σ |a·n| (1: every probe that sees the
  // voxel sees that side; 0: none sees it, or both sides equally).
  int16_t exterior = 0;
};

// The probes tell a side clearly when |Σ a·n| >= kClearExterior Σ |a·n|.
inline constexpr double kClearExterior = 0.5;

// Per voxel (Morton order): its FitPlanes normal n turned to the side of the larger Σ a·n over the probes a
// that see it (ExteriorVisibility). A voxel whose own probes do not tell clearly takes the mean of its own
// and its 26 neighbours' votes (Σ a·n / Σ |a·n|), each neighbour's counted for the side of its plane that
// faces the same way as n. The result does not depend on `threads`.
StatusOr<std::vector<SurfaceNormal>> GeometricNormals(std::span<const Voxel> voxels,
                                                      const CubeMapping& mapping, uint32_t resolution,
                                                      unsigned threads);

}  // namespace oic
