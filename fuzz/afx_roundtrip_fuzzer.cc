// libFuzzer target: the input chooses a resolution and a voxel set; building, afx-encoding and decoding it must
// give back exactly the same octree, through the whole container.
// Run: build-fuzz/fuzz/afx_roundtrip_fuzzer -max_total_time=60
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/octree_image_encoder.h"
#include "decoder/octree_image_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  // R in [1, 65536] from the first two bytes; then 6 bytes per voxel, taken modulo R.
  const uint32_t resolution = 1u + ((uint32_t{data[0]} << 8 | data[1]) % 65536u);
  std::vector<oic::Voxel> voxels;
  for (size_t i = 2; i + 6 <= size; i += 6) {
    auto coord = [&](size_t k) { return (uint32_t{data[i + k]} << 8 | data[i + k + 1]) % resolution; };
    voxels.push_back({coord(0), coord(2), coord(4)});
  }
  auto bvo = oic::Bvo::FromVoxels(resolution, voxels);
  if (!bvo.ok()) __builtin_trap();
  for (oic::Profile profile : {oic::Profile::kAfx, oic::Profile::kRaw}) {
    auto file = oic::EncodeOctreeImage(*bvo, oic::EncodeOptions{profile});
    if (!file.ok()) __builtin_trap();
    auto image = oic::DecodeOctreeImage(*file);
    if (!image.ok() || !(image->bvo == *bvo)) __builtin_trap();
  }
  return 0;
}
