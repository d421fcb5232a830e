// libFuzzer target: the container parser and the whole-file decoder on any bytes, with the tight limits of
// fuzz/fuzz_common.h. Plain byte mutations: framing, CRCs, chunk order and the header are what it explores
// (chunk_fuzzer gets past the CRCs into the chunk payloads).
// Checks: ParseContainer's chunk list tiles the file exactly (magic, then every chunk's 12 framing bytes and
// payload, OHDR first, OEND last, payloads pointing into the file at their offsets); a file that decodes also
// parses, and what it decodes to passes oic::fuzz::CheckOctreeImage (canonical node bytes, sizes, limits).
// Input: a whole .oic file. Seeds: every bitstreams/**/*.oic and the streams fuzz/make_seeds writes.
// Build and run everything: scripts/fuzz. By hand:
//   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DOIC_ENABLE_FUZZERS=ON -DOIC_BUILD_TESTS=OFF \
//     -DOIC_BUILD_BENCH=OFF -DOIC_BUILD_TOOLS=OFF && ninja -C build-fuzz decode_fuzzer
//   build-fuzz/fuzz/decode_fuzzer -max_total_time=60 -timeout=5 -malloc_limit_mb=128 CORPUS_DIR
//   build-fuzz/fuzz/decode_fuzzer CRASH_FILE          (reproduce; or scripts/fuzz --run decode_fuzzer FILE)
#include <cstddef>
#include <cstdint>

#include "decoder/container.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> file(data, size);
  const oic::DecodeLimits limits = oic::fuzz::Limits();
  auto container = oic::ParseContainer(file, limits);
  if (container.ok()) {
    const auto& chunks = container->chunks;
    OIC_FUZZ_CHECK(chunks.size() >= 3);  // OHDR, BVO, OEND at least
    OIC_FUZZ_CHECK(chunks.front().type == oic::kChunkHeader && chunks.back().type == oic::kChunkEnd);
    uint64_t expected_offset = oic::kMagic.size();
    for (const oic::ChunkView& chunk : chunks) {
      OIC_FUZZ_CHECK(chunk.offset == expected_offset);
      OIC_FUZZ_CHECK(chunk.payload.data() == data + chunk.payload_offset());
      expected_offset += oic::kChunkOverhead + chunk.payload.size();
    }
    OIC_FUZZ_CHECK(expected_offset == size);
    OIC_FUZZ_CHECK(oic::CheckHeader(container->header, limits).ok());
    OIC_FUZZ_CHECK(container->FindAll(oic::kChunkImage).size() == container->header.image_count);
  }
  auto image = oic::DecodeOctreeImage(file, limits);
  if (image.ok()) {
    OIC_FUZZ_CHECK(container.ok());
    OIC_FUZZ_CHECK(image->images.size() == container->header.image_count);
    oic::fuzz::CheckOctreeImage(*image, limits);
  } else {
    OIC_FUZZ_CHECK(!image.status().message().empty());
  }
  return 0;
}
