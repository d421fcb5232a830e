#include "codec/encoders/octree_image_encoder.h"

#include <algorithm>

#include "codec/encoders/afx_bvo_encoder.h"
#include "codec/encoders/av1_encoder.h"
#include "codec/encoders/byte_writer.h"
#include "codec/encoders/cm_bvo_encoder.h"
#include "codec/encoders/container_writer.h"
#include "codec/encoders/image_encoder.h"
#include "codec/encoders/tbvo_encoder.h"
#include "decoder/octree_image_decoder.h"
#include "decoder/tbvo_model.h"

namespace oic {
namespace {

// One channel (or three) of an RGBA image, as the image encoders take them.
std::vector<uint8_t> Channels(const RgbaImage& image, int first, int count) {
  std::vector<uint8_t> out;
  out.reserve(image.pixel_count() * static_cast<size_t>(count));
  for (size_t i = 0; i < image.pixel_count(); ++i) {
    for (int c = first; c < first + count; ++c) out.push_back(image.rgba[4 * i + static_cast<size_t>(c)]);
  }
  return out;
}

}  // namespace

std::vector<uint8_t> AssembleBvoChunk(uint64_t node_count, uint64_t voxel_count,
                                      std::span<const uint8_t> coded_nodes) {
  ByteWriter out;
  FieldWriter writer{out};
  const BvoChunkHeader h{node_count, voxel_count};
  VisitBvoChunkFields(writer, h);
  out.Bytes(coded_nodes);
  return out.Take();
}

std::vector<uint8_t> EncodeBvoChunk(const Bvo& bvo, Profile profile) {
  if (profile == Profile::kAfx) {
    return AssembleBvoChunk(bvo.node_count(), bvo.voxel_count(), EncodeAfxBvo(bvo.nodes(), bvo.depth()));
  }
  if (profile == Profile::kCm) {
    return AssembleBvoChunk(bvo.node_count(), bvo.voxel_count(), EncodeCmBvo(bvo.nodes(), bvo.depth()));
  }
  return AssembleBvoChunk(bvo.node_count(), bvo.voxel_count(), bvo.nodes());
}

std::vector<uint8_t> EncodeCamerasChunk(const std::vector<Camera>& cameras) {
  ByteWriter out;
  FieldWriter writer{out};
  const CamerasChunkHeader h{static_cast<uint32_t>(cameras.size())};
  VisitCamerasChunkFields(writer, h);
  for (const Camera& camera : cameras) {
    const CameraRecord record{camera};
    VisitCameraFields(writer, record);
  }
  return out.Take();
}

StatusOr<std::vector<uint8_t>> EncodeTbvoChunk(const Bvo& bvo, std::span<const uint8_t> voxel_image_index,
                                               uint32_t image_count) {
  ByteWriter out;
  FieldWriter writer{out};
  const TbvoChunkHeader h{bvo.voxel_count()};
  VisitTbvoChunkFields(writer, h);
  OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> stream, EncodeTbvo(bvo, voxel_image_index, image_count));
  out.Bytes(stream);
  return out.Take();
}

void FillBackgroundColour(RgbaImage& image) {
  std::vector<uint8_t> covered(image.pixel_count());
  for (size_t i = 0; i < covered.size(); ++i) covered[i] = image.rgba[4 * i + 3] > 0;
  FillUnusedPixels(image, covered, false);
}

