// Bitstream -> OctreeImage. Every count is checked against the limits and the bytes left before allocation.
#pragma once

#include <cstdint>
#include <span>

#include "decoder/container.h"
#include "decoder/limits.h"
#include "decoder/octree_image.h"
#include "decoder/status.h"

namespace oic {

StatusOr<OctreeImage> DecodeOctreeImage(std::span<const uint8_t> file, const DecodeLimits& limits = {});

// The BVO chunk alone, given the header it belongs to; `payload_offset` is its place in the file for messages.
StatusOr<Bvo> DecodeBvoChunk(std::span<const uint8_t> payload, const Header& header, const DecodeLimits& limits,
                             uint64_t payload_offset = 0);
StatusOr<BvoChunkHeader> ReadBvoChunkHeader(std::span<const uint8_t> payload, uint64_t payload_offset = 0);

}  // namespace oic
