// The range decoder of the `afx` profile (encoder: codec/encoders/range_encoder.h; docs/afx-coding.md).
//
// A 32-bit range coder with byte-wise output and carry propagation (Schindler's scheme as used by LZMA):
// range in (2^24, 2^32], renormalised a byte at a time whenever it falls below 2^24; a symbol with cumulative
// frequency c and frequency f out of a total T <= 2^16 narrows the range to f * floor(range / T) at offset
// c * floor(range / T). Integer only, so every build is bit-exact.
//
// Termination: the encoder's output is exactly the bytes this decoder reads, 4 at the start plus 1 per
// renormalisation, so the decoder knows where the stream ends. Reads past the end return zeros and count the
// overrun (the hot loop has no error branches); Close() then reports Truncated. Bytes left unread are
// "trailing bytes" (Corrupt). A valid stream also never yields a target at or above the total; such a target
// (only garbage produces one) is clamped and remembered, and Close() reports it as Corrupt. Debug builds
// assert, when the decoder goes, that such a failure was seen (failed(), overrun() or Close() asked after
// it).
#pragma once

#include <cassert>
#include <cstdint>
#include <span>

#include "decoder/status.h"

namespace oic {

inline constexpr uint32_t kRangeCoderTop = 1u << 24;       // renormalise when the range falls below this
inline constexpr uint32_t kRangeCoderMaxTotal = 1u << 16;  // frequency totals must not exceed this
inline constexpr int kRangeCoderPrefixBytes = 4;           // bytes the decoder reads before the first symbol

class RangeDecoder {
 public:
  explicit RangeDecoder(std::span<const uint8_t> data) : data_(data) {
    for (int i = 0; i < kRangeCoderPrefixBytes; ++i) code_ = (code_ << 8) | NextByte();
  }
  RangeDecoder(const RangeDecoder&) = default;
  RangeDecoder& operator=(const RangeDecoder&) = default;
#ifndef NDEBUG
  ~RangeDecoder() { assert((!Failed() || failure_seen_) && "a RangeDecoder failed unchecked"); }
#endif

  // First half of decoding a symbol: the cumulative frequency target in [0, total), 0 < total <= 2^16.
  uint32_t DecodeTarget(uint32_t total) {
    step_ = range_ / total;
    uint32_t target = code_ / step_;
    if (target >= total) {
      out_of_interval_ = true;
      target = total - 1;
    }
    return target;
  }

  // Second half: removes the symbol found for the target (cumulative frequency, frequency) from the state.
  void Consume(uint32_t cumulative, uint32_t frequency) {
    code_ -= step_ * cumulative;
    range_ = step_ * frequency;
    while (range_ < kRangeCoderTop) {
      code_ = (code_ << 8) | NextByte();
      range_ <<= 8;
    }
  }

  // Convenience for a model with total(), FindSymbol(target, &cumulative) and Frequency(symbol); the model is
  // not updated.
  template <class Model>
  int DecodeSymbol(const Model& model) {
    uint32_t cumulative = 0;
    const int symbol = model.FindSymbol(DecodeTarget(model.total()), &cumulative);
    Consume(cumulative, model.Frequency(symbol));
    return symbol;
  }

  // Bytes read so far, including the zeros fed past the end.
  uint64_t consumed() const { return position_; }
  // Bytes read past the end of the data (0 for every prefix of a decode of a complete stream).
  uint64_t overrun() const {
    failure_seen_ = Failed();
    return position_ > data_.size() ? position_ - data_.size() : 0;
  }
  // Whether garbage has been seen: a read past the end or a target outside the interval.
  bool failed() const { return failure_seen_ = Failed(); }

  // After the last symbol: Ok exactly when every byte was read and none past the end.
  Status Close() const;

 private:
  bool Failed() const { return out_of_interval_ || position_ > data_.size(); }
  uint32_t NextByte() {
    const uint32_t byte = position_ < data_.size() ? data_[position_] : 0u;
    ++position_;
    return byte;
  }

  std::span<const uint8_t> data_;
  uint64_t position_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint32_t code_ = 0;  // the stream's value minus the low end of the interval, in the 32-bit window
  uint32_t step_ = 1;  // range / total of the symbol being decoded
  bool out_of_interval_ = false;
  // The last failed(), overrun() or Close() saw the failure (debug builds check it).
  mutable bool failure_seen_ = false;
};

}  // namespace oic
