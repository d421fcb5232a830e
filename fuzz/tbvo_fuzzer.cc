// libFuzzer target: the TBVO (voxelImageIndex) decoder, decoder/tbvo_decoder.h, over an octree the input
// carries too, so the seeds are real streams' octrees with their TBVO.
// Input: byte 0 the image count - 1 (1..256); bytes 1-2 (little endian) R - 1; bytes 3-6 (little endian) n;
// then n raw node bytes (an invalid octree ends the run; at R = 1 the octree is the one voxel); the rest is
// the TBVO stream (a TBVO chunk payload after its voxel count). Seeds: fuzz/make_seeds, from the TBVO chunk
// of every stream that has one and, for every other stream's octree, a TBVO it encodes for a few images.
// Limits: at most 2^16 nodes and 2^18 voxels, as in oic::fuzz::Limits() but smaller, so runs stay fast.
// Checks: a stream that decodes gives one index per voxel, each below the image count; the stream is
// consumed exactly (one byte shorter or longer does not decode); re-encoding the indices
// (codec/encoders/tbvo_encoder.h) decodes to the same indices (the decoder accepts non-canonical streams, so
// the bytes may differ), and encoding those gives the same bytes again. Build: see fuzz/decode_fuzzer.cc or
// scripts/fuzz. Run:
//   build-fuzz/fuzz/tbvo_fuzzer -max_total_time=60 -timeout=5 -malloc_limit_mb=128 CORPUS_DIR
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/encoders/tbvo_encoder.h"
#include "decoder/tbvo_decoder.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 7) return 0;
  const uint32_t images = 1u + data[0];
  const uint32_t resolution = 1u + (uint32_t{data[1]} | uint32_t{data[2]} << 8);
  const uint32_t node_count =
      uint32_t{data[3]} | uint32_t{data[4]} << 8 | uint32_t{data[5]} << 16 | uint32_t{data[6]} << 24;
  constexpr uint32_t kMaxNodes = 1u << 16;
  constexpr uint64_t kMaxVoxels = uint64_t{1} << 18;
  if (node_count > kMaxNodes || node_count > size - 7) return 0;
  std::vector<uint8_t> nodes(data + 7, data + 7 + node_count);
  auto counts = oic::ValidateNodeBytes(resolution, nodes, kMaxVoxels);
  if (!counts.ok()) return 0;
  const uint64_t voxels = resolution == 1 ? 1 : counts->back();
  auto bvo = oic::Bvo::FromNodeBytes(resolution, std::move(nodes), voxels);
  OIC_FUZZ_CHECK(bvo.ok());

  const std::span<const uint8_t> stream(data + 7 + node_count, size - 7 - node_count);
  auto indices = oic::DecodeTbvo(stream, *bvo, images);
  if (!indices.ok()) return 0;
  OIC_FUZZ_CHECK(indices->size() == bvo->voxel_count());
  for (uint8_t i : *indices) OIC_FUZZ_CHECK(i < images);
  if (!stream.empty()) OIC_FUZZ_CHECK(!oic::DecodeTbvo(stream.first(stream.size() - 1), *bvo, images).ok());
  std::vector<uint8_t> longer(stream.begin(), stream.end());
  longer.push_back(data[0]);
  OIC_FUZZ_CHECK(!oic::DecodeTbvo(longer, *bvo, images).ok());

  auto again = oic::EncodeTbvo(*bvo, *indices, images);
  OIC_FUZZ_CHECK(again.ok());
  auto round = oic::DecodeTbvo(*again, *bvo, images);
  OIC_FUZZ_CHECK(round.ok() && *round == *indices);
  auto twice = oic::EncodeTbvo(*bvo, *round, images);
  OIC_FUZZ_CHECK(twice.ok() && *twice == *again);
  return 0;
}
