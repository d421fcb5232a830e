// libFuzzer target: the encoder's octree path, encode -> decode: the input chooses a resolution and a voxel
// set; building the octree (Bvo::FromVoxels), encoding it in both profiles through the whole container
// (codec/encoders/octree_image_encoder.h) and decoding it must give back exactly the same octree. Each limit
// is then set one below what this octree needs (nodes, voxels, memory, depth), and the decoder must refuse it
// with LimitExceeded: the limits are what an embedder sets, so they must hold at their exact boundary.
// (roundtrip_fuzzer is the other direction: decode -> encode -> decode of a stream.)
// Input: bytes 0-1 (big endian) R - 1, then 6 bytes per voxel, x, y and z big endian, each taken modulo R.
// Seeds: fuzz/make_seeds, the voxels of every bitstreams/**/*.oic octree (about 1024 of them).
// Build: see fuzz/decode_fuzzer.cc or scripts/fuzz. Run:
//   build-fuzz/fuzz/afx_roundtrip_fuzzer -max_total_time=60 -timeout=5 -malloc_limit_mb=128 CORPUS_DIR
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/encoders/octree_image_encoder.h"
#include "decoder/octree_image_decoder.h"
#include "fuzz/fuzz_common.h"

namespace {

// The limits this octree needs exactly (the images and pixels limits are not involved).
oic::DecodeLimits ExactLimits(const oic::Bvo& bvo) {
  oic::DecodeLimits limits = oic::fuzz::Limits();
  limits.max_nodes = bvo.node_count();
  limits.max_voxels = bvo.voxel_count();
  limits.max_memory_bytes = bvo.node_count() + 16 * bvo.voxel_count();
  limits.max_depth = bvo.depth();
  return limits;
}

void CheckRefused(std::span<const uint8_t> file, const oic::DecodeLimits& limits) {
  auto image = oic::DecodeOctreeImage(file, limits);
  OIC_FUZZ_CHECK(!image.ok() && image.status().code() == oic::StatusCode::kLimitExceeded);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const uint32_t resolution = 1u + (uint32_t{data[0]} << 8 | data[1]);
  std::vector<oic::Voxel> voxels;
  for (size_t i = 2; i + 6 <= size; i += 6) {
    auto coord = [&](size_t k) { return (uint32_t{data[i + k]} << 8 | data[i + k + 1]) % resolution; };
    voxels.push_back({coord(0), coord(2), coord(4)});
  }
  auto bvo = oic::Bvo::FromVoxels(resolution, voxels);
  OIC_FUZZ_CHECK(bvo.ok());
  OIC_FUZZ_CHECK(bvo->voxel_count() <= voxels.size());
  const oic::DecodeLimits exact = ExactLimits(*bvo);
  oic::fuzz::CheckBvo(*bvo, exact);
  for (oic::Profile profile : {oic::Profile::kAfx, oic::Profile::kRaw}) {
    auto file = oic::EncodeOctreeImage(*bvo, oic::EncodeOptions{profile});
    OIC_FUZZ_CHECK(file.ok());
    auto image = oic::DecodeOctreeImage(*file, exact);
    OIC_FUZZ_CHECK(image.ok() && image->bvo == *bvo && image->profile == profile);
    OIC_FUZZ_CHECK(image->cameras.empty() && image->images.empty() && image->voxel_image_index.empty());

    oic::DecodeLimits tighter = exact;
    if (bvo->node_count() > 0) {
      tighter.max_nodes = bvo->node_count() - 1;
      CheckRefused(*file, tighter);
      tighter = exact;
    }
    if (bvo->voxel_count() > 0) {
      tighter.max_voxels = bvo->voxel_count() - 1;
      CheckRefused(*file, tighter);
      tighter = exact;
      tighter.max_memory_bytes = exact.max_memory_bytes - 1;
      CheckRefused(*file, tighter);
      tighter = exact;
    }
    if (bvo->depth() > 0) {
      tighter.max_depth = bvo->depth() - 1;
      CheckRefused(*file, tighter);
    }
  }
  return 0;
}
