#include "decoder/tbvo_labels.h"

#include <bit>

namespace oic {

TbvoLabels LabelTbvoNodes(const Bvo& bvo, std::span<const uint8_t> voxel_image_index) {
  const int depth = bvo.depth();
  TbvoLabels labels;
  labels.index.resize(static_cast<size_t>(depth) + 1);
  labels.uniform.resize(static_cast<size_t>(depth) + 1);
  labels.index[static_cast<size_t>(depth)].assign(voxel_image_index.begin(), voxel_image_index.end());
  labels.uniform[static_cast<size_t>(depth)].assign(voxel_image_index.size(), 1);
  std::vector<uint64_t> voxels(voxel_image_index.size(), 1), next_voxels;  // voxels below each node
  for (int level = depth - 1; level >= 0; --level) {
    const std::span<const uint8_t> bytes = bvo.LevelBytes(level);
    const std::vector<uint8_t>& child_index = labels.index[static_cast<size_t>(level) + 1];
    const std::vector<uint8_t>& child_uniform = labels.uniform[static_cast<size_t>(level) + 1];
    std::vector<uint8_t>& index = labels.index[static_cast<size_t>(level)];
    std::vector<uint8_t>& uniform = labels.uniform[static_cast<size_t>(level)];
    index.resize(bytes.size());
    uniform.resize(bytes.size());
    next_voxels.assign(bytes.size(), 0);
    size_t child = 0;
    for (size_t j = 0; j < bytes.size(); ++j) {
      const size_t first = child, end = child + static_cast<size_t>(std::popcount(bytes[j]));
      bool all_uniform_and_equal = true;
      for (size_t c = first; c < end; ++c) {
        next_voxels[j] += voxels[c];
        all_uniform_and_equal &= child_uniform[c] != 0 && child_index[c] == child_index[first];
      }
      // The children's indices weighted by their voxel counts; the smaller index wins a tie.
      uint8_t best = child_index[first];
      uint64_t best_weight = 0;
      for (size_t c = first; c < end; ++c) {
        uint64_t weight = 0;
        for (size_t d = first; d < end; ++d) {
          if (child_index[d] == child_index[c]) weight += voxels[d];
        }
        if (weight > best_weight || (weight == best_weight && child_index[c] < best)) {
          best = child_index[c];
          best_weight = weight;
        }
      }
      index[j] = best;
      uniform[j] = all_uniform_and_equal ? 1 : 0;
      child = end;
    }
    voxels.swap(next_voxels);
  }
  return labels;
}

}  // namespace oic
