// Voxel views of a voxel set (docs/bitstream.md §5, "Voxel views"): reference images that show every voxel
// a camera owns in exactly its own colour, at every pixel it wins. A decoder finds the owners from the octree
// and the cameras alone (FindVoxelOwners, decoder/voxel_views.h), so the pixels no owned voxel wins carry
// nothing it reads: they are filled from their neighbours (push-pull), which costs PNG and JPEG the fewest
// bits, and an opaque set needs no alpha plane (the octree says where the object is).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/encoders/voxel_set.h"
#include "decoder/bvo.h"
#include "decoder/camera.h"
#include "decoder/octree_image.h"
#include "decoder/status.h"

namespace oic {

struct VoxelViewImages {
  std::vector<Camera> cameras;
  std::vector<ReferenceImage> images;  // parallel to cameras
  std::vector<int32_t> owner;          // per voxel, the camera that owns it (FindVoxelOwners), -1 if none
  uint64_t unseen = 0;                 // voxels no camera owns: the decoder fills their colour in
};

// Views of `voxels` (Morton order) with `colours` (parallel; empty: white) through `cameras`. Cameras that
// own no voxel are dropped; with `frame`, each orthographic camera is cropped to the pixels it owns (the same
// pixel grid, so the same voxels win them) and the owners are found again on the cropped cameras, exactly as
// a decoder will. The unused pixels are filled as suits `codec`. Images have alpha only when some colour is
// not opaque.
StatusOr<VoxelViewImages> PaintVoxelViews(std::span<const Voxel> voxels, std::span<const Rgba8> colours,
                                          const CubeMapping& mapping, std::vector<Camera> cameras,
                                          ImageCodec codec, bool frame = true);

// voxelImageIndex naming each voxel's owner, an unseen voxel taking its Morton predecessor's
// (FillUnseenFromNeighbours): a TBVO for views of at most kMaxTbvoImages cameras.
std::vector<uint8_t> OwnerImageIndex(const VoxelViewImages& views);

}  // namespace oic
