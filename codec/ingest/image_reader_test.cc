#include "codec/ingest/image_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "codec/encoders/image_encoder.h"
#include "codec/encoders/test_cmyk_jpeg.h"
#include "codec/ingest/oiio.h"
#include "testing/test_folder.h"

namespace oic {
namespace {

namespace fs = std::filesystem;

class ImageReaderTest : public TestFolderTest {};

// Writes through OpenImageIO, a writer independent of the readers under test: samples of `type` in the file,
// `data` of data_type; `configure` may set tiles, compression, a data window origin.
template <class Configure>
void WriteOiio(const std::string& path, int width, int height, std::vector<std::string> channels,
               OIIO::TypeDesc type, OIIO::TypeDesc data_type, const void* data, Configure configure) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(width, height, static_cast<int>(channels.size()), type);
  spec.channelnames = std::move(channels);
  configure(spec);
  ASSERT_TRUE(out->open(path, spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(data_type, data)) << out->geterror();
  ASSERT_TRUE(out->close()) << out->geterror();
}
void WriteOiio(const std::string& path, int width, int height, std::vector<std::string> channels,
               OIIO::TypeDesc type, const void* data) {
  WriteOiio(path, width, height, std::move(channels), type, type, data, [](OIIO::ImageSpec&) {});
}

template <class T>
const std::vector<T>& Samples(const StatusOr<SampleImage>& image) {
  return std::get<std::vector<T>>(image->samples);
}

constexpr uint64_t kMany = uint64_t{1} << 24;

// Whether oic_oiio.so is mapped into this process.
bool ModuleLoaded() {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    if (line.find("oic_oiio.so") != std::string::npos) return true;
  }
  return false;
}

// ---- PNG and JPEG ----

TEST_F(ImageReaderTest, PngChannelsAreNamedAndKeepTheirDepth) {
  const std::vector<std::vector<std::string>> names = {
      {"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  for (int n = 1; n <= 4; ++n) {
    SCOPED_TRACE(n);
    std::vector<uint8_t> eight(size_t{3} * 2 * n);
    std::vector<uint16_t> sixteen(eight.size());
    for (size_t i = 0; i < eight.size(); ++i) {
      eight[i] = static_cast<uint8_t>(i * 41 + 3);
      sixteen[i] = static_cast<uint16_t>(i * 9973 + 1);
    }
    const auto png8 = ReadImage(Write("a.png", EncodePng(3, 2, n, eight).value()), kMany);
    ASSERT_TRUE(png8.ok()) << png8.status().ToString();
    EXPECT_EQ(png8->width, 3u);
    EXPECT_EQ(png8->height, 2u);
    EXPECT_EQ(png8->channels, names[n - 1]);
    EXPECT_EQ(png8->alpha_channel, n == 2 ? 1 : n == 4 ? 3 : -1);
    EXPECT_EQ(png8->type, SampleType::kU8);
    EXPECT_EQ(Samples<uint8_t>(png8), eight);

    const std::vector<uint8_t> bytes16 = EncodePng16(3, 2, n, sixteen).value();
    const auto png16 = ReadImageFromMemory(bytes16, "png", kMany);
    ASSERT_TRUE(png16.ok()) << png16.status().ToString();
    EXPECT_EQ(png16->type, SampleType::kU16);
    EXPECT_EQ(png16->channels, names[n - 1]);
    EXPECT_EQ(Samples<uint16_t>(png16), sixteen);
    const auto header = ReadImageHeader(Write("b.png", bytes16));
    ASSERT_TRUE(header.ok()) << header.status().ToString();
    EXPECT_EQ(header->width, 3u);
    EXPECT_EQ(header->type, SampleType::kU16);
    EXPECT_EQ(header->channels, names[n - 1]);
  }
}

TEST_F(ImageReaderTest, JpegGreyAndColour) {
  std::vector<uint8_t> grey(16 * 8, 77), rgb(16 * 8 * 3);
  for (size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = 200;
    rgb[i + 1] = 100;
    rgb[i + 2] = 50;
  }
  const auto g = ReadImage(Write("g.jpg", EncodeJpeg(16, 8, 1, grey, 95).value()), kMany);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->channels, std::vector<std::string>{"Y"});
  EXPECT_EQ(g->type, SampleType::kU8);
  for (uint8_t v : Samples<uint8_t>(g)) ASSERT_NEAR(v, 77, 1);
  // The name does not matter when the bytes say what they are; trailing bytes after EOI are tolerated.
  std::vector<uint8_t> bytes = EncodeJpeg(16, 8, 3, rgb, 95).value();
  bytes.insert(bytes.end(), {1, 2, 3});
  const auto c = ReadImage(Write("c.png", bytes), kMany);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->channels, (std::vector<std::string>{"R", "G", "B"}));
  EXPECT_EQ(c->alpha_channel, -1);
  const std::vector<uint8_t>& s = Samples<uint8_t>(c);
  ASSERT_EQ(s.size(), rgb.size());
  for (size_t i = 0; i < s.size(); ++i) ASSERT_NEAR(s[i], rgb[i], 3) << i;
}

