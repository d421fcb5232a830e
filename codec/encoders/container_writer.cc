#include "codec/encoders/container_writer.h"

#include "codec/encoders/byte_writer.h"

namespace oic {
namespace {}  // namespace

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
  ByteWriter out;
  out.U32(static_cast<uint32_t>(payload.size()));
  out.U32(type);
  const std::span<const uint8_t> type_bytes = std::span<const uint8_t>(out.data()).subspan(4, 4);
  const uint32_t crc = Crc32(type_bytes, payload);
  file_.insert(file_.end(), out.data().begin(), out.data().end());
  file_.insert(file_.end(), payload.begin(), payload.end());
  ByteWriter tail;
  tail.U32(crc);
  file_.insert(file_.end(), tail.data().begin(), tail.data().end());
}

std::vector<uint8_t> ContainerWriter::Finish() {
  AddChunk(kChunkEnd, {});
  return std::move(file_);
}

}  // namespace oic
