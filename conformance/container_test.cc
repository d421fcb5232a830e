// The container and the raw BVO chunk: round trips, and every malformed file rejected with its reason.
#include <gtest/gtest.h>

#include <random>

#include "codec/encoders/byte_writer.h"
#include "codec/encoders/container_writer.h"
#include "codec/encoders/octree_image_encoder.h"
#include "decoder/container.h"
#include "decoder/octree_image_decoder.h"
#include "testing/test_shapes.h"

namespace oic {
namespace {

Bvo SampleBvo(uint32_t resolution = 100, size_t count = 500, uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::vector<Voxel> voxels(count);
  for (Voxel& v : voxels) {
    v = {static_cast<uint32_t>(rng() % resolution), static_cast<uint32_t>(rng() % resolution),
         static_cast<uint32_t>(rng() % resolution)};
  }
  Bvo bvo = Bvo::FromVoxels(resolution, voxels).value();
  bvo.set_mapping(CubeMapping{{-1.5, 2.25, 1e6}, 0.03125});
  return bvo;
}

std::vector<uint8_t> Encode(const Bvo& bvo, Profile profile = Profile::kRaw) {
  return EncodeOctreeImage(bvo, EncodeOptions{profile}).value();
}

void ExpectError(std::span<const uint8_t> file, StatusCode code, const std::string& fragment,
                 const DecodeLimits& limits = {}) {
  auto image = DecodeOctreeImage(file, limits);
  ASSERT_FALSE(image.ok()) << "expected: " << fragment;
  EXPECT_EQ(image.status().code(), code) << image.status().ToString();
  EXPECT_NE(image.status().message().find(fragment), std::string::npos) << image.status().ToString();
}

Header HeaderFor(const Bvo& bvo, Profile profile = Profile::kRaw) {
  Header h;
  h.octree_resolution = bvo.resolution();
  h.origin = bvo.mapping().origin;
  h.scale = bvo.mapping().scale;
  h.profile = static_cast<uint8_t>(profile);
  return h;
}

// The magic and an OHDR chunk of these exact field bytes (any length), with a valid CRC; `rest` follows it.
std::vector<uint8_t> WithRawHeader(std::span<const uint8_t> fields, std::span<const uint8_t> rest = {}) {
  std::vector<uint8_t> file(kMagic.begin(), kMagic.end());
  AppendChunk(file, kChunkHeader, fields);
  file.insert(file.end(), rest.begin(), rest.end());
  return file;
}

// docs/bitstream.md's tables, checked at compile time against the field lists that read and write the
// records: the numbers below are the page's, restated on purpose.
consteval uint64_t HeaderAt(auto select) { return FieldPlaceOf<Header>(VisitHeaderFields, select).offset; }
consteval uint64_t CameraAt(auto select) {
  return FieldPlaceOf<CameraRecord>(VisitCameraFields, select).offset;
}
static_assert(kChunkPrefixSize == 8 && kChunkOverhead == 12, "§1: length, type, payload, CRC");
static_assert(kHeaderSize == 48, "§2");
static_assert(HeaderAt([](auto& h) -> auto& { return h.version_minor; }) == 2);
static_assert(HeaderAt([](auto& h) -> auto& { return h.octree_resolution; }) == 4);
static_assert(HeaderAt([](auto& h) -> auto& { return h.origin[0]; }) == 8);
static_assert(HeaderAt([](auto& h) -> auto& { return h.scale; }) == 32);
static_assert(HeaderAt([](auto& h) -> auto& { return h.profile; }) == 40);
static_assert(HeaderAt([](auto& h) -> auto& { return h.flags; }) == 41);
static_assert(HeaderAt([](auto& h) -> auto& { return h.reserved; }) == 42);
static_assert(HeaderAt([](auto& h) -> auto& { return h.image_count; }) == 44);
static_assert(kBvoChunkHeaderSize == 16, "§3: node_count, voxel_count");
static_assert(kCamerasChunkHeaderSize == 4 && kCameraRecordSize == 56, "§4: count, then the records");
static_assert(CameraAt([](auto& r) -> auto& { return r.camera.orientation[0]; }) == 12);
static_assert(CameraAt([](auto& r) -> auto& { return r.camera.field_of_view[0]; }) == 28);
static_assert(CameraAt([](auto& r) -> auto& { return r.camera.near_plane; }) == 36);
static_assert(CameraAt([](auto& r) -> auto& { return r.camera.far_plane; }) == 40);
static_assert(CameraAt([](auto& r) -> auto& { return r.camera.orthographic; }) == 44);
static_assert(CameraAt([](auto& r) -> auto& { return r.reserved8; }) == 45);
static_assert(CameraAt([](auto& r) -> auto& { return r.camera.width; }) == 48);
static_assert(CameraAt([](auto& r) -> auto& { return r.camera.height; }) == 52);
static_assert(kImageChunkHeaderSize == 12, "§5: the IMAG fields");
static_assert(kTbvoChunkHeaderSize == 8, "§6: voxel_count");

TEST(Container, RoundTripKeepsOctreeAndMapping) {
  for (Profile profile : {Profile::kRaw, Profile::kAfx, Profile::kCm})
    for (uint32_t r : {1u, 2u, 100u, 1024u, 65536u}) {
      for (size_t count : {size_t{0}, size_t{1}, size_t{700}}) {
        SCOPED_TRACE(testing::Message() << ProfileName(profile) << " R=" << r << " voxels=" << count);
        const Bvo bvo = SampleBvo(r, r == 1 ? std::min<size_t>(count, 1) : count, r);
        const std::vector<uint8_t> file = Encode(bvo, profile);
        auto image = DecodeOctreeImage(file);
        ASSERT_TRUE(image.ok()) << image.status().ToString();
        EXPECT_EQ(image->profile, profile);
        EXPECT_EQ(image->bvo, bvo);
        EXPECT_EQ(image->bvo.mapping(), bvo.mapping());
      }
    }
}

TEST(Container, LayoutIsMagicHeaderBvoEnd) {
  const Bvo bvo = SampleBvo();
  const std::vector<uint8_t> file = Encode(bvo);
  ASSERT_GE(file.size(), 8u);
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), file.begin()));
  auto container = ParseContainer(file, {});
  ASSERT_TRUE(container.ok());
  ASSERT_EQ(container->chunks.size(), 3u);
  EXPECT_EQ(container->chunks[0].type, kChunkHeader);
  EXPECT_EQ(container->chunks[0].offset, kMagic.size());
  EXPECT_EQ(container->chunks[0].payload.size(), kHeaderSize);
  EXPECT_EQ(container->chunks[1].type, kChunkBvo);
  EXPECT_EQ(container->chunks[1].payload.size(), kBvoChunkHeaderSize + bvo.node_count());
  EXPECT_EQ(container->chunks[2].type, kChunkEnd);
  EXPECT_EQ(file.size(),
            kMagic.size() + 3 * kChunkOverhead + kHeaderSize + kBvoChunkHeaderSize + bvo.node_count());
  // The raw node bytes sit verbatim after the BVO chunk's fixed part.
  EXPECT_TRUE(std::equal(bvo.nodes().begin(), bvo.nodes().end(),
                         container->chunks[1].payload.begin() + kBvoChunkHeaderSize));
}

