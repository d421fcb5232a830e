// libFuzzer target: any byte string into the whole-file decoder, with tight limits as an embedder would set.
// Build: CC=clang CXX=clang++ cmake -B build-fuzz -DOIC_ENABLE_FUZZERS=ON && ninja -C build-fuzz decode_fuzzer
// Run:   build-fuzz/fuzz/decode_fuzzer -max_total_time=60 -malloc_limit_mb=256 -rss_limit_mb=1024 CORPUS
//        (seed CORPUS with bitstreams/conformance/*.oic; the limits catch allocations the checks let through)
#include <cstddef>
#include <cstdint>

#include "decoder/octree_image_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  oic::DecodeLimits limits;
  limits.max_nodes = 1 << 20;
  limits.max_voxels = 1 << 22;
  limits.max_memory_bytes = 64 << 20;
  auto image = oic::DecodeOctreeImage(std::span<const uint8_t>(data, size), limits);
  if (image.ok()) {
    // A stream that decodes must describe a consistent octree.
    const auto voxels = image->bvo.ToVoxels();
    if (voxels.size() != image->bvo.voxel_count()) __builtin_trap();
  }
  return 0;
}
