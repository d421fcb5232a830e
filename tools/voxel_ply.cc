#include "tools/voxel_ply.h"

#include <algorithm>
#include <array>
#include <span>

#include "decoder/voxel_colours.h"
#include "tools/ply_writer.h"

namespace oic {

StatusOr<VoxelColouring> ColourCut(const OctreeImage& image, const Bvo& cut, int level) {
  OIC_RETURN_IF_ERROR(CheckVoxelImageChoice(image, level));
  VoxelColouring colouring;
  colouring.voxels = cut.ToVoxels();
  OIC_ASSIGN_OR_RETURN(colouring.chosen, ChooseVoxelImages(image, level, colouring.voxels, cut.mapping()));
  const std::vector<uint8_t> rgba =
      ColourVoxels(image, level, colouring.voxels, cut.mapping(), colouring.chosen);
  colouring.colours.resize(colouring.voxels.size());
  for (size_t i = 0; i < colouring.voxels.size(); ++i)
    colouring.colours[i] = {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]};
  return colouring;
}

bool VoxelPlyHasColour(const OctreeImage& image, const VoxelPlyOptions& options) {
  return options.colour && !image.cameras.empty();
}

bool VoxelPlyNeedsColouring(const OctreeImage& image, const VoxelPlyOptions& options) {
  return VoxelPlyHasColour(image, options) || options.image_index;
}

StatusOr<StagedOutput> WriteVoxelPly(const std::string& path, const OctreeImage& image, const Bvo& cut,
                                     const VoxelColouring* colouring, const VoxelPlyOptions& options) {
  const bool colour = VoxelPlyHasColour(image, options);
  if (VoxelPlyNeedsColouring(image, options) &&
      (colouring == nullptr || colouring->voxels.size() != cut.voxel_count())) {
    return Internal("WriteVoxelPly: no colouring of the cut's ", cut.voxel_count(), " voxels");
  }
  PlyWriteOptions ply;
  ply.ascii = options.ascii;
  ply.coords = options.double_precision ? PlyCoordType::kDouble : PlyCoordType::kFloat;
  ply.comment = "voxel centres decoded by oicdec " OIC_VERSION;
  ply.write_alpha = colour && std::any_of(image.images.begin(), image.images.end(),
                                          [](const ReferenceImage& r) { return r.has_alpha; });
  const PlyVertexWriter writer(cut.voxel_count(), colour, options.image_index, ply);
  OIC_ASSIGN_OR_RETURN(StagedOutput file, StagedOutput::Create(path));
  OIC_RETURN_IF_ERROR(file.Write(std::span<const uint8_t>(
      reinterpret_cast<const uint8_t*>(writer.header().data()), writer.header().size())));

  // Records a chunk at a time, so that only the chunk's bytes are held.
  constexpr size_t kChunk = size_t{1} << 13;  // small enough that its buffers cost few page faults
  std::vector<std::array<double, 3>> centres;
  std::vector<uint8_t> bytes;
  auto write_chunk = [&](std::span<const Voxel> voxels, std::span<const Rgba8> colours,
                         std::span<const int32_t> index) -> Status {
    centres.resize(voxels.size());
    for (size_t i = 0; i < voxels.size(); ++i) centres[i] = cut.mapping().VoxelCentre(voxels[i]);
    bytes.clear();
    writer.Append(centres, colours, index, bytes);
    return file.Write(bytes);
  };
  if (!VoxelPlyNeedsColouring(image, options)) {
    Status status = Status::Ok();
    cut.ForEachVoxelChunk(kChunk, [&](std::span<const Voxel> voxels) {
      if (status.ok()) status = write_chunk(voxels, {}, {});
    });
    OIC_RETURN_IF_ERROR(status);
    return file;
  }
  const std::vector<Voxel>& voxels = colouring->voxels;
  for (size_t first = 0; first < voxels.size(); first += kChunk) {
    const size_t n = std::min(kChunk, voxels.size() - first);
    OIC_RETURN_IF_ERROR(write_chunk(
        std::span<const Voxel>(voxels).subspan(first, n),
        colour ? std::span<const Rgba8>(colouring->colours).subspan(first, n) : std::span<const Rgba8>(),
        options.image_index ? std::span<const int32_t>(colouring->chosen).subspan(first, n)
                            : std::span<const int32_t>()));
  }
  return file;
}

}  // namespace oic
