// The range encoder of the `afx` profile; the decoder and the scheme: decoder/range_decoder.h,
// docs/afx-coding.md.
//
// low_ holds 32 bits of the interval's low end plus the carry in bit 32. Each renormalisation moves the top
// byte of low_ into a one-byte cache; a run of 0xFF bytes stays pending until a byte below 0xFF (or a carry)
// settles it, so a carry reaches every byte it must. Finish() flushes the 4 bytes of low_: the output is then
// exactly the bytes the decoder reads (4 + one per renormalisation).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "decoder/range_decoder.h"

namespace oic {

class RangeEncoder {
 public:
  RangeEncoder() = default;

  // Codes the symbol with cumulative frequency `cumulative` and frequency `frequency` > 0 out of `total`,
  // cumulative + frequency <= total <= 2^16.
  void Encode(uint32_t cumulative, uint32_t frequency, uint32_t total) {
    const uint32_t step = range_ / total;
    low_ += uint64_t{step} * cumulative;
    range_ = step * frequency;
    while (range_ < kRangeCoderTop) {
      range_ <<= 8;
      ShiftLow();
    }
  }

  // Convenience for a model with total(), CumulativeFrequency(symbol) and Frequency(symbol); the model is not
  // updated.
  template <class Model>
  void EncodeSymbol(const Model& model, int symbol) {
    Encode(model.CumulativeFrequency(symbol), model.Frequency(symbol), model.total());
  }

  // Bytes produced so far (the cached and pending bytes not yet included).
  size_t bytes_written() const { return out_.size(); }

  // Flushes the state and returns the stream; the encoder is spent afterwards.
  std::vector<uint8_t> Finish();

 private:
  void ShiftLow();

  std::vector<uint8_t> out_;
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;        // the byte below the pending 0xFF run, not yet final (a carry may still add 1)
  uint64_t cache_size_ = 1;  // the cache byte plus the pending 0xFF bytes
  bool first_byte_ = true;   // the very first cache byte is always 0 (nothing precedes it) and is not written
};

}  // namespace oic
