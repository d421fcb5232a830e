#include "codec/encoders/voxel_set.h"

#include "decoder/radix_sort.h"

namespace oic {

void VoxelSetBuilder::Reserve(size_t hits) { hits_.reserve(hits); }

VoxelSet VoxelSetBuilder::Finish() {
  VoxelSet set;
  set.resolution = resolution_;
  set.mapping = mapping_;

  // Stable, so equal codes keep their input order (the colour average does not depend on it anyway).
  RadixSortBy(hits_, 3 * DepthForResolution(resolution_), [](const Hit& h) { return h.code; });

  size_t distinct = hits_.empty() ? 0 : 1;
  for (size_t i = 1; i < hits_.size(); ++i) distinct += hits_[i].code != hits_[i - 1].code;
  set.codes.reserve(distinct);
  if (coloured_) set.colours.reserve(distinct);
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