TEST(Container, EveryPrefixFailsAndTrailingBytesFail) {
  for (Profile profile : {Profile::kRaw, Profile::kAfx, Profile::kCm}) {
    const std::vector<uint8_t> file = Encode(SampleBvo(64, 200), profile);
    for (size_t n = 0; n < file.size(); ++n) {
      std::vector<uint8_t> prefix(file.begin(),
                                  file.begin() + static_cast<std::ptrdiff_t>(n));  // exact-size copy
      auto image = DecodeOctreeImage(prefix);
      ASSERT_FALSE(image.ok()) << "prefix of " << n << " bytes decoded";
      EXPECT_EQ(image.status().code(), StatusCode::kTruncated) << n << ": " << image.status().ToString();
    }
    std::vector<uint8_t> longer = file;
    longer.push_back(0);
    ExpectError(longer, StatusCode::kCorrupt, "follow the OEND chunk");
  }
}

TEST(Container, FlippedBytesNeverPass) {
  for (Profile profile : {Profile::kRaw, Profile::kAfx, Profile::kCm}) {
    const std::vector<uint8_t> file = Encode(SampleBvo(64, 200), profile);
    for (size_t i = 0; i < file.size(); ++i) {
      std::vector<uint8_t> bad = file;
      bad[i] ^= 0x10;
      EXPECT_FALSE(DecodeOctreeImage(bad).ok())
          << "flip at byte " << i;  // the CRC catches what framing doesn't
    }
  }
}

