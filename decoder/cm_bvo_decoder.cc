#include "decoder/cm_bvo_decoder.h"

#include <algorithm>

#include "decoder/binary_decoder.h"
#include "decoder/bvo.h"
#include "decoder/cm_octree_coder.h"

namespace oic {
namespace {

struct DecodingIo {
  static constexpr bool kDecoding = true;
  BinaryDecoder decoder;
  int Code(int /*bit*/, int p) { return decoder.Decode(static_cast<uint32_t>(p)); }
  bool Failed() const { return decoder.overrun() > 0; }
};

}  // namespace

uint64_t CmMaxNodesForStreamBytes(uint64_t stream_bytes) {
  return 3300 * std::min<uint64_t>(stream_bytes, uint64_t{1} << 40);  // no overflow
}

StatusOr<std::vector<uint8_t>> DecodeCmBvo(std::span<const uint8_t> stream, int depth, uint64_t node_count,
                                           const DecodeLimits& limits, uint64_t voxel_count) {
  if (depth < 0 || depth > kMaxDepth) {
    return InvalidArgument("cm BVO: depth ", depth, " is outside [0, ", kMaxDepth, "]");
  }
  if (node_count > limits.max_nodes) {
    return LimitExceeded("cm BVO: ", node_count, " nodes exceed the limit of ", limits.max_nodes);
  }
  if (node_count > MaxNodeCountForDepth(depth)) {
    return Corrupt("cm BVO: ", node_count, " nodes is more than an octree of depth ", depth, " can have");
  }
  if (node_count > CmMaxNodesForStreamBytes(stream.size())) {
    // Too few bytes for that many nodes: the stream ends before its nodes do.
    return Truncated("cm BVO: ", node_count, " nodes cannot be coded in ", stream.size(), " bytes");
  }
  DecodingIo io{BinaryDecoder(stream)};
  std::vector<uint8_t> nodes;
  // Reserve no more than the stream plausibly holds; the vector grows for a highly compressible octree.
  nodes.reserve(static_cast<size_t>(std::min<uint64_t>(node_count, 64 * uint64_t{stream.size()} + 64)));
  const Status status = CodeCmOctree(io, nodes, depth, node_count, voxel_count, limits);
  // A structural error found after the stream ran out is reported as the truncation it stems from.
  if (io.Failed()) return io.decoder.Close();
  OIC_RETURN_IF_ERROR(status);
  OIC_RETURN_IF_ERROR(io.decoder.Close());
  return nodes;
}

}  // namespace oic
