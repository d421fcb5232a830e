#include "decoder/voxel_colours.h"

#include <algorithm>
#include <array>
#include <cstdlib>

#include "decoder/tbvo_labels.h"
#include "decoder/voxel_views.h"

namespace oic {

namespace {

// Under voxel views: per node of the cut at `level`, the rounded mean of `voxel_rgba` over its voxels, or the
// most frequent of their owners (ties: the lowest camera). Voxels and cut nodes are both in Morton order, so
// each node's voxels are a contiguous run.
template <class Reduce>
void ForEachCutNode(const Bvo& bvo, int level, std::span<const Voxel> full, const Reduce& reduce) {
  const int shift = bvo.depth() - level;
  size_t begin = 0, node = 0;
  for (size_t i = 1; i <= full.size(); ++i) {
    const bool same = i < full.size() && (full[i].x >> shift) == (full[begin].x >> shift) &&
                      (full[i].y >> shift) == (full[begin].y >> shift) &&
                      (full[i].z >> shift) == (full[begin].z >> shift);
    if (same) continue;
    reduce(node++, begin, i);
    begin = i;
  }
}

StatusOr<std::vector<int32_t>> VoxelViewOwners(const OctreeImage& image, std::span<const Voxel> voxels,
                                               const CubeMapping& mapping) {
  if (!image.voxel_image_index.empty()) {
    return std::vector<int32_t>(image.voxel_image_index.begin(), image.voxel_image_index.end());
  }
  OIC_ASSIGN_OR_RETURN(VoxelViews owners, FindVoxelOwners(voxels, mapping, image.cameras));
  return std::move(owners.best_camera);
}

}  // namespace

Status CheckVoxelImageChoice(const OctreeImage& image, int level) {
  if (image.cameras.empty())
    return InvalidArgument("the stream has no reference images to colour voxels from");
  if (level < 0 || level > image.bvo.depth()) {
    return InvalidArgument("level ", level, " is outside the octree's levels 0..", image.bvo.depth());
  }
  // Voxel views splat every voxel of the octree into every camera, at any cut and with a TBVO too.
  const uint64_t voxels = image.voxel_views ? image.bvo.voxel_count() : image.bvo.LevelNodeCount(level);
  if ((image.voxel_views || image.voxel_image_index.empty()) &&
      voxels > kMaxViewPairs / image.cameras.size()) {
    return LimitExceeded("colouring ", voxels, " voxels from ", image.cameras.size(), " cameras ",
                         image.voxel_views ? "as voxel views" : "without a TBVO", " is over the limit of ",
                         kMaxViewPairs, " (voxel, camera) pairs");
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
  if (image.voxel_views) {
    const bool full_level = level == image.bvo.depth();
    const std::vector<Voxel> full = full_level ? std::vector<Voxel>() : image.bvo.ToVoxels();
    OIC_ASSIGN_OR_RETURN(
        std::vector<int32_t> owners,
        VoxelViewOwners(image, full_level ? voxels : std::span<const Voxel>(full), image.bvo.mapping()));
    if (full_level) return owners;
    std::vector<int32_t> chosen(voxels.size(), -1);
    std::vector<uint64_t> votes(image.cameras.size());
    ForEachCutNode(image.bvo, level, full, [&](size_t node, size_t begin, size_t end) {
      if (node >= chosen.size()) return;
      std::fill(votes.begin(), votes.end(), 0);
      for (size_t i = begin; i < end; ++i) {
        if (owners[i] >= 0 && static_cast<size_t>(owners[i]) < votes.size())
          ++votes[static_cast<size_t>(owners[i])];
      }
      const auto most = std::max_element(votes.begin(), votes.end());
      if (most != votes.end() && *most > 0) chosen[node] = static_cast<int32_t>(most - votes.begin());
    });
    return chosen;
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

std::vector<uint8_t> ColourVoxels(const OctreeImage& image, int level, std::span<const Voxel> voxels,
                                  const CubeMapping& mapping, std::span<const int32_t> chosen) {
  if (!image.voxel_views) return ColourVoxelsFromImages(voxels, mapping, image.cameras, image.images, chosen);
  if (level == image.bvo.depth()) {
    return ColourVoxelsFromOwnedPixels(voxels, mapping, image.cameras, image.images, chosen);
  }
  const std::vector<Voxel> full = image.bvo.ToVoxels();
  // ColourVoxels has no status: owners it cannot find (the system refused memory) colour nothing.
  auto found = VoxelViewOwners(image, full, image.bvo.mapping());
  const std::vector<int32_t> owners =
      found.ok() ? std::move(found).value() : std::vector<int32_t>(full.size(), -1);
  const std::vector<uint8_t> full_rgba =
      ColourVoxelsFromOwnedPixels(full, image.bvo.mapping(), image.cameras, image.images, owners);
  std::vector<uint8_t> rgba(voxels.size() * 4, 0);
  ForEachCutNode(image.bvo, level, full, [&](size_t node, size_t begin, size_t end) {
    if (node >= voxels.size()) return;
    const uint64_t n = end - begin;
    for (size_t k = 0; k < 4; ++k) {
      uint64_t sum = 0;
      for (size_t i = begin; i < end; ++i) sum += full_rgba[4 * i + k];
      rgba[4 * node + k] = static_cast<uint8_t>((sum + n / 2) / n);
    }
  });
  return rgba;
}

}  // namespace oic
