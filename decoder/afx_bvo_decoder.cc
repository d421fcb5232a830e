#include "decoder/afx_bvo_decoder.h"

#include <algorithm>
#include <bit>

#include "decoder/afx_context_model.h"
#include "decoder/bvo.h"
#include "decoder/range_decoder.h"

namespace oic {

uint64_t AfxMaxSymbolsForStreamBytes(uint64_t stream_bytes) {
  if (stream_bytes <= 3) return 0;
  const uint64_t bits = 8 * std::min<uint64_t>(stream_bytes - 3, uint64_t{1} << 40);  // no overflow below
  return (bits * kAfxRescaleLimit) / 255;
}

StatusOr<std::vector<uint8_t>> DecodeAfxBvo(std::span<const uint8_t> stream, int depth, uint64_t node_count,
                                            const DecodeLimits& limits, uint64_t voxel_count) {
  if (depth < 0 || depth > kMaxDepth) {
    return InvalidArgument("afx BVO: depth ", depth, " is outside [0, ", kMaxDepth, "]");
  }
  if (node_count > limits.max_nodes) {
    return LimitExceeded("afx BVO: ", node_count, " nodes exceed the limit of ", limits.max_nodes);
  }
  if (node_count > MaxNodeCountForDepth(depth)) {
    return Corrupt("afx BVO: ", node_count, " nodes is more than an octree of depth ", depth, " can have");
  }
  if (node_count > AfxMaxSymbolsForStreamBytes(stream.size())) {
    // Too few bytes for that many symbols: the stream ends before its nodes do.
    return Truncated("afx BVO: ", node_count, " nodes cannot be coded in ", stream.size(), " bytes");
  }

  RangeDecoder decoder(stream);
  // A structural error found after the stream ran out is reported as the truncation it stems from.
  auto fail = [&decoder](Status status) { return decoder.failed() ? decoder.Close() : status; };

  std::vector<uint8_t> nodes;
  if (node_count > 0) {
    // Reserve no more than the stream plausibly holds; the vector grows for a highly compressible octree.
    nodes.reserve(static_cast<size_t>(std::min<uint64_t>(node_count, 16 * uint64_t{stream.size()} + 64)));
    AfxContextModel model;
    AdaptiveFrequencyModel& root_table = model.RootTable();
    const int root = decoder.DecodeSymbol(root_table);
    root_table.Update(root);
    if (root == 0) return fail(Corrupt("afx BVO: node byte 0 (the root) is zero"));
    nodes.push_back(static_cast<uint8_t>(root));

    size_t level_begin = 0;
    size_t level_end = 1;
    for (int level = 0; level + 1 < depth; ++level) {
      // At the level boundary, before any of the next level is decoded: its size is known, and it can hold
      // neither more nodes than the voxels declared (levels never shrink) nor more than the nodes left.
      uint64_t next = 0;
      for (size_t j = level_begin; j < level_end; ++j) next += static_cast<uint64_t>(std::popcount(nodes[j]));
      if (next > voxel_count) {
        return fail(Corrupt("afx BVO: level ", level + 1, " has ", next, " nodes, more than the ",
                            voxel_count, " voxels the stream declares"));
      }
      if (next > node_count - nodes.size()) {
        return fail(Corrupt("afx BVO: level ", level + 1, " has ", next, " nodes, more than the ",
                            node_count - nodes.size(), " left of the ", node_count, " the stream holds"));
      }
      for (size_t j = level_begin; j < level_end; ++j) {
        if (decoder.failed()) return decoder.Close();  // stop early on garbage, once per parent
        const uint8_t parent = nodes[j];
        for (unsigned bits = parent; bits != 0; bits &= bits - 1) {
          const ChildFrame& frame = model.Frame(parent, std::countr_zero(bits));
          AdaptiveFrequencyModel& table = model.NextTable(frame);
          const int symbol = decoder.DecodeSymbol(table);
          table.Update(symbol);
          const uint8_t byte = model.FromSymbol(frame, static_cast<uint8_t>(symbol));
          if (byte == 0)
            return fail(Corrupt("afx BVO: node byte ", nodes.size(), " (level ", level + 1, ") is zero"));
          nodes.push_back(byte);
        }
      }
      level_begin = level_end;
      level_end = nodes.size();
    }
    if (nodes.size() != node_count) {
      return fail(Corrupt("afx BVO: the levels hold ", nodes.size(), " nodes, the stream says ", node_count));
    }
  }
  OIC_RETURN_IF_ERROR(decoder.Close());
  return nodes;
}

}  // namespace oic
