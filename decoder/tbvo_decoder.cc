#include "decoder/tbvo_decoder.h"

#include <bit>

#include "decoder/range_decoder.h"
#include "decoder/tbvo_model.h"

namespace oic {

StatusOr<std::vector<uint8_t>> DecodeTbvo(std::span<const uint8_t> stream, const Bvo& bvo,
                                          uint32_t image_count) {
  if (image_count == 0 || image_count > kMaxTbvoImages) {
    return Corrupt("TBVO: ", image_count, " reference images (a TBVO needs 1..", kMaxTbvoImages, ")");
  }
  if (bvo.empty()) {
    if (!stream.empty()) return Corrupt("TBVO: ", stream.size(), " bytes for an empty octree");
    return std::vector<uint8_t>{};
  }
  RangeDecoder decoder(stream);
  TbvoContextModel model(bvo.depth());
  const int depth = bvo.depth();
  auto decode_index = [&](TbvoIndexModel& table) -> StatusOr<uint8_t> {
    const int symbol = decoder.DecodeSymbol(table);
    table.Update(symbol);
    if (static_cast<uint32_t>(symbol) >= image_count) {
      if (decoder.failed()) return decoder.Close();
      return Corrupt("TBVO: image index ", symbol, " for a stream of ", image_count, " images");
    }
    return static_cast<uint8_t>(symbol);
  };
  auto decode_flag = [&](TbvoFlagModel& table) {
    const int bit = decoder.DecodeSymbol(table);
    table.Update(bit);
    return bit != 0;
  };

  // index[j], uniform[j] of the nodes of the current level; a voxel level has no flags (uniform).
  OIC_ASSIGN_OR_RETURN(const uint8_t root, decode_index(model.RootIndex()));
  std::vector<uint8_t> index = {root};
  std::vector<uint8_t> uniform = {
      static_cast<uint8_t>(depth == 0 ? 1 : decode_flag(model.Uniform(0, false)))};
  for (int level = 0; level < depth; ++level) {
    if (decoder.failed()) return decoder.Close();  // stop early on garbage, once per level
    const std::span<const uint8_t> bytes = bvo.LevelBytes(level);
    const bool child_is_voxel = level + 1 == depth;
    std::vector<uint8_t> next_index, next_uniform;
    next_index.reserve(static_cast<size_t>(bvo.LevelNodeCount(level + 1)));
    next_uniform.reserve(static_cast<size_t>(bvo.LevelNodeCount(level + 1)));
    for (size_t j = 0; j < bytes.size(); ++j) {
      const int children = std::popcount(bytes[j]);
      for (int c = 0; c < children; ++c) {
        if (uniform[j]) {
          next_index.push_back(index[j]);
          next_uniform.push_back(1);
          continue;
        }
        OIC_ASSIGN_OR_RETURN(const uint8_t child, decode_index(model.ChildIndex(index[j])));
        next_index.push_back(child);
        next_uniform.push_back(child_is_voxel ? 1 : decode_flag(model.Uniform(level + 1, child == index[j])));
      }
    }
    index = std::move(next_index);
    uniform = std::move(next_uniform);
  }
  OIC_RETURN_IF_ERROR(decoder.Close().WithContext("TBVO: "));
  return index;
}

}  // namespace oic
