// The conformance suite (bitstreams/README.md): every valid stream in bitstreams/valid decodes, through the
// C++ decoder and the C API, to exactly what bitstreams/manifest.json says (counts and SHA-256 of the
// canonical forms); every stream in bitstreams/malformed fails with the code and message
// bitstreams/malformed/manifest.json gives, quickly and in bounded memory; and the definitions in
// conformance_streams.cc still produce every committed file byte for byte. Nothing here writes to the source
// tree: `make_conformance --out bitstreams` does.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "codec/encoders/av1_encoder.h"
#include "codec/encoders/cm_bvo_encoder.h"
#include "codec/encoders/octree_image_encoder.h"
#include "conformance/conformance_streams.h"
#include "conformance/sha256.h"
#include "decoder/av1_decoder.h"
#include "decoder/byte_reader.h"
#include "decoder/cm_bvo_decoder.h"
#include "decoder/container.h"
#include "decoder/octree_image_decoder.h"
#include "oic/oic.h"
#include "testing/test_folder.h"

#if defined(__SANITIZE_ADDRESS__)
#define OIC_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define OIC_UNDER_ASAN 1
#endif
#endif

namespace oic {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace conformance;

const fs::path kBitstreams = fs::path(OIC_SOURCE_DIR) / "bitstreams";

std::vector<uint8_t> ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

json LoadJson(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in, nullptr, /*allow_exceptions=*/false);
}

json ManifestStreams(const fs::path& path) {
  const json manifest = LoadJson(path);
  return manifest.is_object() && manifest.contains("streams") ? manifest["streams"] : json::array();
}
json ValidEntries() { return ManifestStreams(kBitstreams / kValidManifest); }
json MalformedEntries() { return ManifestStreams(kBitstreams / kMalformedManifest); }

oic_status ToC(const std::string& expect) {
  if (expect == "truncated") return OIC_ERROR_TRUNCATED;
  if (expect == "corrupt") return OIC_ERROR_CORRUPT;
  if (expect == "limit_exceeded") return OIC_ERROR_LIMIT_EXCEEDED;
  if (expect == "unsupported") return OIC_ERROR_UNSUPPORTED;
  if (expect == "invalid_argument") return OIC_ERROR_INVALID_ARGUMENT;
  return OIC_OK;
}

StatusCode FromExpectName(const std::string& name) {
  for (StatusCode code :
       {StatusCode::kOk, StatusCode::kInvalidArgument, StatusCode::kTruncated, StatusCode::kCorrupt,
        StatusCode::kLimitExceeded, StatusCode::kUnsupported, StatusCode::kIoError}) {
    if (name == ExpectName(code)) return code;
  }
  return StatusCode::kOk;
}

// The code this decoder must report now: the expected one, or what a listed known issue makes it report.
std::string CurrentExpect(const json& entry) {
  return entry.contains("currently") ? entry["currently"].get<std::string>()
                                     : entry["expect"].get<std::string>();
}

// A stream with an AV1 image: a build without AV1 (OIC_WITH_AV1=OFF) refuses it as unsupported, so the
// suite checks only that of it there.
bool UndecodableHere(std::span<const uint8_t> file) {
  if (Av1DecodingAvailable()) return false;
  const auto chunks = SplitChunks(file, /*check_crc=*/false);
  if (!chunks.ok()) return false;
  for (const Chunk& c : *chunks) {
    if (c.type != kChunkImage) continue;
    ByteReader in(c.payload);
    ImageChunkHeader h;
    FieldReader reader{in};
    VisitImageChunkFields(reader, h);
    if (!in.overrun() && h.colour_codec == static_cast<uint8_t>(ImageCodec::kAv1)) return true;
  }
  return false;
}

// ---- Layout ----

