// The C API (oic/oic.h) and its C++ wrappers (oic/oic.hpp): decode from memory and from files, every query
// against the C++ decoder's results for the same stream, the status codes and messages, the limits, NULL and
// small-buffer arguments. Built twice: into conformance_tests against the static decoder, and into
// liboic_tests (decoder/CMakeLists.txt) against liboic.so.
#include <gtest/gtest.h>

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include "codec/encoders/octree_image_encoder.h"
#include "codec/ingest/ingest.h"
#include "codec/views/octree_image_builder.h"
#include "decoder/container.h"
#include "decoder/octree_image_decoder.h"
#include "decoder/voxel_colours.h"
#include "decoder/voxel_views.h"
#include "oic/oic.h"
#include "oic/oic.hpp"
#include "testing/test_chunks.h"
#include "testing/test_folder.h"
#include "testing/test_shapes.h"

// conformance/c_api_check.c (C).
extern "C" {
long long oic_c_sum_of_coordinates(const uint8_t* data, size_t size);
struct oic_c_summary {
  int status;
  uint32_t version_major, version_minor, profile, resolution, depth, image_count, camera_count, has_tbvo;
  uint64_t voxel_count, node_count;
  uint64_t level_counts[17];
  uint64_t level_coordinate_sums[17];
  double camera_sum;
  uint64_t camera_size_sum;
  uint64_t pixel_sum;
  uint32_t alpha_images, jpeg_images;
  uint64_t tbvo_sum;
};
size_t oic_c_summary_size(void);
int oic_c_summarize(const uint8_t* data, size_t size, const char* path, oic_c_summary* out);
int oic_c_argument_checks(const uint8_t* data, size_t size);
int oic_c_voxel_colour_checks(const uint8_t* data, size_t size, const uint8_t* bare, size_t bare_size,
                              uint64_t* colour_sum, uint64_t* image_sum);
}

