// Tests only: what the BVO coders' tests share (codec/encoders/afx_bvo_test.cc, cm_bvo_test.cc).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/test_rng.h"

namespace oic {

inline std::vector<Voxel> RandomVoxels(uint32_t resolution, size_t count, uint32_t seed) {
  TestRng rng(seed);
  std::vector<Voxel> voxels(count);
  for (Voxel& v : voxels) v = {rng() % resolution, rng() % resolution, rng() % resolution};
  return voxels;
}

// The octree of the voxels; an invalid set fails the calling test.
inline Bvo BuildBvo(uint32_t resolution, const std::vector<Voxel>& voxels) {
  StatusOr<Bvo> bvo = Bvo::FromVoxels(resolution, voxels);
  EXPECT_TRUE(bvo.ok()) << bvo.status().ToString();
  return bvo.ok() ? std::move(bvo).value() : Bvo();
}

inline std::vector<uint8_t> NodeBytesOf(const Bvo& bvo) { return {bvo.nodes().begin(), bvo.nodes().end()}; }

inline uint64_t Fnv1a64(std::span<const uint8_t> bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (uint8_t b : bytes) {
    h ^= b;
    h *= 0x100000001b3ull;
  }
  return h;
}

// The first `length` bytes of the stream (zeros past its end) in a fresh heap allocation of exactly that
// size, so that AddressSanitizer sees a decoder that reads past it.
class ExactCopy {
 public:
  ExactCopy(const std::vector<uint8_t>& stream, size_t length)
      : bytes_(length > 0 ? new uint8_t[length]() : nullptr), length_(length) {
    if (length > 0) std::memcpy(bytes_.get(), stream.data(), std::min(length, stream.size()));
  }
  std::span<const uint8_t> span() const { return {bytes_.get(), length_}; }

 private:
  std::unique_ptr<uint8_t[]> bytes_;
  size_t length_;
};

// True when the node bytes are a valid octree of the depth with exactly node_count nodes.
inline bool IsValidOctree(const std::vector<uint8_t>& nodes, int depth, uint64_t node_count) {
  return nodes.size() == node_count && ValidateNodeBytes(1u << depth, nodes).ok();
}

}  // namespace oic