TEST(Container, RejectsBadFraming) {
  const Bvo bvo = SampleBvo();
  std::vector<uint8_t> file = Encode(bvo);
  std::vector<uint8_t> bad_magic = file;
  bad_magic[1] = 'X';
  ExpectError(bad_magic, StatusCode::kCorrupt, "bad magic");
  ExpectError(std::vector<uint8_t>(file.begin(), file.begin() + 5), StatusCode::kTruncated,
              "shorter than the magic");

  std::vector<uint8_t> crc = file;
  crc[kMagic.size() + kChunkPrefixSize + 4] ^= 1;  // inside the OHDR payload
  ExpectError(crc, StatusCode::kCorrupt, "'OHDR' at byte offset 8: CRC-32 mismatch");

  {  // OHDR not first: the same chunks, BVO moved in front
    std::vector<Chunk> chunks = SplitChunks(file).value();
    std::swap(chunks[0], chunks[1]);
    ExpectError(AssembleChunks(chunks), StatusCode::kCorrupt, "the first chunk must be OHDR");
  }
  {  // BVO chunk missing, then twice
    ContainerWriter none(HeaderFor(bvo));
    ExpectError(none.Finish(), StatusCode::kCorrupt, "no 'BVO ' chunk");
    ContainerWriter twice(HeaderFor(bvo));
    const std::vector<uint8_t> payload = AssembleBvoChunk(bvo.node_count(), bvo.voxel_count(), bvo.nodes());
    twice.AddChunk(kChunkBvo, payload);
    twice.AddChunk(kChunkBvo, payload);
    ExpectError(twice.Finish(), StatusCode::kCorrupt, "appears twice");
  }
  {  // no OEND: cut right after the BVO chunk
    const size_t end_chunk = file.size() - kChunkOverhead;
    ExpectError(std::vector<uint8_t>(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(end_chunk)),
                StatusCode::kTruncated, "without the OEND chunk");
  }
  {  // a chunk's length running past the end of the file
    std::vector<uint8_t> f = file;
    const size_t bvo_at = kMagic.size() + kChunkOverhead + kHeaderSize;
    f[bvo_at + 3] = 0x7F;  // the length's high byte
    ExpectError(f, StatusCode::kTruncated, "declares");
  }
}

TEST(Container, UnknownChunksAreSkipped) {
  const Bvo bvo = SampleBvo();
  ContainerWriter w(HeaderFor(bvo));
  const std::vector<uint8_t> extra = {1, 2, 3, 4, 5};
  w.AddChunk(ChunkType("XTRA"), extra);
  w.AddChunk(kChunkBvo, AssembleBvoChunk(bvo.node_count(), bvo.voxel_count(), bvo.nodes()));
  w.AddChunk(ChunkType("meta"), {});
  auto image = DecodeOctreeImage(w.Finish());
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  EXPECT_EQ(image->bvo, bvo);
}

TEST(Container, RejectsBadHeaderFields) {
  const Bvo bvo = SampleBvo();
  auto with_header = [&](const Header& h) {
    ContainerWriter w(h);
    w.AddChunk(kChunkBvo, AssembleBvoChunk(bvo.node_count(), bvo.voxel_count(), bvo.nodes()));
    return w.Finish();
  };
  struct Case {
    void (*edit)(Header&);
    StatusCode code;
    const char* fragment;
  };
  const Case cases[] = {
      {[](Header& h) { h.version_major = 2; }, StatusCode::kUnsupported, "format version 2.0"},
      {[](Header& h) { h.octree_resolution = 0; }, StatusCode::kCorrupt, "octreeResolution 0"},
      {[](Header& h) { h.octree_resolution = 70000; }, StatusCode::kCorrupt, "octreeResolution 70000"},
      {[](Header& h) { h.scale = 0; }, StatusCode::kCorrupt, "scale"},
      {[](Header& h) { h.origin[1] = std::numeric_limits<double>::quiet_NaN(); }, StatusCode::kCorrupt,
       "origin"},
      {[](Header& h) {
         h.origin = {1e308, 0, 0};
         h.scale = 1e307;  // finite, but voxel 100's centre is not
       },
       StatusCode::kCorrupt, "far corner"},
      {[](Header& h) { h.profile = 9; }, StatusCode::kUnsupported, "unknown coding profile 9"},
      {[](Header& h) { h.image_count = 100000; }, StatusCode::kLimitExceeded, "reference images"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.fragment);
    Header h = HeaderFor(bvo);
    c.edit(h);
    ExpectError(with_header(h), c.code, c.fragment);
  }
  // An OHDR cut to `size` bytes, framed with a valid CRC.
  auto short_header = [&](Header header, size_t size) {
    std::vector<uint8_t> fields = SerializeHeader(header);
    fields.resize(size);
    return WithRawHeader(fields);
  };
  ExpectError(short_header(HeaderFor(bvo), 20), StatusCode::kTruncated, "OHDR ends early");
  Header h = HeaderFor(bvo);
  h.version_major = 2;
  // A newer major version is reported as such, whatever its header's length.
  ExpectError(short_header(h, 4), StatusCode::kUnsupported, "format version 2.0");
}

