// Morton (Z-order) codes of 3D voxel coordinates, up to 16 bits per axis (48-bit codes).
// Bit 3k of the code is bit k of x, bit 3k+1 of y, bit 3k+2 of z, so the three bits of one octree level
// are exactly the child index of decoder/bvo.h (x in bit 0, y in bit 1, z in bit 2).
#pragma once

#include <cstdint>

namespace oic {

// Spreads the low 16 bits of v so that bit k lands at bit 3k.
constexpr uint64_t MortonSpread3(uint32_t v) {
  uint64_t x = v & 0xFFFFu;
  x = (x | (x << 16)) & 0x0000FF0000FFull;
  x = (x | (x << 8)) & 0x00F00F00F00Full;
  x = (x | (x << 4)) & 0x0C30C30C30C3ull;
  x = (x | (x << 2)) & 0x249249249249ull;
  return x;
}

// Inverse of MortonSpread3: gathers bits 0, 3, 6, ... into the low 16 bits.
constexpr uint32_t MortonCompact3(uint64_t x) {
  x &= 0x249249249249ull;
  x = (x | (x >> 2)) & 0x0C30C30C30C3ull;
  x = (x | (x >> 4)) & 0x00F00F00F00Full;
  x = (x | (x >> 8)) & 0x0000FF0000FFull;
  x = (x | (x >> 16)) & 0x00000000FFFFull;
  return static_cast<uint32_t>(x);
}

constexpr uint64_t MortonEncode(uint32_t x, uint32_t y, uint32_t z) {
  return MortonSpread3(x) | (MortonSpread3(y) << 1) | (MortonSpread3(z) << 2);
}

constexpr void MortonDecode(uint64_t code, uint32_t& x, uint32_t& y, uint32_t& z) {
  x = MortonCompact3(code);
  y = MortonCompact3(code >> 1);
  z = MortonCompact3(code >> 2);
}

}  // namespace oic
