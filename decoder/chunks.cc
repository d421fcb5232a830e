#include "decoder/chunks.h"

#include <algorithm>

#include <zlib.h>

#include "decoder/byte_reader.h"

namespace oic {
namespace {

// Appends fields little endian: the framing's field lists on the writing side (the encoder's ByteWriter is
// above the decoder).
struct FieldAppender {
  std::vector<uint8_t>& out;
  void U32(const uint32_t& v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
};

// The type as stored, which the CRC covers.
std::array<uint8_t, 4> TypeBytes(uint32_t type) {
  std::array<uint8_t, 4> bytes;
  for (int i = 0; i < 4; ++i) bytes[static_cast<size_t>(i)] = static_cast<uint8_t>(type >> (8 * i));
  return bytes;
}

}  // namespace

std::string ChunkTypeName(uint32_t type) {
  std::string name;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((type >> (8 * i)) & 0xFF);
    name += (c >= 0x20 && c < 0x7F) ? c : '?';
  }
  return name;
}

uint32_t Crc32(std::span<const uint8_t> a, std::span<const uint8_t> b) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths; feed in pieces so a span over 4 GiB cannot wrap.
  for (std::span<const uint8_t> part : {a, b}) {
    while (!part.empty()) {
      const size_t n = std::min<size_t>(part.size(), 1u << 30);
      crc = crc32(crc, part.data(), static_cast<uInt>(n));
      part = part.subspan(n);
    }
  }
  return static_cast<uint32_t>(crc);
}

Status CheckMagic(std::span<const uint8_t> file) {
  // Bytes that differ from the magic make a stream no longer file could fix (corrupt); a true prefix of it is
  // only truncated.
  const size_t checked = std::min(file.size(), kMagic.size());
  if (!std::equal(kMagic.begin(), kMagic.begin() + checked, file.begin()))
    return Corrupt("not an .oic file (bad magic)");
  if (file.size() < kMagic.size())
    return Truncated("file is ", file.size(), " bytes, shorter than the magic");
  return Status::Ok();
}

Status CheckChunkCrc(const ChunkView& chunk) {
  if (Crc32(TypeBytes(chunk.type), chunk.payload) != chunk.crc) {
    return Corrupt("chunk '", ChunkTypeName(chunk.type), "' at byte offset ", chunk.offset,
                   ": CRC-32 mismatch");
  }
  return Status::Ok();
}

StatusOr<ChunkView> ChunkSplitter::Next() {
  const uint64_t offset = pos_;
  if (remaining() < kChunkOverhead) {
    return Truncated("chunk at byte offset ", offset, ": ", remaining(), " bytes left, framing needs ",
                     kChunkOverhead);
  }
  ByteReader in(file_.subspan(pos_));
  FieldReader fields{in};
  ChunkPrefix prefix;
  VisitChunkPrefixFields(fields, prefix);
  constexpr uint64_t kSuffixSize = kChunkOverhead - kChunkPrefixSize;
  if (uint64_t{prefix.length} + kSuffixSize > in.remaining()) {
    return Truncated("chunk '", ChunkTypeName(prefix.type), "' at byte offset ", offset, " declares ",
                     prefix.length, " payload bytes, ",
                     in.remaining() >= kSuffixSize ? in.remaining() - kSuffixSize : 0, " are left");
  }
  ChunkView chunk{prefix.type, offset, in.Bytes(prefix.length)};
  ChunkSuffix suffix;
  VisitChunkSuffixFields(fields, suffix);
  chunk.crc = suffix.crc;
  pos_ += in.position();
  return chunk;
}

void AppendChunk(std::vector<uint8_t>& file, uint32_t type, std::span<const uint8_t> payload) {
  FieldAppender out{file};
  const ChunkPrefix prefix{static_cast<uint32_t>(payload.size()), type};
  VisitChunkPrefixFields(out, prefix);
  file.insert(file.end(), payload.begin(), payload.end());
  const ChunkSuffix suffix{Crc32(TypeBytes(type), payload)};
  VisitChunkSuffixFields(out, suffix);
}

std::vector<uint8_t> AssembleChunks(std::span<const Chunk> chunks) {
  std::vector<uint8_t> file(kMagic.begin(), kMagic.end());
  for (const Chunk& c : chunks) AppendChunk(file, c.type, c.payload);
  return file;
}

StatusOr<std::vector<Chunk>> SplitChunks(std::span<const uint8_t> file, bool check_crc) {
  OIC_RETURN_IF_ERROR(CheckMagic(file));
  std::vector<Chunk> chunks;
  for (ChunkSplitter splitter(file); !splitter.done();) {
    OIC_ASSIGN_OR_RETURN(const ChunkView chunk, splitter.Next());
    if (check_crc) OIC_RETURN_IF_ERROR(CheckChunkCrc(chunk));
    chunks.push_back({chunk.type, {chunk.payload.begin(), chunk.payload.end()}});
  }
  return chunks;
}

std::optional<size_t> FindChunk(std::span<const Chunk> chunks, uint32_t type, int ordinal) {
  for (size_t i = 0; i < chunks.size(); ++i) {
    if (chunks[i].type == type && ordinal-- == 0) return i;
  }
  return std::nullopt;
}

uint64_t AssembledChunkOffset(std::span<const Chunk> chunks, size_t index) {
  uint64_t offset = kMagic.size();
  for (size_t i = 0; i < index && i < chunks.size(); ++i) offset += kChunkOverhead + chunks[i].payload.size();
  return offset;
}

}  // namespace oic
