// link_probe: a program that links oic::encoders (and through it oic::decoder) and nothing else, so that
// ctest tools_dependencies can read from its DT_NEEDED entries what those libraries bring to every program
// that uses them (cmake/check_dependencies.cmake).
#include <cstdio>

#include "codec/encoders/image_encoder.h"
#include "decoder/image_decoder.h"

int main() {
  const uint8_t pixel[1] = {128};
  const auto png = oic::EncodePng(1, 1, 1, pixel);
  const auto image = oic::DefaultImageDecoder().Decode(oic::ImageCodec::kPng, png.value(), 1);
  std::printf("%s\n", image.ok() ? "ok" : image.status().ToString().c_str());
  return image.ok() ? 0 : 1;
}
