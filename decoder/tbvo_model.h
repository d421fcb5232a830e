// The context model of the TBVO stream (voxelImageIndex), shared by codec/encoders/tbvo_encoder.h and
// decoder/tbvo_decoder.h; the scheme and the reasons for its constants: docs/bitstream.md, "TBVO".
//
// Every node of the octree, voxels included, has an image index: a voxel's is the reference image that
// colours it; an internal node's is the index among its children's whose children hold the most voxels (the
// smaller index on a tie; not always the most common index of the voxels below), so a level-of-detail cut has
// an image for every node. An internal node is *uniform* when every voxel below it has its index. Breadth
// first from the root:
//   the root:                  index with the root context, then (if it is internal) its uniform flag, in
//                              Uniform(0, false), which no other flag uses;
//   each child of a node P that is not uniform:
//                              index with context = P's index, then (if internal) its uniform flag with
//                              context (level, whether its index equals P's). Flag 1 is uniform.
// Children of a uniform node are not coded: they inherit its index. So a subtree seen by one image costs one
// index and one flag, which is the octree-like "one index or subdivide" coding of the spec notes, with the
// subdivided node still naming its majority image to serve as its children's context.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/adaptive_frequency_model.h"
#include "decoder/limits.h"

namespace oic {

// Image indices are coded as 8-bit symbols: a TBVO can name up to 256 reference images.
inline constexpr uint32_t kMaxTbvoImages = 256;

using TbvoIndexModel = BasicAdaptiveFrequencyModel<256>;
using TbvoFlagModel = BasicAdaptiveFrequencyModel<2>;
// Index tables adapt like the afx node tables but faster (a smaller limit): one image dominates a region.
inline constexpr FrequencyModelParams kTbvoIndexParams = {1, 32, 1u << 13};
inline constexpr FrequencyModelParams kTbvoFlagParams = {1, 16, 1u << 10};
static_assert(kTbvoIndexParams.limit > 2 * (256 + kTbvoIndexParams.increment));
static_assert(kTbvoFlagParams.limit > 2 * (2 + kTbvoFlagParams.increment));

class TbvoContextModel {
 public:
  explicit TbvoContextModel(int depth)
      : index_(kMaxTbvoImages + 1, TbvoIndexModel(kTbvoIndexParams)),
        flag_(2 * static_cast<size_t>(depth + 1), TbvoFlagModel(kTbvoFlagParams)) {}

  TbvoIndexModel& RootIndex() { return index_[kMaxTbvoImages]; }
  TbvoIndexModel& ChildIndex(uint8_t parent_index) { return index_[parent_index]; }
  TbvoFlagModel& Uniform(int level, bool same_as_parent) {
    return flag_[2 * static_cast<size_t>(level) + (same_as_parent ? 1 : 0)];
  }

 private:
  std::vector<TbvoIndexModel> index_;  // one per parent index, and one for the root
  std::vector<TbvoFlagModel> flag_;
};

}  // namespace oic
