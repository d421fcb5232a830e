// Four pixels of a row at once, for the renderer's pixel loops (GCC/Clang vector extensions: SSE2 on x86-64,
// NEON on Arm): a splat's rows are a few pixels wide, and in lanes a frame runs fewer instructions
// (docs/performance.md, Why the renderer's code is as it is).
#pragma once

#include <cstdint>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace oic {

constexpr int kLanes = 4;
using Lanes = float __attribute__((vector_size(16)));
using Mask = int32_t __attribute__((vector_size(16)));  // a comparison's result: -1 (true) or 0 per lane
static_assert(sizeof(Lanes) == kLanes * sizeof(float) && sizeof(Mask) == sizeof(Lanes));

inline Lanes LoadLanes(const float* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline Mask LoadLanes(const int32_t* p) {
  Mask v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void StoreLanes(float* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
inline void StoreLanes(int32_t* p, Mask v) { std::memcpy(p, &v, sizeof v); }
// Lane by lane m ? a : b.
inline Lanes Select(Mask m, Lanes a, Lanes b) {
  return reinterpret_cast<Lanes>((m & reinterpret_cast<Mask>(a)) | (~m & reinterpret_cast<Mask>(b)));
}
// Lane by lane m ? 0 : x.
inline Lanes Cleared(Lanes x, Mask m) { return reinterpret_cast<Lanes>(reinterpret_cast<Mask>(x) & ~m); }
inline Lanes AbsLanes(Lanes x) { return reinterpret_cast<Lanes>(reinterpret_cast<Mask>(x) & 0x7FFFFFFF); }
#if defined(__SSE2__)
inline bool AllLanes(Mask m) { return _mm_movemask_ps(reinterpret_cast<__m128>(m)) == 0xF; }
#else
inline bool AllLanes(Mask m) { return (m[0] & m[1] & m[2] & m[3]) != 0; }
#endif

}  // namespace oic
