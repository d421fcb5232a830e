// Tests only: a CMYK JPEG (TurboJPEG, Adobe marker), which EncodeJpeg rightly cannot make: the decoder
// refuses CMYK as corrupt (codec/encoders/image_codec_test.cc, the conformance stream jpeg_cmyk) and ingest
// hands it to OpenImageIO (codec/ingest/image_reader_test.cc). Empty when TurboJPEG fails.
#pragma once

#include <turbojpeg.h>

#include <cstdint>
#include <vector>

namespace oic {

// Sample i of the CMYK pixels is (i * step) mod 256; step 0 gives one colour everywhere.
inline std::vector<uint8_t> TestCmykJpeg(unsigned step, uint32_t width = 8, uint32_t height = 8) {
  std::vector<uint8_t> cmyk(size_t{width} * height * 4);
  for (size_t i = 0; i < cmyk.size(); ++i) cmyk[i] = static_cast<uint8_t>(i * step);
  tjhandle tj = tjInitCompress();
  if (tj == nullptr) return {};
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  std::vector<uint8_t> jpeg;
  if (tjCompress2(tj, cmyk.data(), static_cast<int>(width), static_cast<int>(4 * width),
                  static_cast<int>(height), TJPF_CMYK, &buffer, &size, TJSAMP_444, 90, 0) == 0) {
    jpeg.assign(buffer, buffer + size);
  }
  tjFree(buffer);
  tjDestroy(tj);
  return jpeg;
}

}  // namespace oic
