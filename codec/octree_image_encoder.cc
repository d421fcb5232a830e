#include "codec/octree_image_encoder.h"

#include "codec/afx_bvo_encoder.h"
#include "codec/byte_writer.h"
#include "codec/container_writer.h"

namespace oic {
namespace {

}  // namespace

std::vector<uint8_t> EncodeBvoChunk(const Bvo& bvo, Profile profile) {
  ByteWriter out;
  FieldWriter writer{out};
  const BvoChunkHeader h{bvo.node_count(), bvo.voxel_count()};
  VisitBvoChunkFields(writer, h);
  switch (profile) {
    case Profile::kRaw:
      out.Bytes(bvo.nodes());
      break;
    case Profile::kAfx:
      out.Bytes(EncodeAfxBvo(bvo.nodes(), bvo.depth()));
      break;
  }
  return out.Take();
}

StatusOr<std::vector<uint8_t>> EncodeOctreeImage(const Bvo& bvo, const EncodeOptions& options) {
  Header header;
  header.octree_resolution = bvo.resolution();
  header.origin = bvo.mapping().origin;
  header.scale = bvo.mapping().scale;
  header.profile = static_cast<uint8_t>(options.profile);
  const Status valid = CheckHeader(header, DecodeLimits{});
  if (!valid.ok()) return InvalidArgument("cannot encode: ", valid.message());
  const std::vector<uint8_t> bvo_chunk = EncodeBvoChunk(bvo, options.profile);
  if (bvo_chunk.size() > kMaxChunkPayload) {
    return InvalidArgument("cannot encode: the BVO chunk would be ", bvo_chunk.size(), " bytes, over the ",
                           kMaxChunkPayload, "-byte chunk limit");
  }
  ContainerWriter writer(header);
  writer.AddChunk(kChunkBvo, bvo_chunk);
  return writer.Finish();
}

}  // namespace oic
