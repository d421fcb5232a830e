// The .oic container (docs/bitstream.md): magic, then chunks of (length, type, payload, CRC-32).
// The header's fields are listed once, in VisitHeaderFields; the same list drives reading, writing and size.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "decoder/camera.h"
#include "decoder/limits.h"
#include "decoder/status.h"

namespace oic {

inline constexpr std::array<uint8_t, 8> kMagic = {0x89, 'O', 'I', 'C', '\r', '\n', 0x1A, '\n'};
inline constexpr uint16_t kVersionMajor = 1;  // a reader refuses a newer major version
inline constexpr uint16_t kVersionMinor = 0;  // minor versions only add chunk types, which old readers skip

// Chunk types: four ASCII bytes, stored in file order, read as a little-endian u32.
constexpr uint32_t ChunkType(const char (&name)[5]) {
  return uint32_t{uint8_t(name[0])} | (uint32_t{uint8_t(name[1])} << 8) | (uint32_t{uint8_t(name[2])} << 16) |
         (uint32_t{uint8_t(name[3])} << 24);
}
inline constexpr uint32_t kChunkHeader = ChunkType("OHDR");   // first chunk, exactly once
inline constexpr uint32_t kChunkBvo = ChunkType("BVO ");      // exactly once
inline constexpr uint32_t kChunkCameras = ChunkType("CAMS");  // once when image_count > 0, absent otherwise
inline constexpr uint32_t kChunkTbvo = ChunkType("TBVO");     // at most once, only with images
inline constexpr uint32_t kChunkImage = ChunkType("IMAG");    // image_count times, in camera order
inline constexpr uint32_t kChunkEnd = ChunkType("OEND");      // last chunk, empty payload
std::string ChunkTypeName(uint32_t type);

// Per-chunk framing: u32 length of the payload, u32 type, payload, u32 CRC-32 of type + payload.
// ContainerWriter::AddChunk takes payloads up to kMaxChunkPayload; its callers check.
inline constexpr uint64_t kChunkOverhead = 12;
inline constexpr uint32_t kMaxChunkPayload = 0xFFFFFFFFu;

// How the BVO chunk codes the node bytes.
enum class Profile : uint8_t {
  kRaw = 0,  // node bytes stored as they are
  kAfx = 1,  // adaptive range coding with symmetry-reduced contexts (docs/afx-coding.md)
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

// The one field list of Header. V has U8/U16/U32/F64 taking the field by reference.
template <class V, class H>
void VisitHeaderFields(V& v, H& h) {
  v.U16(h.version_major);
  v.U16(h.version_minor);
  v.U32(h.octree_resolution);
  for (auto& o : h.origin) v.F64(o);
  v.F64(h.scale);
  v.U8(h.profile);
  v.U8(h.flags);
  v.U16(h.reserved);
  v.U32(h.image_count);
}

// The BVO chunk's fixed part; the node data (raw bytes or an afx stream) follows it to the end of the chunk.
struct BvoChunkHeader {
  uint64_t node_count = 0;   // internal node bytes
  uint64_t voxel_count = 0;  // occupied leaves
};
template <class V, class H>
void VisitBvoChunkFields(V& v, H& h) {
  v.U64(h.node_count);
  v.U64(h.voxel_count);
}

// One camera record of the CAMS chunk (56 bytes): the DepthImage fields as float32, then the image size.
// CAMS holds u32 count (= image_count) and then count records.
struct CameraRecord {
  Camera camera;
  uint8_t reserved8 = 0;    // 0
  uint16_t reserved16 = 0;  // 0
};
template <class V, class R>
void VisitCameraFields(V& v, R& r) {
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
}
inline constexpr uint64_t kCameraRecordSize = 56;

// The IMAG chunk's fixed part (12 bytes). The colour stream (colour_bytes) follows it; with alpha_mode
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
template <class V, class H>
void VisitImageChunkFields(V& v, H& h) {
  v.U32(h.camera_index);
  v.U8(h.colour_codec);
  v.U8(h.alpha_mode);
  v.U16(h.reserved);
  v.U32(h.colour_bytes);
}
inline constexpr uint64_t kImageChunkHeaderSize = 12;

// The TBVO chunk's fixed part; the range-coded stream (decoder/tbvo_model.h) fills the rest.
struct TbvoChunkHeader {
  uint64_t voxel_count = 0;  // must equal the BVO's
};
template <class V, class H>
void VisitTbvoChunkFields(V& v, H& h) {
  v.U64(h.voxel_count);
}
inline constexpr uint64_t kTbvoChunkHeaderSize = 8;

struct ChunkView {
  uint32_t type = 0;
  uint64_t offset = 0;  // of the chunk's length field in the file
  std::span<const uint8_t> payload;
};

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

// CRC-32 (ISO-HDLC, as zlib and PNG) of the concatenation of two spans.
uint32_t Crc32(std::span<const uint8_t> a, std::span<const uint8_t> b = {});

}  // namespace oic
