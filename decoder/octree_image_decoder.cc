#include "decoder/octree_image_decoder.h"

#include <algorithm>

#include "decoder/afx_bvo_decoder.h"
#include "decoder/byte_reader.h"
#include "decoder/cm_bvo_decoder.h"
#include "decoder/tbvo_decoder.h"
#include "decoder/tbvo_model.h"

namespace oic {
namespace {

// A decoded colour or alpha stream of the expected size, or the error naming which.
StatusOr<DecodedImage> DecodeStream(const ImageDecoder& decoder, ImageCodec codec,
                                    std::span<const uint8_t> bytes, const Camera& camera,
                                    const DecodeLimits& limits, const char* what) {
  // The stream must be its camera's size: no image decoder may allocate for more pixels than that, whatever
  // the image's own header claims (the memory budget counted the camera's size).
  const uint64_t expected = uint64_t{camera.width} * camera.height;
  auto decoded = decoder.Decode(codec, bytes, std::min(limits.max_image_pixels, expected));
  if (!decoded.ok()) {
    if (decoded.status().code() == StatusCode::kLimitExceeded && expected < limits.max_image_pixels) {
      return Corrupt(what, ": larger than its camera's ", camera.width, "x", camera.height, " (",
                     decoded.status().message(), ")");
    }
    return decoded.status().WithContext(StrCat(what, ": "));
  }
  if (decoded->channels < 1 || decoded->channels > 4) {
    return Corrupt(what, ": the image decoder returned ", int{decoded->channels}, " channels");
  }
  if (decoded->width != camera.width || decoded->height != camera.height) {
    return Corrupt(what, " is ", decoded->width, "x", decoded->height, ", its camera ", camera.width, "x",
                   camera.height);
  }
  if (decoded->pixels.size() != size_t{decoded->width} * decoded->height * decoded->channels) {
    return Corrupt(what, ": the image decoder returned ", decoded->pixels.size(), " bytes for ",
                   decoded->width, "x", decoded->height, "x", int{decoded->channels});
  }
  return decoded;
}

// Widens 1-4 channel pixels to RGBA (grey to r = g = b; a missing alpha is 255).
RgbaImage ToRgba(const DecodedImage& d) {
  RgbaImage out(d.width, d.height);
  const size_t n = out.pixel_count();
  const uint8_t* in = d.pixels.data();
  for (size_t i = 0; i < n; ++i) {
    uint8_t* o = &out.rgba[4 * i];
    switch (d.channels) {
      case 1:
        o[0] = o[1] = o[2] = in[i];
        o[3] = 255;
        break;
      case 2:
        o[0] = o[1] = o[2] = in[2 * i];
        o[3] = in[2 * i + 1];
        break;
      case 3:
        o[0] = in[3 * i];
        o[1] = in[3 * i + 1];
        o[2] = in[3 * i + 2];
        o[3] = 255;
        break;
      default:
        o[0] = in[4 * i];
        o[1] = in[4 * i + 1];
        o[2] = in[4 * i + 2];
        o[3] = in[4 * i + 3];
        break;
    }
  }
  return out;
}

}  // namespace

Status CheckDecodedMemory(uint64_t node_count, uint64_t voxel_count, std::span<const Camera> cameras,
                          bool tbvo, const DecodeLimits& limits) {
  uint64_t budget = limits.max_memory_bytes;
  // bytes = count * per_unit, taken from the budget by division so that nothing can wrap.
  auto take = [&budget](uint64_t count, uint64_t per_unit) {
    if (count > budget / per_unit) return false;
    budget -= count * per_unit;
    return true;
  };
  bool fits = take(node_count, 1) && take(voxel_count, 16);
  uint64_t largest = 0;
  for (const Camera& c : cameras) {
    const uint64_t pixels = uint64_t{c.width} * c.height;  // < 2^64: both are u32
    fits = fits && take(pixels, 4);
    // In flight: the codec's own buffers (libjpeg's progressive coefficients, ~6 bytes a pixel; the decoded
    // samples) and libpng's row pointers, 8 bytes a row.
    largest = std::max(largest, fits && pixels <= (UINT64_MAX - 8 * uint64_t{c.height}) / 8
                                    ? 8 * pixels + 8 * uint64_t{c.height}
                                    : UINT64_MAX);
  }
  fits = fits && take(largest, 1) && (!tbvo || take(voxel_count, 3));
  if (!fits) {
    return LimitExceeded("the octree (", node_count, " nodes, ", voxel_count, " voxels) and ", cameras.size(),
                         tbvo ? " images with a TBVO" : " images", " exceed the memory limit of ",
                         limits.max_memory_bytes, " bytes");
  }
  return Status::Ok();
}

StatusOr<std::vector<Camera>> DecodeCamerasChunk(std::span<const uint8_t> payload, uint32_t image_count,
                                                 const DecodeLimits& limits, uint64_t payload_offset) {
  ByteReader in(payload, payload_offset);
  FieldReader count_reader{in};
  CamerasChunkHeader h;
  VisitCamerasChunkFields(count_reader, h);
  if (in.overrun()) return Truncated("CAMS chunk at byte offset ", payload_offset, " has no camera count");
  const uint32_t count = h.count;
  if (count != image_count) {
    return Corrupt("CAMS chunk at byte offset ", payload_offset, ": ", count, " cameras, the header says ",
                   image_count);
  }
  const uint64_t expected = kCamerasChunkHeaderSize + kCameraRecordSize * count;
  if (payload.size() < expected) {
    return Truncated("CAMS chunk at byte offset ", payload_offset, ": ", payload.size(), " bytes for ", count,
                     " cameras of ", kCameraRecordSize, " bytes");
  }
  if (payload.size() > expected) {
    return Corrupt("CAMS chunk at byte offset ", payload_offset, ": ", payload.size(), " bytes for ", count,
                   " cameras of ", kCameraRecordSize, " bytes");
  }
  std::vector<Camera> cameras;
  cameras.reserve(count);
  for (uint32_t i = 0; i < count; ++i) {
    CameraRecord record;
    FieldReader reader{in};
    VisitCameraFields(reader, record);
    const uint64_t at = payload_offset + kCamerasChunkHeaderSize + kCameraRecordSize * i;
    // The record's own bytes first: the value checks read `orthographic`, so it must be 0 or 1.
    if (reader.bad_flag || record.reserved8 != 0 || record.reserved16 != 0) {
      return Corrupt("CAMS chunk: camera ", i, " at byte offset ", at,
                     ": orthographic is not 0 or 1, or reserved bytes are not 0");
    }
    const Status valid = CheckCamera(record.camera, limits);
    if (!valid.ok()) return valid.WithContext(StrCat("CAMS chunk: camera ", i, " at byte offset ", at, ": "));
    cameras.push_back(record.camera);
  }
  return cameras;
}

StatusOr<ReferenceImage> DecodeImageChunk(std::span<const uint8_t> payload, uint32_t ordinal,
                                          const Camera& camera, const ImageDecoder& image_decoder,
                                          const DecodeLimits& limits, uint64_t payload_offset) {
  const std::string where = StrCat("IMAG chunk ", ordinal, " at byte offset ", payload_offset);
  ByteReader in(payload, payload_offset);
  ImageChunkHeader h;
  FieldReader reader{in};
  VisitImageChunkFields(reader, h);
  OIC_RETURN_IF_ERROR(in.Close(where, false));
  if (h.camera_index != ordinal)
    return Corrupt(where, ": camera index ", h.camera_index, ", expected ", ordinal);
  if (h.colour_codec < static_cast<uint8_t>(ImageCodec::kPng) ||
      h.colour_codec > static_cast<uint8_t>(ImageCodec::kAv1)) {
    return Unsupported(where, ": unknown image codec ", int{h.colour_codec});
  }
  if (h.alpha_mode > static_cast<uint8_t>(AlphaMode::kSeparatePng)) {
    return Unsupported(where, ": unknown alpha mode ", int{h.alpha_mode});
  }
  // Like an unknown codec or alpha mode: bits a later version may give a meaning that changes the image.
  if (h.reserved != 0) return Unsupported(where, ": reserved field ", h.reserved, ", not 0");
  const ImageCodec codec = static_cast<ImageCodec>(h.colour_codec);
  const AlphaMode alpha = static_cast<AlphaMode>(h.alpha_mode);
  if (alpha == AlphaMode::kInColour && codec != ImageCodec::kPng) {
    return Corrupt(where, ": alpha inside ", codec == ImageCodec::kAv1 ? "an " : "a ", ImageCodecName(codec),
                   " colour stream");
  }
  if (h.colour_bytes > in.remaining()) {
    return Truncated(where, ": colour stream of ", h.colour_bytes, " bytes, ", in.remaining(), " are left");
  }
  const std::span<const uint8_t> colour_bytes = in.Bytes(h.colour_bytes);
  const std::span<const uint8_t> alpha_bytes = in.Bytes(in.remaining());
  if (alpha != AlphaMode::kSeparatePng && !alpha_bytes.empty()) {
    return Corrupt(where, ": ", alpha_bytes.size(), " bytes after the colour stream");
  }
  OIC_ASSIGN_OR_RETURN(const DecodedImage colour, DecodeStream(image_decoder, codec, colour_bytes, camera,
                                                               limits, StrCat(where, ": colour").c_str()));
  const bool colour_has_alpha = colour.channels == 2 || colour.channels == 4;
  if (colour_has_alpha != (alpha == AlphaMode::kInColour)) {
    return Corrupt(where, ": the colour stream has ", int{colour.channels}, " channels, alpha mode ",
                   int{h.alpha_mode});
  }
  ReferenceImage image;
  image.codec = codec;
  image.has_alpha = alpha != AlphaMode::kOpaque;
  image.coded_bytes = payload.size() - kImageChunkHeaderSize;
  image.pixels = ToRgba(colour);
  if (alpha == AlphaMode::kSeparatePng) {
    OIC_ASSIGN_OR_RETURN(const DecodedImage plane,
                         DecodeStream(image_decoder, ImageCodec::kPng, alpha_bytes, camera, limits,
                                      StrCat(where, ": alpha plane").c_str()));
    if (plane.channels != 1)
      return Corrupt(where, ": the alpha plane has ", int{plane.channels}, " channels, not 1");
    for (size_t i = 0; i < plane.pixels.size(); ++i) image.pixels.rgba[4 * i + 3] = plane.pixels[i];
  }
  return image;
}

StatusOr<BvoChunkHeader> ReadBvoChunkHeader(std::span<const uint8_t> payload, uint64_t payload_offset) {
  ByteReader in(payload.first(std::min<size_t>(payload.size(), kBvoChunkHeaderSize)), payload_offset);
  BvoChunkHeader h;
  FieldReader reader{in};
  VisitBvoChunkFields(reader, h);
  OIC_RETURN_IF_ERROR(in.Close("BVO chunk header", true));
  return h;
}

StatusOr<Bvo> DecodeBvoChunk(std::span<const uint8_t> payload, const Header& header,
                             const DecodeLimits& limits, uint64_t payload_offset) {
  OIC_ASSIGN_OR_RETURN(const BvoChunkHeader h, ReadBvoChunkHeader(payload, payload_offset));
  if (h.node_count > limits.max_nodes) {
    return LimitExceeded("BVO chunk: ", h.node_count, " nodes exceed the limit of ", limits.max_nodes);
  }
  if (h.voxel_count > limits.max_voxels) {
    return LimitExceeded("BVO chunk: ", h.voxel_count, " voxels exceed the limit of ", limits.max_voxels);
  }
  // The node bytes, plus the two arrays of 8-byte Morton codes that expanding them to voxels holds at once
  // (Bvo::ToMortonCodes): the bulk of what decoding and using the octree allocates. Division, not
  // multiplication, so that limits near 2^64 (the C API lets a caller set them) cannot wrap.
  constexpr uint64_t kBytesPerVoxel = 16;
  if (h.node_count > limits.max_memory_bytes ||
      h.voxel_count > (limits.max_memory_bytes - h.node_count) / kBytesPerVoxel) {
    return LimitExceeded("BVO chunk: ", h.node_count, " nodes and ", h.voxel_count,
                         " voxels exceed the memory limit of ", limits.max_memory_bytes, " bytes");
  }
  // Every node has at least one child, so no level has more nodes than the next: nodes <= depth * voxels.
  const int depth = DepthForResolution(header.octree_resolution);
  const uint64_t min_voxels = depth == 0 ? 0
                                         : h.node_count / static_cast<uint64_t>(depth) +
                                               (h.node_count % static_cast<uint64_t>(depth) != 0);
  if ((depth == 0 && h.node_count != 0) || h.voxel_count < min_voxels) {
    return Corrupt("BVO chunk: ", h.node_count, " nodes cannot hold only ", h.voxel_count,
                   " voxels at depth ", depth);
  }
  const std::span<const uint8_t> data = payload.subspan(kBvoChunkHeaderSize);
  const uint64_t data_offset = payload_offset + kBvoChunkHeaderSize;
  std::vector<uint8_t> nodes;
  switch (static_cast<Profile>(header.profile)) {
    case Profile::kRaw:
      // Fewer bytes than the count: the payload ends before its node bytes do.
      if (data.size() < h.node_count) {
        return Truncated("BVO chunk (raw) at byte offset ", data_offset, ": ", data.size(),
                         " node bytes, header says ", h.node_count);
      }
      if (data.size() > h.node_count) {
        return Corrupt("BVO chunk (raw) at byte offset ", data_offset, ": ", data.size(),
                       " node bytes, header says ", h.node_count);
      }
      nodes.assign(data.begin(), data.end());
      break;
    case Profile::kAfx: {
      auto decoded = DecodeAfxBvo(data, depth, h.node_count, limits, h.voxel_count);
      if (!decoded.ok())
        return decoded.status().WithContext(StrCat("BVO chunk (afx) at byte offset ", data_offset, ": "));
      nodes = std::move(decoded).value();
      break;
    }
    case Profile::kCm: {
      // The model and its scratch come out of what the node bytes and voxels leave of the memory limit.
      DecodeLimits left = limits;
      left.max_memory_bytes -= h.node_count + h.voxel_count * kBytesPerVoxel;
      auto decoded = DecodeCmBvo(data, depth, h.node_count, left, h.voxel_count);
      if (!decoded.ok())
        return decoded.status().WithContext(StrCat("BVO chunk (cm) at byte offset ", data_offset, ": "));
      nodes = std::move(decoded).value();
      break;
    }
  }
  auto bvo = Bvo::FromNodeBytes(header.octree_resolution, std::move(nodes), h.voxel_count);
  if (!bvo.ok()) return bvo.status().WithContext("BVO chunk: ");
  bvo->set_mapping(CubeMapping{header.origin, header.scale});
  return bvo;
}

StatusOr<OctreeImage> DecodeOctreeImage(std::span<const uint8_t> file, const DecodeLimits& limits,
                                        const ImageDecoder* image_decoder) {
  OIC_ASSIGN_OR_RETURN(const Container container, ParseContainer(file, limits));
  const Header& header = container.header;
  OctreeImage image;
  image.header = header;
  image.profile = static_cast<Profile>(header.profile);
  const ChunkView* bvo_chunk = container.Find(kChunkBvo);
  OIC_ASSIGN_OR_RETURN(image.bvo,
                       DecodeBvoChunk(bvo_chunk->payload, header, limits, bvo_chunk->payload_offset()));
  if (header.image_count == 0) return image;

  const ChunkView* cameras_chunk = container.Find(kChunkCameras);
  OIC_ASSIGN_OR_RETURN(image.cameras, DecodeCamerasChunk(cameras_chunk->payload, header.image_count, limits,
                                                         cameras_chunk->payload_offset()));
  if (const ChunkView* views = container.Find(kChunkVoxelViews); views != nullptr) {
    ByteReader in(views->payload, views->payload_offset());
    VoxelViewsChunk v;
    FieldReader reader{in};
    VisitVoxelViewsChunkFields(reader, v);
    OIC_RETURN_IF_ERROR(in.Close("VOXV chunk", true));
    image.voxel_views = v.rule == kVoxelViewsRule;  // another rule is a later version's: colour as without
  }
  const ChunkView* tbvo_chunk = container.Find(kChunkTbvo);
  if (tbvo_chunk != nullptr && header.image_count > kMaxTbvoImages) {
    return Unsupported("TBVO chunk at byte offset ", tbvo_chunk->payload_offset(), ": ", header.image_count,
                       " images, a TBVO names at most ", kMaxTbvoImages);
  }
  OIC_RETURN_IF_ERROR(CheckDecodedMemory(image.bvo.node_count(), image.bvo.voxel_count(), image.cameras,
                                         tbvo_chunk != nullptr, limits));

  const ImageDecoder& decoder = image_decoder != nullptr ? *image_decoder : DefaultImageDecoder();
  const std::vector<const ChunkView*> image_chunks = container.FindAll(kChunkImage);
  image.images.reserve(image_chunks.size());
  for (uint32_t i = 0; i < image_chunks.size(); ++i) {
    OIC_ASSIGN_OR_RETURN(ReferenceImage decoded,
                         DecodeImageChunk(image_chunks[i]->payload, i, image.cameras[i], decoder, limits,
                                          image_chunks[i]->payload_offset()));
    image.images.push_back(std::move(decoded));
  }

  if (tbvo_chunk != nullptr) {
    const uint64_t offset = tbvo_chunk->payload_offset();  // image_count <= kMaxTbvoImages was checked above
    ByteReader in(tbvo_chunk->payload, offset);
    TbvoChunkHeader h;
    FieldReader reader{in};
    VisitTbvoChunkFields(reader, h);
    OIC_RETURN_IF_ERROR(in.Close("TBVO chunk header", false));
    if (h.voxel_count != image.bvo.voxel_count()) {
      return Corrupt("TBVO chunk at byte offset ", offset, ": ", h.voxel_count, " voxels, the BVO has ",
                     image.bvo.voxel_count());
    }
    auto indices =
        DecodeTbvo(tbvo_chunk->payload.subspan(kTbvoChunkHeaderSize), image.bvo, header.image_count);
    if (!indices.ok())
      return indices.status().WithContext(StrCat("TBVO chunk at byte offset ", offset, ": "));
    image.voxel_image_index = std::move(indices).value();
  }
  return image;
}

}  // namespace oic
