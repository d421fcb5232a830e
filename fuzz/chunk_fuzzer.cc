// libFuzzer target: whole .oic files whose chunks are mutated behind valid framing. A custom mutator splits the
// file into chunks, lets libFuzzer mutate one payload (or the chunk list), and writes the chunks back with
// correct lengths and CRCs, so the decoder's CAMS, IMAG, TBVO and BVO parsing is reached instead of stopping at
// a CRC mismatch (which is all decode_fuzzer mostly finds). Limits are tight, as an embedder would set them.
// Build: see fuzz/decode_fuzzer.cc. Run (seed with bitstreams/conformance/*.oic and files made by
//   oicenc --example torus -r 32 --image-size 16 --cameras sphere:3 --tbvo):
//   build-fuzz/fuzz/chunk_fuzzer -max_total_time=60 -malloc_limit_mb=256 -rss_limit_mb=1024 CORPUS
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "codec/byte_writer.h"
#include "decoder/container.h"
#include "decoder/octree_image_decoder.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

struct Chunk {
  uint32_t type;
  std::vector<uint8_t> payload;
};

// The chunks of a file after the magic, read leniently (CRCs ignored); false when the framing is broken.
bool Split(const uint8_t* data, size_t size, std::vector<Chunk>& chunks) {
  if (size < oic::kMagic.size() || std::memcmp(data, oic::kMagic.data(), oic::kMagic.size()) != 0) return false;
  size_t pos = oic::kMagic.size();
  while (pos + 12 <= size) {
    uint32_t length = 0, type = 0;
    std::memcpy(&length, data + pos, 4);
    std::memcpy(&type, data + pos + 4, 4);
    if (length > size - pos - 12) return false;
    chunks.push_back({type, std::vector<uint8_t>(data + pos + 8, data + pos + 8 + length)});
    pos += 12 + length;
  }
  return pos == size;
}

std::vector<uint8_t> Join(const std::vector<Chunk>& chunks) {
  oic::ByteWriter out;
  out.Bytes(oic::kMagic);
  for (const Chunk& c : chunks) {
    out.U32(static_cast<uint32_t>(c.payload.size()));
    oic::ByteWriter type;
    type.U32(c.type);
    out.Bytes(type.data());
    out.Bytes(c.payload);
    out.U32(oic::Crc32(type.data(), c.payload));
  }
  return out.Take();
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  std::vector<Chunk> chunks;
  if (!Split(data, size, chunks) || chunks.empty()) return LLVMFuzzerMutate(data, size, max_size);
  Chunk& chunk = chunks[seed % chunks.size()];
  switch ((seed >> 8) % 8) {
    case 0:  // drop a chunk
      chunks.erase(chunks.begin() + static_cast<std::ptrdiff_t>(seed % chunks.size()));
      break;
    case 1:  // duplicate one
      chunks.insert(chunks.begin() + static_cast<std::ptrdiff_t>((seed >> 16) % chunks.size()), chunk);
      break;
    default: {  // mutate a payload in place, allowing it to grow a little
      const size_t old_size = chunk.payload.size();
      chunk.payload.resize(old_size + 64);
      chunk.payload.resize(LLVMFuzzerMutate(chunk.payload.data(), old_size, chunk.payload.size()));
      break;
    }
  }
  const std::vector<uint8_t> joined = Join(chunks);
  if (joined.size() > max_size) return size;
  std::memcpy(data, joined.data(), joined.size());
  return joined.size();
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  oic::DecodeLimits limits;
  limits.max_nodes = 1 << 20;
  limits.max_voxels = 1 << 22;
  limits.max_images = 64;
  limits.max_image_pixels = 1 << 20;
  limits.max_memory_bytes = 64 << 20;
  auto image = oic::DecodeOctreeImage(std::span<const uint8_t>(data, size), limits);
  if (image.ok()) {
    if (image->images.size() != image->cameras.size()) __builtin_trap();
    for (size_t i = 0; i < image->images.size(); ++i) {
      const oic::RgbaImage& p = image->images[i].pixels;
      if (p.width != image->cameras[i].width || p.height != image->cameras[i].height ||
          p.rgba.size() != size_t{p.width} * p.height * 4) {
        __builtin_trap();
      }
    }
    if (!image->voxel_image_index.empty() && image->voxel_image_index.size() != image->bvo.voxel_count()) {
      __builtin_trap();
    }
  }
  return 0;
}
