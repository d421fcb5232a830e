#include "codec/voxel_set.h"

#include <algorithm>

namespace oic {

void VoxelSetBuilder::Reserve(size_t hits) { hits_.reserve(hits); }

VoxelSet VoxelSetBuilder::Finish() {
  VoxelSet set;
  set.resolution = resolution_;
  set.mapping = mapping_;

  // LSD radix sort of the hits by code (stable, so the colour average is order-independent anyway).
  const int bits = 3 * DepthForResolution(resolution_);
  constexpr int kDigitBits = 11;
  constexpr size_t kBuckets = size_t{1} << kDigitBits;
  std::vector<Hit> scratch(hits_.size());
  std::vector<size_t> histogram(kBuckets);
  for (int shift = 0; shift < bits && hits_.size() > 1; shift += kDigitBits) {
    std::fill(histogram.begin(), histogram.end(), 0);
    for (const Hit& h : hits_) ++histogram[(h.code >> shift) & (kBuckets - 1)];
    if (std::find(histogram.begin(), histogram.end(), hits_.size()) != histogram.end()) continue;
    size_t sum = 0;
    for (size_t& h : histogram) {
      const size_t count = h;
      h = sum;
      sum += count;
    }
    for (const Hit& h : hits_) scratch[histogram[(h.code >> shift) & (kBuckets - 1)]++] = h;
    hits_.swap(scratch);
  }
  scratch = {};

  for (size_t i = 0; i < hits_.size();) {
    const uint64_t code = hits_[i].code;
    uint64_t sum[4] = {0, 0, 0, 0};
    size_t n = 0;
    for (; i < hits_.size() && hits_[i].code == code; ++i, ++n) {
      for (int c = 0; c < 4; ++c) sum[c] += (hits_[i].rgba >> (8 * c)) & 0xFF;
    }
    set.codes.push_back(code);
    if (coloured_) {
      Rgba8 colour;
      for (int c = 0; c < 4; ++c) colour[c] = static_cast<uint8_t>((sum[c] + n / 2) / n);  // rounded mean
      set.colours.push_back(colour);
    }
  }
  hits_ = {};
  return set;
}

}  // namespace oic
