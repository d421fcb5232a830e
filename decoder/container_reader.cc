#include <algorithm>
#include <cmath>

#include "decoder/bvo.h"
#include "decoder/byte_reader.h"
#include "decoder/container.h"

namespace oic {

Status CheckHeader(const Header& h, const DecodeLimits& limits) {
  if (h.version_major != kVersionMajor) {
    return Unsupported("OHDR: format version ", h.version_major, ".", h.version_minor,
                       " (this decoder reads ", kVersionMajor, ".x)");
  }
  const Status resolution = CheckResolution(h.octree_resolution);
  if (!resolution.ok()) return Corrupt("OHDR: ", resolution.message());
  if (const int depth = DepthForResolution(h.octree_resolution); depth > limits.max_depth) {
    return LimitExceeded("OHDR: octreeResolution ", h.octree_resolution, " needs ", depth,
                         " octree levels, more than the limit of ", limits.max_depth);
  }
  for (double o : h.origin) {
    if (!std::isfinite(o)) return Corrupt("OHDR: cube origin is not finite");
  }
  if (!std::isfinite(h.scale) || h.scale <= 0)
    return Corrupt("OHDR: cube scale ", h.scale, " is not positive");
  for (double o : h.origin) {
    // The far corner too: every voxel centre must be a finite point.
    if (!std::isfinite(o + h.scale * h.octree_resolution))
      return Corrupt("OHDR: the cube's far corner is not finite");
  }
  if (h.profile > static_cast<uint8_t>(Profile::kCm)) {
    return Unsupported("OHDR: unknown coding profile ", int{h.profile});
  }
  if (h.image_count > limits.max_images) {
    return LimitExceeded("OHDR: ", h.image_count, " reference images exceed the limit of ",
                         limits.max_images);
  }
  return Status::Ok();
}

const char* ProfileName(Profile profile) {
  switch (profile) {
    case Profile::kRaw:
      return "raw";
    case Profile::kAfx:
      return "afx";
    case Profile::kCm:
      return "cm";
  }
  return "unknown";
}

StatusOr<Profile> ParseProfileName(const std::string& name) {
  if (name == "raw") return Profile::kRaw;
  if (name == "afx") return Profile::kAfx;
  if (name == "cm") return Profile::kCm;
  return InvalidArgument("unknown profile '", name, "' (expected raw, afx or cm)");
}

std::vector<const ChunkView*> Container::FindAll(uint32_t type) const {
  std::vector<const ChunkView*> found;
  for (const ChunkView& c : chunks) {
    if (c.type == type) found.push_back(&c);
  }
  return found;
}

const ChunkView* Container::Find(uint32_t type) const {
  for (const ChunkView& c : chunks) {
    if (c.type == type) return &c;
  }
  return nullptr;
}

StatusOr<Container> ParseContainer(std::span<const uint8_t> file, const DecodeLimits& limits) {
  OIC_RETURN_IF_ERROR(CheckMagic(file));
  // The version's bytes: another major version may lay out the rest of the header differently.
  constexpr FieldPlace kVersionMajorPlace = FieldPlaceOf<Header>(
      VisitHeaderFields, [](auto& h) -> auto& { return h.version_major; });

  Container container;
  ChunkSplitter splitter(file);
  bool saw_bvo = false, saw_end = false;
  uint64_t cameras_chunks = 0, image_chunks = 0, tbvo_chunks = 0, voxel_views_chunks = 0;
  while (!splitter.done() && !saw_end) {
    OIC_ASSIGN_OR_RETURN(const ChunkView chunk, splitter.Next());
    OIC_RETURN_IF_ERROR(CheckChunkCrc(chunk));
    const uint32_t type = chunk.type;
    const uint64_t offset = chunk.offset;
    const std::span<const uint8_t> payload = chunk.payload;
    const std::string name = ChunkTypeName(type);
    const bool first = container.chunks.empty();
    if (first != (type == kChunkHeader)) {
      return Corrupt("chunk '", name, "' at byte offset ", offset,
                     first ? ": the first chunk must be OHDR" : ": OHDR appears twice");
    }
    if (type == kChunkHeader) {
      ByteReader fields(payload, chunk.payload_offset());
      FieldReader reader{fields};
      VisitHeaderFields(reader, container.header);
      // Another major version may lay the header out differently: say so before judging its length.
      if (payload.size() >= kVersionMajorPlace.offset + kVersionMajorPlace.size &&
          container.header.version_major != kVersionMajor) {
        fields.SetAsideOverrun();
        return CheckHeader(container.header, limits);
      }
      // Minor versions may append fields, so only a short header is an error here.
      OIC_RETURN_IF_ERROR(fields.Close("OHDR", container.header.version_minor <= kVersionMinor));
      OIC_RETURN_IF_ERROR(CheckHeader(container.header, limits));
    } else if (type == kChunkBvo) {
      if (saw_bvo) return Corrupt("chunk 'BVO ' at byte offset ", offset, " appears twice");
      saw_bvo = true;
    } else if (type == kChunkCameras || type == kChunkTbvo) {
      if ((type == kChunkCameras ? cameras_chunks : tbvo_chunks)++ != 0) {
        return Corrupt("chunk '", name, "' at byte offset ", offset, " appears twice");
      }
    } else if (type == kChunkVoxelViews) {
      if (voxel_views_chunks++ != 0) return Corrupt("chunk 'VOXV' at byte offset ", offset, " appears twice");
    } else if (type == kChunkImage) {
      if (++image_chunks > container.header.image_count) {
        return Corrupt("chunk 'IMAG' at byte offset ", offset, " is one more than the header's ",
                       container.header.image_count, " images");
      }
    } else if (type == kChunkEnd) {
      if (!payload.empty()) return Corrupt("chunk 'OEND' at byte offset ", offset, " is not empty");
      saw_end = true;
    }
    container.chunks.push_back(chunk);
  }
  if (!saw_end) return Truncated("file ends at byte ", file.size(), " without the OEND chunk");
  if (!splitter.done()) {
    return Corrupt(splitter.remaining(), " bytes follow the OEND chunk at byte offset ", splitter.position());
  }
  if (!saw_bvo) return Corrupt("the file has no 'BVO ' chunk");
  const uint32_t images = container.header.image_count;
  if ((images > 0) != (cameras_chunks == 1)) {
    return Corrupt(images > 0 ? "the file has no 'CAMS' chunk for its " : "a 'CAMS' chunk in a file of ",
                   images, " reference images");
  }
  if (image_chunks != images) {
    return Corrupt("the file has ", image_chunks, " 'IMAG' chunks, the header says ", images, " images");
  }
  if (tbvo_chunks != 0 && images == 0) return Corrupt("a 'TBVO' chunk in a file without reference images");
  if (voxel_views_chunks != 0 && images == 0)
    return Corrupt("a 'VOXV' chunk in a file without reference images");
  return container;
}

}  // namespace oic
