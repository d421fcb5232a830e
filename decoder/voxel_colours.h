// How a decoder colours voxels from the reference images: which image each voxel (or each node of a
// level-of-detail cut) takes its colour from, and whether the images carry colour at all. oicdec's PLY and
// the C API's oic_voxel_colours* both read these, so they agree; the colour itself is ColourVoxelsFromImages
// (decoder/voxel_views.h) with the images chosen here.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/octree_image.h"
#include "decoder/status.h"

namespace oic {

// Whether ChooseVoxelImages can choose for the cut of image.bvo at `level` (0..depth; depth is the octree
// itself), checked before the cut's voxels are expanded: InvalidArgument without reference images or for a
// level outside 0..depth; LimitExceeded when there is no TBVO and the cut's voxels times the cameras are
// more than kMaxViewPairs (the best-view search would take minutes), or for voxel views when the octree's
// voxels times the cameras are (their colours splat every voxel into every camera, at any cut).
Status CheckVoxelImageChoice(const OctreeImage& image, int level);

// The image that colours each of `voxels`: the voxels of image.bvo's cut at `level` (Bvo::CutToLevel; at
// level depth the octree itself), in their (Morton) order, under that cut's mapping; the caller expands them
// once for this and for the colours. With a TBVO, its voxelImageIndex, and at a cut each node's own label
// (LabelTbvoNodes); without one, the best view (FindBestViews), unseen voxels taking a neighbour's
// (FillUnseenFromNeighbours; -1 only when no camera sees any voxel). Errors: CheckVoxelImageChoice's, and
// InvalidArgument when voxels is not the cut's size.
StatusOr<std::vector<int32_t>> ChooseVoxelImages(const OctreeImage& image, int level,
                                                 std::span<const Voxel> voxels, const CubeMapping& mapping);

// Whether the reference images show colour at all: not when nearly every pixel they cover (alpha > 0) has
// one colour, as the views of a mesh without colour or texture do (JPEG's ringing at silhouettes aside).
// oicdec renders such a stream lit (shaded) by default.
bool ImagesCarryColour(const OctreeImage& image);

// RGBA per voxel (4 bytes each, in the voxels' order) for `voxels`, the cut at `level` that ChooseVoxelImages
// chose `chosen` for: the colour a decoder gives each voxel (oicdec's PLY, the C API). Without voxel views,
// the pixel under the voxel's centre in its chosen image (ColourVoxelsFromImages). With them, the voxels'
// own colours (ColourVoxelsFromOwnedPixels, at the chosen images); a cut's node takes the rounded mean of
// the colours of the voxels below it.
std::vector<uint8_t> ColourVoxels(const OctreeImage& image, int level, std::span<const Voxel> voxels,
                                  const CubeMapping& mapping, std::span<const int32_t> chosen);

}  // namespace oic
