// Little-endian byte writer, the mirror of decoder/byte_reader.h.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace oic {

class ByteWriter {
 public:
  void U8(uint8_t v) { Write(v, 1); }
  void U16(uint16_t v) { Write(v, 2); }
  void U32(uint32_t v) { Write(v, 4); }
  void U64(uint64_t v) { Write(v, 8); }
  void F32(float f) {
    uint32_t bits;
    std::memcpy(&bits, &f, sizeof f);
    U32(bits);
  }
  void F64(double d) {
    uint64_t bits;
    std::memcpy(&bits, &d, sizeof d);
    U64(bits);
  }
  void Bytes(std::span<const uint8_t> bytes) { data_.insert(data_.end(), bytes.begin(), bytes.end()); }

  size_t size() const { return data_.size(); }
  std::vector<uint8_t>& data() { return data_; }
  std::vector<uint8_t> Take() { return std::move(data_); }

 private:
  void Write(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) data_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t> data_;
};

// Adapts a ByteWriter to the field lists (VisitHeaderFields and friends in decoder/container.h).
struct FieldWriter {
  ByteWriter& out;
  void U8(const uint8_t& v) { out.U8(v); }
  void U16(const uint16_t& v) { out.U16(v); }
  void U32(const uint32_t& v) { out.U32(v); }
  void U64(const uint64_t& v) { out.U64(v); }
  void F32(const float& v) { out.F32(v); }
  void F64(const double& v) { out.F64(v); }
  void Bool(const bool& v) { out.U8(v ? 1 : 0); }
};

}  // namespace oic