// ---- OpenEXR, written by OpenImageIO ----

TEST_F(ImageReaderTest, ExrFloatChannelsComeOutInColourOrder) {
  // The file lists channels alphabetically (A, B, G, R, Z, id); the reader puts R, G, B, A first.
  const int w = 5, h = 3;
  std::vector<float> rgbaz;
  for (int i = 0; i < w * h; ++i) {
    const float f = static_cast<float>(i);
    rgbaz.insert(rgbaz.end(),
                 {0.1f * f, 0.5f, -2.0f, 0.25f, i == 7 ? std::numeric_limits<float>::infinity() : 3.5f + f});
  }
  WriteOiio(Path("f.exr"), w, h, {"R", "G", "B", "A", "Z"}, OIIO::TypeFloat, rgbaz.data());
  const auto image = ReadImage(Path("f.exr"), kMany);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  EXPECT_EQ(image->width, 5u);
  EXPECT_EQ(image->height, 3u);
  EXPECT_EQ(image->channels, (std::vector<std::string>{"R", "G", "B", "A", "Z"}));
  EXPECT_EQ(image->alpha_channel, 3);
  EXPECT_EQ(image->type, SampleType::kF32);
  EXPECT_EQ(Samples<float>(image), rgbaz);
}

TEST_F(ImageReaderTest, ExrHalfTiledAndOffsetWindowsReadExactly) {
  const int w = 37, h = 19;  // not a multiple of the tile size
  std::vector<float> rgb;
  for (int i = 0; i < w * h * 3; ++i)
    rgb.push_back(static_cast<float>((i % 97) * 0.125 - 3));  // exact in half
  for (const bool tiled : {false, true}) {
    for (const char* compression : {"zip", "piz", "none", "rle"}) {
      SCOPED_TRACE(testing::Message() << (tiled ? "tiled " : "scanline ") << compression);
      // Half samples in the file, from floats that half holds exactly.
      WriteOiio(Path("h.exr"), w, h, {"R", "G", "B"}, OIIO::TypeHalf, OIIO::TypeFloat, rgb.data(),
                [&](OIIO::ImageSpec& spec) {
                  spec.attribute("compression", compression);
                  spec.x = -4;  // a data window that does not start at the origin
                  spec.y = 11;
                  if (tiled) spec.tile_width = spec.tile_height = 16;
                });
      const auto image = ReadImage(Path("h.exr"), kMany);
      ASSERT_TRUE(image.ok()) << image.status().ToString();
      EXPECT_EQ(image->width, static_cast<uint32_t>(w));
      EXPECT_EQ(image->height, static_cast<uint32_t>(h));
      EXPECT_EQ(image->type, SampleType::kF32);
      EXPECT_EQ(Samples<float>(image), rgb);
    }
  }
}