namespace oic {
namespace {

namespace fs = std::filesystem;

Bvo Sample() {
  std::mt19937 rng(9);
  std::vector<Voxel> voxels(400);
  for (Voxel& v : voxels)
    v = {static_cast<uint32_t>(rng() % 77), static_cast<uint32_t>(rng() % 77),
         static_cast<uint32_t>(rng() % 77)};
  Bvo bvo = Bvo::FromVoxels(77, voxels).value();
  bvo.set_mapping(CubeMapping{{1, 2, 3}, 0.5});
  return bvo;
}

// A procedural torus at R = 32 with 16 x 16 reference views (box6: orthographic; sphere:N: perspective), with
// or without TBVO.
OctreeImage Views(RigSpec rig, bool tbvo) {
  IngestOptions ingest;
  ingest.resolution = 32;
  Scene scene = LoadProceduralScene("torus", ingest).value();
  ViewOptions views;
  views.rig = rig;
  views.image_size = 16;
  views.tbvo = tbvo;
  return BuildOctreeImage(scene, views).value();
}

// Six box6 views, PNG.
std::vector<uint8_t> PngViewsStream(bool tbvo) {
  EncodeOptions options;
  options.image_codec = ImageCodec::kPng;
  return EncodeOctreeImage(Views(RigSpec{}, tbvo), options).value();
}

// With a TBVO: the stream most tests read.
const std::vector<uint8_t>& ViewsStream() {
  static const std::vector<uint8_t> stream = PngViewsStream(true);
  return stream;
}

// Owns an oic_object for the length of a test.
struct Decoded {
  oic_object* object = nullptr;
  oic_status status = OIC_ERROR_CORRUPT;
  char error[512] = "unset";
  explicit Decoded(const std::vector<uint8_t>& bytes, const oic_limits* limits = nullptr) {
    status = oic_decode(bytes.data(), bytes.size(), limits, &object, error, sizeof error);
  }
  explicit Decoded(const std::string& path, const oic_limits* limits = nullptr) {
    status = oic_decode_file(path.c_str(), limits, &object, error, sizeof error);
  }
  ~Decoded() { oic_object_destroy(object); }
  Decoded(const Decoded&) = delete;
  Decoded& operator=(const Decoded&) = delete;
};

std::vector<Voxel> CVoxelsAtLevel(const oic_object* object, uint32_t level, uint64_t count) {
  std::vector<uint32_t> xyz(3 * count + 1, 0xDEADBEEF);
  EXPECT_EQ(oic_voxels_at_level(object, level, xyz.data(), 3 * count), OIC_OK) << level;
  EXPECT_EQ(xyz.back(), 0xDEADBEEF) << "wrote past its count";
  std::vector<Voxel> voxels(count);
  for (size_t i = 0; i < count; ++i) voxels[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
  return voxels;
}

// Everything the C API says about the octree against the C++ Bvo.
void ExpectSameOctree(const oic_object* object, const Bvo& bvo) {
  EXPECT_EQ(oic_resolution(object), bvo.resolution());
  ASSERT_EQ(oic_depth(object), static_cast<uint32_t>(bvo.depth()));
  EXPECT_EQ(oic_voxel_count(object), bvo.voxel_count());
  ASSERT_EQ(oic_node_count(object), bvo.node_count());
  if (bvo.node_count() > 0) {
    EXPECT_EQ(std::memcmp(oic_node_bytes(object), bvo.nodes().data(), bvo.node_count()), 0);
  }
  double origin[3], scale = 0;
  oic_cube_mapping(object, origin, &scale);
  EXPECT_EQ(origin[0], bvo.mapping().origin[0]);
  EXPECT_EQ(origin[1], bvo.mapping().origin[1]);
  EXPECT_EQ(origin[2], bvo.mapping().origin[2]);
  EXPECT_EQ(scale, bvo.mapping().scale);
  const int depth = bvo.depth();
  std::vector<uint64_t> counts(depth + 2, 12345);
  ASSERT_EQ(oic_level_counts(object, counts.data(), depth + 1), OIC_OK);
  EXPECT_EQ(counts.back(), 12345u) << "wrote past depth + 1";
  for (int level = 0; level <= depth; ++level) {
    EXPECT_EQ(counts[level], bvo.LevelNodeCount(level)) << level;
    const Bvo cut = bvo.CutToLevel(level);
    ASSERT_EQ(counts[level], cut.voxel_count()) << level;
    EXPECT_EQ(CVoxelsAtLevel(object, static_cast<uint32_t>(level), counts[level]), cut.ToVoxels()) << level;
  }
  std::vector<uint32_t> xyz(3 * bvo.voxel_count());
  ASSERT_EQ(oic_voxels(object, xyz.data(), xyz.size()), OIC_OK);
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  for (size_t i = 0; i < voxels.size(); ++i) {
    ASSERT_EQ((Voxel{xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}), voxels[i]) << i;
  }
}

// Cameras, images and TBVO against the C++ OctreeImage.
void ExpectSameViews(const oic_object* object, const OctreeImage& image) {
  ASSERT_EQ(oic_camera_count(object), image.cameras.size());
  ASSERT_EQ(oic_image_count(object), image.images.size());
  for (uint32_t i = 0; i < image.cameras.size(); ++i) {
    const Camera& want = image.cameras[i];
    oic_camera c;
    std::memset(&c, 0xAB, sizeof c);
    ASSERT_EQ(oic_camera_at(object, i, &c), OIC_OK);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(c.position[k], want.position[k]) << i;
    for (int k = 0; k < 4; ++k) EXPECT_EQ(c.orientation[k], want.orientation[k]) << i;
    for (int k = 0; k < 2; ++k) EXPECT_EQ(c.field_of_view[k], want.field_of_view[k]) << i;
    EXPECT_EQ(c.near_plane, want.near_plane) << i;
    EXPECT_EQ(c.far_plane, want.far_plane) << i;
    EXPECT_EQ(c.orthographic, want.orthographic ? 1u : 0u) << i;
    EXPECT_EQ(c.width, want.width) << i;
    EXPECT_EQ(c.height, want.height) << i;

    const ReferenceImage& ref = image.images[i];
    uint32_t width = 0, height = 0;
    int has_alpha = -1;
    oic_image_codec codec = static_cast<oic_image_codec>(0);
    ASSERT_EQ(oic_image_info(object, i, &width, &height, &has_alpha, &codec), OIC_OK);
    EXPECT_EQ(width, ref.pixels.width);
    EXPECT_EQ(height, ref.pixels.height);
    EXPECT_EQ(has_alpha, ref.has_alpha ? 1 : 0);
    EXPECT_EQ(static_cast<int>(codec), static_cast<int>(ref.codec));
    const uint8_t* rgba = oic_image_rgba(object, i);
    ASSERT_NE(rgba, nullptr);
    EXPECT_EQ(std::memcmp(rgba, ref.pixels.rgba.data(), ref.pixels.rgba.size()), 0) << i;
  }
  EXPECT_EQ(oic_has_voxel_image_index(object), image.voxel_image_index.empty() ? 0 : 1);
  const uint8_t* index = oic_voxel_image_index(object);
  if (image.voxel_image_index.empty()) {
    EXPECT_EQ(index, nullptr);
  } else {
    ASSERT_NE(index, nullptr);
    ASSERT_EQ(image.voxel_image_index.size(), oic_voxel_count(object));
    EXPECT_TRUE(std::equal(image.voxel_image_index.begin(), image.voxel_image_index.end(), index));
  }
}

// The C side's summary, computed here from the C++ decoder's result.
oic_c_summary Summarize(const OctreeImage& image) {
  oic_c_summary s{};
  s.version_major = 1;
  s.profile = static_cast<uint32_t>(image.profile);
  s.resolution = image.bvo.resolution();
  s.depth = static_cast<uint32_t>(image.bvo.depth());
  s.image_count = s.camera_count = static_cast<uint32_t>(image.cameras.size());
  s.has_tbvo = image.voxel_image_index.empty() ? 0 : 1;
  s.voxel_count = image.bvo.voxel_count();
  s.node_count = image.bvo.node_count();
  for (int level = 0; level <= image.bvo.depth(); ++level) {
    s.level_counts[level] = image.bvo.LevelNodeCount(level);
    for (const Voxel& v : image.bvo.CutToLevel(level).ToVoxels())
      s.level_coordinate_sums[level] += v.x + v.y + v.z;
  }
  for (size_t i = 0; i < image.cameras.size(); ++i) {
    const Camera& c = image.cameras[i];
    for (float f : c.position) s.camera_sum += f;
    for (float f : c.orientation) s.camera_sum += f;
    s.camera_sum += c.field_of_view[0] + c.field_of_view[1] + c.near_plane + c.far_plane;
    s.camera_size_sum += c.width + 2 * uint64_t{c.height} + (c.orthographic ? 4 : 0);
    const ReferenceImage& r = image.images[i];
    for (size_t p = 0; p < r.pixels.rgba.size(); ++p) s.pixel_sum += r.pixels.rgba[p] * (p % 7 + 1);
    s.alpha_images += r.has_alpha ? 1 : 0;
    s.jpeg_images += r.codec == ImageCodec::kJpeg ? 1 : 0;
  }
  for (size_t i = 0; i < image.voxel_image_index.size(); ++i)
    s.tbvo_sum += image.voxel_image_index[i] * (i % 5 + 1);
  return s;
}

void ExpectSameSummary(const oic_c_summary& c, const oic_c_summary& want) {
  EXPECT_EQ(c.status, OIC_OK);
  EXPECT_EQ(c.version_major, want.version_major);
  EXPECT_EQ(c.version_minor, want.version_minor);
  EXPECT_EQ(c.profile, want.profile);
  EXPECT_EQ(c.resolution, want.resolution);
  EXPECT_EQ(c.depth, want.depth);
  EXPECT_EQ(c.image_count, want.image_count);
  EXPECT_EQ(c.camera_count, want.camera_count);
  EXPECT_EQ(c.has_tbvo, want.has_tbvo);
  EXPECT_EQ(c.voxel_count, want.voxel_count);
  EXPECT_EQ(c.node_count, want.node_count);
  for (int level = 0; level < 17; ++level) {
    EXPECT_EQ(c.level_counts[level], want.level_counts[level]) << level;
    EXPECT_EQ(c.level_coordinate_sums[level], want.level_coordinate_sums[level]) << level;
  }
  EXPECT_EQ(c.camera_sum, want.camera_sum);
  EXPECT_EQ(c.camera_size_sum, want.camera_size_sum);
  EXPECT_EQ(c.pixel_sum, want.pixel_sum);
  EXPECT_EQ(c.alpha_images, want.alpha_images);
  EXPECT_EQ(c.jpeg_images, want.jpeg_images);
  EXPECT_EQ(c.tbvo_sum, want.tbvo_sum);
}

#ifdef OIC_TEST_SHARED_LIBRARY
// liboic_tests must exercise liboic.so, not a copy of c_api.cc that the static decoder could have brought in.
TEST(CApi, CallsBindToTheSharedLibrary) {
  Dl_info info{};
  ASSERT_NE(dladdr(reinterpret_cast<void*>(&oic_decode), &info), 0);
  EXPECT_NE(std::string(info.dli_fname).find("liboic.so.0"), std::string::npos) << info.dli_fname;
  ASSERT_NE(dladdr(reinterpret_cast<void*>(&oic_voxels_at_level), &info), 0);
  EXPECT_NE(std::string(info.dli_fname).find("liboic.so.0"), std::string::npos) << info.dli_fname;
  void* library = dlopen("liboic.so.0", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(library, nullptr);
  EXPECT_EQ(dlsym(library, "oic_decode"), reinterpret_cast<void*>(&oic_decode));
  dlclose(library);
}
#endif

TEST(CApi, DecodesAndReadsOut) {
  const Bvo bvo = Sample();
  for (Profile profile : {Profile::kRaw, Profile::kAfx, Profile::kCm}) {
    const std::vector<uint8_t> file = EncodeOctreeImage(bvo, EncodeOptions{profile}).value();
    oic_object* object = nullptr;
    char error[256] = "unset";
    ASSERT_EQ(oic_decode(file.data(), file.size(), nullptr, &object, error, sizeof error), OIC_OK) << error;
    EXPECT_EQ(oic_resolution(object), 77u);
    EXPECT_EQ(oic_depth(object), 7u);
    EXPECT_EQ(oic_voxel_count(object), bvo.voxel_count());
    ASSERT_EQ(oic_node_count(object), bvo.node_count());
    EXPECT_TRUE(std::equal(bvo.nodes().begin(), bvo.nodes().end(), oic_node_bytes(object)));
    double origin[3], scale = 0;
    oic_cube_mapping(object, origin, &scale);
    EXPECT_EQ(origin[2], 3.0);
    EXPECT_EQ(scale, 0.5);
    std::vector<uint32_t> xyz(3 * bvo.voxel_count());
    EXPECT_EQ(oic_voxels(object, xyz.data(), xyz.size() - 1), OIC_ERROR_INVALID_ARGUMENT);
    ASSERT_EQ(oic_voxels(object, xyz.data(), xyz.size()), OIC_OK);
    const std::vector<Voxel> voxels = bvo.ToVoxels();
    long long sum = 0;
    for (size_t i = 0; i < voxels.size(); ++i) {
      EXPECT_EQ(xyz[3 * i], voxels[i].x);
      EXPECT_EQ(xyz[3 * i + 1], voxels[i].y);
      EXPECT_EQ(xyz[3 * i + 2], voxels[i].z);
      sum += voxels[i].x + voxels[i].y + voxels[i].z;
    }
    oic_object_destroy(object);
    EXPECT_EQ(oic_c_sum_of_coordinates(file.data(), file.size()), sum);
  }
}

TEST(CApi, HeaderQueries) {
  const Bvo bvo = Sample();
  for (Profile profile : {Profile::kRaw, Profile::kAfx, Profile::kCm}) {
    const Decoded d(EncodeOctreeImage(bvo, EncodeOptions{profile}).value());
    ASSERT_EQ(d.status, OIC_OK) << d.error;
    uint32_t major = 99, minor = 99;
    ASSERT_EQ(oic_format_version(d.object, &major, &minor), OIC_OK);
    EXPECT_EQ(major, kVersionMajor);
    EXPECT_EQ(minor, kVersionMinor);
    EXPECT_EQ(static_cast<int>(oic_object_profile(d.object)), static_cast<int>(profile));
    EXPECT_EQ(oic_image_count(d.object), 0u);
    EXPECT_EQ(oic_camera_count(d.object), 0u);
    EXPECT_EQ(oic_has_voxel_image_index(d.object), 0);
    EXPECT_EQ(oic_voxel_image_index(d.object), nullptr);
    EXPECT_EQ(oic_image_rgba(d.object, 0), nullptr);
    ExpectSameOctree(d.object, bvo);
  }
}

// A later minor version is read, and reported as it is.
TEST(CApi, FormatVersionIsTheStreams) {
  std::vector<Chunk> chunks =
      SplitChunks(EncodeOctreeImage(Sample(), EncodeOptions{Profile::kRaw}).value()).value();
  ASSERT_EQ(chunks.front().type, kChunkHeader);
  constexpr FieldPlace kMinor = FieldPlaceOf<Header>(
      VisitHeaderFields, [](auto& h) -> auto& { return h.version_minor; });
  PutField(ChunkPayload(chunks, kChunkHeader), kMinor, 3);
  const Decoded d(AssembleChunks(chunks));
  ASSERT_EQ(d.status, OIC_OK) << d.error;
  uint32_t major = 0, minor = 0;
  ASSERT_EQ(oic_format_version(d.object, &major, &minor), OIC_OK);
  EXPECT_EQ(major, 1u);
  EXPECT_EQ(minor, 3u);
}

TEST(CApi, LevelCountsAndLevelOfDetailVoxels) {
  const Bvo bvo = Sample();
  const Decoded d(EncodeOctreeImage(bvo, EncodeOptions{Profile::kAfx}).value());
  ASSERT_EQ(d.status, OIC_OK) << d.error;
  ExpectSameOctree(d.object, bvo);
  // Hand-checked ends: one root, and the voxels.
  uint64_t counts[8];
  ASSERT_EQ(oic_level_counts(d.object, counts, 8), OIC_OK);
  EXPECT_EQ(counts[0], 1u);
  EXPECT_EQ(counts[7], bvo.voxel_count());
  // Level 1 of R = 77 (L = 7): cells of 64 voxels, so a grid of side 2.
  const std::vector<Voxel> level1 = CVoxelsAtLevel(d.object, 1, counts[1]);
  for (const Voxel& v : level1) EXPECT_TRUE(v.x < 2 && v.y < 2 && v.z < 2);
  // Buffers one value too small: refused, nothing written.
  uint64_t small[7] = {42, 42, 42, 42, 42, 42, 42};
  EXPECT_EQ(oic_level_counts(d.object, small, 7), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(small[0], 42u);
  std::vector<uint32_t> xyz(3 * counts[3], 7);
  EXPECT_EQ(oic_voxels_at_level(d.object, 3, xyz.data(), xyz.size() - 1), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(xyz[0], 7u);
  EXPECT_EQ(oic_voxels_at_level(d.object, 8, xyz.data(), xyz.size()), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_voxels_at_level(d.object, UINT32_MAX, xyz.data(), xyz.size()), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_voxels_at_level(d.object, 3, nullptr, xyz.size()), OIC_ERROR_INVALID_ARGUMENT);
}

// The committed edge cases: an empty octree (NULL buffers are fine with nothing to write), R = 1, depth 16.
TEST(CApi, CommittedStreamsMatchTheCppDecoder) {
  const fs::path bitstreams = fs::path(OIC_SOURCE_DIR) / "bitstreams";
  const fs::path dir = bitstreams / "valid";
  std::vector<fs::directory_entry> entries;
  for (const char* folder : {"valid", "malformed"}) {
    for (const auto& entry : fs::directory_iterator(bitstreams / folder)) entries.push_back(entry);
  }
  int decoded = 0, refused = 0;
  for (const auto& entry : entries) {
    if (entry.path().extension() != ".oic") continue;
    const std::string name = entry.path().filename().string();
    const std::vector<uint8_t> bytes = ReadFileBytes(entry.path());
    const auto want = DecodeOctreeImage(bytes);
    const Decoded from_file(entry.path().string());
    const Decoded from_memory(bytes);
    if (!want.ok()) {
      ++refused;
      EXPECT_NE(from_file.status, OIC_OK) << name;
      EXPECT_EQ(from_file.status, from_memory.status) << name;
      EXPECT_EQ(from_file.object, nullptr) << name;
      // The same message, with the file named in front.
      EXPECT_EQ(std::string(from_file.error), StrCat(StatusCodeName(want.status().code()), ": '",
                                                     entry.path().string(), "': ", want.status().message())
                                                  .substr(0, sizeof from_file.error - 1))
          << name;
      EXPECT_EQ(std::string(from_memory.error),
                want.status().ToString().substr(0, sizeof from_memory.error - 1));
      continue;
    }
    ++decoded;
    ASSERT_EQ(from_file.status, OIC_OK) << name << ": " << from_file.error;
    ASSERT_EQ(from_memory.status, OIC_OK) << name << ": " << from_memory.error;
    ExpectSameOctree(from_file.object, want->bvo);
    ExpectSameViews(from_file.object, *want);
    oic_c_summary c;
    oic_c_summarize(nullptr, 0, entry.path().string().c_str(), &c);
    oic_c_summary want_summary = Summarize(*want);
    want_summary.version_minor =
        ParseContainer(bytes, DecodeLimits{}).value().header.version_minor;  // 1.1 too
    ExpectSameSummary(c, want_summary);
    if (want->bvo.empty()) {
      EXPECT_EQ(oic_voxels(from_file.object, nullptr, 0), OIC_OK) << name;
      EXPECT_EQ(oic_voxels_at_level(from_file.object, 0, nullptr, 0), OIC_OK) << name;
    }
  }
  EXPECT_GE(decoded, 20);
  EXPECT_GE(refused, 89);
  // From bitstreams/manifest.json.
  const Decoded torus((dir / "torus_r64_afx.oic").string());
  ASSERT_EQ(torus.status, OIC_OK) << torus.error;
  EXPECT_EQ(oic_voxel_count(torus.object), 10952u);
  EXPECT_EQ(oic_node_count(torus.object), 3585u);
  EXPECT_EQ(oic_object_profile(torus.object), OIC_PROFILE_AFX);
  const Decoded raw((dir / "torus_r64_raw.oic").string());
  EXPECT_EQ(oic_object_profile(raw.object), OIC_PROFILE_RAW);
  const Decoded empty((dir / "empty_r256_afx.oic").string());
  uint64_t counts[9];
  ASSERT_EQ(oic_level_counts(empty.object, counts, 9), OIC_OK);
  for (uint64_t c : counts) EXPECT_EQ(c, 0u);
}

TEST(CApi, CamerasImagesAndVoxelImageIndex) {
  const std::vector<uint8_t>& stream = ViewsStream();
  const OctreeImage want = DecodeOctreeImage(stream).value();
  ASSERT_EQ(want.cameras.size(), 6u);
  ASSERT_FALSE(want.voxel_image_index.empty());
  const Decoded d(stream);
  ASSERT_EQ(d.status, OIC_OK) << d.error;
  ExpectSameOctree(d.object, want.bvo);
  ExpectSameViews(d.object, want);
  oic_camera c{};
  ASSERT_EQ(oic_camera_at(d.object, 0, &c), OIC_OK);
  EXPECT_EQ(c.orthographic, 1u);  // box6
  EXPECT_EQ(c.width, 16u);
  EXPECT_EQ(c.height, 16u);
  EXPECT_GT(c.far_plane, c.near_plane);
  uint32_t width = 0;
  int has_alpha = 0;
  oic_image_codec codec = OIC_IMAGE_CODEC_JPEG;
  ASSERT_EQ(oic_image_info(d.object, 5, &width, nullptr, &has_alpha, &codec), OIC_OK);
  EXPECT_EQ(width, 16u);
  EXPECT_EQ(has_alpha, 1);
  EXPECT_EQ(codec, OIC_IMAGE_CODEC_PNG);
  // Some pixel is covered, some is not: real pixels, not a blank buffer.
  const uint8_t* rgba = oic_image_rgba(d.object, 0);
  bool covered = false, uncovered = false;
  for (size_t p = 0; p < 16 * 16; ++p) (rgba[4 * p + 3] ? covered : uncovered) = true;
  EXPECT_TRUE(covered && uncovered);
  // Every index names one of the images.
  const uint8_t* index = oic_voxel_image_index(d.object);
  for (uint64_t i = 0; i < oic_voxel_count(d.object); ++i) ASSERT_LT(index[i], 6) << i;
  // Out of range.
  EXPECT_EQ(oic_camera_at(d.object, 6, &c), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_camera_at(d.object, UINT32_MAX, &c), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_image_info(d.object, 6, &width, nullptr, nullptr, nullptr), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_image_rgba(d.object, 6), nullptr);
  // The same, read from C.
  oic_c_summary s;
  ASSERT_EQ(oic_c_summary_size(), sizeof s);
  oic_c_summarize(stream.data(), stream.size(), nullptr, &s);
  ExpectSameSummary(s, Summarize(want));
  EXPECT_EQ(s.alpha_images, 6u);
  EXPECT_GT(s.tbvo_sum, 0u);
  EXPECT_EQ(oic_c_argument_checks(stream.data(), stream.size()), 0) << "c_api_check.c line";
}

TEST(CApi, PerspectiveCamerasAndJpegImages) {
  EncodeOptions options;
  options.image_codec = ImageCodec::kJpeg;
  options.profile = Profile::kRaw;
  RigSpec sphere;
  sphere.kind = RigSpec::Kind::kSphere;
  sphere.count = 3;
  const std::vector<uint8_t> stream = EncodeOctreeImage(Views(sphere, false), options).value();
  const OctreeImage want = DecodeOctreeImage(stream).value();
  const Decoded d(stream);
  ASSERT_EQ(d.status, OIC_OK) << d.error;
  EXPECT_EQ(oic_object_profile(d.object), OIC_PROFILE_RAW);
  ExpectSameViews(d.object, want);
  ASSERT_EQ(oic_camera_count(d.object), 3u);
  for (uint32_t i = 0; i < 3; ++i) {
    oic_camera c{};
    ASSERT_EQ(oic_camera_at(d.object, i, &c), OIC_OK);
    EXPECT_EQ(c.orthographic, 0u);
    EXPECT_GT(c.field_of_view[0], 0.0f);
    EXPECT_LT(c.field_of_view[0], 3.1416f);
    oic_image_codec codec = OIC_IMAGE_CODEC_PNG;
    int has_alpha = 0;
    ASSERT_EQ(oic_image_info(d.object, i, nullptr, nullptr, &has_alpha, &codec), OIC_OK);
    EXPECT_EQ(codec, OIC_IMAGE_CODEC_JPEG);
    EXPECT_EQ(has_alpha, 1);  // a separate alpha plane
  }
  EXPECT_EQ(oic_has_voxel_image_index(d.object), 0);
  oic_c_summary s;
  oic_c_summarize(stream.data(), stream.size(), nullptr, &s);
  ExpectSameSummary(s, Summarize(want));
  EXPECT_EQ(s.jpeg_images, 3u);
}

TEST(CApi, ReportsErrorsWithCodesAndMessages) {
  const std::vector<uint8_t> file = EncodeOctreeImage(Sample(), EncodeOptions{Profile::kRaw}).value();
  oic_object* object = reinterpret_cast<oic_object*>(0x1);
  char error[256];
  EXPECT_EQ(oic_decode(file.data(), file.size() - 1, nullptr, &object, error, sizeof error),
            OIC_ERROR_TRUNCATED);
  EXPECT_EQ(object, nullptr);
  EXPECT_NE(std::string(error).find("truncated"), std::string::npos) << error;
  std::vector<uint8_t> bad = file;
  bad[0] = 0;
  EXPECT_EQ(oic_decode(bad.data(), bad.size(), nullptr, &object, error, sizeof error), OIC_ERROR_CORRUPT);
  EXPECT_STREQ(error, "corrupt: not an .oic file (bad magic)");
  char tiny[8];
  EXPECT_EQ(oic_decode(bad.data(), bad.size(), nullptr, &object, tiny, sizeof tiny), OIC_ERROR_CORRUPT);
  EXPECT_STREQ(tiny, "corrupt");  // cut to fit, always terminated
  char one[1] = {'x'};
  EXPECT_EQ(oic_decode(bad.data(), bad.size(), nullptr, &object, one, sizeof one), OIC_ERROR_CORRUPT);
  EXPECT_EQ(one[0], '\0');
  EXPECT_EQ(oic_decode(file.data(), file.size(), nullptr, nullptr, nullptr, 0), OIC_ERROR_INVALID_ARGUMENT);
  object = reinterpret_cast<oic_object*>(0x1);
  EXPECT_EQ(oic_decode(nullptr, 10, nullptr, &object, error, sizeof error), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(object, nullptr);
  EXPECT_NE(std::string(error).find("must not be NULL"), std::string::npos) << error;
  EXPECT_EQ(oic_decode(nullptr, 0, nullptr, &object, error, sizeof error), OIC_ERROR_TRUNCATED);
  EXPECT_EQ(oic_c_sum_of_coordinates(bad.data(), bad.size()), -1 - OIC_ERROR_CORRUPT);

  oic_limits limits;
  oic_default_limits(&limits);
  EXPECT_GT(limits.max_nodes, 0u);
  limits.max_voxels = 10;
  EXPECT_EQ(oic_decode(file.data(), file.size(), &limits, &object, error, sizeof error),
            OIC_ERROR_LIMIT_EXCEEDED);
  EXPECT_STREQ(oic_status_string(OIC_ERROR_LIMIT_EXCEEDED), "limit exceeded");
  EXPECT_STREQ(oic_status_string(OIC_ERROR_IO), "i/o error");
  EXPECT_STREQ(oic_status_string(OIC_ERROR_OUT_OF_MEMORY), "out of memory");
  EXPECT_STREQ(oic_status_string(OIC_ERROR_INTERNAL), "internal error");
  EXPECT_TRUE(std::regex_match(oic_version_string(), std::regex("[0-9]+\\.[0-9]+\\.[0-9]+")))
      << oic_version_string();
#ifdef OIC_TEST_VERSION
  EXPECT_STREQ(oic_version_string(), OIC_TEST_VERSION);
#endif
}

TEST(CApi, DecodesFiles) {
  const TestFolder folder;
  const std::vector<uint8_t>& stream = ViewsStream();
  const std::string path = folder.Write("views.oic", stream);
  const OctreeImage want = DecodeOctreeImage(stream).value();
  {
    const Decoded d(path);
    ASSERT_EQ(d.status, OIC_OK) << d.error;
    ExpectSameOctree(d.object, want.bvo);
    ExpectSameViews(d.object, want);
  }
  // Missing, a directory, NULL.
  const std::string missing = folder.Path("missing.oic");
  {
    const Decoded d(missing);
    EXPECT_EQ(d.status, OIC_ERROR_IO);
    EXPECT_EQ(d.object, nullptr);
    EXPECT_EQ(std::string(d.error), "i/o error: cannot open '" + missing + "': No such file or directory");
  }
  {
    const Decoded d(folder.dir().string());
    EXPECT_EQ(d.status, OIC_ERROR_IO);
    EXPECT_NE(std::string(d.error).find("'" + folder.dir().string() + "'"), std::string::npos) << d.error;
  }
  oic_object* object = reinterpret_cast<oic_object*>(0x1);
  char error[64];
  EXPECT_EQ(oic_decode_file(nullptr, nullptr, &object, error, sizeof error), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(object, nullptr);
  EXPECT_EQ(oic_decode_file(path.c_str(), nullptr, nullptr, error, sizeof error), OIC_ERROR_INVALID_ARGUMENT);
  // A corrupt file: the decoder's message, the file named.
  std::vector<uint8_t> bad = stream;
  bad[bad.size() / 2] ^= 0x40;
  const std::string bad_path = folder.Write("bad.oic", bad);
  {
    const Decoded d(bad_path);
    EXPECT_EQ(d.status, OIC_ERROR_CORRUPT);
    EXPECT_EQ(std::string(d.error).rfind("corrupt: '" + bad_path + "': ", 0), 0u) << d.error;
    EXPECT_NE(std::string(d.error).find("CRC"), std::string::npos) << d.error;
  }
  // Not a regular file: read to its end (here at once).
  {
    const Decoded d(std::string("/dev/null"));
    EXPECT_EQ(d.status, OIC_ERROR_TRUNCATED) << d.error;
  }
}

// A file is refused by its size, before it is read; a stream without a size (a device) once it passes the
// limit.
TEST(CApi, FileSizeIsBoundedByTheMemoryLimit) {
  const TestFolder folder;
  const std::vector<uint8_t>& stream = ViewsStream();
  const std::string path = folder.Write("views.oic", stream);
  oic_limits limits;
  oic_default_limits(&limits);
  limits.max_memory_bytes = stream.size() - 1;
  {
    const Decoded d(path, &limits);
    EXPECT_EQ(d.status, OIC_ERROR_LIMIT_EXCEEDED);
    EXPECT_EQ(std::string(d.error),
              StrCat("limit exceeded: file '", path, "' is ", stream.size(),
                     " bytes, more than the memory limit of ", stream.size() - 1, " bytes"));
  }
  // A sparse 64 GiB file under the default 4 GiB: refused at once, not read (that would take minutes and the
  // memory of the machine).
  const std::string huge = folder.Write("huge.oic", stream);
  fs::resize_file(huge, uint64_t{64} << 30);
  {
    const Decoded d(huge);
    EXPECT_EQ(d.status, OIC_ERROR_LIMIT_EXCEEDED);
    EXPECT_EQ(std::string(d.error),
              StrCat("limit exceeded: file '", huge, "' is ", uint64_t{64} << 30,
                     " bytes, more than the memory limit of ", DecodeLimits{}.max_memory_bytes, " bytes"));
  }
  limits.max_memory_bytes = 1000;
  {
    const Decoded d(std::string("/dev/zero"), &limits);
    EXPECT_EQ(d.status, OIC_ERROR_LIMIT_EXCEEDED) << d.error;
    EXPECT_NE(std::string(d.error).find("'/dev/zero' is 1001 bytes"), std::string::npos) << d.error;
  }
  // Fits: the same limit as the decode itself then applies.
  oic_default_limits(&limits);
  limits.max_memory_bytes = stream.size();
  {
    const Decoded d(path, &limits);
    EXPECT_EQ(d.status, OIC_ERROR_LIMIT_EXCEEDED);
    EXPECT_NE(std::string(d.error).find("exceed the memory limit"), std::string::npos) << d.error;
  }
}

TEST(CApi, Limits) {
  oic_limits limits;
  std::memset(&limits, 0xFF, sizeof limits);
  oic_default_limits(&limits);
  const DecodeLimits defaults;
  EXPECT_EQ(limits.struct_size, sizeof(oic_limits));
  EXPECT_EQ(limits.struct_size, 48u);
  EXPECT_EQ(limits.max_depth, static_cast<uint32_t>(defaults.max_depth));
  EXPECT_EQ(limits.max_depth, 16u);
  EXPECT_EQ(limits.max_nodes, defaults.max_nodes);
  EXPECT_EQ(limits.max_voxels, defaults.max_voxels);
  EXPECT_EQ(limits.max_images, defaults.max_images);
  EXPECT_EQ(limits.max_image_pixels, defaults.max_image_pixels);
  EXPECT_EQ(limits.max_memory_bytes, defaults.max_memory_bytes);
  EXPECT_EQ(limits.reserved, 0u);
  oic_limits init;
  std::memset(&init, 0xFF, sizeof init);
  ASSERT_EQ(oic_limits_init(&init, sizeof init), OIC_OK);
  EXPECT_EQ(std::memcmp(&init, &limits, sizeof init), 0);
  // Sizes the library does not know: refused, nothing written.
  std::memset(&init, 0xFF, sizeof init);
  EXPECT_EQ(oic_limits_init(&init, sizeof init - 8), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_limits_init(&init, sizeof init + 8), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_limits_init(&init, 0), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(init.struct_size, 0xFFFFFFFFu);
  EXPECT_EQ(oic_limits_init(nullptr, sizeof init), OIC_ERROR_INVALID_ARGUMENT);
  oic_default_limits(nullptr);  // no crash

  const std::vector<uint8_t>& stream = ViewsStream();  // R = 32: depth 5; 6 images of 16 x 16
  const TestFolder folder;
  const std::string path = folder.Write("views.oic", stream);
  // Each limit, just below what the stream needs and at it, from memory and from the file.
  struct Case {
    const char* what;
    void (*lower)(oic_limits&);
    void (*meet)(oic_limits&);
    const char* message;
  };
  const Case cases[] = {
      {"max_depth", [](oic_limits& l) { l.max_depth = 4; }, [](oic_limits& l) { l.max_depth = 5; },
       "needs 5 octree levels"},
      {"max_images", [](oic_limits& l) { l.max_images = 5; }, [](oic_limits& l) { l.max_images = 6; },
       "reference images exceed"},
      {"max_image_pixels", [](oic_limits& l) { l.max_image_pixels = 255; },
       [](oic_limits& l) { l.max_image_pixels = 256; }, "CAMS"},
      {"max_voxels", [](oic_limits& l) { l.max_voxels = 10; }, [](oic_limits& l) { l.max_voxels = 1u << 20; },
       "voxels exceed"},
      {"max_nodes", [](oic_limits& l) { l.max_nodes = 10; }, [](oic_limits& l) { l.max_nodes = 1u << 20; },
       "nodes exceed"},
  };
  for (const Case& c : cases) {
    oic_limits l;
    oic_default_limits(&l);
    c.lower(l);
    for (const bool from_file : {false, true}) {
      const auto refused =
          from_file ? std::make_unique<Decoded>(path, &l) : std::make_unique<Decoded>(stream, &l);
      EXPECT_EQ(refused->status, OIC_ERROR_LIMIT_EXCEEDED) << c.what << ": " << refused->error;
      EXPECT_EQ(refused->object, nullptr);
      EXPECT_NE(std::string(refused->error).find(c.message), std::string::npos)
          << c.what << ": " << refused->error;
    }
    c.meet(l);
    const Decoded fits(stream, &l);
    EXPECT_EQ(fits.status, OIC_OK) << c.what << ": " << fits.error;
  }
  // A depth limit beyond the format's maximum is the maximum.
  oic_limits deep;
  oic_default_limits(&deep);
  deep.max_depth = UINT32_MAX;
  const Decoded sparse((fs::path(OIC_SOURCE_DIR) / "bitstreams/valid/sparse_r65536_afx.oic").string(), &deep);
  EXPECT_EQ(sparse.status, OIC_OK) << sparse.error;
  EXPECT_EQ(oic_depth(sparse.object), 16u);
  deep.max_depth = 0;
  const Decoded one_voxel((fs::path(OIC_SOURCE_DIR) / "bitstreams/valid/one_voxel_r1_afx.oic").string(),
                          &deep);
  EXPECT_EQ(one_voxel.status, OIC_OK) << one_voxel.error;
  const Decoded too_deep(stream, &deep);
  EXPECT_EQ(too_deep.status, OIC_ERROR_LIMIT_EXCEEDED);

  // A struct the caller did not fill: refused, saying how to fill it.
  oic_limits unset{};
  unset.max_depth = 16;
  const Decoded refused(stream, &unset);
  EXPECT_EQ(refused.status, OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(refused.error).find("struct_size is 0"), std::string::npos) << refused.error;
  const Decoded refused_file(path, &unset);
  EXPECT_EQ(refused_file.status, OIC_ERROR_INVALID_ARGUMENT);
  oic_default_limits(&unset);
  unset.struct_size = sizeof unset + 8;
  const Decoded larger(stream, &unset);
  EXPECT_EQ(larger.status, OIC_ERROR_INVALID_ARGUMENT);
}

TEST(CApi, NullObjectIsSafe) {
  EXPECT_EQ(oic_resolution(nullptr), 0u);
  EXPECT_EQ(oic_depth(nullptr), 0u);
  EXPECT_EQ(oic_voxel_count(nullptr), 0u);
  EXPECT_EQ(oic_node_count(nullptr), 0u);
  EXPECT_EQ(oic_node_bytes(nullptr), nullptr);
  EXPECT_EQ(oic_image_count(nullptr), 0u);
  EXPECT_EQ(oic_camera_count(nullptr), 0u);
  EXPECT_EQ(oic_has_voxel_image_index(nullptr), 0);
  EXPECT_EQ(oic_voxel_image_index(nullptr), nullptr);
  EXPECT_EQ(oic_image_rgba(nullptr, 0), nullptr);
  EXPECT_EQ(oic_object_profile(nullptr), OIC_PROFILE_RAW);
  uint32_t major = 7;
  EXPECT_EQ(oic_format_version(nullptr, &major, nullptr), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(major, 7u);
  double origin[3] = {5, 5, 5}, scale = 5;
  oic_cube_mapping(nullptr, origin, &scale);
  EXPECT_EQ(scale, 5.0);
  uint64_t counts[17];
  EXPECT_EQ(oic_level_counts(nullptr, counts, 17), OIC_ERROR_INVALID_ARGUMENT);
  uint32_t xyz[3];
  EXPECT_EQ(oic_voxels(nullptr, xyz, 3), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_voxels_at_level(nullptr, 0, xyz, 3), OIC_ERROR_INVALID_ARGUMENT);
  oic_camera camera;
  EXPECT_EQ(oic_camera_at(nullptr, 0, &camera), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_image_info(nullptr, 0, nullptr, nullptr, nullptr, nullptr), OIC_ERROR_INVALID_ARGUMENT);
  oic_object_destroy(nullptr);
}

// ---- Voxel colours ----

// What the C API colours a cut with, computed here from the C++ decoder's result with the same functions
// oicdec uses.
struct CutColours {
  std::vector<int32_t> chosen;
  std::vector<uint8_t> rgba;
};
CutColours CppColours(const OctreeImage& image, int level) {
  const Bvo cut = image.bvo.CutToLevel(level);
  const Bvo& bvo = level == image.bvo.depth() ? image.bvo : cut;
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  CutColours out;
  out.chosen = ChooseVoxelImages(image, level, voxels, bvo.mapping()).value();
  out.rgba = ColourVoxelsFromImages(voxels, bvo.mapping(), image.cameras, image.images, out.chosen);
  return out;
}

CutColours CColours(const oic_object* object, uint32_t level) {
  std::vector<uint64_t> counts(oic_depth(object) + 1);
  EXPECT_EQ(oic_level_counts(object, counts.data(), counts.size()), OIC_OK);
  CutColours out;
  out.rgba.resize(4 * counts[level]);
  out.chosen.resize(counts[level]);
  EXPECT_EQ(oic_voxel_colours_at_level(object, level, out.rgba.data(), out.rgba.size()), OIC_OK) << level;
  EXPECT_EQ(oic_voxel_chosen_images_at_level(object, level, out.chosen.data(), out.chosen.size()), OIC_OK)
      << level;
  return out;
}

// A stream of six box6 views (PNG) without a TBVO: the colours come from the best-view search.
const std::vector<uint8_t>& ViewsStreamWithoutTbvo() {
  static const std::vector<uint8_t> stream = PngViewsStream(false);
  return stream;
}

TEST(CApi, VoxelColoursAreTheDecodersAtEveryLevel) {
  const std::vector<uint8_t> bare = EncodeOctreeImage(Sample(), EncodeOptions{}).value();
  for (const std::vector<uint8_t>* stream : {&ViewsStream(), &ViewsStreamWithoutTbvo()}) {
    const OctreeImage want = DecodeOctreeImage(*stream).value();
    const Decoded d(*stream);
    ASSERT_EQ(d.status, OIC_OK) << d.error;
    uint64_t want_colour_sum = 0, want_image_sum = 0;
    for (int level = 0; level <= want.bvo.depth(); ++level) {
      const CutColours cpp = CppColours(want, level);
      const CutColours c = CColours(d.object, static_cast<uint32_t>(level));
      EXPECT_EQ(c.rgba, cpp.rgba) << level;
      EXPECT_EQ(c.chosen, cpp.chosen) << level;
      for (size_t i = 0; i < cpp.rgba.size(); ++i) want_colour_sum += cpp.rgba[i] * (i % 7 + 1);
      for (size_t i = 0; i < cpp.chosen.size(); ++i)
        want_image_sum += static_cast<uint64_t>(cpp.chosen[i] + 1) * (i % 5 + 1);
    }
    // The full-depth calls; with a TBVO, its index.
    std::vector<uint8_t> rgba(4 * want.bvo.voxel_count());
    std::vector<int32_t> chosen(want.bvo.voxel_count());
    ASSERT_EQ(oic_voxel_colours(d.object, rgba.data(), rgba.size()), OIC_OK);
    ASSERT_EQ(oic_voxel_chosen_images(d.object, chosen.data(), chosen.size()), OIC_OK);
    EXPECT_EQ(rgba, CppColours(want, want.bvo.depth()).rgba);
    if (!want.voxel_image_index.empty()) {
      EXPECT_TRUE(std::equal(chosen.begin(), chosen.end(), want.voxel_image_index.begin(),
                             want.voxel_image_index.end()));
    }
    // Some voxels take real pixels: not every colour is the grey of a voxel no image covers.
    EXPECT_NE(std::count(rgba.begin(), rgba.end(), 128), static_cast<std::ptrdiff_t>(3 * rgba.size() / 4));
    // The same from C, with its argument checks.
    uint64_t colour_sum = 0, image_sum = 0;
    EXPECT_EQ(oic_c_voxel_colour_checks(stream->data(), stream->size(), bare.data(), bare.size(), &colour_sum,
                                        &image_sum),
              0)
        << "c_api_check.c line";
    EXPECT_EQ(colour_sum, want_colour_sum);
    EXPECT_EQ(image_sum, want_image_sum);
  }
}

TEST(CApi, VoxelColourArgumentChecks) {
  const Decoded d(ViewsStream());
  ASSERT_EQ(d.status, OIC_OK) << d.error;
  const uint64_t n = oic_voxel_count(d.object);
  const uint32_t depth = oic_depth(d.object);
  std::vector<uint8_t> rgba(4 * n, 9);
  std::vector<int32_t> chosen(n, 9);
  EXPECT_EQ(oic_voxel_colours(nullptr, rgba.data(), rgba.size()), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_voxel_chosen_images(nullptr, chosen.data(), chosen.size()), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_voxel_colours(d.object, rgba.data(), rgba.size() - 1), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_voxel_colours(d.object, nullptr, rgba.size()), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_voxel_chosen_images(d.object, chosen.data(), chosen.size() - 1), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_voxel_colours_at_level(d.object, depth + 1, rgba.data(), rgba.size()),
            OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_voxel_chosen_images_at_level(d.object, UINT32_MAX, chosen.data(), chosen.size()),
            OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(std::count(rgba.begin(), rgba.end(), 9), static_cast<std::ptrdiff_t>(rgba.size()));
  EXPECT_EQ(std::count(chosen.begin(), chosen.end(), 9), static_cast<std::ptrdiff_t>(chosen.size()));
  // No reference images: nothing to colour from, whatever the buffer.
  const Decoded bare(EncodeOctreeImage(Sample(), EncodeOptions{}).value());
  ASSERT_EQ(bare.status, OIC_OK) << bare.error;
  std::vector<uint8_t> big(4 * oic_voxel_count(bare.object));
  EXPECT_EQ(oic_voxel_colours(bare.object, big.data(), big.size()), OIC_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(oic_voxel_colours_at_level(bare.object, 0, big.data(), big.size()), OIC_ERROR_INVALID_ARGUMENT);
  // An empty octree with images: nothing to write, so NULL is fine.
  const Decoded empty((fs::path(OIC_SOURCE_DIR) / "bitstreams/valid/empty_r8_png_images.oic").string());
  ASSERT_EQ(empty.status, OIC_OK) << empty.error;
  EXPECT_EQ(oic_voxel_colours(empty.object, nullptr, 0), OIC_OK);
  EXPECT_EQ(oic_voxel_chosen_images_at_level(empty.object, 1, nullptr, 0), OIC_OK);
}

// 4096 cameras (the default image limit) and over 2^18 voxels without a TBVO: more (voxel, camera) pairs than
// the best-view search takes (2^30), refused, where a coarse cut is coloured.
TEST(CApi, VoxelColoursRefuseTooManyViewPairs) {
  const OctreeImage views = Views(RigSpec{}, false);
  OctreeImage image;
  const std::vector<Voxel> voxels = SolidCubeVoxels(66);
  image.bvo = Bvo::FromVoxels(128, voxels).value();
  image.bvo.set_mapping({views.bvo.mapping().origin, views.bvo.mapping().scale / 4});
  for (size_t i = 0; i < 4096; ++i) {
    image.cameras.push_back(views.cameras[i % views.cameras.size()]);
    image.images.push_back(views.images[i % views.images.size()]);
  }
  EncodeOptions options;
  options.image_codec = ImageCodec::kPng;
  const Decoded d(EncodeOctreeImage(image, options).value());
  ASSERT_EQ(d.status, OIC_OK) << d.error;
  ASSERT_GT(oic_voxel_count(d.object) * 4096, uint64_t{1} << 30);
  std::vector<uint8_t> rgba(4 * voxels.size(), 9);
  EXPECT_EQ(oic_voxel_colours(d.object, rgba.data(), rgba.size()), OIC_ERROR_LIMIT_EXCEEDED);
  std::vector<int32_t> chosen(voxels.size(), 9);
  EXPECT_EQ(oic_voxel_chosen_images(d.object, chosen.data(), chosen.size()), OIC_ERROR_LIMIT_EXCEEDED);
  EXPECT_EQ(std::count(rgba.begin(), rgba.end(), 9), static_cast<std::ptrdiff_t>(rgba.size()));
  EXPECT_EQ(chosen[0], 9);
  EXPECT_EQ(oic_voxel_colours_at_level(d.object, 1, rgba.data(), rgba.size()), OIC_OK);
}

#ifdef OIC_OICDEC
// What oicdec writes to a binary PLY with --index-property: each vertex's colour (RGBA, alpha 255 when the
// PLY has none) and image index.
struct PlyVertices {
  uint64_t count = 0;
  bool has_alpha = false;
  std::vector<uint8_t> rgba;
  std::vector<int32_t> image_index;
};
PlyVertices ReadPlyVertices(const std::vector<uint8_t>& ply) {
  const std::string text(ply.begin(), ply.end());
  const size_t end = text.find("end_header\n");
  EXPECT_NE(end, std::string::npos);
  std::istringstream header(text.substr(0, end));
  PlyVertices out;
  size_t record = 0;
  std::map<std::string, size_t> offset;
  for (std::string line; std::getline(header, line);) {
    std::istringstream words(line);
    std::string word, type, name;
    words >> word;
    if (word == "element") {
      words >> name >> out.count;
    } else if (word == "property") {
      words >> type >> name;
      offset[name] = record;
      record += type == "uchar" ? 1 : type == "double" ? 8 : 4;
    }
  }
  out.has_alpha = offset.contains("alpha");
  const uint8_t* data = ply.data() + end + std::strlen("end_header\n");
  EXPECT_EQ(ply.size() - (end + std::strlen("end_header\n")), out.count * record);
  for (uint64_t i = 0; i < out.count; ++i) {
    const uint8_t* v = data + i * record;
    out.rgba.insert(out.rgba.end(), {v[offset.at("red")], v[offset.at("green")], v[offset.at("blue")],
                                     out.has_alpha ? v[offset.at("alpha")] : uint8_t{255}});
    int32_t index = 0;
    std::memcpy(&index, v + offset.at("image_index"), sizeof index);
    out.image_index.push_back(index);
  }
  return out;
}

// The embedder's colours are oicdec's, byte for byte: every valid conformance stream with images, at every
// level and without --level.
TEST(CApi, VoxelColoursAreWhatOicdecWritesToPly) {
  const TestFolder folder;
  const std::string ply = folder.Path("out.ply");
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(OIC_SOURCE_DIR) / "bitstreams/valid")) {
    const std::string stream = entry.path().string();
    const Decoded d(stream);
    // A build without AV1 (OIC_WITH_AV1=OFF) refuses the AV1 stream, and so does its oicdec.
    if (d.status == OIC_ERROR_UNSUPPORTED && std::strstr(d.error, "AV1: ") != nullptr) continue;
    ASSERT_EQ(d.status, OIC_OK) << stream << ": " << d.error;
    if (oic_image_count(d.object) == 0) continue;
    const uint32_t depth = oic_depth(d.object);
    for (int level = -1; level <= static_cast<int>(depth); ++level) {
      const std::string command = StrCat(OIC_OICDEC, " -q '", stream, "' -o '", ply, "' --index-property",
                                         level >= 0 ? StrCat(" --level ", level) : std::string());
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
      const PlyVertices want = ReadPlyVertices(ReadFileBytes(ply));
      CutColours c;
      c.rgba.resize(4 * want.count);
      c.chosen.resize(want.count);
      if (level < 0) {
        ASSERT_EQ(oic_voxel_colours(d.object, c.rgba.data(), c.rgba.size()), OIC_OK) << command;
        ASSERT_EQ(oic_voxel_chosen_images(d.object, c.chosen.data(), c.chosen.size()), OIC_OK) << command;
      } else {
        c = CColours(d.object, static_cast<uint32_t>(level));
      }
      EXPECT_EQ(c.rgba, want.rgba) << command;
      EXPECT_EQ(c.chosen, want.image_index) << command;
      ++compared;
    }
  }
  EXPECT_GE(compared, 40);
}
#endif

// ---- oic/oic.hpp ----

TEST(CxxApi, ReadsWhatTheCApiReads) {
  const std::vector<uint8_t>& stream = ViewsStream();
  const OctreeImage want = DecodeOctreeImage(stream).value();
  const api::Object object = api::Object::Decode(stream);
  ASSERT_TRUE(object);
  EXPECT_EQ(object.format_version().major, 1u);
  EXPECT_EQ(object.format_version().minor, 0u);
  EXPECT_EQ(object.profile(), OIC_PROFILE_AFX);
  EXPECT_EQ(object.resolution(), want.bvo.resolution());
  EXPECT_EQ(object.depth(), static_cast<uint32_t>(want.bvo.depth()));
  EXPECT_EQ(object.cube_mapping().origin, want.bvo.mapping().origin);
  EXPECT_EQ(object.cube_mapping().scale, want.bvo.mapping().scale);
  EXPECT_EQ(object.voxel_count(), want.bvo.voxel_count());
  EXPECT_EQ(object.node_count(), want.bvo.node_count());
  EXPECT_TRUE(std::ranges::equal(object.node_bytes(), want.bvo.nodes()));
  const std::vector<uint64_t> counts = object.level_counts();
  ASSERT_EQ(counts.size(), static_cast<size_t>(want.bvo.depth()) + 1);
  for (int level = 0; level <= want.bvo.depth(); ++level) {
    EXPECT_EQ(counts[level], want.bvo.LevelNodeCount(level));
    const std::vector<Voxel> cut = want.bvo.CutToLevel(level).ToVoxels();
    const std::vector<api::Voxel> got = object.voxels_at_level(static_cast<uint32_t>(level));
    ASSERT_EQ(got.size(), cut.size());
    for (size_t i = 0; i < cut.size(); ++i) ASSERT_EQ((Voxel{got[i].x, got[i].y, got[i].z}), cut[i]);
  }
  const std::vector<api::Voxel> voxels = object.voxels();
  const std::vector<Voxel> want_voxels = want.bvo.ToVoxels();
  ASSERT_EQ(voxels.size(), want_voxels.size());
  for (size_t i = 0; i < voxels.size(); ++i)
    ASSERT_EQ((Voxel{voxels[i].x, voxels[i].y, voxels[i].z}), want_voxels[i]);
  ASSERT_EQ(object.camera_count(), 6u);
  ASSERT_EQ(object.image_count(), 6u);
  const std::vector<oic_camera> cameras = object.cameras();
  ASSERT_EQ(cameras.size(), 6u);
  for (uint32_t i = 0; i < 6; ++i) {
    EXPECT_EQ(cameras[i].position[0], want.cameras[i].position[0]);
    EXPECT_EQ(cameras[i].orientation[3], want.cameras[i].orientation[3]);
    EXPECT_EQ(cameras[i].width, want.cameras[i].width);
    const api::ImageInfo info = object.image_info(i);
    EXPECT_EQ(info.width, want.images[i].pixels.width);
    EXPECT_EQ(info.height, want.images[i].pixels.height);
    EXPECT_TRUE(info.has_alpha);
    EXPECT_EQ(info.codec, OIC_IMAGE_CODEC_PNG);
    EXPECT_TRUE(std::ranges::equal(object.image_rgba(i), want.images[i].pixels.rgba));
  }
  EXPECT_TRUE(object.has_voxel_image_index());
  EXPECT_TRUE(std::ranges::equal(object.voxel_image_index(), want.voxel_image_index));
  for (uint32_t level = 0; level <= object.depth(); ++level) {
    const CutColours c = CColours(object.get(), level);
    EXPECT_EQ(object.voxel_colours_at_level(level), c.rgba) << level;
    EXPECT_EQ(object.voxel_chosen_images_at_level(level), c.chosen) << level;
  }
  EXPECT_EQ(object.voxel_colours(), CColours(object.get(), object.depth()).rgba);
  EXPECT_EQ(object.voxel_chosen_images(), CColours(object.get(), object.depth()).chosen);
}

TEST(CxxApi, ErrorsAreExceptionsWithTheStatus) {
  std::vector<uint8_t> bad = ViewsStream();
  bad[0] = 0;
  try {
    (void)api::Object::Decode(bad);
    ADD_FAILURE() << "no exception";
  } catch (const api::Error& e) {
    EXPECT_EQ(e.status(), OIC_ERROR_CORRUPT);
    EXPECT_STREQ(e.what(), "corrupt: not an .oic file (bad magic)");
  }
  try {
    (void)api::Object::DecodeFile("/nonexistent/views.oic");
    ADD_FAILURE() << "no exception";
  } catch (const api::Error& e) {
    EXPECT_EQ(e.status(), OIC_ERROR_IO);
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/views.oic'"), std::string::npos) << e.what();
  }
  oic_limits limits = api::DefaultLimits();
  EXPECT_EQ(limits.struct_size, sizeof(oic_limits));
  limits.max_depth = 4;
  try {
    (void)api::Object::Decode(ViewsStream(), &limits);
    ADD_FAILURE() << "no exception";
  } catch (const api::Error& e) {
    EXPECT_EQ(e.status(), OIC_ERROR_LIMIT_EXCEEDED);
  }
  const api::Object object = api::Object::Decode(ViewsStream());
  for (auto query : {+[](const api::Object& o) { (void)o.camera(6); },
                     +[](const api::Object& o) { (void)o.image_info(6); },
                     +[](const api::Object& o) { (void)o.image_rgba(99); },
                     +[](const api::Object& o) { (void)o.voxels_at_level(6); },
                     +[](const api::Object& o) { (void)o.voxel_colours_at_level(6); },
                     +[](const api::Object& o) { (void)o.voxel_chosen_images_at_level(6); }}) {
    try {
      query(object);
      ADD_FAILURE() << "no exception";
    } catch (const api::Error& e) {
      EXPECT_EQ(e.status(), OIC_ERROR_INVALID_ARGUMENT) << e.what();
    }
  }
}

TEST(CxxApi, ObjectIsAMoveOnlyOwner) {
  static_assert(!std::is_copy_constructible_v<api::Object> && !std::is_copy_assignable_v<api::Object>);
  static_assert(std::is_nothrow_move_constructible_v<api::Object> &&
                std::is_nothrow_move_assignable_v<api::Object>);
  const TestFolder folder;
  const std::string path = folder.Write("views.oic", ViewsStream());
  api::Object a = api::Object::DecodeFile(path);
  oic_object* raw = a.get();
  ASSERT_NE(raw, nullptr);
  api::Object b = std::move(a);
  EXPECT_FALSE(a);  // the moved-from state is part of the contract
  EXPECT_EQ(b.get(), raw);
  EXPECT_EQ(b.voxel_count(), oic_voxel_count(raw));
  EXPECT_THROW((void)a.voxel_count(), api::Error);
  api::Object c = api::Object::Decode(EncodeOctreeImage(Sample(), EncodeOptions{}).value());
  c = std::move(b);  // frees c's own object (the sanitizer build would see a leak)
  EXPECT_EQ(c.get(), raw);
  api::Object& alias = c;
  c = std::move(alias);  // self-move keeps the object
  EXPECT_EQ(c.get(), raw);
  oic_object* released = c.release();
  EXPECT_EQ(released, raw);
  EXPECT_FALSE(c);
  const api::Object adopted(released);
  EXPECT_EQ(adopted.image_count(), 6u);
  const api::Object empty;
  EXPECT_THROW((void)empty.depth(), api::Error);
  // An empty octree: empty vectors, no exception.
  const api::Object none =
      api::Object::DecodeFile(std::string(OIC_SOURCE_DIR) + "/bitstreams/valid/empty_r256_afx.oic");
  EXPECT_TRUE(none.voxels().empty());
  EXPECT_TRUE(none.voxels_at_level(3).empty());
  EXPECT_TRUE(none.node_bytes().empty());
  EXPECT_TRUE(none.voxel_image_index().empty());
  EXPECT_TRUE(none.cameras().empty());
  // No images to colour from: an error, even with nothing to colour.
  try {
    (void)none.voxel_colours();
    ADD_FAILURE() << "no exception";
  } catch (const api::Error& e) {
    EXPECT_EQ(e.status(), OIC_ERROR_INVALID_ARGUMENT);
  }
}

}  // namespace
}  // namespace oic
