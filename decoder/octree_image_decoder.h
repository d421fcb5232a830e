// Bitstream -> OctreeImage. Every count is checked against the limits and the bytes left before allocation.
#pragma once

#include <cstdint>
#include <span>

#include "decoder/container.h"
#include "decoder/limits.h"
#include "decoder/octree_image.h"
#include "decoder/status.h"

namespace oic {

// Decodes everything: the BVO, the cameras, every image (through image_decoder, or libpng / libjpeg-turbo
// when it is null) and the TBVO. The limits bound the octree, the images (count and pixels each) and the
// memory of the whole result, all checked before the allocations they size.
StatusOr<OctreeImage> DecodeOctreeImage(std::span<const uint8_t> file, const DecodeLimits& limits = {},
                                        const ImageDecoder* image_decoder = nullptr);

// Whether a decoded node of this size fits limits.max_memory_bytes: the octree (node bytes, and 16 bytes a
// voxel for the Morton-code arrays of expanding it), 4 bytes a pixel of every image, 8 bytes a pixel and a
// row of the largest (the codec's buffers while it decodes), and 3 bytes a voxel for a TBVO. Division-based:
// no wrap-around for any limits. The decoder checks it before decoding any image; the encoder before writing.
Status CheckDecodedMemory(uint64_t node_count, uint64_t voxel_count, std::span<const Camera> cameras,
                          bool tbvo, const DecodeLimits& limits);

// The CAMS chunk alone: image_count camera records, each passing CheckCamera.
StatusOr<std::vector<Camera>> DecodeCamerasChunk(std::span<const uint8_t> payload, uint32_t image_count,
                                                 const DecodeLimits& limits, uint64_t payload_offset = 0);
// One IMAG chunk for `camera` (the ordinal-th image): colour and alpha decoded and checked against its size.
StatusOr<ReferenceImage> DecodeImageChunk(std::span<const uint8_t> payload, uint32_t ordinal,
                                          const Camera& camera, const ImageDecoder& image_decoder,
                                          const DecodeLimits& limits, uint64_t payload_offset = 0);

// The BVO chunk alone, given the header it belongs to; `payload_offset` is its place in the file for
// messages.
StatusOr<Bvo> DecodeBvoChunk(std::span<const uint8_t> payload, const Header& header,
                             const DecodeLimits& limits, uint64_t payload_offset = 0);
StatusOr<BvoChunkHeader> ReadBvoChunkHeader(std::span<const uint8_t> payload, uint64_t payload_offset = 0);

}  // namespace oic