void FillUnusedPixels(RgbaImage& image, std::span<const uint8_t> used, bool fill_alpha) {
  const size_t channels = fill_alpha ? 4 : 3;
  // Level 0 is the image; each coarser level averages the covered pixels of 2x2 blocks ("push"), then each
  // uncovered pixel takes its parent's colour on the way back down ("pull").
  struct Level {
    uint32_t w, h;
    std::vector<float> rgb;  // premultiplied by weight
    std::vector<float> weight;
  };
  std::vector<Level> levels;
  Level base{image.width, image.height, std::vector<float>(image.pixel_count() * channels),
             std::vector<float>(image.pixel_count())};
  for (size_t i = 0; i < image.pixel_count(); ++i) {
    const float w = used[i] ? 1.0f : 0.0f;
    base.weight[i] = w;
    for (size_t c = 0; c < channels; ++c) base.rgb[channels * i + c] = w * image.rgba[4 * i + c];
  }
  levels.push_back(std::move(base));
  while (levels.back().w > 1 || levels.back().h > 1) {
    const Level& fine = levels.back();
    Level coarse{(fine.w + 1) / 2, (fine.h + 1) / 2, {}, {}};
    coarse.rgb.assign(size_t{coarse.w} * coarse.h * channels, 0.0f);
    coarse.weight.assign(size_t{coarse.w} * coarse.h, 0.0f);
    for (uint32_t y = 0; y < fine.h; ++y) {
      for (uint32_t x = 0; x < fine.w; ++x) {
        const size_t f = size_t{y} * fine.w + x, c = size_t{y / 2} * coarse.w + x / 2;
        coarse.weight[c] += fine.weight[f];
        for (size_t k = 0; k < channels; ++k) coarse.rgb[channels * c + k] += fine.rgb[channels * f + k];
      }
    }
    // Normalise to weight <= 1 so a coarse colour stays a colour.
    for (size_t c = 0; c < coarse.weight.size(); ++c) {
      if (coarse.weight[c] > 1.0f) {
        for (size_t k = 0; k < channels; ++k) coarse.rgb[channels * c + k] /= coarse.weight[c];
        coarse.weight[c] = 1.0f;
      }
    }
    levels.push_back(std::move(coarse));
  }
  for (size_t l = levels.size() - 1; l-- > 0;) {
    Level& fine = levels[l];
    const Level& coarse = levels[l + 1];
    for (uint32_t y = 0; y < fine.h; ++y) {
      for (uint32_t x = 0; x < fine.w; ++x) {
        const size_t f = size_t{y} * fine.w + x, c = size_t{y / 2} * coarse.w + x / 2;
        if (fine.weight[f] >= 1.0f || coarse.weight[c] <= 0.0f) continue;
        const float missing = 1.0f - fine.weight[f];
        for (size_t k = 0; k < channels; ++k)
          fine.rgb[channels * f + k] += missing * coarse.rgb[channels * c + k] / coarse.weight[c];
        fine.weight[f] = 1.0f;
      }
    }
  }
  const Level& top = levels[0];
  for (size_t i = 0; i < image.pixel_count(); ++i) {
    if (used[i] || top.weight[i] <= 0.0f) continue;
    for (size_t c = 0; c < channels; ++c) {
      image.rgba[4 * i + c] =
          static_cast<uint8_t>(std::clamp(top.rgb[channels * i + c] / top.weight[i] + 0.5f, 0.0f, 255.0f));
    }
  }
}

StatusOr<std::vector<uint8_t>> EncodeImageChunk(const RgbaImage& pixels, bool has_alpha, uint32_t ordinal,
                                                const EncodeOptions& options, uint64_t* alpha_bytes) {
  ImageChunkHeader h;
  h.camera_index = ordinal;
  h.colour_codec = static_cast<uint8_t>(options.image_codec);
  std::vector<uint8_t> colour, alpha;
  if (options.image_codec == ImageCodec::kPng) {
    h.alpha_mode = static_cast<uint8_t>(has_alpha ? AlphaMode::kInColour : AlphaMode::kOpaque);
    OIC_ASSIGN_OR_RETURN(
        colour, EncodePng(pixels.width, pixels.height, has_alpha ? 4 : 3,
                          has_alpha ? std::span<const uint8_t>(pixels.rgba) : Channels(pixels, 0, 3)));
  } else {
    h.alpha_mode = static_cast<uint8_t>(has_alpha ? AlphaMode::kSeparatePng : AlphaMode::kOpaque);
    RgbaImage filled = pixels;
    if (has_alpha && options.fill_transparent) FillBackgroundColour(filled);
    if (options.image_codec == ImageCodec::kAv1) {
      OIC_ASSIGN_OR_RETURN(colour, EncodeAv1(pixels.width, pixels.height, Channels(filled, 0, 3),
                                             options.jpeg_quality, options.av1_speed));
    } else {
      OIC_ASSIGN_OR_RETURN(
          colour, EncodeJpeg(pixels.width, pixels.height, 3, Channels(filled, 0, 3), options.jpeg_quality,
                             options.jpeg_optimized_tables, options.jpeg_chroma, options.jpeg_quantization));
    }
    if (has_alpha) {
      OIC_ASSIGN_OR_RETURN(alpha, EncodePng(pixels.width, pixels.height, 1, Channels(pixels, 3, 1)));
    }
  }
  if (alpha_bytes != nullptr) *alpha_bytes = alpha.size();
  h.colour_bytes = static_cast<uint32_t>(colour.size());
  ByteWriter out;
  FieldWriter writer{out};
  VisitImageChunkFields(writer, h);
  out.Bytes(colour);
  out.Bytes(alpha);
  return out.Take();
}

