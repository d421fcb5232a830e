// The chunk framing of an .oic file (docs/bitstream.md §1), declared once: the magic, then chunks of
// length:u32, type:u32, payload, crc:u32 (CRC-32 of type and payload). The one splitter and the one
// assembler: the container reader, the container writer, the conformance suite, the tests and the fuzzers all
// read and frame chunks here, so the framing is written in no other place.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "decoder/format_fields.h"
#include "decoder/status.h"

namespace oic {

inline constexpr std::array<uint8_t, 8> kMagic = {0x89, 'O', 'I', 'C', '\r', '\n', 0x1A, '\n'};

// Chunk types: four ASCII bytes, stored in file order, read as a little-endian u32.
constexpr uint32_t ChunkType(const char (&name)[5]) {
  return uint32_t{uint8_t(name[0])} | (uint32_t{uint8_t(name[1])} << 8) | (uint32_t{uint8_t(name[2])} << 16) |
         (uint32_t{uint8_t(name[3])} << 24);
}
std::string ChunkTypeName(uint32_t type);

// The framing around a payload: before it, its length (the payload only) and type; after it, the CRC.
struct ChunkPrefix {
  uint32_t length = 0;
  uint32_t type = 0;
};
inline constexpr auto VisitChunkPrefixFields = [](auto& v, auto& p) {
  v.U32(p.length);
  v.U32(p.type);
};
struct ChunkSuffix {
  uint32_t crc = 0;  // CRC-32 of the type's bytes and the payload
};
inline constexpr auto VisitChunkSuffixFields = [](auto& v, auto& s) { v.U32(s.crc); };

inline constexpr uint64_t kChunkPrefixSize = RecordSize<ChunkPrefix>(VisitChunkPrefixFields);
inline constexpr uint64_t kChunkOverhead = kChunkPrefixSize + RecordSize<ChunkSuffix>(VisitChunkSuffixFields);
// AppendChunk takes payloads up to kMaxChunkPayload (the length field's range); its callers check.
inline constexpr uint32_t kMaxChunkPayload = 0xFFFFFFFFu;

// CRC-32 (ISO-HDLC, as zlib and PNG) of the concatenation of two spans.
uint32_t Crc32(std::span<const uint8_t> a, std::span<const uint8_t> b = {});

// One chunk as it lies in a file.
struct ChunkView {
  uint32_t type = 0;
  uint64_t offset = 0;  // of the chunk's length field in the file
  std::span<const uint8_t> payload;
  uint32_t crc = 0;  // as stored
  uint64_t payload_offset() const { return offset + kChunkPrefixSize; }
};

// The magic: bytes that differ from it are corrupt ("bad magic"), however short the file; a true prefix of it
// is truncated.
Status CheckMagic(std::span<const uint8_t> file);
// Corrupt, naming the chunk and its offset, when the stored CRC does not match.
Status CheckChunkCrc(const ChunkView& chunk);

// Reads a file's chunks in order, from `start` (just after the magic): the framing only, every length within
// the file. CRCs, chunk types and their order are the caller's (ParseContainer's) to judge.
class ChunkSplitter {
 public:
  explicit ChunkSplitter(std::span<const uint8_t> file, uint64_t start = kMagic.size())
      : file_(file), pos_(start) {}
  bool done() const { return pos_ >= file_.size(); }
  uint64_t position() const { return pos_; }
  uint64_t remaining() const { return done() ? 0 : file_.size() - pos_; }
  // The next chunk; Truncated when its framing or its payload runs past the end of the file.
  StatusOr<ChunkView> Next();

 private:
  std::span<const uint8_t> file_;
  uint64_t pos_;
};

// ---- Owning chunks, for building and editing whole files: find a chunk, change its payload, assemble. ----

struct Chunk {
  uint32_t type = 0;
  std::vector<uint8_t> payload;
};

// Frames one payload at the end of `file`: length, type, payload, CRC.
void AppendChunk(std::vector<uint8_t>& file, uint32_t type, std::span<const uint8_t> payload);
// The magic, then every chunk framed, in order: a file with every length and CRC right.
std::vector<uint8_t> AssembleChunks(std::span<const Chunk> chunks);
// The inverse: the magic checked, then every chunk in file order, their CRCs checked when check_crc. Reads
// past OEND too; judges nothing else.
StatusOr<std::vector<Chunk>> SplitChunks(std::span<const uint8_t> file, bool check_crc = true);
// The index of the ordinal-th chunk of a type.
std::optional<size_t> FindChunk(std::span<const Chunk> chunks, uint32_t type, int ordinal = 0);
// Where chunks[index] (its length field) starts in AssembleChunks(chunks).
uint64_t AssembledChunkOffset(std::span<const Chunk> chunks, size_t index);

}  // namespace oic
