#include "decoder/octree_image_decoder.h"

#include "decoder/afx_bvo_decoder.h"
#include "decoder/byte_reader.h"

namespace oic {
namespace {

constexpr uint64_t kBvoChunkHeaderSize = 16;

}  // namespace

StatusOr<BvoChunkHeader> ReadBvoChunkHeader(std::span<const uint8_t> payload, uint64_t payload_offset) {
  ByteReader in(payload.first(std::min<size_t>(payload.size(), kBvoChunkHeaderSize)), payload_offset);
  BvoChunkHeader h;
  FieldReader reader{in};
  VisitBvoChunkFields(reader, h);
  OIC_RETURN_IF_ERROR(in.Close("BVO chunk header", true));
  return h;
}

StatusOr<Bvo> DecodeBvoChunk(std::span<const uint8_t> payload, const Header& header, const DecodeLimits& limits,
                             uint64_t payload_offset) {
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
  const uint64_t min_voxels =
      depth == 0 ? 0 : h.node_count / static_cast<uint64_t>(depth) + (h.node_count % static_cast<uint64_t>(depth) != 0);
  if ((depth == 0 && h.node_count != 0) || h.voxel_count < min_voxels) {
    return Corrupt("BVO chunk: ", h.node_count, " nodes cannot hold only ", h.voxel_count, " voxels at depth ",
                   depth);
  }
  const std::span<const uint8_t> data = payload.subspan(kBvoChunkHeaderSize);
  const uint64_t data_offset = payload_offset + kBvoChunkHeaderSize;
  std::vector<uint8_t> nodes;
  switch (static_cast<Profile>(header.profile)) {
    case Profile::kRaw:
      if (data.size() != h.node_count) {
        return Corrupt("BVO chunk (raw) at byte offset ", data_offset, ": ", data.size(), " node bytes, header says ",
                       h.node_count);
      }
      nodes.assign(data.begin(), data.end());
      break;
    case Profile::kAfx: {
      auto decoded = DecodeAfxBvo(data, depth, h.node_count, limits);
      if (!decoded.ok()) return decoded.status().WithContext(StrCat("BVO chunk (afx) at byte offset ", data_offset, ": "));
      nodes = std::move(decoded).value();
      break;
    }
  }
  auto bvo = Bvo::FromNodeBytes(header.octree_resolution, std::move(nodes), h.voxel_count);
  if (!bvo.ok()) return bvo.status().WithContext("BVO chunk: ");
  bvo->set_mapping(CubeMapping{header.origin, header.scale});
  return bvo;
}

StatusOr<OctreeImage> DecodeOctreeImage(std::span<const uint8_t> file, const DecodeLimits& limits) {
  OIC_ASSIGN_OR_RETURN(const Container container, ParseContainer(file, limits));
  OctreeImage image;
  image.profile = static_cast<Profile>(container.header.profile);
  const ChunkView* bvo_chunk = container.Find(kChunkBvo);
  OIC_ASSIGN_OR_RETURN(image.bvo, DecodeBvoChunk(bvo_chunk->payload, container.header, limits, bvo_chunk->offset + 8));
  return image;
}

}  // namespace oic
