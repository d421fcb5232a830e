// Caller-settable limits on what a decoder may be asked to build. Every count read from a stream is checked
// against these (and against the bytes left) before anything sized by it is allocated.
#pragma once

#include <cstdint>

namespace oic {

inline constexpr int kMaxDepth = 16;  // octreeResolution <= 65536
inline constexpr uint32_t kMaxResolution = 1u << kMaxDepth;

struct DecodeLimits {
  uint64_t max_nodes = uint64_t{1} << 28;         // internal node bytes of one BVO
  uint64_t max_voxels = uint64_t{1} << 30;        // occupied leaf voxels of one BVO
  uint32_t max_images = 4096;                     // reference images (cameras)
  uint64_t max_image_pixels = uint64_t{1} << 26;  // pixels of one reference image
  uint64_t max_memory_bytes = uint64_t{4} << 30;  // everything a decode allocates, summed
  int max_depth = kMaxDepth;  // octree levels L = ceil(log2 octreeResolution), <= kMaxDepth
};

}  // namespace oic
