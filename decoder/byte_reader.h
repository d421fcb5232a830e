// Little-endian reader over a byte span that can never read past its end: past the end it returns zeros and
// remembers the overrun, which Close() reports. Callers check once per structure, not per read. Debug builds
// assert, when the reader goes, that an overrun was seen (overrun() or Close() asked after it): zeros read
// past the end must never pass for data, nor a truncation be reported as something else.
#pragma once

#include <cassert>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>

#include "decoder/status.h"

namespace oic {

class ByteReader {
 public:
  // base_offset: where data[0] sits in the whole file, so errors can name absolute byte offsets.
  explicit ByteReader(std::span<const uint8_t> data, uint64_t base_offset = 0)
      : data_(data), base_offset_(base_offset) {}
  ByteReader(const ByteReader&) = default;
  ByteReader& operator=(const ByteReader&) = default;
#ifndef NDEBUG
  ~ByteReader() { assert((!overrun_ || overrun_seen_) && "a ByteReader ran past its end unchecked"); }
#endif

  uint8_t U8() { return static_cast<uint8_t>(Read(1)); }
  uint16_t U16() { return static_cast<uint16_t>(Read(2)); }
  uint32_t U32() { return static_cast<uint32_t>(Read(4)); }
  uint64_t U64() { return Read(8); }
  float F32() {
    const uint32_t bits = U32();
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  double F64() {
    const uint64_t bits = U64();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  // The next n bytes, or an empty span (and an overrun) when fewer are left.
  std::span<const uint8_t> Bytes(uint64_t n) {
    if (n > remaining()) {
      overrun_ = true;
      pos_ = data_.size();
      return {};
    }
    std::span<const uint8_t> out = data_.subspan(pos_, n);
    pos_ += n;
    return out;
  }

  uint64_t position() const { return pos_; }
  uint64_t absolute_position() const { return base_offset_ + pos_; }
  uint64_t remaining() const { return data_.size() - pos_; }
  bool overrun() const {
    overrun_seen_ = overrun_;
    return overrun_;
  }
  // The caller reports another error instead, on purpose (an unknown version's header, whose length is not
  // ours to judge): no overrun check is owed.
  void SetAsideOverrun() const { overrun_seen_ = true; }

  // Truncated when any read ran past the end; Corrupt when require_end and bytes are left over.
  Status Close(const std::string& what, bool require_end) const {
    overrun_seen_ = overrun_;
    if (overrun_) {
      return Truncated(what, " ends early: ", data_.size(), " bytes at byte offset ", base_offset_,
                       " are too few");
    }
    if (require_end && pos_ != data_.size()) {
      return Corrupt(what, " has ", data_.size() - pos_, " trailing bytes at byte offset ",
                     absolute_position());
    }
    return Status::Ok();
  }

 private:
  uint64_t Read(size_t n) {
    if (n > remaining()) {
      overrun_ = true;
      pos_ = data_.size();
      return 0;
    }
    uint64_t v = 0;
    for (size_t i = 0; i < n; ++i) v |= uint64_t{data_[pos_ + i]} << (8 * i);
    pos_ += n;
    return v;
  }

  std::span<const uint8_t> data_;
  uint64_t base_offset_;
  size_t pos_ = 0;
  bool overrun_ = false;
  // The last overrun() or Close() saw the overrun (debug builds check it).
  mutable bool overrun_seen_ = false;
};

// Adapts a ByteReader to the field lists (VisitHeaderFields and friends in decoder/container.h).
struct FieldReader {
  ByteReader& in;
  void U8(uint8_t& v) { v = in.U8(); }
  void U16(uint16_t& v) { v = in.U16(); }
  void U32(uint32_t& v) { v = in.U32(); }
  void U64(uint64_t& v) { v = in.U64(); }
  void F32(float& v) { v = in.F32(); }
  void F64(double& v) { v = in.F64(); }
  // A flag stored as one byte: 0 or 1; any other value sets bad_flag, which the caller reports.
  void Bool(bool& v) {
    const uint8_t b = in.U8();
    v = b != 0;
    bad_flag |= b > 1;
  }
  bool bad_flag = false;
};

}  // namespace oic
