// Tests only: an 8x8 CMYK JPEG (TurboJPEG), which EncodeJpeg rightly cannot make: the decoder refuses CMYK as
// unsupported (codec/encoders/image_codec_test.cc) and ingest hands it to OpenImageIO
// (codec/ingest/image_reader_test.cc). Empty when TurboJPEG fails.
#pragma once

#include <turbojpeg.h>

#include <cstdint>
#include <vector>

namespace oic {

// Sample i of the CMYK pixels is (i * step) mod 256; step 0 gives one colour everywhere.
inline std::vector<uint8_t> TestCmykJpeg(unsigned step) {
  std::vector<uint8_t> cmyk(8 * 8 * 4);
  for (size_t i = 0; i < cmyk.size(); ++i) cmyk[i] = static_cast<uint8_t>(i * step);
  tjhandle tj = tjInitCompress();
  if (tj == nullptr) return {};
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  std::vector<uint8_t> jpeg;
  if (tjCompress2(tj, cmyk.data(), 8, 32, 8, TJPF_CMYK, &buffer, &size, TJSAMP_444, 90, 0) == 0) {
    jpeg.assign(buffer, buffer + size);
  }
  tjFree(buffer);
  tjDestroy(tj);
  return jpeg;
}

}  // namespace oic