TEST(ConformanceSuite, ManifestsListEveryFileOnceAndEachIsSmall) {
  const json valid = ValidEntries(), malformed = MalformedEntries();
  ASSERT_GE(valid.size(), 12u) << "bitstreams/manifest.json is missing, not JSON, or too short";
  EXPECT_LE(valid.size(), 32u);  // a handful per feature, not a corpus
  ASSERT_GE(malformed.size(), 30u) << "bitstreams/malformed/manifest.json is missing, not JSON, or too short";
  std::set<fs::path> listed;
  for (const json& e : valid) {
    const fs::path path = kBitstreams / e["file"].get<std::string>();
    EXPECT_TRUE(listed.insert(path.lexically_normal()).second) << path << " is listed twice";
  }
  for (const json& e : malformed) {
    const fs::path path = kBitstreams / kMalformedDir / e["file"].get<std::string>();
    EXPECT_TRUE(listed.insert(path.lexically_normal()).second) << path << " is listed twice";
  }
  for (const fs::path& path : listed) {
    SCOPED_TRACE(path.string());
    ASSERT_TRUE(fs::is_regular_file(path));
    EXPECT_LE(fs::file_size(path), kMaxStreamBytes) << "conformance streams stay small";
  }
  for (const char* sub : {kValidDir, kMalformedDir}) {
    for (const auto& entry : fs::directory_iterator(kBitstreams / sub)) {
      if (entry.path().filename() == "manifest.json") continue;
      EXPECT_TRUE(listed.count(entry.path().lexically_normal())) << entry.path() << " is in no manifest";
    }
  }
  for (const json& e : valid) {
    const std::vector<uint8_t> bytes = ReadFile(kBitstreams / e["file"].get<std::string>());
    EXPECT_EQ(bytes.size(), e["bytes"].get<uint64_t>()) << e["file"];
    EXPECT_EQ(Sha256Hex(bytes), e["file_sha256"].get<std::string>()) << e["file"];
  }
  for (const json& e : malformed) {
    const std::vector<uint8_t> bytes = ReadFile(kBitstreams / kMalformedDir / e["file"].get<std::string>());
    EXPECT_EQ(Sha256Hex(bytes), e["file_sha256"].get<std::string>()) << e["file"];
  }
}

// What the issue asks the valid streams to cover, together.
TEST(ConformanceSuite, ValidStreamsCoverEveryFeature) {
  std::set<std::string> profiles, codecs, alpha_modes, versions;
  std::set<uint32_t> resolutions;
  bool sparse_65536 = false, orthographic = false, perspective = false, tbvo_on = false, tbvo_off = false;
  bool no_images = false, images_without_voxels = false, non_square = false;
  for (const json& e : ValidEntries()) {
    profiles.insert(e["profile"].get<std::string>());
    versions.insert(e["version"].get<std::string>());
    const uint32_t r = e["resolution"];
    resolutions.insert(r);
    sparse_65536 |= r == 65536 && e["voxels"].get<uint64_t>() > 0 && e["voxels"].get<uint64_t>() < 10000;
    orthographic |= e["cameras"]["orthographic"].get<int>() > 0;
    perspective |= e["cameras"]["perspective"].get<int>() > 0;
    const bool has_images = !e["images"].empty();
    no_images |= !has_images;
    images_without_voxels |= has_images && e["voxels"].get<uint64_t>() == 0;
    tbvo_on |= has_images && e["tbvo"].get<bool>();
    tbvo_off |= has_images && !e["tbvo"].get<bool>();
    for (const json& image : e["images"]) {
      codecs.insert(image["codec"].get<std::string>());
      alpha_modes.insert(image["alpha"].get<std::string>());
      non_square |= image["width"] != image["height"];
    }
  }
  EXPECT_EQ(profiles, (std::set<std::string>{"afx", "cm", "raw"}));
  for (uint32_t r : {1u, 2u, 3u, 256u, 1024u, 65536u}) EXPECT_TRUE(resolutions.count(r)) << "R = " << r;
  EXPECT_TRUE(sparse_65536);
  EXPECT_TRUE(orthographic);
  EXPECT_TRUE(perspective);
  EXPECT_EQ(codecs, (std::set<std::string>{"av1", "jpeg", "png"}));
  EXPECT_EQ(alpha_modes, (std::set<std::string>{"in_colour", "opaque", "separate_png"}));
  EXPECT_TRUE(tbvo_on);
  EXPECT_TRUE(tbvo_off);
  EXPECT_TRUE(no_images);
  EXPECT_TRUE(images_without_voxels);
  EXPECT_TRUE(non_square);
  EXPECT_TRUE(versions.count("1.1")) << "a newer minor version a 1.0 reader must accept";
}

// ---- Valid streams ----

std::string AlphaModeOf(const Container& container, size_t image) {
  const uint8_t mode = container.FindAll(kChunkImage)[image]->payload[5];
  return mode == 0 ? "opaque" : mode == 1 ? "in_colour" : mode == 2 ? "separate_png" : "?";
}

