// 8-bit RGB/RGBA pixels -> PNG bytes in memory (libpng), for rendered frames and, later, lossless reference images.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/status.h"

namespace oic {

// pixels: height rows of width * channels bytes, row 0 at the top; channels 3 (RGB) or 4 (RGBA).
StatusOr<std::vector<uint8_t>> EncodePng(int width, int height, int channels, std::span<const uint8_t> pixels);

}  // namespace oic
