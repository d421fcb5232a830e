// The binary arithmetic decoder of the `cm` profile (encoder: codec/encoders/binary_encoder.h; the scheme:
// docs/bitstream.md §3, "Profile `cm` node data").
//
// A carry-less 32-bit binary coder: the interval [low, high] starts as [0, 2^32 - 1]; a bit whose probability
// of being 1 is p / 4096 (1 <= p <= 4095) splits it at mid = low + floor((high - low) * p / 4096): 1 keeps
// [low, mid], 0 keeps [mid + 1, high]. While low and high agree in their top byte, that byte is final: both
// shift left by 8 (high takes 0xFF in) and the decoder reads one byte. Integer only, so every build is
// bit-exact.
//
// Termination: the encoder ends with the 4 bytes of low, so its output is exactly the bytes this decoder
// reads (4 at the start plus one per shift). Reads past the end return zeros and count the overrun (the hot
// loop has no error branches); Close() then reports Truncated, and bytes left unread are Corrupt. Every
// byte string decodes to some bit sequence: the code value never leaves the interval.
#pragma once

#include <cstdint>
#include <span>

#include "decoder/status.h"

namespace oic {

inline constexpr int kBinaryCoderProbabilityBits = 12;  // p is a probability of 1 in units of 2^-12
inline constexpr int kBinaryCoderPrefixBytes = 4;       // bytes the decoder reads before the first bit

// The split point of the interval [low, high] for probability p (of a 1) in [1, 4095].
inline uint32_t BinaryCoderSplit(uint32_t low, uint32_t high, uint32_t p) {
  return low + static_cast<uint32_t>((uint64_t{high - low} * p) >> kBinaryCoderProbabilityBits);
}

class BinaryDecoder {
 public:
  explicit BinaryDecoder(std::span<const uint8_t> data) : data_(data) {
    for (int i = 0; i < kBinaryCoderPrefixBytes; ++i) code_ = (code_ << 8) | NextByte();
  }

  // Decodes one bit whose probability of being 1 is p / 4096, p in [1, 4095].
  int Decode(uint32_t p) {
    const uint32_t mid = BinaryCoderSplit(low_, high_, p);
    const int bit = code_ <= mid;
    if (bit) {
      high_ = mid;
    } else {
      low_ = mid + 1;
    }
    while (((low_ ^ high_) & 0xFF000000u) == 0) {
      low_ <<= 8;
      high_ = (high_ << 8) | 0xFFu;
      code_ = (code_ << 8) | NextByte();
    }
    return bit;
  }

  // Bytes read past the end of the data (0 while the stream lasts).
  uint64_t overrun() const { return position_ > data_.size() ? position_ - data_.size() : 0; }
  // Bytes read so far, including the zeros fed past the end.
  uint64_t consumed() const { return position_; }

  // After the last bit: Ok exactly when every byte was read and none past the end.
  Status Close() const {
    if (position_ > data_.size()) {
      return Truncated("arithmetic-coded stream of ", data_.size(), " bytes ended ", position_ - data_.size(),
                       " bytes early");
    }
    if (position_ < data_.size()) {
      return Corrupt("arithmetic-coded stream: ", data_.size() - position_, " trailing bytes after the ",
                     position_, " bytes coded");
    }
    return Status::Ok();
  }

 private:
  uint32_t NextByte() {
    const uint32_t byte = position_ < data_.size() ? data_[position_] : 0u;
    ++position_;
    return byte;
  }

  std::span<const uint8_t> data_;
  uint64_t position_ = 0;
  uint32_t low_ = 0;
  uint32_t high_ = 0xFFFFFFFFu;
  uint32_t code_ = 0;
};

}  // namespace oic