TEST(ConformanceSuite, ValidStreamsDecodeToTheManifestHashes) {
  const json entries = ValidEntries();
  ASSERT_FALSE(entries.empty());
  for (const json& e : entries) {
    const std::string file = e["file"];
    SCOPED_TRACE(file);
    const std::vector<uint8_t> bytes = ReadFile(kBitstreams / file);
    const auto decoded = DecodeOctreeImage(bytes);
    if (UndecodableHere(bytes)) {
      EXPECT_EQ(decoded.status().code(), StatusCode::kUnsupported) << decoded.status().ToString();
      continue;
    }
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    const OctreeImage& image = *decoded;
    const Bvo& bvo = image.bvo;
    const auto container = ParseContainer(bytes, {});
    ASSERT_TRUE(container.ok());
    EXPECT_EQ(StrCat(container->header.version_major, ".", container->header.version_minor), e["version"]);
    EXPECT_EQ(ProfileName(image.profile), e["profile"].get<std::string>());
    EXPECT_EQ(bvo.resolution(), e["resolution"].get<uint32_t>());
    EXPECT_EQ(bvo.depth(), e["depth"].get<int>());
    EXPECT_EQ(bvo.mapping().origin, (e["origin"].get<std::array<double, 3>>()));
    EXPECT_EQ(bvo.mapping().scale, e["scale"].get<double>());
    EXPECT_EQ(bvo.node_count(), e["nodes"].get<uint64_t>());
    EXPECT_EQ(bvo.voxel_count(), e["voxels"].get<uint64_t>());
    EXPECT_EQ(Sha256Hex(bvo.nodes()), e["node_bytes_sha256"].get<std::string>());
    EXPECT_EQ(Sha256Hex(CanonicalVoxels(bvo.ToVoxels())), e["voxels_sha256"].get<std::string>());
    const json& cameras = e["cameras"];
    EXPECT_EQ(image.cameras.size(), cameras["count"].get<size_t>());
    int orthographic = 0;
    for (const Camera& c : image.cameras) orthographic += c.orthographic ? 1 : 0;
    EXPECT_EQ(orthographic, cameras["orthographic"].get<int>());
    EXPECT_EQ(static_cast<int>(image.cameras.size()) - orthographic, cameras["perspective"].get<int>());
    EXPECT_EQ(Sha256Hex(CanonicalCamerasJson(image.cameras)), cameras["sha256"].get<std::string>());
    ASSERT_EQ(image.images.size(), e["images"].size());
    for (size_t i = 0; i < image.images.size(); ++i) {
      const json& want = e["images"][i];
      const ReferenceImage& r = image.images[i];
      EXPECT_EQ(CodecName(r.codec), want["codec"].get<std::string>()) << i;
      EXPECT_EQ(AlphaModeOf(*container, i), want["alpha"].get<std::string>()) << i;
      EXPECT_EQ(r.pixels.width, want["width"].get<uint32_t>()) << i;
      EXPECT_EQ(r.pixels.height, want["height"].get<uint32_t>()) << i;
      EXPECT_EQ(Sha256Hex(r.pixels.rgba), want["rgba_sha256"].get<std::string>()) << i;
    }
    EXPECT_EQ(!image.voxel_image_index.empty(), e["tbvo"].get<bool>());
    if (!image.voxel_image_index.empty()) {
      EXPECT_EQ(Sha256Hex(image.voxel_image_index), e["voxel_image_index_sha256"].get<std::string>());
    }
    // Voxel views: the colours a decoder gives the voxels are part of the result.
    EXPECT_EQ(image.voxel_views, e.value("voxel_views", false));
    if (image.voxel_views) {
      const auto rgba = DecodedVoxelColours(image);
      ASSERT_TRUE(rgba.ok()) << rgba.status().ToString();
      EXPECT_EQ(Sha256Hex(*rgba), e["voxel_colours_sha256"].get<std::string>());
    }
  }
}

