// libFuzzer target: the BVO chunk decoder behind the container's CRC, which would otherwise stop almost every
// mutation. Byte 0 picks the profile, bytes 1-2 the resolution; the rest is the chunk payload.
// Run: build-fuzz/fuzz/bvo_chunk_fuzzer -max_total_time=60 -malloc_limit_mb=256 -rss_limit_mb=1024
#include <cstddef>
#include <cstdint>

#include "decoder/octree_image_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  oic::Header header;
  header.profile = data[0] & 1;
  header.octree_resolution = 1u + ((uint32_t{data[1]} << 8 | data[2]) % 65536u);
  oic::DecodeLimits limits;
  limits.max_nodes = 1 << 20;
  limits.max_voxels = 1 << 22;
  limits.max_memory_bytes = 64 << 20;
  auto bvo = oic::DecodeBvoChunk(std::span<const uint8_t>(data + 3, size - 3), header, limits);
  if (bvo.ok() && bvo->ToMortonCodes().size() != bvo->voxel_count()) __builtin_trap();
  return 0;
}
