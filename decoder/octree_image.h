// The decoded OctreeImage: what a bitstream carries, in memory — the geometry (BVO), the reference cameras
// (DepthImage nodes) with their images, and optionally the TBVO's voxelImageIndex. The encoder takes the same
// struct as its input.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/camera.h"
#include "decoder/container.h"
#include "decoder/image.h"
#include "decoder/image_decoder.h"

namespace oic {

struct ReferenceImage {
  RgbaImage pixels;        // the camera's width x height; alpha 255 everywhere when has_alpha is false
  bool has_alpha = false;  // the stream keeps an alpha plane (always lossless)
  ImageCodec codec = ImageCodec::kPng;  // how the colour was (or is to be) coded
  uint64_t coded_bytes = 0;             // colour + alpha streams, as decoded (0 on the encoder side)
};

struct OctreeImage {
  // The stream's header as read, its format version included. The encoder writes its own from the fields
  // below and ignores this one.
  Header header;
  Profile profile = Profile::kRaw;     // = header.profile when decoded
  Bvo bvo;                             // carries the cube mapping back to model coordinates
  std::vector<Camera> cameras;         // one per reference image
  std::vector<ReferenceImage> images;  // parallel to cameras
  // TBVO: per voxel (Morton order) the index of the image that colours it; empty when the stream has none.
  std::vector<uint8_t> voxel_image_index;
  // The images are voxel views (a VOXV chunk, docs/bitstream.md §5): each voxel is coloured by the pixels it
  // wins in the camera that owns it (decoder/voxel_views.h, FindVoxelOwners).
  bool voxel_views = false;
};

}  // namespace oic
