// The binary volumetric octree (BVO): the geometry of an OctreeImage.
//
// One byte per internal node, breadth first from the root; bit i of a byte set means child i is occupied.
// Child numbering (the one table of the format, docs/bitstream.md): child i covers the octant whose offset
// from the node's minimum corner is (i & 1, (i >> 1) & 1, (i >> 2) & 1) in half-node units, i.e. x is bit 0,
// y bit 1, z bit 2. The leaves (voxels) are not stored: the bytes of the last internal level mark them.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "decoder/limits.h"
#include "decoder/status.h"

namespace oic {

// Integer voxel coordinates in [0, R)^3.
struct Voxel {
  uint32_t x = 0, y = 0, z = 0;
  friend bool operator==(const Voxel&, const Voxel&) = default;
};

// Child index of the octant with the given x, y, z half (0 or 1).
constexpr int ChildIndex(int x_half, int y_half, int z_half) {
  return x_half | (y_half << 1) | (z_half << 2);
}

// The internal nodes of a full octree of the given depth: the sum of 8^k for k < depth (no octree of that
// depth has more node bytes).
constexpr uint64_t MaxNodeCountForDepth(int depth) {
  uint64_t total = 0;
  for (int k = 0; k < depth; ++k) total += uint64_t{1} << (3 * k);
  return total;
}

// L = ceil(log2 R) for 1 <= R <= 65536; R = 1 gives depth 0 (the cube is one voxel).
int DepthForResolution(uint32_t resolution);
Status CheckResolution(uint32_t resolution);

// Where the voxel grid sits in model space: voxel i spans [origin + i * scale, origin + (i + 1) * scale) on
// each axis, so its centre is origin + (i + 0.5) * scale. An integer grid is origin -0.5, scale 1 (centre =
// i).
struct CubeMapping {
  std::array<double, 3> origin = {0.0, 0.0, 0.0};
  double scale = 1.0;  // model units per voxel side

  std::array<double, 3> VoxelCentre(const Voxel& v) const {
    return {origin[0] + (v.x + 0.5) * scale, origin[1] + (v.y + 0.5) * scale,
            origin[2] + (v.z + 0.5) * scale};
  }
  static CubeMapping IntegerGrid() { return CubeMapping{{-0.5, -0.5, -0.5}, 1.0}; }
  friend bool operator==(const CubeMapping&, const CubeMapping&) = default;
};

// The per-level node counts of a node-byte sequence, checked: level 0 has one node (or none for an empty
// octree), level k + 1 has as many nodes as level k has set bits, the bytes end exactly after level L - 1,
// no byte is zero, and no occupied child lies outside [0, R) when R is not a power of two.
// counts has L + 1 entries; counts[L] is the number of voxels. A level with more nodes than max_voxels is
// corrupt at once (levels never shrink), which bounds the work and memory by what the caller accepts.
StatusOr<std::vector<uint64_t>> ValidateNodeBytes(uint32_t resolution, std::span<const uint8_t> nodes,
                                                  uint64_t max_voxels = UINT64_MAX);

class Bvo {
 public:
  Bvo() = default;  // empty octree, R = 1

  // Builds the octree of a voxel set (duplicates allowed) by radix-sorting Morton codes: O(n) per level.
  static StatusOr<Bvo> FromVoxels(uint32_t resolution, std::span<const Voxel> voxels);
  // Same, from Morton codes (decoder/morton.h) in any order; the vector is consumed as scratch space.
  static StatusOr<Bvo> FromMortonCodes(uint32_t resolution, std::vector<uint64_t> codes);
  // Adopts a breadth-first node-byte sequence after ValidateNodeBytes. voxel_count must equal the number of
  // leaves the bytes mark; at depth 0 (R = 1) it alone says whether the single voxel is occupied (0 or 1).
  static StatusOr<Bvo> FromNodeBytes(uint32_t resolution, std::vector<uint8_t> nodes, uint64_t voxel_count);

  uint32_t resolution() const { return resolution_; }
  int depth() const { return depth_; }
  bool empty() const { return voxel_count() == 0; }
  uint64_t voxel_count() const { return level_counts_.back(); }
  uint64_t node_count() const { return nodes_.size(); }
  // All node bytes, breadth first (the OctreeImage node's `octree` field).
  std::span<const uint8_t> nodes() const { return nodes_; }
  // Nodes at level k in [0, L]: level 0 is the root, level L the voxels.
  uint64_t LevelNodeCount(int level) const { return level_counts_[level]; }
  // The node bytes of internal level k in [0, L).
  std::span<const uint8_t> LevelBytes(int level) const;

  // Occupied voxels as sorted Morton codes, and as coordinates in the same (Morton) order.
  std::vector<uint64_t> ToMortonCodes() const;
  std::vector<Voxel> ToVoxels() const;
  // The voxels of ToVoxels, in the same order, handed to `visit` at most max(chunk, 8) at a time: a caller
  // that writes them out holds the last level's parents and one chunk, never every voxel at once.
  void ForEachVoxelChunk(size_t chunk, const std::function<void(std::span<const Voxel>)>& visit) const;

  // Level-of-detail cut: the octree of the nodes at level l in [0, L], each now one voxel of a grid of side
  // ceil(R / 2^(L - l)); the cube mapping's scale grows by 2^(L - l) so the cut covers the same space.
  Bvo CutToLevel(int level) const;

  const CubeMapping& mapping() const { return mapping_; }
  void set_mapping(const CubeMapping& mapping) { mapping_ = mapping; }

  friend bool operator==(const Bvo&, const Bvo&) = default;

 private:
  uint32_t resolution_ = 1;
  int depth_ = 0;
  std::vector<uint8_t> nodes_;
  std::vector<uint64_t> level_counts_ = {0};  // L + 1 entries
  CubeMapping mapping_;
};

// Sorts keys below 2^significant_bits in place (decoder/radix_sort.h); the BVO builder's sort.
void RadixSortKeys(std::vector<uint64_t>& keys, int significant_bits);

// Back-to-front drawing order of the 8 children for a view direction d (from the eye into the scene):
// the child farthest along d first. For a perspective camera pass the direction from the eye to the node's
// centre. The 8 orders are i ^ far_mask for i = 0..7, with bit a of far_mask set when d points to +a:
// every child comes after all children that are farther on every axis where they differ.
constexpr int FarChildMask(double dx, double dy, double dz) {
  return (dx > 0 ? 1 : 0) | (dy > 0 ? 2 : 0) | (dz > 0 ? 4 : 0);
}
constexpr std::array<uint8_t, 8> BackToFrontChildOrder(int far_mask) {
  std::array<uint8_t, 8> order{};
  for (int i = 0; i < 8; ++i) order[i] = static_cast<uint8_t>(i ^ (far_mask & 7));
  return order;
}
constexpr std::array<uint8_t, 8> FrontToBackChildOrder(int far_mask) {
  std::array<uint8_t, 8> order{};
  for (int i = 0; i < 8; ++i) order[i] = static_cast<uint8_t>((7 - i) ^ (far_mask & 7));
  return order;
}

}  // namespace oic
