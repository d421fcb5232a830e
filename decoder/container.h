// The .oic container (docs/bitstream.md): magic, then chunks (decoder/chunks.h), and the records inside them.
// Each record's fields are listed once, in its Visit*Fields; the same list drives reading, writing, the
// record's size and every field's offset (decoder/format_fields.h), so no size or offset is kept by hand.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "decoder/camera.h"
#include "decoder/chunks.h"
#include "decoder/format_fields.h"
#include "decoder/limits.h"
#include "decoder/status.h"

namespace oic {

inline constexpr uint16_t kVersionMajor = 1;  // a reader refuses a newer major version
inline constexpr uint16_t kVersionMinor = 0;  // minor versions only add chunk types, which old readers skip

inline constexpr uint32_t kChunkHeader = ChunkType("OHDR");   // first chunk, exactly once
inline constexpr uint32_t kChunkBvo = ChunkType("BVO ");      // exactly once
inline constexpr uint32_t kChunkCameras = ChunkType("CAMS");  // once when image_count > 0, absent otherwise
inline constexpr uint32_t kChunkTbvo = ChunkType("TBVO");     // at most once, only with images
inline constexpr uint32_t kChunkImage = ChunkType("IMAG");    // image_count times, in camera order
inline constexpr uint32_t kChunkVoxelViews = ChunkType("VOXV");  // at most once, only with images
inline constexpr uint32_t kChunkEnd = ChunkType("OEND");         // last chunk, empty payload

// How the BVO chunk codes the node bytes.
enum class Profile : uint8_t {
  kRaw = 0,  // node bytes stored as they are
  kAfx = 1,  // adaptive range coding with symmetry-reduced contexts (docs/afx-coding.md)
  kCm = 2,   // oic's extension: binary decisions, context mixing, arithmetic coding (docs/bitstream.md §3,
             // "Profile `cm` node data")
};
const char* ProfileName(Profile profile);
StatusOr<Profile> ParseProfileName(const std::string& name);

struct Header {
  uint16_t version_major = kVersionMajor;
  uint16_t version_minor = kVersionMinor;
  uint32_t octree_resolution = 1;            // the node's octreeResolution, 1..65536
  std::array<double, 3> origin = {0, 0, 0};  // CubeMapping: voxel i's centre is origin + (i + 0.5) * scale
  double scale = 1.0;
  uint8_t profile = 0;  // Profile
  uint8_t flags = 0;    // reserved, 0
  uint16_t reserved = 0;
  uint32_t image_count = 0;  // reference images (DepthImage nodes), each with its camera
};

// The field lists. V has U8/U16/U32/U64/F32/F64/Bool taking the field by reference (FieldReader,
// FieldWriter, the measurer of decoder/format_fields.h). Lambdas, so that they can be passed as values.

// The one field list of Header.
inline constexpr auto VisitHeaderFields = [](auto& v, auto& h) {
  v.U16(h.version_major);
  v.U16(h.version_minor);
  v.U32(h.octree_resolution);
  for (auto& o : h.origin) v.F64(o);
  v.F64(h.scale);
  v.U8(h.profile);
  v.U8(h.flags);
  v.U16(h.reserved);
  v.U32(h.image_count);
};
inline constexpr uint64_t kHeaderSize = RecordSize<Header>(VisitHeaderFields);

// The BVO chunk's fixed part; the node data (raw bytes or an afx stream) follows it to the end of the chunk.
struct BvoChunkHeader {
  uint64_t node_count = 0;   // internal node bytes
  uint64_t voxel_count = 0;  // occupied leaves
};
inline constexpr auto VisitBvoChunkFields = [](auto& v, auto& h) {
  v.U64(h.node_count);
  v.U64(h.voxel_count);
};
inline constexpr uint64_t kBvoChunkHeaderSize = RecordSize<BvoChunkHeader>(VisitBvoChunkFields);

// The CAMS chunk: its fixed part, then `count` camera records.
struct CamerasChunkHeader {
  uint32_t count = 0;  // = image_count
};
inline constexpr auto VisitCamerasChunkFields = [](auto& v, auto& h) { v.U32(h.count); };
inline constexpr uint64_t kCamerasChunkHeaderSize = RecordSize<CamerasChunkHeader>(VisitCamerasChunkFields);

// One camera record of the CAMS chunk: the DepthImage fields as float32, then the image size.
struct CameraRecord {
  Camera camera;
  uint8_t reserved8 = 0;    // 0
  uint16_t reserved16 = 0;  // 0
};
inline constexpr auto VisitCameraFields = [](auto& v, auto& r) {
  auto& c = r.camera;
  for (auto& p : c.position) v.F32(p);
  for (auto& o : c.orientation) v.F32(o);
  for (auto& f : c.field_of_view) v.F32(f);
  v.F32(c.near_plane);
  v.F32(c.far_plane);
  v.Bool(c.orthographic);
  v.U8(r.reserved8);
  v.U16(r.reserved16);
  v.U32(c.width);
  v.U32(c.height);
};
inline constexpr uint64_t kCameraRecordSize = RecordSize<CameraRecord>(VisitCameraFields);

// The IMAG chunk's fixed part. The colour stream (colour_bytes) follows it; with alpha_mode
// kSeparatePng the alpha plane's PNG fills the rest of the chunk, otherwise nothing may follow.
enum class AlphaMode : uint8_t {
  kOpaque = 0,       // no alpha: every pixel 255
  kInColour = 1,     // the colour stream is a PNG with an alpha channel (grey+alpha or RGBA)
  kSeparatePng = 2,  // a one-channel PNG of the alpha plane follows the colour stream (JPEG colour)
};
struct ImageChunkHeader {
  uint32_t camera_index = 0;  // equals the chunk's ordinal among the IMAG chunks
  uint8_t colour_codec = 0;   // ImageCodec (decoder/image_decoder.h): 1 PNG, 2 JPEG
  uint8_t alpha_mode = 0;     // AlphaMode
  uint16_t reserved = 0;
  uint32_t colour_bytes = 0;
};
inline constexpr auto VisitImageChunkFields = [](auto& v, auto& h) {
  v.U32(h.camera_index);
  v.U8(h.colour_codec);
  v.U8(h.alpha_mode);
  v.U16(h.reserved);
  v.U32(h.colour_bytes);
};
inline constexpr uint64_t kImageChunkHeaderSize = RecordSize<ImageChunkHeader>(VisitImageChunkFields);

// The TBVO chunk's fixed part; the range-coded stream (decoder/tbvo_model.h) fills the rest.
struct TbvoChunkHeader {
  uint64_t voxel_count = 0;  // must equal the BVO's
};
inline constexpr auto VisitTbvoChunkFields = [](auto& v, auto& h) { v.U64(h.voxel_count); };
inline constexpr uint64_t kTbvoChunkHeaderSize = RecordSize<TbvoChunkHeader>(VisitTbvoChunkFields);

// The VOXV chunk (docs/bitstream.md §5, "Voxel views"): its presence says the images are voxel views.
inline constexpr uint8_t kVoxelViewsRule = 1;
struct VoxelViewsChunk {
  uint8_t rule = kVoxelViewsRule;  // voxel views as specified; a reader ignores a chunk with another value
};
inline constexpr auto VisitVoxelViewsChunkFields = [](auto& v, auto& h) { v.U8(h.rule); };

struct Container {
  Header header;
  std::vector<ChunkView> chunks;  // every chunk in file order, OHDR and OEND included
  const ChunkView* Find(uint32_t type) const;
  std::vector<const ChunkView*> FindAll(uint32_t type) const;
};

// The header's own checks: version, resolution (1..65536), a finite mapping with scale > 0, a known profile,
// a finite far corner, the image count within limits. flags and reserved are not checked: later minor
// versions may use them. The reader applies them; the writer refuses to write a header that fails them.
Status CheckHeader(const Header& header, const DecodeLimits& limits);

// Splits a file into checked chunks: magic, framing, CRCs, chunk order (OHDR first, OEND last, nothing
// after), the header's fields (version, resolution, finite mapping, known profile, image count within
// limits), and the chunk counts: one BVO; CAMS once exactly when image_count > 0; image_count IMAG chunks;
// TBVO at most once and only with images. Unknown chunk types are kept (and skipped by the decoder) so the
// format can grow.
StatusOr<Container> ParseContainer(std::span<const uint8_t> file, const DecodeLimits& limits);

}  // namespace oic
