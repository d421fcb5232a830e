// Tests only: a tiny deterministic generator with 32-bit results (std::mt19937's result_type is wider,
// which -Wconversion flags at every use), the same sequence on every platform and build.
#pragma once

#include <cstdint>

namespace oic {

// xorshift64.
struct TestRng {
  explicit TestRng(uint64_t seed) : state(seed * 0x9E3779B97F4A7C15ull + 1) {}
  uint32_t operator()() {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<uint32_t>(state >> 32);
  }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * ((*this)() * (1.0 / 4294967296.0)); }
  uint64_t state;
};

}  // namespace oic
