// Decoder of the TBVO stream: voxelImageIndex, which reference image colours each voxel (the scheme:
// decoder/tbvo_model.h; the encoder: codec/encoders/tbvo_encoder.h).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/status.h"

namespace oic {

// The image index of every voxel of `bvo`, in its voxel (Morton) order. Every index is checked to be below
// image_count (1..kMaxTbvoImages): Corrupt otherwise; an early end of the stream is Truncated, bytes left
// over Corrupt. Allocates one byte per node of the widest two levels.
StatusOr<std::vector<uint8_t>> DecodeTbvo(std::span<const uint8_t> stream, const Bvo& bvo,
                                          uint32_t image_count);

}  // namespace oic