TEST(ConformanceSuite, ValidStreamsDecodeThroughTheCApi) {
  const json entries = ValidEntries();
  ASSERT_FALSE(entries.empty());
  for (const json& e : entries) {
    const std::string file = e["file"];
    SCOPED_TRACE(file);
    const std::vector<uint8_t> bytes = ReadFile(kBitstreams / file);
    oic_object* object = nullptr;
    char error[1024] = "";
    if (UndecodableHere(bytes)) {
      EXPECT_EQ(oic_decode(bytes.data(), bytes.size(), nullptr, &object, error, sizeof error),
                OIC_ERROR_UNSUPPORTED)
          << error;
      continue;
    }
    ASSERT_EQ(oic_decode(bytes.data(), bytes.size(), nullptr, &object, error, sizeof error), OIC_OK) << error;
    ASSERT_NE(object, nullptr);
    EXPECT_EQ(oic_resolution(object), e["resolution"].get<uint32_t>());
    EXPECT_EQ(oic_depth(object), e["depth"].get<uint32_t>());
    const uint64_t nodes = oic_node_count(object), voxels = oic_voxel_count(object);
    EXPECT_EQ(nodes, e["nodes"].get<uint64_t>());
    EXPECT_EQ(voxels, e["voxels"].get<uint64_t>());
    const uint8_t* node_bytes = oic_node_bytes(object);
    ASSERT_TRUE(node_bytes != nullptr || nodes == 0);
    EXPECT_EQ(Sha256Hex(std::span<const uint8_t>(node_bytes, nodes)),
              e["node_bytes_sha256"].get<std::string>());
    std::vector<uint32_t> xyz(3 * voxels + 1, 0xDEADBEEF);  // one spare value: nothing is written past 3 n
    EXPECT_EQ(oic_voxels(object, xyz.data(), 3 * voxels), OIC_OK);
    EXPECT_EQ(xyz.back(), 0xDEADBEEFu);
    xyz.pop_back();
    EXPECT_EQ(Sha256Hex(CanonicalVoxelsFromXyz(xyz)), e["voxels_sha256"].get<std::string>());
    double origin[3], scale = 0;
    oic_cube_mapping(object, origin, &scale);
    EXPECT_EQ((std::array<double, 3>{origin[0], origin[1], origin[2]}),
              (e["origin"].get<std::array<double, 3>>()));
    EXPECT_EQ(scale, e["scale"].get<double>());
    // The views: cameras (the canonical JSON of what oic_camera_at gives), each image's pixels, the TBVO.
    const uint32_t camera_count = oic_camera_count(object);
    EXPECT_EQ(camera_count, e["cameras"]["count"].get<uint32_t>());
    std::vector<Camera> cameras(camera_count);
    for (uint32_t i = 0; i < camera_count; ++i) {
      oic_camera c{};
      ASSERT_EQ(oic_camera_at(object, i, &c), OIC_OK);
      Camera& to = cameras[i];
      std::copy(std::begin(c.position), std::end(c.position), to.position.begin());
      std::copy(std::begin(c.orientation), std::end(c.orientation), to.orientation.begin());
      std::copy(std::begin(c.field_of_view), std::end(c.field_of_view), to.field_of_view.begin());
      to.near_plane = c.near_plane;
      to.far_plane = c.far_plane;
      to.orthographic = c.orthographic != 0;
      to.width = c.width;
      to.height = c.height;
    }
    EXPECT_EQ(Sha256Hex(CanonicalCamerasJson(cameras)), e["cameras"]["sha256"].get<std::string>());
    ASSERT_EQ(oic_image_count(object), e["images"].size());
    for (uint32_t i = 0; i < oic_image_count(object); ++i) {
      const json& want = e["images"][i];
      uint32_t width = 0, height = 0;
      int has_alpha = -1;
      oic_image_codec codec{};
      ASSERT_EQ(oic_image_info(object, i, &width, &height, &has_alpha, &codec), OIC_OK);
      EXPECT_EQ(CodecName(static_cast<ImageCodec>(codec)), want["codec"].get<std::string>()) << i;
      EXPECT_EQ(has_alpha != 0, want["alpha"].get<std::string>() != "opaque") << i;
      EXPECT_EQ(width, want["width"].get<uint32_t>()) << i;
      EXPECT_EQ(height, want["height"].get<uint32_t>()) << i;
      const uint8_t* rgba = oic_image_rgba(object, i);
      ASSERT_NE(rgba, nullptr);
      EXPECT_EQ(Sha256Hex(std::span<const uint8_t>(rgba, size_t{width} * height * 4)),
                want["rgba_sha256"].get<std::string>())
          << i;
    }
    EXPECT_EQ(oic_has_voxel_image_index(object) != 0, e["tbvo"].get<bool>());
    if (e["tbvo"].get<bool>()) {
      const uint8_t* index = oic_voxel_image_index(object);
      ASSERT_TRUE(index != nullptr || voxels == 0);
      EXPECT_EQ(Sha256Hex(std::span<const uint8_t>(index, voxels)),
                e["voxel_image_index_sha256"].get<std::string>());
    }
    oic_object_destroy(object);
  }
}

