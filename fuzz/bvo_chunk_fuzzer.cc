// libFuzzer target: the BVO chunk decoder (profiles raw, afx and cm) behind the container's CRC, which would
// stop almost every mutation of a whole file. Limits: oic::fuzz::Limits(), except max_depth = 16, since here
// the resolution is part of the input.
// Input: byte 0 modulo 3 the profile (0 raw, 1 afx, 2 cm); bytes 1-2 (big endian) R - 1; the rest is the BVO
// chunk payload (node_count:u64, voxel_count:u64, node data). Seeds: the BVO chunk of every
// bitstreams/**/*.oic and of the streams fuzz/make_seeds writes, behind its header's profile and resolution,
// and every such octree small enough coded in cm too.
// Checks: a chunk that decodes passes oic::fuzz::CheckBvo (canonical node bytes, limits) and carries the
// header's resolution and mapping; re-encoding it (codec/encoders/octree_image_encoder.h EncodeBvoChunk)
// decodes to the same octree in its profile and in the others (raw <-> afx, cm -> both; raw and afx octrees
// in cm: cm_roundtrip_fuzzer, fuzz/fuzz_common.h ConversionProfiles); the input one byte shorter or longer
// does not decode; in raw
// the re-encoded chunk is the input byte for byte (afx and cm decoders may accept non-canonical streams, for
// one the last bytes of an arithmetic coder's flush, so only the octree must match, and re-encoding that is
// a fixed point). Build: see fuzz/decode_fuzzer.cc or scripts/fuzz. Run:
//   build-fuzz/fuzz/bvo_chunk_fuzzer -max_total_time=60 -timeout=5 -malloc_limit_mb=128 CORPUS_DIR
#include <cstddef>
#include <cstdint>
#include <vector>

#include "codec/encoders/octree_image_encoder.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  oic::Header header;
  header.profile = data[0] % 3;
  header.octree_resolution = 1u + (uint32_t{data[1]} << 8 | data[2]);
  header.origin = {-1.5, 0.25, 3.0};
  header.scale = 0.125;
  oic::DecodeLimits limits = oic::fuzz::Limits();
  limits.max_depth = oic::kMaxDepth;
  OIC_FUZZ_CHECK(oic::CheckHeader(header, limits).ok());
  const std::span<const uint8_t> payload(data + 3, size - 3);
  auto bvo = oic::DecodeBvoChunk(payload, header, limits);
  if (!bvo.ok()) return 0;
  oic::fuzz::CheckBvo(*bvo, limits);
  OIC_FUZZ_CHECK(bvo->resolution() == header.octree_resolution);
  OIC_FUZZ_CHECK((bvo->mapping() == oic::CubeMapping{header.origin, header.scale}));
  auto counts = oic::ReadBvoChunkHeader(payload);
  OIC_FUZZ_CHECK(counts.ok() && counts->node_count == bvo->node_count() &&
                 counts->voxel_count == bvo->voxel_count());

  // The chunk is consumed exactly: without its last byte, or with one more, it must not decode.
  std::vector<uint8_t> longer(payload.begin(), payload.end());
  longer.push_back(data[0]);
  OIC_FUZZ_CHECK(!oic::DecodeBvoChunk(longer, header, limits).ok());
  OIC_FUZZ_CHECK(!oic::DecodeBvoChunk(payload.first(payload.size() - 1), header, limits).ok());

  const auto profile = static_cast<oic::Profile>(header.profile);
  const std::vector<uint8_t> chunk = oic::EncodeBvoChunk(*bvo, profile);
  if (profile == oic::Profile::kRaw) OIC_FUZZ_CHECK(std::ranges::equal(chunk, payload));
  auto again = oic::DecodeBvoChunk(chunk, header, limits);
  OIC_FUZZ_CHECK(again.ok() && *again == *bvo);
  OIC_FUZZ_CHECK(oic::EncodeBvoChunk(*again, profile) == chunk);

  for (const oic::Profile to : oic::fuzz::ConversionProfiles(profile)) {
    oic::Header other = header;
    other.profile = static_cast<uint8_t>(to);
    auto converted = oic::DecodeBvoChunk(oic::EncodeBvoChunk(*bvo, to), other, limits);
    OIC_FUZZ_CHECK(converted.ok() && *converted == *bvo);
  }
  return 0;
}
