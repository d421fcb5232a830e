// libFuzzer target: the cm profile's octree path, encode -> decode (afx_roundtrip_fuzzer does raw and afx;
// cm has a target of its own, since its model's set-up makes each execution far slower). The input chooses a
// resolution and a voxel set; building the octree (Bvo::FromVoxels), encoding it in cm through the whole
// container (codec/encoders/octree_image_encoder.h) and decoding it must give back exactly the same octree.
// Each limit is then set one below what this octree needs (nodes, voxels, memory, depth), and the decoder
// must refuse it with LimitExceeded. In cm the memory an octree needs is its node bytes plus 16 bytes a voxel
// (the BVO chunk's budget), plus, for a non-empty octree, the model's tables (CmModelBytes) and the scratch
// memory of its largest level (CmScratchBytes, decoder/cm_octree_coder.h), which the cm decoder checks
// against what the chunk's budget leaves. And the cm payload itself (decoder/cm_bvo_decoder.h DecodeCmBvo):
// one byte short or cut to half is Truncated, one byte longer Corrupt, whole it decodes to the node bytes.
// Input: bytes 0-1 (big endian) R - 1, then 6 bytes per voxel, x, y and z big endian, each taken modulo R (as
// afx_roundtrip_fuzzer's). Seeds: fuzz/make_seeds, the voxels of every bitstreams/**/*.oic octree (about 1024
// of them). Build: see fuzz/decode_fuzzer.cc or scripts/fuzz. Run:
//   build-fuzz/fuzz/cm_roundtrip_fuzzer -max_total_time=60 -timeout=5 -malloc_limit_mb=128 CORPUS_DIR
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/encoders/cm_bvo_encoder.h"
#include "codec/encoders/octree_image_encoder.h"
#include "decoder/cm_bvo_decoder.h"
#include "decoder/cm_octree_coder.h"
#include "decoder/octree_image_decoder.h"
#include "fuzz/fuzz_common.h"

namespace {

// The cm decoder's scratch memory for its largest level: level L's check, before the level is coded, asks for
// CmScratchBytes(its nodes when a level follows it, else 0; the nodes of level L - 1).
uint64_t CmScratchNeed(const oic::Bvo& bvo) {
  if (bvo.node_count() == 0) return 0;
  uint64_t need = 0;
  for (int level = 0; level < bvo.depth(); ++level) {
    const uint64_t nodes = level + 1 < bvo.depth() ? bvo.LevelNodeCount(level) : 0;
    const uint64_t parents = level == 0 ? 0 : bvo.LevelNodeCount(level - 1);
    need = std::max(need, oic::CmScratchBytes(nodes, parents));
  }
  return need;
}

// The limits this octree needs exactly in cm (the images and pixels limits are not involved).
oic::DecodeLimits ExactLimits(const oic::Bvo& bvo) {
  oic::DecodeLimits limits = oic::fuzz::Limits();
  limits.max_nodes = bvo.node_count();
  limits.max_voxels = bvo.voxel_count();
  limits.max_memory_bytes = bvo.node_count() + 16 * bvo.voxel_count();
  if (bvo.node_count() > 0)
    limits.max_memory_bytes += oic::CmModelBytes(bvo.node_count()) + CmScratchNeed(bvo);
  limits.max_depth = bvo.depth();
  return limits;
}

void CheckRefused(std::span<const uint8_t> file, const oic::DecodeLimits& limits) {
  auto image = oic::DecodeOctreeImage(file, limits);
  OIC_FUZZ_CHECK(!image.ok() && image.status().code() == oic::StatusCode::kLimitExceeded);
}

oic::StatusCode DecodeCode(std::span<const uint8_t> stream, const oic::Bvo& bvo) {
  auto nodes =
      oic::DecodeCmBvo(stream, bvo.depth(), bvo.node_count(), oic::DecodeLimits{}, bvo.voxel_count());
  return nodes.ok() ? oic::StatusCode::kOk : nodes.status().code();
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
  const oic::DecodeLimits exact = ExactLimits(*bvo);
  oic::fuzz::CheckBvo(*bvo, exact);

  auto file = oic::EncodeOctreeImage(*bvo, oic::EncodeOptions{oic::Profile::kCm});
  OIC_FUZZ_CHECK(file.ok());
  auto image = oic::DecodeOctreeImage(*file, exact);
  OIC_FUZZ_CHECK(image.ok() && image->bvo == *bvo && image->profile == oic::Profile::kCm);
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

  // The payload alone, each cut or lengthened copy in an allocation of its own size.
  const std::vector<uint8_t> stream = oic::EncodeCmBvo(bvo->nodes(), bvo->depth());
  OIC_FUZZ_CHECK(stream.size() >= 4);
  auto nodes = oic::DecodeCmBvo(std::vector<uint8_t>(stream), bvo->depth(), bvo->node_count(),
                                oic::DecodeLimits{}, bvo->voxel_count());
  OIC_FUZZ_CHECK(nodes.ok() && std::ranges::equal(*nodes, bvo->nodes()));
  const std::vector<uint8_t> shorter(stream.begin(), stream.end() - 1);
  OIC_FUZZ_CHECK(DecodeCode(shorter, *bvo) == oic::StatusCode::kTruncated);
  const std::vector<uint8_t> half(stream.begin(),
                                  stream.begin() + static_cast<std::ptrdiff_t>(stream.size() / 2));
  OIC_FUZZ_CHECK(DecodeCode(half, *bvo) == oic::StatusCode::kTruncated);
  std::vector<uint8_t> longer = stream;
  longer.push_back(data[size - 1]);
  OIC_FUZZ_CHECK(DecodeCode(longer, *bvo) == oic::StatusCode::kCorrupt);
  return 0;
}
