#include "codec/encoders/tbvo_encoder.h"

#include <array>
#include <bit>

#include "codec/encoders/range_encoder.h"
#include "decoder/tbvo_labels.h"
#include "decoder/tbvo_model.h"

namespace oic {

StatusOr<std::vector<uint8_t>> EncodeTbvo(const Bvo& bvo, std::span<const uint8_t> voxel_image_index,
                                          uint32_t image_count) {
  if (image_count == 0 || image_count > kMaxTbvoImages) {
    return InvalidArgument("TBVO: ", image_count, " reference images (a TBVO needs 1..", kMaxTbvoImages, ")");
  }
  if (voxel_image_index.size() != bvo.voxel_count()) {
    return InvalidArgument("TBVO: ", voxel_image_index.size(), " indices for ", bvo.voxel_count(), " voxels");
  }
  for (size_t i = 0; i < voxel_image_index.size(); ++i) {
    if (voxel_image_index[i] >= image_count) {
      return InvalidArgument("TBVO: voxel ", i, " names image ", int{voxel_image_index[i]}, " of ",
                             image_count);
    }
  }
  if (bvo.empty()) return std::vector<uint8_t>{};

  const TbvoLabels labels = LabelTbvoNodes(bvo, voxel_image_index);
  const int depth = bvo.depth();
  RangeEncoder encoder;
  TbvoContextModel model(depth);
  auto code_index = [&](TbvoIndexModel& table, uint8_t symbol) {
    encoder.EncodeSymbol(table, symbol);
    table.Update(symbol);
  };
  auto code_flag = [&](TbvoFlagModel& table, bool bit) {
    encoder.EncodeSymbol(table, bit ? 1 : 0);
    table.Update(bit ? 1 : 0);
  };
  code_index(model.RootIndex(), labels.index[0][0]);
  if (depth > 0) code_flag(model.Uniform(0, false), labels.uniform[0][0] != 0);
  for (int level = 0; level < depth; ++level) {
    const std::span<const uint8_t> bytes = bvo.LevelBytes(level);
    const std::vector<uint8_t>& index = labels.index[static_cast<size_t>(level)];
    const std::vector<uint8_t>& uniform = labels.uniform[static_cast<size_t>(level)];
    const std::vector<uint8_t>& child_index = labels.index[static_cast<size_t>(level) + 1];
    const std::vector<uint8_t>& child_uniform = labels.uniform[static_cast<size_t>(level) + 1];
    const bool child_is_voxel = level + 1 == depth;
    size_t child = 0;
    for (size_t j = 0; j < bytes.size(); ++j) {
      const size_t end = child + static_cast<size_t>(std::popcount(bytes[j]));
      if (!uniform[j]) {
        for (size_t c = child; c < end; ++c) {
          code_index(model.ChildIndex(index[j]), child_index[c]);
          if (!child_is_voxel)
            code_flag(model.Uniform(level + 1, child_index[c] == index[j]), child_uniform[c] != 0);
        }
      }
      child = end;
    }
  }
  return encoder.Finish();
}

}  // namespace oic
