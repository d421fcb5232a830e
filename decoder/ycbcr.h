// Y'CbCr planes to RGB, exactly as docs/bitstream.md §5 ("AV1") defines it: integer arithmetic only, so every
// decoder of an AV1 reference image gives the same bytes whatever library decoded the planes. The encoder's
// half (RGB to 4:2:0 planes) is codec/encoders/av1_encoder.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace oic {

enum class YcbcrMatrix : uint8_t {
  kIdentity,  // G = Y, B = Cb, R = Cr (4:4:4 only)
  kBt709,
  kBt601,
};

// Chroma planes are (width + shift_x) >> shift_x by (height + shift_y) >> shift_y samples; 4:2:0 is shift 1,
// 1, 4:2:2 is 1, 0, 4:4:4 is 0, 0. monochrome: no chroma planes (Cb = Cr = 128).
struct YcbcrPlanes {
  uint32_t width = 0, height = 0;
  int shift_x = 0, shift_y = 0;
  bool monochrome = false;
  bool full_range = true;  // else studio range: Y 16..235, Cb and Cr 16..240
  YcbcrMatrix matrix = YcbcrMatrix::kBt709;
  const uint8_t* plane[3] = {nullptr, nullptr, nullptr};
  ptrdiff_t stride[3] = {0, 0, 0};
};

// Writes width * height RGB triples to `rgb` (3 * width * height bytes). Subsampled chroma is brought to full
// resolution by the triangle filter (each chroma sample centred on the luma samples it covers: weights 3/4
// and 1/4 per subsampled direction, edges repeated), then each pixel is converted with 16-bit fixed-point
// coefficients.
void YcbcrToRgb(const YcbcrPlanes& planes, std::span<uint8_t> rgb);

}  // namespace oic
