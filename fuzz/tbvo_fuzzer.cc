// libFuzzer target: the TBVO (voxelImageIndex) decoder on any bytes. The first byte picks the image count
// (1..256), the next two an octree (a sphere shell of side 8..64, or a single voxel); the rest is the stream.
// A stream that decodes must give one valid index per voxel, and re-encoding those indices must decode to
// the same indices (the decoder accepts non-canonical streams, so the bytes may differ).
// Build: see fuzz/decode_fuzzer.cc. Run: build-fuzz/fuzz/tbvo_fuzzer -max_total_time=60 -malloc_limit_mb=256
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/tbvo_encoder.h"
#include "decoder/tbvo_decoder.h"

namespace {

oic::Bvo Shell(uint32_t r) {
  std::vector<oic::Voxel> voxels;
  const double c = r / 2.0, outer = r / 2.0 - 0.5, inner = outer - 1.5;
  for (uint32_t z = 0; z < r; ++z) {
    for (uint32_t y = 0; y < r; ++y) {
      for (uint32_t x = 0; x < r; ++x) {
        const double d2 = (x + 0.5 - c) * (x + 0.5 - c) + (y + 0.5 - c) * (y + 0.5 - c) + (z + 0.5 - c) * (z + 0.5 - c);
        if (d2 <= outer * outer && d2 >= inner * inner) voxels.push_back({x, y, z});
      }
    }
  }
  return oic::Bvo::FromVoxels(r, voxels).value();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  static const oic::Bvo shells[] = {Shell(8), Shell(13), Shell(64),
                                    oic::Bvo::FromVoxels(1, std::vector<oic::Voxel>{{0, 0, 0}}).value()};
  const uint32_t images = 1u + data[0];
  const oic::Bvo& bvo = shells[data[1] % 4];
  const std::span<const uint8_t> stream(data + 3, size - 3);
  auto indices = oic::DecodeTbvo(stream, bvo, images);
  if (!indices.ok()) return 0;
  if (indices->size() != bvo.voxel_count()) __builtin_trap();
  for (uint8_t i : *indices) {
    if (i >= images) __builtin_trap();
  }
  auto again = oic::EncodeTbvo(bvo, *indices, images);
  if (!again.ok()) __builtin_trap();
  auto round = oic::DecodeTbvo(*again, bvo, images);
  if (!round.ok() || *round != *indices) __builtin_trap();
  return 0;
}
