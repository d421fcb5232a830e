#include "codec/encoders/cm_bvo_encoder.h"

#include "codec/encoders/binary_encoder.h"
#include "decoder/cm_octree_coder.h"

namespace oic {
namespace {

struct EncodingIo {
  static constexpr bool kDecoding = false;
  BinaryEncoder encoder;
  int Code(int bit, int p) {
    encoder.Encode(bit, static_cast<uint32_t>(p));
    return bit;
  }
  static bool Failed() { return false; }
};

}  // namespace

std::vector<uint8_t> EncodeCmBvo(std::span<const uint8_t> node_bytes, int depth) {
  EncodingIo io;
  std::vector<uint8_t> nodes(node_bytes.begin(), node_bytes.end());
  DecodeLimits unlimited;
  unlimited.max_memory_bytes = UINT64_MAX;
  unlimited.max_nodes = UINT64_MAX;
  // The octree is valid, so the level checks pass.
  (void)CodeCmOctree(io, nodes, depth, nodes.size(), UINT64_MAX, unlimited);
  return io.encoder.Finish();
}

}  // namespace oic
