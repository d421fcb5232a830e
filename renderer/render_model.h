// A decoded OctreeImage prepared for rendering (renderer/preprocess.h builds it once per object; every frame
// of renderer/frame_renderer.h reads it): the octree's nodes of every level, each with the attributes a splat
// needs when the traversal stops there — the voxels themselves, or an inner node drawn whole at a
// level-of-detail cut.
//
// Nodes are numbered in one index space, level by level from the root, each level in the BVO's breadth-first
// (Morton) order: node ids [level_begin[k], level_begin[k + 1]) are level k, level 0 is the root and level L
// (= depth) the voxels. The children of an inner node are contiguous: child c (bit c of its mask set) is
// first_child[id] + popcount(mask & ((1 << c) - 1)).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/camera.h"

namespace oic {

// One reference camera's view of one node: an oriented sample of the Implicit Light Field.
struct ViewSample {
  std::array<uint8_t, 4> rgba{};       // the colour and alpha the camera saw (for an inner node: blended)
  std::array<int16_t, 3> direction{};  // unit vector from the node towards the camera, times 32767
  uint16_t camera = 0;                 // reference camera index
  // Significance k (falls as the depth gradient at the pixel rises: grazing views count less) times the
  // position kernel (falls with the distance between the node and the surface the camera saw there). > 0.
  float weight = 0;
};
static_assert(sizeof(ViewSample) == 16);

// View-independent attributes of a node: what diffuse, transparent and lit modes draw.
struct NodeShade {
  std::array<uint8_t, 4> rgba{};  // Σ K f / Σ K over the node's samples with the direction kernel constant
  std::array<int16_t, 3> normal{};  // unit normal times 32767 (0, 0, 0: unknown)
  uint16_t flags = 0;               // kShadeSeen when some camera saw the node; else colour was filled in
};
static_assert(sizeof(NodeShade) == 12);
inline constexpr uint16_t kShadeSeen = 1;

struct RenderModel {
  uint32_t resolution = 1;  // R
  int depth = 0;            // L
  CubeMapping mapping;      // voxel grid -> model (world) coordinates
  std::vector<Camera> cameras;

  std::vector<uint64_t> level_begin = {0,
                                       0};  // L + 2 entries: level k is [level_begin[k], level_begin[k + 1])
  std::vector<uint8_t> child_mask;          // per inner node (ids below level_begin[L]): the BVO node byte
  std::vector<uint64_t> first_child;        // per inner node: id of its first child
  std::vector<NodeShade> shade;             // per node (all levels)
  std::vector<uint64_t> sample_begin = {
      0};  // per node + 1: its samples are [sample_begin[id], sample_begin[id + 1])
  std::vector<ViewSample> samples;

  uint64_t node_count() const { return shade.size(); }
  bool empty() const { return shade.empty(); }
  // Voxels (nodes of level L) are ids level_begin[L] + i, i their index in Bvo::ToVoxels order.
  uint64_t voxel_begin() const { return level_begin[static_cast<size_t>(depth)]; }
};

}  // namespace oic
