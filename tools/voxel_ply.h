// A decoded stream's voxels as the tools give them: coloured as a decoder colours them
// (decoder/voxel_colours.h) and written as PLY. oicdec -o, oicdec --compare and oicenc --reconstructed all
// come here, so the PLY of oicenc --reconstructed is byte for byte oicdec's, and --compare measures the
// colours that PLY holds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codec/encoders/voxel_set.h"
#include "decoder/bvo.h"
#include "decoder/octree_image.h"
#include "decoder/status.h"
#include "tools/output_files.h"

namespace oic {

// The voxels of a cut, in their (Morton) order, with the reference image chosen for each and its RGBA.
struct VoxelColouring {
  std::vector<Voxel> voxels;
  std::vector<int32_t> chosen;
  std::vector<Rgba8> colours;
};

// ChooseVoxelImages then ColourVoxels for `cut`, image.bvo's cut at `level` (the octree itself at its depth).
// Errors: CheckVoxelImageChoice's, which the caller words with its own way out of a LimitExceeded.
StatusOr<VoxelColouring> ColourCut(const OctreeImage& image, const Bvo& cut, int level);

struct VoxelPlyOptions {
  bool ascii = false;
  bool double_precision = false;  // coordinates as double (default float)
  bool colour = true;             // from the reference images, when the stream has them
  bool image_index = false;       // property int image_index
};

// Whether the PLY carries colours (asked, and the stream has reference images), and whether writing it needs
// a ColourCut (colours or the image index).
bool VoxelPlyHasColour(const OctreeImage& image, const VoxelPlyOptions& options);
bool VoxelPlyNeedsColouring(const OctreeImage& image, const VoxelPlyOptions& options);

// The voxel centres of `cut` (image.bvo or its cut) as PLY in a staged output at `path`, which the caller
// commits: streamed from the octree a chunk at a time when no colouring is needed, else the records of
// `colouring` (ColourCut of the same cut, required then).
StatusOr<StagedOutput> WriteVoxelPly(const std::string& path, const OctreeImage& image, const Bvo& cut,
                                     const VoxelColouring* colouring, const VoxelPlyOptions& options);

}  // namespace oic
