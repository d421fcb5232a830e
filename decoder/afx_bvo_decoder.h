// Decoder of the `afx` BVO profile (encoder: codec/encoders/afx_bvo_encoder.h; the scheme:
// docs/afx-coding.md).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/limits.h"
#include "decoder/status.h"

namespace oic {

// The most symbols a valid `afx` stream of `stream_bytes` bytes can hold. Every table keeps each of its 256
// counts >= 1 and its total <= kAfxRescaleLimit (L), so a symbol's frequency is at most T - 255 of T <= L and
// each symbol shrinks the range by a factor <= q = 1 - 255 / L. The decoder starts with range < 2^32, gains a
// factor 2^8 per byte it reads after the first 4 and ends with range >= 2^24, so n symbols need
// n * -log2(q) < 8 * (bytes - 3); as -log2(q) > 255 / L, n < 8 * (bytes - 3) * L / 255 (514 per byte for
// L = 2^14).
uint64_t AfxMaxSymbolsForStreamBytes(uint64_t stream_bytes);

// Decodes the payload of EncodeAfxBvo back into exactly node_count node bytes, breadth first, for an octree
// of the given depth in [0, 16] (docs/afx-coding.md §5 gives the order of the checks). Before allocating:
// node_count <= limits.max_nodes (LimitExceeded), <= the nodes a tree of this depth can have (Corrupt),
// <= AfxMaxSymbolsForStreamBytes(stream size) (Truncated: the stream is too short to hold them). At each
// level boundary, before the next level is decoded: it has no more nodes than voxel_count (the BVO chunk's
// declared voxels; levels never shrink) nor than the nodes left of node_count (Corrupt). While decoding: no
// node byte is zero (Corrupt, with the node index); at the end the levels hold exactly node_count nodes
// (Corrupt); then the range decoder's close check: a stream ending early is Truncated, bytes left over are
// Corrupt. A structural error found after the stream has run out is the Truncated it stems from. Clipping to
// a resolution that is not a power of two is the caller's check (oic::ValidateNodeBytes). The default
// voxel_count leaves only node_count to bound the levels, for callers without a BVO chunk.
StatusOr<std::vector<uint8_t>> DecodeAfxBvo(std::span<const uint8_t> stream, int depth, uint64_t node_count,
                                            const DecodeLimits& limits, uint64_t voxel_count = UINT64_MAX);

}  // namespace oic