// Meshoptimizer's truncation sweep: every strict prefix of every valid stream, each in an allocation of its
// own size (so a sanitizer sees an over-read), is truncated; the whole stream plus one byte is corrupt.
TEST(ConformanceSuite, EveryPrefixOfAValidStreamIsTruncated) {
  for (const json& e : ValidEntries()) {
    const std::string file = e["file"];
    SCOPED_TRACE(file);
    const std::vector<uint8_t> bytes = ReadFile(kBitstreams / file);
    int wrong = 0;
    for (size_t n = 0; n < bytes.size() && wrong < 3; ++n) {
      const std::vector<uint8_t> prefix(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
      const auto decoded = DecodeOctreeImage(prefix);
      if (decoded.ok() || decoded.status().code() != StatusCode::kTruncated) {
        ADD_FAILURE() << "prefix of " << n
                      << " bytes: " << (decoded.ok() ? std::string("decoded") : decoded.status().ToString());
        ++wrong;
      }
    }
    std::vector<uint8_t> longer = bytes;
    longer.push_back(0);
    const auto decoded = DecodeOctreeImage(longer);
    ASSERT_FALSE(decoded.ok());
    EXPECT_EQ(decoded.status().code(), StatusCode::kCorrupt) << decoded.status().ToString();
  }
}

// ---- The definitions reproduce the committed suite ----

TEST(ConformanceSuite, TheDefinitionsReproduceEveryCommittedFile) {
  // Encoder, TBVO coder, image codecs and scene drift shows up here: valid streams are frozen per format
  // version.
  // Without AV1 decoding the manifests cannot be described again; the streams still come out the same.
  const auto files = BuildSuite(/*manifests=*/Av1DecodingAvailable());
  ASSERT_TRUE(files.ok()) << files.status().ToString();
  size_t valid = 0, malformed = 0;
  for (const SuiteFile& f : *files) {
    const std::vector<uint8_t> committed = ReadFile(kBitstreams / f.path);
    EXPECT_TRUE(committed == f.bytes)
        << f.path << ": the definitions give " << f.bytes.size() << " bytes (SHA-256 " << Sha256Hex(f.bytes)
        << "), bitstreams/ has " << committed.size() << " (" << Sha256Hex(committed) << ")";
    valid += f.path.rfind(std::string(kValidDir) + "/", 0) == 0;
    malformed += f.path.rfind(std::string(kMalformedDir) + "/", 0) == 0 && f.path != kMalformedManifest;
  }
  EXPECT_EQ(valid, ValidEntries().size());
  EXPECT_EQ(malformed, MalformedEntries().size());
}

// The AV1 colour streams are frozen (bitstreams/README.md, "AV1 colour streams"): libaom's bytes change from
// one version to the next, AV1 decoding does not. With the libaom that wrote them the encoder must still
// write exactly them, so every stream that holds them comes out byte for byte from the encoder itself; with
// another libaom only their decoding is compared (ValidStreamsDecodeToTheManifestHashes, always).
TEST(ConformanceSuite, FrozenAv1StreamsAreWhatLibaomWrites) {
  std::set<std::string> recorded;
  for (const json& e : ValidEntries()) {
    if (e.contains("av1_encoder")) recorded.insert(e["av1_encoder"].get<std::string>());
  }
  ASSERT_EQ(recorded, std::set<std::string>{kAv1FrozenEncoder}) << "the manifest names who wrote them";
  const std::string running = Av1EncoderVersion();
  if (running != kAv1FrozenEncoder) {
    GTEST_SKIP() << "the frozen AV1 colour streams are " << kAv1FrozenEncoder
                 << "'s and this build encodes with " << (running.empty() ? "no AV1 encoder" : running)
                 << ": their bytes are not compared with the encoder's (their decoding is)";
  }
  const auto frozen = DefineValidStreams(Av1Source::kFrozen);
  const auto now = DefineValidStreams(Av1Source::kEncodeNow);
  ASSERT_TRUE(frozen.ok()) << frozen.status().ToString();
  ASSERT_TRUE(now.ok()) << now.status().ToString();
  ASSERT_EQ(frozen->size(), now->size());
  int with_av1 = 0;
  for (size_t i = 0; i < frozen->size(); ++i) {
    const ValidStream &a = (*frozen)[i], &b = (*now)[i];
    ASSERT_EQ(a.name, b.name);
    EXPECT_EQ(a.av1_encoder, b.av1_encoder) << a.name;
    EXPECT_TRUE(a.bytes == b.bytes) << a.name << ": libaom " << running << " now writes " << b.bytes.size()
                                    << " bytes (SHA-256 " << Sha256Hex(b.bytes)
                                    << "), the frozen streams make " << a.bytes.size() << " ("
                                    << Sha256Hex(a.bytes) << ")";
    with_av1 += !a.av1_encoder.empty();
  }
  EXPECT_GE(with_av1, 1);
}

// The format and the encoder are frozen together: decoding a stream the encoder wrote and encoding the result
// again gives the same bytes, where nothing lossy is in between (geometry, PNG, TBVO).
TEST(ConformanceSuite, ReencodingTheDecodedNodeGivesTheSameStream) {
  int checked = 0;
  for (const json& e : ValidEntries()) {
    if (e["producer"] != "encoder") continue;
    bool lossless = true;
    for (const json& image : e["images"]) lossless = lossless && image["codec"] == "png";
    if (!lossless) continue;
    const std::string file = e["file"];
    SCOPED_TRACE(file);
    const std::vector<uint8_t> bytes = ReadFile(kBitstreams / file);
    const auto decoded = DecodeOctreeImage(bytes);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EncodeOptions options;
    options.profile = decoded->profile;
    options.image_codec = ImageCodec::kPng;
    const auto again = EncodeOctreeImage(*decoded, options);
    ASSERT_TRUE(again.ok()) << again.status().ToString();
    EXPECT_TRUE(*again == bytes) << "re-encoding changed the stream";
    ++checked;
  }
  EXPECT_GE(checked, 14);
}

// ---- The golden cm stream ----

// bitstreams/golden/cm_bvo_v1_shells.bin, the cm payload of CmGoldenOctree(): make_conformance writes it (and
// refuses to change it without --allow-changed-valid), and these constants freeze it. The octree's constants
// belong to the procedural definition and never change; the stream's SHA-256 changes with the cm model and
// nothing else: after a deliberate change of the model, regenerate (make_conformance --out bitstreams
// --allow-changed-valid) and set kCmGoldenStreamSha256 to the SHA-256 this test then reports.
constexpr uint64_t kCmGoldenNodeCount = 8164;
constexpr uint64_t kCmGoldenVoxelCount = 19259;
constexpr char kCmGoldenNodeBytesSha256[] =
    "e8e42e8fb8bb86eae88f018c7132b46ec1790fb27f7885b0ab65e1265856405a";
constexpr char kCmGoldenStreamSha256[] = "5f314802af556f1c223608b62b1b5966b8061066a97f72fb8b01c27568427760";

TEST(ConformanceSuite, GoldenCmStreamIsFrozen) {
  const auto bvo = CmGoldenOctree();
  ASSERT_TRUE(bvo.ok()) << bvo.status().ToString();
  EXPECT_EQ(bvo->node_count(), kCmGoldenNodeCount);
  EXPECT_EQ(bvo->voxel_count(), kCmGoldenVoxelCount);
  EXPECT_EQ(Sha256Hex(bvo->nodes()), kCmGoldenNodeBytesSha256) << "the golden octree's definition changed";

  const std::vector<uint8_t> committed = ReadFile(kBitstreams / kCmGoldenFile);
  ASSERT_FALSE(committed.empty()) << "missing " << (kBitstreams / kCmGoldenFile);
  EXPECT_EQ(Sha256Hex(committed), kCmGoldenStreamSha256)
      << kCmGoldenFile << " (" << committed.size() << " bytes) is not the frozen golden cm stream";
  EXPECT_TRUE(EncodeCmBvo(bvo->nodes(), bvo->depth()) == committed)
      << "the cm encoder no longer writes " << kCmGoldenFile;

  // Decoded from allocations of exactly their size, so a sanitizer sees an over-read.
  const std::vector<uint8_t> exact(committed.begin(), committed.end());
  const auto decoded =
      DecodeCmBvo(exact, bvo->depth(), kCmGoldenNodeCount, DecodeLimits{}, kCmGoldenVoxelCount);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(Sha256Hex(*decoded), kCmGoldenNodeBytesSha256);
  EXPECT_TRUE(std::ranges::equal(*decoded, bvo->nodes()));
  for (const size_t size : {size_t{0}, size_t{3}, size_t{4}, committed.size() / 2, committed.size() - 1}) {
    const std::vector<uint8_t> prefix(committed.begin(),
                                      committed.begin() + static_cast<std::ptrdiff_t>(size));
    const auto cut =
        DecodeCmBvo(prefix, bvo->depth(), kCmGoldenNodeCount, DecodeLimits{}, kCmGoldenVoxelCount);
    ASSERT_FALSE(cut.ok()) << "a prefix of " << size << " bytes decoded";
    EXPECT_EQ(cut.status().code(), StatusCode::kTruncated) << size << ": " << cut.status().ToString();
  }
  for (const uint8_t extra : {uint8_t{0}, uint8_t{0xFF}}) {
    std::vector<uint8_t> longer = committed;
    longer.push_back(extra);
    const auto more =
        DecodeCmBvo(longer, bvo->depth(), kCmGoldenNodeCount, DecodeLimits{}, kCmGoldenVoxelCount);
    ASSERT_FALSE(more.ok()) << "a trailing byte was accepted";
    EXPECT_EQ(more.status().code(), StatusCode::kCorrupt) << more.status().ToString();
  }
}

// ---- Malformed streams ----

TEST(ConformanceSuite, MalformedStreamsFailWithTheirCodes) {
  const json entries = MalformedEntries();
  ASSERT_GE(entries.size(), 30u);
  // "Quickly": the slowest takes a few hundredths of a second optimised.
#ifdef NDEBUG
  constexpr double kBudgetSeconds = 2;
#else
  constexpr double kBudgetSeconds = 30;
#endif
  std::set<std::string> categories;
  for (const json& e : entries) {
    const std::string file = e["file"];
    SCOPED_TRACE(file);
    categories.insert(e["category"].get<std::string>());
    const std::vector<uint8_t> bytes = ReadFile(kBitstreams / kMalformedDir / file);
    const std::string expect = CurrentExpect(e);
    const std::string fragment = e.contains("currently") ? e["currently_message"] : e["message"];
    const auto start = std::chrono::steady_clock::now();
    const auto decoded = DecodeOctreeImage(bytes);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, kBudgetSeconds) << "rejected too slowly";
    ASSERT_FALSE(decoded.ok()) << "a malformed stream decoded";
    if (UndecodableHere(bytes) && decoded.status().code() == StatusCode::kUnsupported) continue;
    EXPECT_EQ(ExpectName(decoded.status().code()), expect) << decoded.status().ToString();
    EXPECT_EQ(std::string(CStatusName(FromExpectName(e["expect"]))), e["c_status"].get<std::string>());
    EXPECT_NE(decoded.status().message().find(fragment), std::string::npos) << decoded.status().ToString();
    if (e.contains("currently")) {
      EXPECT_NE(e["currently"], e["expect"]);
      std::printf("known decoder issue, %s: reports %s, should report %s: %s\n", file.c_str(), expect.c_str(),
                  e["expect"].get<std::string>().c_str(), e["known_issue"].get<std::string>().c_str());
    }

    oic_object* object = reinterpret_cast<oic_object*>(&categories);  // must be reset to NULL
    char error[1024] = "";
    EXPECT_EQ(oic_decode(bytes.data(), bytes.size(), nullptr, &object, error, sizeof error), ToC(expect))
        << error;
    EXPECT_EQ(object, nullptr);
    const std::string message = error;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
  }
  for (const char* c : {"truncation", "bad_crc", "flipped_bits", "lying_count", "giant", "version",
                        "trailing", "chunks", "bomb"}) {
    EXPECT_TRUE(categories.count(c)) << "no malformed stream of category " << c;
  }
}