StatusOr<std::vector<uint8_t>> EncodeOctreeImage(const OctreeImage& image, const EncodeOptions& options,
                                                 EncodeStats* stats) {
  const Bvo& bvo = image.bvo;
  Header header;
  header.octree_resolution = bvo.resolution();
  header.origin = bvo.mapping().origin;
  header.scale = bvo.mapping().scale;
  header.profile = static_cast<uint8_t>(options.profile);
  header.image_count = static_cast<uint32_t>(image.cameras.size());
  if (image.cameras.size() > DecodeLimits{}.max_images) {
    return InvalidArgument("cannot encode ", image.cameras.size(), " cameras: the default decoder limit is ",
                           DecodeLimits{}.max_images);
  }
  const Status valid = CheckHeader(header, DecodeLimits{});
  if (!valid.ok()) return InvalidArgument("cannot encode: ", valid.message());
  if (image.images.size() != image.cameras.size()) {
    return InvalidArgument("cannot encode ", image.cameras.size(), " cameras with ", image.images.size(),
                           " images");
  }
  if (options.image_codec < ImageCodec::kPng || options.image_codec > ImageCodec::kAv1) {
    return InvalidArgument("cannot encode: unknown image codec");
  }
  for (size_t i = 0; i < image.cameras.size(); ++i) {
    const Status camera = CheckCamera(image.cameras[i]);
    if (!camera.ok()) return InvalidArgument("cannot encode camera ", i, ": ", camera.message());
    const RgbaImage& pixels = image.images[i].pixels;
    if (pixels.width != image.cameras[i].width || pixels.height != image.cameras[i].height ||
        pixels.rgba.size() != pixels.pixel_count() * 4) {
      return InvalidArgument("cannot encode image ", i, ": ", pixels.width, "x", pixels.height, " for a ",
                             image.cameras[i].width, "x", image.cameras[i].height, " camera");
    }
  }

  // A stream the decoder's default limits would refuse is not worth writing.
  const Status fits = CheckDecodedMemory(bvo.node_count(), bvo.voxel_count(), image.cameras,
                                         !image.voxel_image_index.empty(), DecodeLimits{});
  if (!fits.ok())
    return InvalidArgument("cannot encode: a decoder with the default limits would refuse it: ",
                           fits.message());

  EncodeStats s;
  ContainerWriter writer(header);
  auto add = [&writer](uint32_t type, std::span<const uint8_t> payload, uint64_t* counter) -> Status {
    if (payload.size() > kMaxChunkPayload) {
      return InvalidArgument("cannot encode: the '", ChunkTypeName(type), "' chunk would be ", payload.size(),
                             " bytes, over the ", kMaxChunkPayload, "-byte chunk limit");
    }
    writer.AddChunk(type, payload);
    *counter += payload.size() + kChunkOverhead;
    return Status::Ok();
  };
  if (!image.cameras.empty()) {
    OIC_RETURN_IF_ERROR(add(kChunkCameras, EncodeCamerasChunk(image.cameras), &s.header_bytes));
  }
  if (image.voxel_views && !image.cameras.empty()) {
    ByteWriter views;
    FieldWriter writer_fields{views};
    VoxelViewsChunk v;
    VisitVoxelViewsChunkFields(writer_fields, v);
    OIC_RETURN_IF_ERROR(add(kChunkVoxelViews, views.Take(), &s.header_bytes));
  }
  OIC_RETURN_IF_ERROR(add(kChunkBvo, EncodeBvoChunk(bvo, options.profile), &s.bvo_bytes));
  if (!image.voxel_image_index.empty()) {
    if (image.cameras.size() > kMaxTbvoImages) {
      return InvalidArgument("cannot encode a TBVO for ", image.cameras.size(), " images (at most ",
                             kMaxTbvoImages, ")");
    }
    OIC_ASSIGN_OR_RETURN(
        const std::vector<uint8_t> tbvo,
        EncodeTbvoChunk(bvo, image.voxel_image_index, static_cast<uint32_t>(image.cameras.size())));
    OIC_RETURN_IF_ERROR(add(kChunkTbvo, tbvo, &s.tbvo_bytes));
  }
  EncodeOptions image_options = options;
  if (image.voxel_views) {
    if (image_options.jpeg_chroma == JpegChroma::kAuto) image_options.jpeg_chroma = JpegChroma::k420;
    image_options.fill_transparent = false;
    if (image_options.jpeg_quantization == JpegQuantization::kAuto)
      image_options.jpeg_quantization = JpegQuantization::kFlat;
  }
  for (size_t i = 0; i < image.images.size(); ++i) {
    uint64_t alpha = 0;
    auto chunk = EncodeImageChunk(image.images[i].pixels, image.images[i].has_alpha, static_cast<uint32_t>(i),
                                  image_options, &alpha);
    if (!chunk.ok()) return chunk.status().WithContext(StrCat("cannot encode image ", i, ": "));
    OIC_RETURN_IF_ERROR(add(kChunkImage, *chunk, &s.image_bytes));
    s.alpha_bytes += alpha;
  }
  std::vector<uint8_t> file = writer.Finish();
  s.total_bytes = file.size();
  s.header_bytes = s.total_bytes - s.bvo_bytes - s.tbvo_bytes - s.image_bytes;
  if (stats != nullptr) *stats = s;
  return file;
}

StatusOr<std::vector<uint8_t>> EncodeOctreeImage(const Bvo& bvo, const EncodeOptions& options) {
  OctreeImage image;
  image.bvo = bvo;
  return EncodeOctreeImage(image, options);
}

}  // namespace oic
