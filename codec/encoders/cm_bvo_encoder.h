// Encoder of the `cm` BVO profile: the node bytes as binary decisions, each predicted by the context-mixing
// model of decoder/cm_octree_coder.h and arithmetic coded. Decoder: decoder/cm_bvo_decoder.h; the scheme:
// docs/bitstream.md §3, "Profile `cm` node data".
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace oic {

// The coded payload of a BVO. node_bytes: breadth first and valid for `depth` (oic::ValidateNodeBytes). An
// empty octree codes to the 4 bytes of a flushed coder.
std::vector<uint8_t> EncodeCmBvo(std::span<const uint8_t> node_bytes, int depth);

}  // namespace oic
