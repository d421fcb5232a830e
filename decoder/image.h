// An 8-bit RGBA picture: a decoded reference image, or a rendered view. Row 0 is the top row.
#pragma once

#include <cstdint>
#include <vector>

namespace oic {

struct RgbaImage {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4 bytes: r, g, b, a per pixel, rows top to bottom

  RgbaImage() = default;
  RgbaImage(uint32_t w, uint32_t h) : width(w), height(h), rgba(size_t{w} * h * 4, 0) {}

  size_t pixel_count() const { return size_t{width} * height; }
  uint8_t* at(uint32_t x, uint32_t y) { return &rgba[(size_t{y} * width + x) * 4]; }
  const uint8_t* at(uint32_t x, uint32_t y) const { return &rgba[(size_t{y} * width + x) * 4]; }
  // True when some pixel's alpha is below 255.
  bool HasTransparency() const {
    for (size_t i = 3; i < rgba.size(); i += 4) {
      if (rgba[i] != 255) return true;
    }
    return false;
  }

  friend bool operator==(const RgbaImage&, const RgbaImage&) = default;
};

}  // namespace oic
