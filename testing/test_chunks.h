// Tests only: breaking a valid file chunk by chunk. decoder/chunks.h splits and assembles (every length and
// CRC right); these find a payload and change a field as its field list places it (decoder/format_fields.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "decoder/chunks.h"
#include "decoder/format_fields.h"

namespace oic {

// The payload of the ordinal-th chunk of a type; throws (a test failure) when the file has none.
std::vector<uint8_t>& ChunkPayload(std::vector<Chunk>& chunks, uint32_t type, int ordinal = 0);

// A little-endian field of a record that starts at byte `base` of `bytes`.
void PutField(std::vector<uint8_t>& bytes, FieldPlace field, uint64_t value, size_t base = 0);
uint64_t GetField(const std::vector<uint8_t>& bytes, FieldPlace field, size_t base = 0);

}  // namespace oic
