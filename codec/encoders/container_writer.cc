#include "codec/encoders/container_writer.h"

#include "codec/encoders/byte_writer.h"

namespace oic {

std::vector<uint8_t> SerializeHeader(const Header& header) {
  ByteWriter out;
  FieldWriter writer{out};
  VisitHeaderFields(writer, header);
  return out.Take();
}

ContainerWriter::ContainerWriter(const Header& header) : file_(kMagic.begin(), kMagic.end()) {
  AddChunk(kChunkHeader, SerializeHeader(header));
}

void ContainerWriter::AddChunk(uint32_t type, std::span<const uint8_t> payload) {
  AppendChunk(file_, type, payload);
}

std::vector<uint8_t> ContainerWriter::Finish() {
  AddChunk(kChunkEnd, {});
  return std::move(file_);
}

}  // namespace oic
