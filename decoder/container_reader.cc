#include <algorithm>
#include <cmath>

#include <zlib.h>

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
  if (h.profile > static_cast<uint8_t>(Profile::kAfx)) {
    return Unsupported("OHDR: unknown coding profile ", int{h.profile});
  }
  if (h.image_count > limits.max_images) {
    return LimitExceeded("OHDR: ", h.image_count, " reference images exceed the limit of ",
                         limits.max_images);
  }
  return Status::Ok();
}

std::string ChunkTypeName(uint32_t type) {
  std::string name;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((type >> (8 * i)) & 0xFF);
    name += (c >= 0x20 && c < 0x7F) ? c : '?';
  }
  return name;
}

const char* ProfileName(Profile profile) {
  switch (profile) {
    case Profile::kRaw:
      return "raw";
    case Profile::kAfx:
      return "afx";
  }
  return "unknown";
}

StatusOr<Profile> ParseProfileName(const std::string& name) {
  if (name == "raw") return Profile::kRaw;
  if (name == "afx") return Profile::kAfx;
  return InvalidArgument("unknown profile '", name, "' (expected raw or afx)");
}

uint32_t Crc32(std::span<const uint8_t> a, std::span<const uint8_t> b) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths; feed in pieces so a span over 4 GiB cannot wrap.
  for (std::span<const uint8_t> part : {a, b}) {
    while (!part.empty()) {
      const size_t n = std::min<size_t>(part.size(), 1u << 30);
      crc = crc32(crc, part.data(), static_cast<uInt>(n));
      part = part.subspan(n);
    }
  }
  return static_cast<uint32_t>(crc);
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
  // Bytes that differ from the magic make a stream no longer file could fix (corrupt); a true prefix of it is
  // only truncated.
  const size_t checked = std::min(file.size(), kMagic.size());
  if (!std::equal(kMagic.begin(), kMagic.begin() + checked, file.begin()))
    return Corrupt("not an .oic file (bad magic)");
  if (file.size() < kMagic.size())
    return Truncated("file is ", file.size(), " bytes, shorter than the magic");

  Container container;
  ByteReader in(file);
  in.Bytes(kMagic.size());
  bool saw_bvo = false, saw_end = false;
  uint64_t cameras_chunks = 0, image_chunks = 0, tbvo_chunks = 0;
  while (in.remaining() > 0 && !saw_end) {
    const uint64_t offset = in.position();
    if (in.remaining() < kChunkOverhead) {
      return Truncated("chunk at byte offset ", offset, ": ", in.remaining(),
                       " bytes left, framing needs 12");
    }
    const uint32_t length = in.U32();
    const std::span<const uint8_t> type_bytes = file.subspan(in.position(), 4);
    const uint32_t type = in.U32();
    const std::string name = ChunkTypeName(type);
    if (uint64_t{length} + 4 > in.remaining()) {
      return Truncated("chunk '", name, "' at byte offset ", offset, " declares ", length, " payload bytes, ",
                       in.remaining() >= 4 ? in.remaining() - 4 : 0, " are left");
    }
    const std::span<const uint8_t> payload = in.Bytes(length);
    const uint32_t crc = in.U32();
    if (Crc32(type_bytes, payload) != crc) {
      return Corrupt("chunk '", name, "' at byte offset ", offset, ": CRC-32 mismatch");
    }
    const bool first = container.chunks.empty();
    if (first != (type == kChunkHeader)) {
      return Corrupt("chunk '", name, "' at byte offset ", offset,
                     first ? ": the first chunk must be OHDR" : ": OHDR appears twice");
    }
    if (type == kChunkHeader) {
      ByteReader fields(payload, offset + 8);
      FieldReader reader{fields};
      VisitHeaderFields(reader, container.header);
      // Another major version may lay the header out differently: say so before judging its length.
      if (payload.size() >= 2 && container.header.version_major != kVersionMajor) {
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
    } else if (type == kChunkImage) {
      if (++image_chunks > container.header.image_count) {
        return Corrupt("chunk 'IMAG' at byte offset ", offset, " is one more than the header's ",
                       container.header.image_count, " images");
      }
    } else if (type == kChunkEnd) {
      if (length != 0) return Corrupt("chunk 'OEND' at byte offset ", offset, " is not empty");
      saw_end = true;
    }
    container.chunks.push_back(ChunkView{type, offset, payload});
  }
  if (!saw_end) return Truncated("file ends at byte ", file.size(), " without the OEND chunk");
  if (in.remaining() != 0) {
    return Corrupt(in.remaining(), " bytes follow the OEND chunk at byte offset ", in.position());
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
  return container;
}

}  // namespace oic
