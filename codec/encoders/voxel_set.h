// A set of occupied voxels with one colour each: what ingest produces and the encoder consumes.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "decoder/bvo.h"

namespace oic {

using Rgba8 = std::array<uint8_t, 4>;

struct VoxelSet {
  uint32_t resolution = 1;
  CubeMapping mapping;          // voxel indices -> model coordinates
  std::vector<uint64_t> codes;  // Morton codes (decoder/morton.h), ascending, unique
  std::vector<Rgba8> colours;   // parallel to codes; empty when the input had no colour
};

// Collects voxel hits, with or without a colour each, and turns them into a VoxelSet: sorted, deduplicated,
// each voxel's colour the average of the colours that landed in it. Either all hits carry a colour or none.
class VoxelSetBuilder {
 public:
  VoxelSetBuilder(uint32_t resolution, const CubeMapping& mapping)
      : resolution_(resolution), mapping_(mapping) {}

  void Reserve(size_t hits);
  void Add(uint64_t code) { hits_.push_back({code, 0}); }
  void Add(uint64_t code, const Rgba8& colour) {
    hits_.push_back({code, uint32_t{colour[0]} | (uint32_t{colour[1]} << 8) | (uint32_t{colour[2]} << 16) |
                               (uint32_t{colour[3]} << 24)});
    coloured_ = true;
  }
  size_t hit_count() const { return hits_.size(); }

  // Consumes the hits.
  VoxelSet Finish();

 private:
  struct Hit {
    uint64_t code;
    uint32_t rgba;  // packed r | g << 8 | b << 16 | a << 24
  };
  uint32_t resolution_;
  CubeMapping mapping_;
  std::vector<Hit> hits_;
  bool coloured_ = false;
};

}  // namespace oic