// Bounded memory, concretely: each malformed stream is decoded in a child process whose address space may
// grow by no more than 256 MiB (the default limits allow 4 GiB), and must still be refused with its code
// rather than running out of memory. (Not under AddressSanitizer, whose shadow memory an address-space limit
// breaks.)
TEST(ConformanceSuite, MalformedStreamsAreRefusedInBoundedMemory) {
#ifdef OIC_UNDER_ASAN
  GTEST_SKIP() << "address-space limits do not work under AddressSanitizer";
#else
  long pages = 0;
  {
    std::ifstream statm("/proc/self/statm");
    statm >> pages;
  }
  ASSERT_GT(pages, 0);
  const rlim_t limit =
      static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + (rlim_t{256} << 20);
  for (const json& e : MalformedEntries()) {
    const std::string file = e["file"];
    SCOPED_TRACE(file);
    const std::vector<uint8_t> bytes = ReadFile(kBitstreams / kMalformedDir / file);
    std::fflush(nullptr);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const rlimit as = {limit, limit};
      if (::setrlimit(RLIMIT_AS, &as) != 0) ::_exit(100);
      oic_object* object = nullptr;
      const oic_status status = oic_decode(bytes.data(), bytes.size(), nullptr, &object, nullptr, 0);
      ::_exit(static_cast<int>(status));
    }
    int wstatus = 0;
    ASSERT_EQ(::waitpid(child, &wstatus, 0), child);
    ASSERT_TRUE(WIFEXITED(wstatus)) << "the decoder crashed";
    if (UndecodableHere(bytes) && WEXITSTATUS(wstatus) == OIC_ERROR_UNSUPPORTED) continue;
    EXPECT_EQ(WEXITSTATUS(wstatus), static_cast<int>(ToC(CurrentExpect(e))))
        << "(7 is OIC_ERROR_OUT_OF_MEMORY: the decoder allocated beyond the bound)";
  }
