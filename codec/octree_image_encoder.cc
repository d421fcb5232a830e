#include "codec/octree_image_encoder.h"

#include "codec/afx_bvo_encoder.h"
#include "codec/byte_writer.h"
#include "codec/container_writer.h"

namespace oic {
namespace {

struct FieldWriter {
  ByteWriter& out;
  void U64(const uint64_t& v) { out.U64(v); }
};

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
  if (!(bvo.mapping().scale > 0)) return InvalidArgument("the cube mapping's scale must be positive");
  ContainerWriter writer(header);
  writer.AddChunk(kChunkBvo, EncodeBvoChunk(bvo, options.profile));
  return writer.Finish();
}

}  // namespace oic
