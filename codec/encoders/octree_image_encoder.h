// OctreeImage -> bitstream: the mirror of decoder/octree_image_decoder.h.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "codec/encoders/image_encoder.h"
#include "decoder/bvo.h"
#include "decoder/container.h"
#include "decoder/octree_image.h"
#include "decoder/status.h"

namespace oic {

struct EncodeOptions {
  Profile profile = Profile::kAfx;
  ImageCodec image_codec = ImageCodec::kJpeg;  // colour of every reference image; alpha is always PNG
  int jpeg_quality = 90;                       // 1..100, JPEG's and AV1's (Av1QuantizerForQuality)
  int av1_speed = 4;                           // libaom's cpu-used, 0..9 (codec/encoders/av1_encoder.h)
  // Huffman tables fitted to each image (EncodeJpeg); false: the standard tables, as the encoder wrote
  // before (the frozen conformance streams are made that way).
  bool jpeg_optimized_tables = true;
  // kAuto: 4:2:0 for voxel views at every quality (measured on sarah9_vox9: the same Y-PSNR for a fifth fewer
  // bits even at quality 95), else EncodeJpeg's kAuto.
  JpegChroma jpeg_chroma = JpegChroma::kAuto;
  // Before JPEG coding, fill the colour of pixels with alpha 0 (FillBackgroundColour). EncodeOctreeImage
  // clears it for voxel views: their painter has filled what is unused, and a voxel of alpha 0 keeps its
  // colour.
  bool fill_transparent = true;
  // kAuto: the flat luma table for voxel views (on sarah9_vox9 9-23 % fewer colour bits at equal Y-PSNR than
  // IJG's; on a voxelized bunny with a marble texture 2-20 % more: `oicenc --jpeg-tables`), IJG's otherwise.
  JpegQuantization jpeg_quantization = JpegQuantization::kAuto;
};

// Where the bytes of a stream went: chunk payloads plus their 12 bytes of framing each.
struct EncodeStats {
  uint64_t header_bytes = 0;  // magic, OHDR, CAMS, OEND
  uint64_t bvo_bytes = 0;
  uint64_t tbvo_bytes = 0;
  uint64_t image_bytes = 0;  // every IMAG chunk
  uint64_t alpha_bytes = 0;  // of which separate alpha planes
  uint64_t total_bytes = 0;
};

// The whole node: image.bvo, image.cameras with image.images (pixels and has_alpha; codec and coded_bytes are
// ignored: options decide), and image.voxel_image_index when not empty (a TBVO chunk). InvalidArgument when
// the parts disagree (sizes, counts, a camera that fails CheckCamera, more than 256 images with a TBVO).
StatusOr<std::vector<uint8_t>> EncodeOctreeImage(const OctreeImage& image, const EncodeOptions& options,
                                                 EncodeStats* stats = nullptr);
// Geometry only: no cameras, no images.
StatusOr<std::vector<uint8_t>> EncodeOctreeImage(const Bvo& bvo, const EncodeOptions& options);

// The chunk payloads alone, each the mirror of its decoder in decoder/octree_image_decoder.h.
std::vector<uint8_t> EncodeBvoChunk(const Bvo& bvo, Profile profile);
// The BVO chunk's payload from its two counts and the coded node bytes as given (tests write lying counts).
std::vector<uint8_t> AssembleBvoChunk(uint64_t node_count, uint64_t voxel_count,
                                      std::span<const uint8_t> coded_nodes);
std::vector<uint8_t> EncodeCamerasChunk(const std::vector<Camera>& cameras);
// The TBVO chunk: the voxel count, then the range-coded voxelImageIndex (codec/encoders/tbvo_encoder.h).
StatusOr<std::vector<uint8_t>> EncodeTbvoChunk(const Bvo& bvo, std::span<const uint8_t> voxel_image_index,
                                               uint32_t image_count);
StatusOr<std::vector<uint8_t>> EncodeImageChunk(const RgbaImage& pixels, bool has_alpha, uint32_t ordinal,
                                                const EncodeOptions& options,
                                                uint64_t* alpha_bytes = nullptr);

// Fills the colour of every pixel whose alpha is 0 from the nearest covered pixels (push-pull over a
// pyramid), leaving covered pixels as they are: a JPEG then spends no bits on a hard edge against the
// background and does not bleed background colour into the object's silhouette.
void FillBackgroundColour(RgbaImage& image);
// The same for the pixels with used[i] == 0 (one entry per pixel), whatever their alpha; their alpha too when
// fill_alpha. Voxel views fill the pixels no voxel takes its colour from (codec/views/voxel_view_painter.h).
void FillUnusedPixels(RgbaImage& image, std::span<const uint8_t> used, bool fill_alpha);

}  // namespace oic