#endif
}

#ifdef OIC_OICDEC
// oicdec on malformed streams: a non-zero exit, one line on stderr naming the fault, and no output left
// behind.
TEST(ConformanceSuite, OicdecRefusesMalformedStreamsCleanly) {
  const TestFolder folder;
  const fs::path err = folder.Path("stderr.txt"), out_dir = folder.Path("out");
  fs::create_directories(out_dir);
  auto run = [&](const fs::path& input, const std::string& outputs) {
    const std::string command = std::string(OIC_OICDEC) + " '" + input.string() + "' " + outputs +
                                " -q > /dev/null 2> '" + err.string() + "'";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  const std::string outputs = "-o '" + (out_dir / "voxels.ply").string() + "' --images '" +
                              (out_dir / "views").string() + "' --cameras-json '" +
                              (out_dir / "cameras.json").string() + "'";
  // The harness sees success: a valid stream with images writes all three.
  ASSERT_EQ(run(kBitstreams / kValidDir / "torus_r32_box6_png_alpha_tbvo.oic", outputs), 0)
      << ReadFileText(err);
  EXPECT_TRUE(fs::exists(out_dir / "voxels.ply"));
  EXPECT_TRUE(fs::exists(out_dir / "cameras.json"));
  fs::remove_all(out_dir);
  fs::create_directories(out_dir);

  std::map<std::string, json> entries;
  for (const json& e : MalformedEntries()) entries[e["file"]] = e;
  for (const char* name :
       {"bad_crc.oic", "truncated_in_image.oic", "truncated_png_stream.oic", "giant_camera_image.oic",
        "unknown_profile.oic", "bomb_full_depth16_claim.oic", "flip_png_idat.oic", "lie_image_width.oic"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(entries.count(name));
    EXPECT_NE(run(kBitstreams / kMalformedDir / name, outputs), 0);
    const std::string text = ReadFileText(err);
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.find('\n'), text.size() - 1) << "one line: " << text;
    EXPECT_NE(text.find(entries[name]["message"].get<std::string>()), std::string::npos) << text;
    std::vector<std::string> left;
    for (const auto& f : fs::recursive_directory_iterator(out_dir)) {
      if (!f.is_directory()) left.push_back(f.path().string());
    }
    EXPECT_TRUE(left.empty()) << "left behind: " << (left.empty() ? "" : left[0]);
  }
}
#endif

}  // namespace
}  // namespace oic
