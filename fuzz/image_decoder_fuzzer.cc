// libFuzzer target: any byte string into the default reference-image decoder (libpng, libjpeg-turbo). The first
// byte picks the codec, the rest is the image; the pixel limit is tight, as an embedder would set it.
// Build: CC=clang CXX=clang++ cmake -B build-fuzz -DOIC_ENABLE_FUZZERS=ON && ninja -C build-fuzz image_decoder_fuzzer
// Run:   build-fuzz/fuzz/image_decoder_fuzzer -max_total_time=60 -malloc_limit_mb=256 -rss_limit_mb=1024 CORPUS
//        (seed CORPUS with small PNG and JPEG files, each behind a 0x01 (PNG) or 0x02 (JPEG) byte)
#include <cstddef>
#include <cstdint>

#include "decoder/image_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const auto codec = static_cast<oic::ImageCodec>(data[0] % 2 == 1 ? 1 : 2);
  constexpr uint64_t kMaxPixels = uint64_t{1} << 22;
  auto image = oic::DefaultImageDecoder().Decode(codec, std::span<const uint8_t>(data + 1, size - 1), kMaxPixels);
  if (image.ok()) {
    // A decoded image must be exactly what it says it is.
    const uint64_t expected = uint64_t{image->width} * image->height * image->channels;
    if (image->width == 0 || image->height == 0 || image->channels < 1 || image->channels > 4 ||
        image->pixels.size() != expected || uint64_t{image->width} * image->height > kMaxPixels) {
      __builtin_trap();
    }
  }
  return 0;
}
