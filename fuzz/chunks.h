// The chunks of an .oic file read leniently (CRCs ignored) and written back with correct framing: for the
// structure-aware mutators and for fuzz/make_seeds, which splits streams into per-target seeds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "codec/encoders/byte_writer.h"
#include "decoder/container.h"

namespace oic::fuzz {

struct RawChunk {
  uint32_t type = 0;
  std::vector<uint8_t> payload;
};

// The chunks of a file after the magic, read leniently (CRCs ignored); false when the framing is broken.
inline bool SplitChunks(const uint8_t* data, size_t size, std::vector<RawChunk>& chunks) {
  if (size < kMagic.size() || std::memcmp(data, kMagic.data(), kMagic.size()) != 0) return false;
  size_t pos = kMagic.size();
  while (pos + kChunkOverhead <= size) {
    uint32_t length = 0, type = 0;
    for (int i = 0; i < 4; ++i) {
      length |= uint32_t{data[pos + i]} << (8 * i);
      type |= uint32_t{data[pos + 4 + i]} << (8 * i);
    }
    if (length > size - pos - kChunkOverhead) return false;
    chunks.push_back({type, std::vector<uint8_t>(data + pos + 8, data + pos + 8 + length)});
    pos += kChunkOverhead + length;
  }
  return pos == size;
}

// The magic and the chunks, each framed with its length and a correct CRC.
inline std::vector<uint8_t> JoinChunks(const std::vector<RawChunk>& chunks) {
  ByteWriter out;
  out.Bytes(kMagic);
  for (const RawChunk& c : chunks) {
    out.U32(static_cast<uint32_t>(c.payload.size()));
    ByteWriter type;
    type.U32(c.type);
    out.Bytes(type.data());
    out.Bytes(c.payload);
    out.U32(Crc32(type.data(), c.payload));
  }
  return out.Take();
}

}  // namespace oic::fuzz
