// The image index of every node of an octree, from its voxels' indices, as the TBVO defines it
// (decoder/tbvo_model.h): shared by the encoder (codec/encoders/tbvo_encoder.h, which codes these labels) and
// the decoder (decoder/voxel_colours.h, which colours a level-of-detail cut with them).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/bvo.h"

namespace oic {

// The image index of every node, level by level from the root (level L = the voxels), and whether each node
// is uniform.
struct TbvoLabels {
  std::vector<std::vector<uint8_t>> index;    // [level][node]
  std::vector<std::vector<uint8_t>> uniform;  // [level][node], 1 when every voxel below has the node's index
};
// voxel_image_index: one index per voxel of `bvo`, in its voxel (Morton) order.
TbvoLabels LabelTbvoNodes(const Bvo& bvo, std::span<const uint8_t> voxel_image_index);

}  // namespace oic