// Issue 15 item 6 (docs/bitstream.md §2): OHDR's flags and reserved are ignored on purpose: any value in them
// decodes exactly as zeros do.
TEST(Container, HeaderFlagsAndReservedAreIgnored) {
  const Bvo bvo = SampleBvo();
  const auto reference = DecodeOctreeImage(Encode(bvo, Profile::kAfx));
  ASSERT_TRUE(reference.ok());
  for (const auto& [flags, reserved] : {std::pair<uint8_t, uint16_t>{0xFF, 0}, {0, 0xFFFF}, {0x5A, 0x1234}}) {
    Header h = HeaderFor(bvo, Profile::kAfx);
    h.flags = flags;
    h.reserved = reserved;
    ContainerWriter w(h);
    w.AddChunk(kChunkBvo, EncodeBvoChunk(bvo, Profile::kAfx));
    const auto decoded = DecodeOctreeImage(w.Finish());
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->bvo, reference->bvo);
    EXPECT_EQ(decoded->profile, reference->profile);
  }
}

TEST(Container, RejectsMisplacedAndMalformedFramingChunks) {
  const Bvo bvo = SampleBvo();
  const std::vector<uint8_t> payload = AssembleBvoChunk(bvo.node_count(), bvo.voxel_count(), bvo.nodes());
  {  // OEND with a payload
    ContainerWriter w(HeaderFor(bvo));
    w.AddChunk(kChunkBvo, payload);
    const std::vector<uint8_t> one = {7};
    w.AddChunk(kChunkEnd, one);
    ExpectError(w.Finish(), StatusCode::kCorrupt, "'OEND' at byte offset");
  }
  {  // a second OHDR
    ContainerWriter w(HeaderFor(bvo));
    w.AddChunk(kChunkHeader, SerializeHeader(HeaderFor(bvo)));
    w.AddChunk(kChunkBvo, payload);
    ExpectError(w.Finish(), StatusCode::kCorrupt, "OHDR appears twice");
  }
  {  // an OHDR longer than its (current) minor version defines
    ContainerWriter rest(HeaderFor(bvo));
    rest.AddChunk(kChunkBvo, payload);
    const std::vector<uint8_t> whole = rest.Finish();
    // The chunks after the writer's own magic and OHDR.
    const auto tail = std::span<const uint8_t>(whole).subspan(kMagic.size() + kChunkOverhead + kHeaderSize);
    std::vector<uint8_t> longer = SerializeHeader(HeaderFor(bvo));
    longer.push_back(0);
    ExpectError(WithRawHeader(longer, tail), StatusCode::kCorrupt, "OHDR has 1 trailing bytes");
    // The same extra byte from a newer minor version is a field this reader does not know: accepted.
    Header newer = HeaderFor(bvo);
    newer.version_minor = kVersionMinor + 1;
    std::vector<uint8_t> newer_fields = SerializeHeader(newer);
    newer_fields.push_back(0);
    auto image = DecodeOctreeImage(WithRawHeader(newer_fields, tail));
    ASSERT_TRUE(image.ok()) << image.status().ToString();
    EXPECT_EQ(image->bvo, bvo);
  }
}

