// Writes the .oic container: the mirror of decoder/container.h's ParseContainer.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/container.h"

namespace oic {

class ContainerWriter {
 public:
  // Starts the file with the magic and the OHDR chunk.
  explicit ContainerWriter(const Header& header);

  void AddChunk(uint32_t type, std::span<const uint8_t> payload);
  // Appends OEND and hands over the file.
  std::vector<uint8_t> Finish();

 private:
  std::vector<uint8_t> file_;
};

std::vector<uint8_t> SerializeHeader(const Header& header);

}  // namespace oic
