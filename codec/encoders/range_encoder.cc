#include "codec/encoders/range_encoder.h"

#include <utility>

namespace oic {

void RangeEncoder::ShiftLow() {
  // The top byte settles unless it is 0xFF without a carry: then a later carry could still ripple through it.
  if (static_cast<uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const uint8_t carry = static_cast<uint8_t>(low_ >> 32);
    if (first_byte_) {
      first_byte_ = false;  // the interval starts inside [0, 2^32), so no carry can reach this byte
    } else {
      out_.push_back(static_cast<uint8_t>(cache_ + carry));
    }
    for (; cache_size_ > 1; --cache_size_) out_.push_back(static_cast<uint8_t>(0xFF + carry));
    cache_size_ = 0;
    cache_ = static_cast<uint8_t>(low_ >> 24);
  }
  ++cache_size_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

std::vector<uint8_t> RangeEncoder::Finish() {
  // Four shifts move the 4 bytes of low_ into the pipeline, the fifth pushes the last of them out; the byte
  // it leaves in the cache is beyond what the decoder reads.
  for (int i = 0; i < 5; ++i) ShiftLow();
  return std::move(out_);
}

}  // namespace oic