TEST(Container, MemoryLimitCoversNodesAndExpandedVoxels) {
  const Bvo bvo = SampleBvo(64, 300);
  const std::vector<uint8_t> file = Encode(bvo);
  // Exactly enough: node bytes + 16 bytes per voxel.
  DecodeLimits limits;
  limits.max_memory_bytes = bvo.node_count() + 16 * bvo.voxel_count();
  ASSERT_TRUE(DecodeOctreeImage(file, limits).ok());
  limits.max_memory_bytes -= 1;
  ExpectError(file, StatusCode::kLimitExceeded, "exceed the memory limit", limits);
  limits.max_memory_bytes = bvo.node_count() - 1;  // not even the node bytes fit
  ExpectError(file, StatusCode::kLimitExceeded, "exceed the memory limit", limits);
  // Limits near 2^64 (settable through the C API) must not wrap the arithmetic into a pass or a crash.
  DecodeLimits open;
  open.max_nodes = open.max_voxels = open.max_memory_bytes = UINT64_MAX;
  ContainerWriter w(HeaderFor(bvo));
  w.AddChunk(kChunkBvo, AssembleBvoChunk(UINT64_MAX / 2, UINT64_MAX / 2 + 7, bvo.nodes()));
  auto image = DecodeOctreeImage(w.Finish(), open);
  ASSERT_FALSE(image.ok());
  EXPECT_EQ(image.status().code(), StatusCode::kLimitExceeded) << image.status().ToString();
}

TEST(Container, RejectsInconsistentBvoChunks) {
  const Bvo bvo = SampleBvo(64, 300);
  auto with_payload = [&](const std::vector<uint8_t>& payload) {
    ContainerWriter w(HeaderFor(bvo));
    w.AddChunk(kChunkBvo, payload);
    return w.Finish();
  };
  const std::vector<uint8_t> nodes(bvo.nodes().begin(), bvo.nodes().end());
  // Raw node bytes fewer than the count: the payload ends before them (truncated); more: corrupt.
  ExpectError(with_payload(AssembleBvoChunk(bvo.node_count() + 1, bvo.voxel_count(), nodes)),
              StatusCode::kTruncated, "node bytes, header says");
  ExpectError(with_payload(AssembleBvoChunk(bvo.node_count() - 1, bvo.voxel_count(), nodes)),
              StatusCode::kCorrupt, "node bytes, header says");
  ExpectError(with_payload(AssembleBvoChunk(bvo.node_count(), bvo.voxel_count() + 1, nodes)),
              StatusCode::kCorrupt, "the stream says");
  std::vector<uint8_t> zero = nodes;
  zero[3] = 0;
  ExpectError(with_payload(AssembleBvoChunk(bvo.node_count(), bvo.voxel_count(), zero)), StatusCode::kCorrupt,
              "node byte 3 (level 1) is zero");
  ExpectError(with_payload({1, 2, 3}), StatusCode::kTruncated, "BVO chunk header ends early");
  DecodeLimits tight;
  tight.max_nodes = bvo.node_count() - 1;
  ExpectError(with_payload(AssembleBvoChunk(bvo.node_count(), bvo.voxel_count(), nodes)),
              StatusCode::kLimitExceeded, "exceed the limit", tight);
  tight = {};
  tight.max_voxels = 10;
  ExpectError(with_payload(AssembleBvoChunk(bvo.node_count(), bvo.voxel_count(), nodes)),
              StatusCode::kLimitExceeded, "voxels exceed the limit", tight);
  {
    // A clipped cube (R = 63) declaring far fewer voxels than its node bytes mark: refused at the first level
    // that outgrows the declared count, before the per-node work and memory of the deeper levels.
    const std::vector<Voxel> all = SolidCubeVoxels(63);
    const Bvo full = Bvo::FromVoxels(63, all).value();
    const uint64_t declared = (full.node_count() + 5) / 6;  // the fewest voxels 6 levels of nodes can hold
    ContainerWriter w(HeaderFor(full));
    w.AddChunk(kChunkBvo, AssembleBvoChunk(full.node_count(), declared, full.nodes()));
    ExpectError(w.Finish(), StatusCode::kCorrupt,
                "level 5 has " + std::to_string(full.LevelNodeCount(5)) + " nodes, more than the " +
                    std::to_string(declared));
  }
  // A node count no octree of that many voxels can have is refused before anything is allocated.
  ExpectError(with_payload(AssembleBvoChunk(uint64_t{1} << 27, 2, {})), StatusCode::kCorrupt,
              "cannot hold only 2 voxels");
}

}  // namespace
}  // namespace oic
