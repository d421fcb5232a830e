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

}  // namespace oic