TEST_F(ImageReaderTest, ExrUintChannels) {
  const std::vector<uint32_t> ids = {0, 1, 4000000000u, 77, 65536, 3};
  WriteOiio(Path("u.exr"), 3, 2, {"id"}, OIIO::TypeUInt32, ids.data());
  const auto image = ReadImage(Path("u.exr"), kMany);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  EXPECT_EQ(image->type, SampleType::kU32);
  EXPECT_EQ(image->channels, std::vector<std::string>{"id"});
  EXPECT_EQ(Samples<uint32_t>(image), ids);
}

TEST_F(ImageReaderTest, ExrMixingUintWithFloatIsFloat) {
  // Per-channel formats: Z float, id uint.
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(Path("m.exr"));
  OIIO::ImageSpec spec(2, 2, 2, OIIO::TypeFloat);
  spec.channelnames = {"Z", "id"};
  spec.channelformats = {OIIO::TypeFloat, OIIO::TypeUInt32};
  ASSERT_TRUE(out->open(Path("m.exr"), spec)) << out->geterror();
  const float zs[4] = {1.5f, 2.5f, 3.5f, 4.5f};
  const uint32_t ids[4] = {9, 8, 7, 1000000};
  std::vector<unsigned char> pixel_bytes;
  for (int i = 0; i < 4; ++i) {
    const auto* z = reinterpret_cast<const unsigned char*>(&zs[i]);
    const auto* id = reinterpret_cast<const unsigned char*>(&ids[i]);
    pixel_bytes.insert(pixel_bytes.end(), z, z + 4);
    pixel_bytes.insert(pixel_bytes.end(), id, id + 4);
  }
  ASSERT_TRUE(out->write_image(OIIO::TypeUnknown, pixel_bytes.data())) << out->geterror();
  ASSERT_TRUE(out->close());
  const auto image = ReadImage(Path("m.exr"), kMany);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  EXPECT_EQ(image->type, SampleType::kF32);
  EXPECT_EQ(image->channels, (std::vector<std::string>{"Z", "id"}));
  EXPECT_EQ(Samples<float>(image), (std::vector<float>{1.5f, 9, 2.5f, 8, 3.5f, 7, 4.5f, 1000000}));
}

// ---- formats through OpenImageIO's module ----

