// The binary arithmetic encoder of the `cm` profile; the decoder and the scheme: decoder/binary_decoder.h.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/binary_decoder.h"

namespace oic {

class BinaryEncoder {
 public:
  // Codes one bit whose probability of being 1 is p / 4096, p in [1, 4095].
  void Encode(int bit, uint32_t p) {
    const uint32_t mid = BinaryCoderSplit(low_, high_, p);
    if (bit) {
      high_ = mid;
    } else {
      low_ = mid + 1;
    }
    while (((low_ ^ high_) & 0xFF000000u) == 0) {
      out_.push_back(static_cast<uint8_t>(high_ >> 24));
      low_ <<= 8;
      high_ = (high_ << 8) | 0xFFu;
    }
  }

  // The 4 bytes of low end the stream: the output is exactly what the decoder reads.
  std::vector<uint8_t> Finish() {
    for (int shift = 24; shift >= 0; shift -= 8) out_.push_back(static_cast<uint8_t>(low_ >> shift));
    return std::move(out_);
  }

 private:
  std::vector<uint8_t> out_;
  uint32_t low_ = 0;
  uint32_t high_ = 0xFFFFFFFFu;
};

}  // namespace oic
