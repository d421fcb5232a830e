// Decoder of the `cm` BVO profile (encoder: codec/encoders/cm_bvo_encoder.h; the model and traversal both
// share: decoder/cm_octree_coder.h; the scheme: docs/bitstream.md §3, "Profile `cm` node data").
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/limits.h"
#include "decoder/status.h"

namespace oic {

// The most nodes a valid `cm` stream of `stream_bytes` bytes can hold: every coded decision narrows the
// coder's interval by a factor of at most 4095/4096 (log2(4096/4095) > 1/2840 bit), the decoder's interval
// starts at 32 bits and gains 8 per byte read after the first 4, and every node takes at least 7 decisions,
// so n nodes need 7 n / 2840 < 8 bytes: n < 3246 per byte; 3300 per byte leaves room for rounding.
uint64_t CmMaxNodesForStreamBytes(uint64_t stream_bytes);

// Decodes the payload of EncodeCmBvo back into exactly node_count node bytes, breadth first, for an octree of
// the given depth in [0, 16]. Before allocating: node_count <= limits.max_nodes (LimitExceeded), <= the
// nodes a tree of this depth can have (Corrupt) and <= CmMaxNodesForStreamBytes (Truncated). At each level
// boundary: the next level has no more nodes than voxel_count nor than the nodes left of node_count
// (Corrupt), and the level's scratch memory fits limits.max_memory_bytes (LimitExceeded). The work is bounded
// by node_count (at most 8 decisions a node), never by the bytes: a stream that runs out stops at the next
// node and is Truncated. At the end the levels hold exactly node_count nodes (Corrupt) and the coder has read
// every byte and no more (Truncated; bytes left over are Corrupt). No node byte can be zero: the last bit of
// an otherwise empty node is implied.
StatusOr<std::vector<uint8_t>> DecodeCmBvo(std::span<const uint8_t> stream, int depth, uint64_t node_count,
                                           const DecodeLimits& limits, uint64_t voxel_count = UINT64_MAX);

}  // namespace oic
