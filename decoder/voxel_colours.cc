#include "decoder/voxel_colours.h"

#include <array>
#include <cstdlib>

#include "decoder/tbvo_labels.h"
#include "decoder/voxel_views.h"

namespace oic {

Status CheckVoxelImageChoice(const OctreeImage& image, int level) {
  if (image.cameras.empty())
    return InvalidArgument("the stream has no reference images to colour voxels from");
  if (level < 0 || level > image.bvo.depth()) {
    return InvalidArgument("level ", level, " is outside the octree's levels 0..", image.bvo.depth());
  }
  const uint64_t voxels = image.bvo.LevelNodeCount(level);
  if (image.voxel_image_index.empty() && voxels > kMaxViewPairs / image.cameras.size()) {
    return LimitExceeded("colouring ", voxels, " voxels from ", image.cameras.size(),
                         " cameras without a TBVO is over the limit of ", kMaxViewPairs,
                         " (voxel, camera) pairs");
  }
  return Status::Ok();
}

StatusOr<std::vector<int32_t>> ChooseVoxelImages(const OctreeImage& image, int level,
                                                 std::span<const Voxel> voxels, const CubeMapping& mapping) {
  OIC_RETURN_IF_ERROR(CheckVoxelImageChoice(image, level));
  if (voxels.size() != image.bvo.LevelNodeCount(level)) {
    return InvalidArgument(voxels.size(), " voxels for a cut of ", image.bvo.LevelNodeCount(level),
                           " at level ", level);
  }
  if (!image.voxel_image_index.empty()) {
    if (level == image.bvo.depth()) {
      return std::vector<int32_t>(image.voxel_image_index.begin(), image.voxel_image_index.end());
    }
    const TbvoLabels labels = LabelTbvoNodes(image.bvo, image.voxel_image_index);
    const std::vector<uint8_t>& cut = labels.index[static_cast<size_t>(level)];
    return std::vector<int32_t>(cut.begin(), cut.end());
  }
  OIC_ASSIGN_OR_RETURN(VoxelViews views, FindBestViews(voxels, mapping, image.cameras, image.images));
  std::vector<int32_t> best = std::move(views.best_camera);
  FillUnseenFromNeighbours(best);
  return best;
}

bool ImagesCarryColour(const OctreeImage& image) {
  std::array<std::array<uint64_t, 256>, 3> histogram{};
  uint64_t covered = 0;
  for (const ReferenceImage& r : image.images) {
    const std::vector<uint8_t>& p = r.pixels.rgba;
    for (size_t i = 0; i + 3 < p.size(); i += 4) {
      if (p[i + 3] == 0) continue;
      ++covered;
      for (int k = 0; k < 3; ++k) ++histogram[k][p[i + k]];
    }
  }
  if (covered == 0) return false;
  std::array<int, 3> median{};
  for (int k = 0; k < 3; ++k) {
    uint64_t seen = 0;
    while (seen + histogram[k][median[k]] <= covered / 2) seen += histogram[k][median[k]++];
  }
  constexpr int kTolerance = 12;
  uint64_t other = 0;
  for (const ReferenceImage& r : image.images) {
    const std::vector<uint8_t>& p = r.pixels.rgba;
    for (size_t i = 0; i + 3 < p.size(); i += 4) {
      if (p[i + 3] == 0) continue;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(p[i + k] - median[k]) > kTolerance) {
          ++other;
          break;
        }
      }
    }
  }
  return other * 100 > covered;  // more than 1 % of another colour
}

std::vector<uint8_t> ColourVoxels(const OctreeImage& image, std::span<const Voxel> voxels,
                                  const CubeMapping& mapping, std::span<const int32_t> chosen) {
  return ColourVoxelsFromImages(voxels, mapping, image.cameras, image.images, chosen);
}

}  // namespace oic
