// Scene -> OctreeImage: the encoder's middle stage. Builds the octree from the voxels, places the reference
// cameras, renders their views (meshes and point clouds) or takes them as given (DIBR), and chooses the TBVO
// indices. EncodeOctreeImage (codec/encoders/octree_image_encoder.h) then writes the stream.
#pragma once

#include <cstdint>
#include <vector>

#include "codec/ingest/dibr_ingest.h"
#include "codec/ingest/ingest.h"
#include "codec/views/camera_rig.h"
#include "codec/views/rasterizer.h"
#include "decoder/octree_image.h"
#include "decoder/status.h"

namespace oic {

struct ViewOptions {
  RigSpec rig;                  // box6 (default), sphere:N, or a file (then `cameras` holds its cameras)
  std::vector<Camera> cameras;  // for RigSpec::Kind::kFile
  // Width and height of every rendered view of a rig (file cameras keep theirs); 0: DefaultImageSize(R).
  uint32_t image_size = 0;
  Shading shading;     // specular on or off
  bool tbvo = false;   // choose and carry voxelImageIndex
  bool images = true;  // false: geometry only, no cameras
  // Multiplies every rendered view's alpha (rounded), in (0, 1]: a semi-transparent object for the renderer's
  // transparent mode. Applies to rendered views only (BuildOctreeImage).
  double opacity = 1.0;
  // The codec the images will be coded with: voxel views fill their unused pixels to suit it.
  ImageCodec image_codec = ImageCodec::kPng;
  int quality = 90;  // the lossy codec's quality (1..100): the layered rig of AV1 voxel views follows it
};

// About one pixel per voxel across the cube: R clamped to [64, 512].
uint32_t DefaultImageSize(uint32_t resolution);

// The reference cameras of a rig around the octree's cube.
StatusOr<std::vector<Camera>> RigCameras(const Bvo& bvo, const ViewOptions& options);

// The scene's voxels as an octree plus, unless options.images is false, its reference views: meshes rendered
// with options.shading, point clouds splatted at the voxel size, alpha scaled by options.opacity
// (InvalidArgument outside (0, 1]). Consumes the scene's voxels.
StatusOr<OctreeImage> BuildOctreeImage(Scene& scene, const ViewOptions& options);

// A DIBR rig: the octree of its back-projected depth pixels, its own cameras and colour images.
StatusOr<OctreeImage> BuildOctreeImageFromDibr(const DibrRig& rig, uint32_t resolution, bool tbvo);

// voxelImageIndex for the images already in `image`: the best view of every voxel (decoder/voxel_views.h),
// then a second pass preferring the majority image of each voxel's 4^3 neighbourhood (docs/bitstream.md §6);
// a voxel no camera sees takes that neighbourhood's image (cheap to code, and the likeliest to be right).
// InvalidArgument beyond kMaxTbvoImages cameras.
StatusOr<std::vector<uint8_t>> ChooseTbvoIndices(const OctreeImage& image, uint64_t* unseen = nullptr);

}  // namespace oic
