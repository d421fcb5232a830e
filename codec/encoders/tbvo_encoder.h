// Encoder of the TBVO stream (voxelImageIndex): the mirror of decoder/tbvo_decoder.h; the scheme:
// decoder/tbvo_model.h.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/status.h"

namespace oic {

// voxel_image_index: one index per voxel of `bvo`, in its voxel (Morton) order, each below image_count
// (1..kMaxTbvoImages). InvalidArgument when the sizes or an index are wrong.
StatusOr<std::vector<uint8_t>> EncodeTbvo(const Bvo& bvo, std::span<const uint8_t> voxel_image_index,
                                          uint32_t image_count);

// The image index of every node, level by level from the root (level L = the voxels), as the TBVO defines
// it (decoder/tbvo_model.h), and whether each node is uniform. For the encoder and for tests.
struct TbvoLabels {
  std::vector<std::vector<uint8_t>> index;    // [level][node]
  std::vector<std::vector<uint8_t>> uniform;  // [level][node], 1 when every voxel below has the node's index
};
TbvoLabels LabelTbvoNodes(const Bvo& bvo, std::span<const uint8_t> voxel_image_index);

}  // namespace oic