TEST_F(ImageReaderTest, OtherFormatsGoThroughTheModule) {
  // Colour under alpha 128 stays as stored (OIIO would premultiply it unless told not to).
  const uint8_t rgba[8] = {200, 100, 50, 128, 10, 20, 30, 255};
  WriteOiio(Path("t.tif"), 2, 1, {"R", "G", "B", "A"}, OIIO::TypeUInt8, OIIO::TypeUInt8, rgba,
            [](OIIO::ImageSpec& spec) { spec.alpha_channel = 3; });
  const auto tif = ReadImage(Path("t.tif"), kMany);
  ASSERT_TRUE(tif.ok()) << tif.status().ToString();
  EXPECT_EQ(tif->channels, (std::vector<std::string>{"R", "G", "B", "A"}));
  EXPECT_EQ(tif->alpha_channel, 3);
  EXPECT_EQ(Samples<uint8_t>(tif), std::vector<uint8_t>(rgba, rgba + 8));
  EXPECT_TRUE(ModuleLoaded());

  const uint16_t grey[3] = {0, 1234, 65535};
  WriteOiio(Path("g.tif"), 3, 1, {"Y"}, OIIO::TypeUInt16, grey);
  const auto g = ReadImage(Path("g.tif"), kMany);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->type, SampleType::kU16);
  EXPECT_EQ(Samples<uint16_t>(g), std::vector<uint16_t>(grey, grey + 3));
  const auto header = ReadImageHeader(Path("g.tif"));
  ASSERT_TRUE(header.ok());
  EXPECT_EQ(header->width, 3u);
  EXPECT_EQ(header->type, SampleType::kU16);

  const float f[2] = {0.25f, -1.5f};
  WriteOiio(Path("f.tif"), 1, 2, {"Y"}, OIIO::TypeFloat, f);
  const auto ft = ReadImage(Path("f.tif"), kMany);
  ASSERT_TRUE(ft.ok()) << ft.status().ToString();
  EXPECT_EQ(ft->type, SampleType::kF32);
  EXPECT_EQ(Samples<float>(ft), std::vector<float>(f, f + 2));

  // From memory, by the hint.
  const uint8_t rgb[6] = {1, 2, 3, 250, 251, 252};
  WriteOiio(Path("m.tga"), 2, 1, {"R", "G", "B"}, OIIO::TypeUInt8, rgb);
  std::ifstream in(Path("m.tga"), std::ios::binary);
  const std::vector<uint8_t> tga((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto m = ReadImageFromMemory(tga, "tga", kMany);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(Samples<uint8_t>(m), std::vector<uint8_t>(rgb, rgb + 6));

  EXPECT_EQ(ReadImage(Path("g.tif"), 2).status().code(), StatusCode::kLimitExceeded);
  const int16_t signed_samples[2] = {-5, 5};
  WriteOiio(Path("s.tif"), 2, 1, {"Y"}, OIIO::TypeInt16, signed_samples);
  const auto s = ReadImage(Path("s.tif"), kMany);
  EXPECT_EQ(s.status().code(), StatusCode::kUnsupported) << s.status().ToString();
  EXPECT_EQ(
      s.status().message(),
      "image has int16 samples; oic reads 8-, 16- and 32-bit unsigned integer and floating-point images");
}

// libjpeg-turbo refuses CMYK as unsupported; OpenImageIO converts it to RGB.
TEST_F(ImageReaderTest, CmykJpegGoesToTheModule) {
  const std::vector<uint8_t> jpeg = TestCmykJpeg(0);  // one colour everywhere
  ASSERT_FALSE(jpeg.empty());
  const auto image = ReadImage(Write("cmyk.jpg", jpeg), kMany);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  EXPECT_EQ(image->width, 8u);
  ASSERT_GE(image->channels.size(), 3u);
  const RgbaImage rgba = ToRgba8(*image);
  for (size_t i = 4; i < rgba.rgba.size(); ++i) ASSERT_NEAR(rgba.rgba[i], rgba.rgba[i % 4], 1) << i;
  EXPECT_TRUE(ModuleLoaded());
}

// PNG, JPEG and OpenEXR never load OpenImageIO, nor does a file that is named like one but is not.
TEST_F(ImageReaderTest, NativeFormatsLeaveOpenImageIOUnloaded) {
  if (ModuleLoaded()) GTEST_SKIP() << "another test in this process loaded oic_oiio.so";
  const std::vector<uint8_t> rgb(12, 9);
  ASSERT_TRUE(ReadImage(Write("a.png", EncodePng(2, 2, 3, rgb).value()), kMany).ok());
  ASSERT_TRUE(ReadImage(Write("a.jpg", EncodeJpeg(2, 2, 3, rgb, 90).value()), kMany).ok());
  const float one[4] = {1, 1, 1, 1};
  WriteOiio(Path("a.exr"), 1, 1, {"R", "G", "B", "A"}, OIIO::TypeFloat, one);
  ASSERT_TRUE(ReadImage(Path("a.exr"), kMany).ok());
  for (const char* name : {"junk.png", "junk.JPG", "junk.exr"}) {
    const auto junk =
        ReadImage(Write(name, {'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm', 'a', 'g', 'e'}), kMany);
    EXPECT_EQ(junk.status().code(), StatusCode::kIoError) << name;
    EXPECT_TRUE(junk.status().message().starts_with("cannot read image: the name says "))
        << junk.status().message();
  }
  EXPECT_EQ(ReadImageFromMemory(std::vector<uint8_t>(20, 0), "png", kMany).status().message(),
            "cannot read image: the name says PNG but the data is not PNG");
  EXPECT_FALSE(ModuleLoaded());
}

// ---- errors ----

TEST_F(ImageReaderTest, ErrorsAndLimits) {
  EXPECT_EQ(ReadImage(Path("absent.png"), kMany).status().message(), "no such file");
  EXPECT_EQ(ReadImage(Path("absent.png"), kMany).status().code(), StatusCode::kIoError);
  EXPECT_EQ(ReadImage(dir().string(), kMany).status().code(), StatusCode::kIoError);
  const std::vector<uint8_t> rgb(6 * 4 * 3, 1);
  const std::string png = Write("big.png", EncodePng(6, 4, 3, rgb).value());
  EXPECT_EQ(ReadImage(png, 23).status().code(), StatusCode::kLimitExceeded);
  EXPECT_TRUE(ReadImage(png, 24).ok());
  const std::vector<float> floats(6 * 4, 0.5f);
  WriteOiio(Path("big.exr"), 6, 4, {"Y"}, OIIO::TypeFloat, floats.data());
  EXPECT_EQ(ReadImage(Path("big.exr"), 23).status().message(), "image of 6x4 pixels exceeds the limit of 23");
  EXPECT_TRUE(ReadImage(Path("big.exr"), 24).ok());
  // A cut EXR and a cut PNG are errors, not crashes or grey filler.
  std::ifstream in(Path("big.exr"), std::ios::binary);
  const std::vector<uint8_t> exr((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::vector<uint8_t> png_bytes = EncodePng(6, 4, 3, rgb).value();
  for (const auto* bytes : {&exr, &png_bytes}) {
    for (size_t n = 4; n < bytes->size(); n += 3) {
      const auto cut = ReadImageFromMemory(std::span<const uint8_t>(bytes->data(), n), "x", kMany);
      ASSERT_FALSE(cut.ok()) << n << " of " << bytes->size();
      EXPECT_EQ(cut.status().code(), StatusCode::kIoError) << cut.status().ToString();
    }
  }
}

// ---- to 8-bit RGBA ----

TEST(ToRgba8, GreyColourAlphaAndEveryType) {
  SampleImage grey_alpha;
  grey_alpha.width = 3;
  grey_alpha.height = 1;
  grey_alpha.channels = {"Y", "A"};
  grey_alpha.alpha_channel = 1;
  grey_alpha.type = SampleType::kU16;
  grey_alpha.samples = std::vector<uint16_t>{0, 65535, 32896, 257, 65535, 0};
  EXPECT_EQ(ToRgba8(grey_alpha).rgba,
            (std::vector<uint8_t>{0, 0, 0, 255, 128, 128, 128, 1, 255, 255, 255, 0}));

  SampleImage rgb;
  rgb.width = 2;
  rgb.height = 1;
  rgb.channels = {"R", "G", "B", "Z"};  // no alpha: opaque; Z is not colour
  rgb.type = SampleType::kF32;
  rgb.samples = std::vector<float>{-0.5f, 0.5f, 2.0f, 9, std::nanf(""), 0.2f, 1.0f, 9};
  EXPECT_EQ(ToRgba8(rgb).rgba, (std::vector<uint8_t>{0, 128, 255, 255, 0, 51, 255, 255}));

  SampleImage u32;
  u32.width = 1;
  u32.height = 1;
  u32.channels = {"R", "G", "B", "A"};
  u32.alpha_channel = 3;
  u32.type = SampleType::kU32;
  u32.samples = std::vector<uint32_t>{0, 4294967295u, 2155905152u, 16843009};
  EXPECT_EQ(ToRgba8(u32).rgba, (std::vector<uint8_t>{0, 255, 128, 1}));
}

}  // namespace
}  // namespace oic
