#include "testing/test_chunks.h"

#include <optional>
#include <stdexcept>

namespace oic {

std::vector<uint8_t>& ChunkPayload(std::vector<Chunk>& chunks, uint32_t type, int ordinal) {
  const std::optional<size_t> i = FindChunk(chunks, type, ordinal);
  if (!i) {
    throw std::out_of_range("no chunk '" + ChunkTypeName(type) + "' #" + std::to_string(ordinal) +
                            " in the file");
  }
  return chunks[*i].payload;
}

void PutField(std::vector<uint8_t>& bytes, FieldPlace field, uint64_t value, size_t base) {
  for (uint64_t i = 0; i < field.size; ++i)
    bytes.at(base + field.offset + i) = static_cast<uint8_t>(value >> (8 * i));
}

uint64_t GetField(const std::vector<uint8_t>& bytes, FieldPlace field, size_t base) {
  uint64_t value = 0;
  for (uint64_t i = 0; i < field.size; ++i) value |= uint64_t{bytes.at(base + field.offset + i)} << (8 * i);
  return value;
}

}  // namespace oic
