// A structure-aware libFuzzer mutator for whole .oic files: it splits the file into chunks, mutates one
// payload (or drops, duplicates or swaps chunks), and writes the chunks back with correct lengths and CRCs,
// so the mutations reach the decoder's OHDR, CAMS, IMAG, TBVO and BVO parsing instead of stopping at a CRC
// mismatch. Inputs whose framing is broken, and one mutation in eight, get libFuzzer's plain mutations, so
// framing and CRC errors are reached too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "decoder/chunks.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace oic::fuzz {

// The body of LLVMFuzzerCustomMutator for a target whose input is a whole .oic file.
inline size_t MutateChunks(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  // One mutation in eight ignores the structure, so framing and CRC errors stay covered.
  if ((seed & 7) == 0) return LLVMFuzzerMutate(data, size, max_size);
  // Read leniently: a wrong CRC is rewritten, not refused.
  auto split = SplitChunks(std::span<const uint8_t>(data, size), /*check_crc=*/false);
  if (!split.ok() || split->empty()) return LLVMFuzzerMutate(data, size, max_size);
  std::vector<Chunk>& chunks = *split;
  seed >>= 3;
  const size_t pick = seed % chunks.size();
  switch ((seed >> 8) % 10) {
    case 0:  // drop a chunk
      chunks.erase(chunks.begin() + static_cast<std::ptrdiff_t>(pick));
      break;
    case 1:  // duplicate one
      chunks.insert(chunks.begin() + static_cast<std::ptrdiff_t>((seed >> 16) % chunks.size()), chunks[pick]);
      break;
    case 2:  // swap two
      std::swap(chunks[pick], chunks[(seed >> 16) % chunks.size()]);
      break;
    default: {  // mutate a payload in place, letting it grow a little
      Chunk& chunk = chunks[pick];
      const size_t old_size = chunk.payload.size();
      chunk.payload.resize(old_size + 64);
      chunk.payload.resize(LLVMFuzzerMutate(chunk.payload.data(), old_size, chunk.payload.size()));
      break;
    }
  }
  const std::vector<uint8_t> joined = AssembleChunks(chunks);
  if (joined.size() > max_size) return LLVMFuzzerMutate(data, size, max_size);
  std::memcpy(data, joined.data(), joined.size());
  return joined.size();
}

}  // namespace oic::fuzz
