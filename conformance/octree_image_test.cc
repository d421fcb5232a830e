// The whole OctreeImage in one stream: cameras, reference images with alpha, TBVO. Round trips through the
// encoder and decoder, and every malformed camera, image and TBVO chunk rejected with its reason.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "codec/encoders/byte_writer.h"
#include "codec/encoders/image_encoder.h"
#include "codec/encoders/octree_image_encoder.h"
#include "codec/ingest/procedural.h"
#include "codec/ingest/voxelizer.h"
#include "codec/views/camera_rig.h"
#include "codec/views/octree_image_builder.h"
#include "decoder/container.h"
#include "decoder/octree_image_decoder.h"
#include "decoder/voxel_views.h"
#include "testing/test_chunks.h"

namespace oic {
namespace {

// A procedural torus at R = 64 with its box6 views at 64 x 64 (small enough to be quick, large enough that
// JPEG has structure to lose).
OctreeImage SampleImage(const ViewOptions& views = {}) {
  IngestOptions ingest;
  ingest.resolution = 64;
  Scene scene = LoadProceduralScene("torus", ingest).value();
  ViewOptions options = views;
  options.image_size = 64;
  return BuildOctreeImage(scene, options).value();
}

// PSNR of the colour over the pixels the alpha of `a` covers.
double MaskedPsnr(const RgbaImage& a, const RgbaImage& b) {
  std::vector<uint8_t> x, y;
  for (size_t i = 0; i < a.pixel_count(); ++i) {
    if (a.rgba[4 * i + 3] == 0) continue;
    for (int c = 0; c < 3; ++c) {
      x.push_back(a.rgba[4 * i + c]);
      y.push_back(b.rgba[4 * i + c]);
    }
  }
  return Psnr(x, y);
}

TEST(OctreeImageTest, PngRoundTripIsExact) {
  ViewOptions views;
  views.tbvo = true;
  const OctreeImage source = SampleImage(views);
  ASSERT_EQ(source.cameras.size(), 6u);
  EncodeOptions options;
  options.image_codec = ImageCodec::kPng;
  EncodeStats stats;
  const std::vector<uint8_t> file = EncodeOctreeImage(source, options, &stats).value();
  EXPECT_EQ(stats.total_bytes, file.size());
  EXPECT_EQ(stats.header_bytes + stats.bvo_bytes + stats.tbvo_bytes + stats.image_bytes, file.size());
  EXPECT_GT(stats.tbvo_bytes, 0u);
  const OctreeImage decoded = DecodeOctreeImage(file).value();
  EXPECT_EQ(decoded.bvo, source.bvo);
  EXPECT_EQ(decoded.cameras, source.cameras);
  ASSERT_EQ(decoded.images.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(decoded.images[i].pixels, source.images[i].pixels) << i;
    EXPECT_TRUE(decoded.images[i].has_alpha);
    EXPECT_EQ(decoded.images[i].codec, ImageCodec::kPng);
  }
  EXPECT_EQ(decoded.voxel_image_index, source.voxel_image_index);
  // Encoding is deterministic: the decoded node encodes to the same bytes.
  EXPECT_EQ(EncodeOctreeImage(decoded, options).value(), file);
}

TEST(OctreeImageTest, JpegKeepsAlphaExactAndColourAboveAFloor) {
  const OctreeImage source = SampleImage();
  double previous = 0;
  // Floors a little under the measured masked PSNR of the worst of the six views (31.8 / 33.3 / 41.4 dB at
  // these qualities: 64 x 64 views of a torus are mostly edges).
  for (const auto& [quality, floor] : {std::pair{50, 30.5}, std::pair{75, 32.0}, std::pair{95, 40.0}}) {
    EncodeOptions options;
    options.image_codec = ImageCodec::kJpeg;
    options.jpeg_quality = quality;
    EncodeStats stats;
    const OctreeImage decoded = DecodeOctreeImage(EncodeOctreeImage(source, options, &stats).value()).value();
    EXPECT_GT(stats.alpha_bytes, 0u);
    double worst = 1e9;
    for (size_t i = 0; i < source.images.size(); ++i) {
      const RgbaImage& a = source.images[i].pixels;
      const RgbaImage& b = decoded.images[i].pixels;
      ASSERT_EQ(a.width, b.width);
      for (size_t p = 0; p < a.pixel_count(); ++p)
        ASSERT_EQ(a.rgba[4 * p + 3], b.rgba[4 * p + 3]) << i << " " << p;
      worst = std::min(worst, MaskedPsnr(a, b));
      EXPECT_EQ(decoded.images[i].codec, ImageCodec::kJpeg);
    }
    EXPECT_GT(worst, floor) << "quality " << quality;
    EXPECT_GT(worst, previous) << "quality " << quality;
    previous = worst;
  }
}

TEST(OctreeImageTest, OpaqueImagesCarryNoAlpha) {
  OctreeImage source = SampleImage();
  for (ReferenceImage& r : source.images) {
    for (size_t i = 3; i < r.pixels.rgba.size(); i += 4) r.pixels.rgba[i] = 255;
    r.has_alpha = false;
  }
  for (ImageCodec codec : {ImageCodec::kPng, ImageCodec::kJpeg}) {
    EncodeOptions options;
    options.image_codec = codec;
    EncodeStats stats;
    const OctreeImage decoded = DecodeOctreeImage(EncodeOctreeImage(source, options, &stats).value()).value();
    EXPECT_EQ(stats.alpha_bytes, 0u);
    for (const ReferenceImage& r : decoded.images) {
      EXPECT_FALSE(r.has_alpha);
      EXPECT_FALSE(r.pixels.HasTransparency());
    }
  }
}

// Voxel colours read back from the decoded images (TBVO choice, and the best-view rule without TBVO) against
// the colours voxelization gave the same voxels (the mean of the surface colour inside each).
TEST(OctreeImageTest, VoxelColoursFromImagesMatchTheSurface) {
  IngestOptions ingest;
  ingest.resolution = 64;
  Scene scene = LoadProceduralScene("torus", ingest).value();
  const std::vector<Rgba8> truth = scene.voxels.colours;
  ViewOptions views;
  views.image_size = 128;
  views.tbvo = true;
  const OctreeImage source = BuildOctreeImage(scene, views).value();
  EncodeOptions options;
  options.image_codec = ImageCodec::kJpeg;
  const OctreeImage decoded = DecodeOctreeImage(EncodeOctreeImage(source, options).value()).value();
  const std::vector<Voxel> voxels = decoded.bvo.ToVoxels();
  std::vector<int32_t> tbvo(decoded.voxel_image_index.begin(), decoded.voxel_image_index.end());
  std::vector<int32_t> best =
      FindBestViews(voxels, decoded.bvo.mapping(), decoded.cameras, decoded.images).value().best_camera;
  FillUnseenFromNeighbours(best);
  for (const auto* chosen : {&tbvo, &best}) {
    const std::vector<uint8_t> rgba =
        ColourVoxelsFromImages(voxels, decoded.bvo.mapping(), decoded.cameras, decoded.images, *chosen);
    ASSERT_EQ(rgba.size(), 4 * truth.size());
    double error = 0;
    for (size_t i = 0; i < truth.size(); ++i) {
      for (int c = 0; c < 3; ++c) error += std::abs(static_cast<double>(rgba[4 * i + c]) - truth[i][c]);
    }
    error /= 3.0 * static_cast<double>(truth.size());
    RecordProperty(chosen == &tbvo ? "tbvo_mean_abs_error" : "best_view_mean_abs_error",
                   std::to_string(error));
    std::printf("%s: mean absolute colour error %.2f of 255\n", chosen == &tbvo ? "TBVO" : "best view",
                error);
    EXPECT_LT(error, 4.0);
  }
}

TEST(OctreeImageTest, EncoderRefusesInconsistentNodes) {
  OctreeImage source = SampleImage();
  OctreeImage bad = source;
  bad.images.pop_back();
  EXPECT_EQ(EncodeOctreeImage(bad, {}).status().code(), StatusCode::kInvalidArgument);
  bad = source;
  bad.cameras[2].width = 65;
  EXPECT_EQ(EncodeOctreeImage(bad, {}).status().code(), StatusCode::kInvalidArgument);
  bad = source;
  bad.cameras[1].far_plane = -1;
  EXPECT_EQ(EncodeOctreeImage(bad, {}).status().code(), StatusCode::kInvalidArgument);
  bad = source;
  bad.voxel_image_index.assign(source.bvo.voxel_count(), 6);  // image 6 of 6
  EXPECT_EQ(EncodeOctreeImage(bad, {}).status().code(), StatusCode::kInvalidArgument);
}

// A valid file split into its chunks (OHDR and OEND included), so each can be broken on its own.
using Parts = std::vector<Chunk>;

Parts SampleParts(const OctreeImage& image, const EncodeOptions& options) {
  return SplitChunks(EncodeOctreeImage(image, options).value()).value();
}
std::vector<uint8_t>& Cameras(Parts& parts) { return ChunkPayload(parts, kChunkCameras); }
std::vector<uint8_t>& Tbvo(Parts& parts) { return ChunkPayload(parts, kChunkTbvo); }
std::vector<uint8_t>& Image(Parts& parts, int i) { return ChunkPayload(parts, kChunkImage, i); }
void RemoveAll(Parts& parts, uint32_t type) {
  std::erase_if(parts, [&](const Chunk& chunk) { return chunk.type == type; });
}

// Fields of the payloads, as their field lists place them.
constexpr FieldPlace kCamerasCount = FieldPlaceOf<CamerasChunkHeader>(
    VisitCamerasChunkFields, [](auto& h) -> auto& { return h.count; });
template <class Select>
consteval FieldPlace CameraField(Select select) {
  return FieldPlaceOf<CameraRecord>(VisitCameraFields, select);
}
constexpr FieldPlace kCameraFar = CameraField([](auto& r) -> auto& { return r.camera.far_plane; });
constexpr FieldPlace kCameraOrthographic =
    CameraField([](auto& r) -> auto& { return r.camera.orthographic; });
constexpr FieldPlace kCameraWidth = CameraField([](auto& r) -> auto& { return r.camera.width; });
// Where camera i's record starts in the CAMS payload.
constexpr uint64_t CameraBase(int i) { return kCamerasChunkHeaderSize + uint64_t(i) * kCameraRecordSize; }
template <class Select>
consteval FieldPlace ImageField(Select select) {
  return FieldPlaceOf<ImageChunkHeader>(VisitImageChunkFields, select);
}
constexpr FieldPlace kImageCameraIndex = ImageField([](auto& h) -> auto& { return h.camera_index; });
constexpr FieldPlace kImageCodec = ImageField([](auto& h) -> auto& { return h.colour_codec; });
constexpr FieldPlace kImageAlphaMode = ImageField([](auto& h) -> auto& { return h.alpha_mode; });
constexpr FieldPlace kImageReserved = ImageField([](auto& h) -> auto& { return h.reserved; });
constexpr FieldPlace kImageColourBytes = ImageField([](auto& h) -> auto& { return h.colour_bytes; });
constexpr FieldPlace kTbvoVoxelCount = FieldPlaceOf<TbvoChunkHeader>(
    VisitTbvoChunkFields, [](auto& h) -> auto& { return h.voxel_count; });

void ExpectError(const Parts& parts, StatusCode code, const std::string& fragment) {
  const auto decoded = DecodeOctreeImage(AssembleChunks(parts));
  ASSERT_FALSE(decoded.ok()) << "expected: " << fragment;
  EXPECT_EQ(decoded.status().code(), code) << decoded.status().ToString();
  EXPECT_NE(decoded.status().message().find(fragment), std::string::npos) << decoded.status().ToString();
}

TEST(OctreeImageTest, RejectsMalformedCameraAndTbvoChunks) {
  ViewOptions views;
  views.tbvo = true;
  const OctreeImage image = SampleImage(views);
  EncodeOptions options;
  options.image_codec = ImageCodec::kPng;
  const Parts good = SampleParts(image, options);
  ASSERT_TRUE(DecodeOctreeImage(AssembleChunks(good)).ok());

  Parts p = good;
  RemoveAll(p, kChunkCameras);
  ExpectError(p, StatusCode::kCorrupt, "no 'CAMS' chunk");
  p = good;
  PutField(Cameras(p), kCamerasCount, 5);
  ExpectError(p, StatusCode::kCorrupt, "5 cameras, the header says 6");
  p = good;
  Cameras(p).pop_back();
  ExpectError(p, StatusCode::kTruncated, "CAMS chunk");
  p = good;
  Cameras(p).push_back(0);
  ExpectError(p, StatusCode::kCorrupt, "CAMS chunk");
  p = good;
  PutField(Cameras(p), kCameraOrthographic, 2, CameraBase(1));
  ExpectError(p, StatusCode::kCorrupt, "camera 1 at byte offset");
  p = good;
  PutField(Cameras(p), kCameraWidth, 0, CameraBase(2));  // 64 -> 0
  ExpectError(p, StatusCode::kCorrupt, "camera 2");
  p = good;
  PutField(Cameras(p), kCameraFar, std::bit_cast<uint32_t>(-1.0f), CameraBase(3));  // below the near plane
  ExpectError(p, StatusCode::kCorrupt, "camera 3 at byte offset");
  p = good;
  PutField(ChunkPayload(p, kChunkHeader),
           FieldPlaceOf<Header>(
               VisitHeaderFields, [](auto& h) -> auto& { return h.image_count; }),
           0);
  RemoveAll(p, kChunkImage);
  RemoveAll(p, kChunkTbvo);
  ExpectError(p, StatusCode::kCorrupt, "a 'CAMS' chunk in a file of 0");
  p = good;
  p.erase(p.begin() + static_cast<std::ptrdiff_t>(*FindChunk(p, kChunkImage, 5)));  // the last
  ExpectError(p, StatusCode::kCorrupt, "5 'IMAG' chunks, the header says 6");

  p = good;
  PutField(Tbvo(p), kTbvoVoxelCount, GetField(Tbvo(p), kTbvoVoxelCount) ^ 1);
  ExpectError(p, StatusCode::kCorrupt, "TBVO chunk");
  p = good;
  Tbvo(p).resize(5);
  ExpectError(p, StatusCode::kTruncated, "TBVO chunk header");
  p = good;
  Tbvo(p).resize(Tbvo(p).size() - 1);
  {
    const auto decoded = DecodeOctreeImage(AssembleChunks(p));
    ASSERT_FALSE(decoded.ok());
    EXPECT_NE(decoded.status().message().find("TBVO"), std::string::npos) << decoded.status().ToString();
  }
}

// docs/bitstream.md §6: the TBVO of an empty octree is its voxel count (0) alone, with no range-coded stream;
// the encoder writes none, but a reader accepts it, and refuses the 4 bytes an empty afx BVO would have.
TEST(OctreeImageTest, TbvoOfAnEmptyOctreeIsItsVoxelCountAlone) {
  OctreeImage image;
  image.bvo = Bvo::FromVoxels(8, std::vector<Voxel>{}).value();
  Camera camera;
  camera.width = camera.height = 4;
  image.cameras = {camera};
  ReferenceImage view;
  view.pixels = RgbaImage(4, 4);
  std::fill(view.pixels.rgba.begin(), view.pixels.rgba.end(), uint8_t{255});
  image.images = {view};
  EncodeOptions png;
  png.image_codec = ImageCodec::kPng;
  Parts parts = SampleParts(image, png);
  ASSERT_FALSE(FindChunk(parts, kChunkTbvo));
  parts.insert(parts.begin() + static_cast<std::ptrdiff_t>(*FindChunk(parts, kChunkBvo)) + 1,
               Chunk{kChunkTbvo, std::vector<uint8_t>(kTbvoChunkHeaderSize, 0)});
  const auto decoded = DecodeOctreeImage(AssembleChunks(parts));
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_TRUE(decoded->voxel_image_index.empty());
  Tbvo(parts).resize(kTbvoChunkHeaderSize + 4, 0);
  ExpectError(parts, StatusCode::kCorrupt, "TBVO: 4 bytes for an empty octree");
}

TEST(OctreeImageTest, RejectsMalformedImageChunks) {
  const OctreeImage image = SampleImage();
  EncodeOptions jpeg;
  const Parts good = SampleParts(image, jpeg);  // JPEG colour + separate alpha planes
  ASSERT_TRUE(DecodeOctreeImage(AssembleChunks(good)).ok());
  // One field of one image's header.
  struct Case {
    int image;
    FieldPlace field;
    uint64_t value;
    StatusCode code;
    const char* fragment;
  };
  const Case cases[] = {
      {2, kImageCameraIndex, 3, StatusCode::kCorrupt, "IMAG chunk 2 at byte offset"},
      {1, kImageCodec, 7, StatusCode::kUnsupported, "unknown image codec 7"},
      {1, kImageAlphaMode, 9, StatusCode::kUnsupported, "unknown alpha mode 9"},
      {1, kImageReserved, 2, StatusCode::kUnsupported, "reserved field 2, not 0"},
      // Alpha "in colour" for a JPEG; opaque, yet an alpha plane follows.
      {1, kImageAlphaMode, 1, StatusCode::kCorrupt, "alpha inside a JPEG"},
      {1, kImageAlphaMode, 0, StatusCode::kCorrupt, "bytes after the colour stream"},
  };
  Parts p;
  for (const Case& c : cases) {
    p = good;
    PutField(Image(p, c.image), c.field, c.value);
    ExpectError(p, c.code, c.fragment);
  }
  p = good;
  PutField(Image(p, 0), kImageColourBytes,
           GetField(Image(p, 0), kImageColourBytes) | 0x7F000000);  // far past the chunk
  ExpectError(p, StatusCode::kTruncated, "colour stream of");
  p = good;
  Image(p, 0).resize(20);  // both streams cut
  ExpectError(p, StatusCode::kTruncated, "IMAG chunk 0");
  p = good;
  Image(p, 3).resize(Image(p, 3).size() - 10);  // the alpha plane's PNG cut
  ExpectError(p, StatusCode::kTruncated, "IMAG chunk 3");

  // An image whose size is not its camera's.
  p = good;
  {
    std::vector<uint8_t> grey(32 * 32, 100);
    const std::vector<uint8_t> png = EncodePng(32, 32, 1, grey).value();
    ByteWriter chunk;
    chunk.U32(4);
    chunk.U8(static_cast<uint8_t>(ImageCodec::kPng));
    chunk.U8(0);
    chunk.U16(0);
    chunk.U32(static_cast<uint32_t>(png.size()));
    chunk.Bytes(png);
    Image(p, 4) = chunk.Take();
  }
  ExpectError(p, StatusCode::kCorrupt, "is 32x32, its camera 64x64");
  // A pixel limit below the cameras' images.
  DecodeLimits small;
  small.max_image_pixels = 1000;
  const auto limited = DecodeOctreeImage(AssembleChunks(good), small);
  ASSERT_FALSE(limited.ok());
  EXPECT_EQ(limited.status().code(), StatusCode::kLimitExceeded) << limited.status().ToString();
  DecodeLimits tight;
  tight.max_memory_bytes = 100000;
  const auto memory = DecodeOctreeImage(AssembleChunks(good), tight);
  ASSERT_FALSE(memory.ok());
  EXPECT_EQ(memory.status().code(), StatusCode::kLimitExceeded) << memory.status().ToString();
}

// A caller's depth limit refuses a deeper octree at the header, before any chunk is read; the stream's own
// depth passes.
TEST(OctreeImageTest, DepthLimitIsCheckedAtTheHeader) {
  const std::vector<uint8_t> stream =
      EncodeOctreeImage(SampleImage(), EncodeOptions{}).value();  // R = 64: depth 6
  DecodeLimits limits;
  limits.max_depth = 5;
  const auto refused = DecodeOctreeImage(stream, limits);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kLimitExceeded) << refused.status().ToString();
  EXPECT_NE(refused.status().message().find("needs 6 octree levels"), std::string::npos)
      << refused.status().message();
  limits.max_depth = 6;
  EXPECT_TRUE(DecodeOctreeImage(stream, limits).ok());
}

// A PNG whose header claims far more pixels than its camera has: refused before the codec allocates for them.
TEST(OctreeImageTest, ImageLargerThanItsCameraIsRefusedBeforeAllocation) {
  OctreeImage image = SampleImage();
  EncodeOptions png_options;
  png_options.image_codec = ImageCodec::kPng;
  const Parts good = SampleParts(image, png_options);
  std::vector<uint8_t> png = EncodePng(64, 64, 4, std::vector<uint8_t>(64 * 64 * 4, 7)).value();
  // IHDR at byte 8: length, "IHDR", width, height (big endian) ... then its CRC over type + data.
  png[16] = 0x00, png[17] = 0x00, png[18] = 0x20, png[19] = 0x00;  // width 8192
  png[20] = 0x00, png[21] = 0x00, png[22] = 0x20, png[23] = 0x00;  // height 8192
  const uint32_t crc = Crc32(std::span<const uint8_t>(png).subspan(12, 17));
  for (int k = 0; k < 4; ++k) png[29 + k] = static_cast<uint8_t>(crc >> (24 - 8 * k));
  Parts p = good;
  ByteWriter chunk;
  chunk.U32(0);
  chunk.U8(static_cast<uint8_t>(ImageCodec::kPng));
  chunk.U8(static_cast<uint8_t>(AlphaMode::kInColour));
  chunk.U16(0);
  chunk.U32(static_cast<uint32_t>(png.size()));
  chunk.Bytes(png);
  Image(p, 0) = chunk.Take();
  ExpectError(p, StatusCode::kCorrupt, "larger than its camera's 64x64");
}

TEST(OctreeImageTest, MemoryArithmeticCannotWrap) {
  // Cameras of 2^31 x 2^31 pixels with every limit at its maximum: the sum of their pixels overflows 64 bits
  // unless the budget is taken by division.
  std::vector<Camera> cameras(4);
  for (Camera& c : cameras) c.width = c.height = 1u << 31;
  DecodeLimits limits;
  limits.max_memory_bytes = UINT64_MAX;
  limits.max_image_pixels = UINT64_MAX;
  EXPECT_EQ(CheckDecodedMemory(10, 10, cameras, true, limits).code(), StatusCode::kLimitExceeded);
  cameras.resize(1);
  cameras[0].width = cameras[0].height = 1000;
  limits.max_memory_bytes = 100 + 16 * 10 + 4 * 1000000 + 8 * 1000000 + 8 * 1000 + 3 * 10;
  EXPECT_TRUE(CheckDecodedMemory(100, 10, cameras, true, limits).ok());
  limits.max_memory_bytes -= 1;
  EXPECT_EQ(CheckDecodedMemory(100, 10, cameras, true, limits).code(), StatusCode::kLimitExceeded);
  EXPECT_TRUE(CheckDecodedMemory(100, 10, cameras, false, limits).ok());
}

// An embedder's image decoder that returns nonsense is caught, not trusted.
TEST(OctreeImageTest, CustomImageDecoderResultsAreChecked) {
  struct Liar : ImageDecoder {
    uint8_t channels;
    explicit Liar(uint8_t c) : channels(c) {}
    StatusOr<DecodedImage> Decode(ImageCodec, std::span<const uint8_t>, uint64_t) const override {
      DecodedImage d;
      d.width = d.height = 64;
      d.channels = channels;
      d.pixels.resize(size_t{64} * 64 * channels);
      return d;
    }
  };
  const std::vector<uint8_t> file = EncodeOctreeImage(SampleImage(), EncodeOptions{}).value();
  for (uint8_t channels : {uint8_t{0}, uint8_t{5}}) {
    const Liar liar(channels);
    const auto decoded = DecodeOctreeImage(file, {}, &liar);
    ASSERT_FALSE(decoded.ok());
    EXPECT_EQ(decoded.status().code(), StatusCode::kCorrupt) << decoded.status().ToString();
  }
  const Liar grey(1);  // one channel for a JPEG colour stream is fine (grey), and so is its alpha plane
  EXPECT_TRUE(DecodeOctreeImage(file, {}, &grey).ok());
}

TEST(OctreeImageTest, ViewsTheDecoderWouldRefuseAreRefusedBeforeRendering) {
  IngestOptions ingest;
  ingest.resolution = 16;
  Scene scene = LoadProceduralScene("sphere", ingest).value();
  ViewOptions views;
  views.rig = ParseRigSpec("sphere:70").value();
  views.image_size = 8192;  // 70 x 8192^2 x 12 bytes: far over the default 4 GiB
  const auto built = BuildOctreeImage(scene, views);
  ASSERT_FALSE(built.ok());
  EXPECT_EQ(built.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(built.status().message().find("memory limit"), std::string::npos) << built.status().ToString();
}

TEST(OctreeImageTest, UnknownChunksBetweenKnownOnesAreSkipped) {
  const OctreeImage image = SampleImage();
  const Parts parts = SampleParts(image, EncodeOptions{});
  Parts p;
  for (const Chunk& chunk : parts) {
    if (chunk.type == kChunkImage) {
      p.push_back(
          {chunk.payload.size() % 2 ? ChunkType("meta") : ChunkType("xtra"), std::vector<uint8_t>{1, 2, 3}});
    }
    p.push_back(chunk);
    if (chunk.type == kChunkHeader) p.push_back({ChunkType("zzzz"), std::vector<uint8_t>(17, 0xAB)});
  }
  const auto decoded = DecodeOctreeImage(AssembleChunks(p));
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(decoded->images.size(), 6u);
}

}  // namespace
}  // namespace oic
