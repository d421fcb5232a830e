// AV1 reference images: codec/encoders/av1_encoder.h against decoder/av1_decoder.h (and the default image
// decoder's dispatch), with hostile input: empty, cut, garbage, two frames, oversized.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "codec/encoders/av1_encoder.h"
#include "codec/encoders/image_encoder.h"
#include "decoder/av1_decoder.h"
#include "decoder/image_decoder.h"
#include "decoder/ycbcr.h"

namespace oic {
namespace {

std::vector<uint8_t> Smooth(uint32_t width, uint32_t height) {
  std::vector<uint8_t> rgb;
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      const double u = x / double(width), v = y / double(height);
      rgb.push_back(static_cast<uint8_t>(std::lround(128 + 100 * std::sin(6.0 * u + 2.0 * v))));
      rgb.push_back(static_cast<uint8_t>(std::lround(40 + 180 * u * v)));
      rgb.push_back(static_cast<uint8_t>(std::lround(128 + 90 * std::cos(5.0 * v - 3.0 * u * u))));
    }
  }
  return rgb;
}

class Av1CodecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!Av1EncodingAvailable() || !Av1DecodingAvailable()) GTEST_SKIP() << "built with OIC_WITH_AV1=OFF";
  }
};

TEST_F(Av1CodecTest, RoundTripsWithinAQualityBound) {
  const std::vector<uint8_t> rgb = Smooth(96, 64);
  size_t previous_bytes = 0;
  for (const auto& [quality, min_psnr] : {std::pair{30, 30.0}, std::pair{60, 36.0}, std::pair{95, 42.0}}) {
    auto stream = EncodeAv1(96, 64, rgb, quality, 6);
    ASSERT_TRUE(stream.ok()) << stream.status().ToString();
    EXPECT_GT(stream->size(), previous_bytes) << quality;  // higher quality, more bytes
    previous_bytes = stream->size();
    auto image = DefaultImageDecoder().Decode(ImageCodec::kAv1, *stream, 96 * 64);
    ASSERT_TRUE(image.ok()) << image.status().ToString();
    EXPECT_EQ(image->width, 96u);
    EXPECT_EQ(image->height, 64u);
    EXPECT_EQ(image->channels, 3);
    EXPECT_GE(Psnr(image->pixels, rgb), min_psnr) << quality;
  }
}

// Quantizer 0 codes the planes losslessly: what is left is the colour conversion's rounding and the chroma
// halving, none on a flat colour.
TEST_F(Av1CodecTest, AFlatColourComesBackWithinConversionRounding) {
  std::vector<uint8_t> rgb;
  for (int i = 0; i < 17 * 9; ++i) rgb.insert(rgb.end(), {200, 100, 50});
  auto stream = EncodeAv1(17, 9, rgb, 100, 6);
  ASSERT_TRUE(stream.ok()) << stream.status().ToString();
  auto image = DecodeAv1(*stream, 17 * 9);
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  for (size_t i = 0; i < rgb.size(); ++i) EXPECT_NEAR(image->pixels[i], rgb[i], 1) << i;
}

// Odd sizes keep their last column and row. The reference is the colour conversion alone (4:2:0 loses much of
// a colour that changes from pixel to pixel, as this one does at these sizes), so only the coding is
// measured.
TEST_F(Av1CodecTest, OddAndTinySizes) {
  for (const auto& [w, h] : {std::pair{1u, 1u}, std::pair{3u, 5u}, std::pair{17u, 2u}, std::pair{1u, 40u}}) {
    const std::vector<uint8_t> rgb = Smooth(w, h);
    const Ycbcr420 planes = RgbToYcbcr420(w, h, rgb);
    YcbcrPlanes view;
    view.width = w;
    view.height = h;
    view.shift_x = view.shift_y = 1;
    view.plane[0] = planes.y.data();
    view.plane[1] = planes.cb.data();
    view.plane[2] = planes.cr.data();
    view.stride[0] = w;
    view.stride[1] = view.stride[2] = (w + 1) / 2;
    std::vector<uint8_t> converted(rgb.size());
    YcbcrToRgb(view, converted);

    auto stream = EncodeAv1(w, h, rgb, 95, 8);
    ASSERT_TRUE(stream.ok()) << stream.status().ToString();
    auto image = DecodeAv1(*stream, uint64_t{w} * h);
    ASSERT_TRUE(image.ok()) << image.status().ToString();
    EXPECT_EQ(image->width, w);
    EXPECT_EQ(image->height, h);
    EXPECT_GE(Psnr(image->pixels, converted), 38.0) << w << "x" << h;
  }
}

TEST_F(Av1CodecTest, Deterministic) {
  const std::vector<uint8_t> rgb = Smooth(40, 24);
  EXPECT_EQ(*EncodeAv1(40, 24, rgb, 50, 6), *EncodeAv1(40, 24, rgb, 50, 6));
}

TEST_F(Av1CodecTest, QualityMapsToTheQuantizerAsLibavifDoes) {
  EXPECT_EQ(Av1QuantizerForQuality(100), 0);
  EXPECT_EQ(Av1QuantizerForQuality(50), 32);  // 31.5 rounds up
  EXPECT_EQ(Av1QuantizerForQuality(1), 62);
}

TEST_F(Av1CodecTest, BadArguments) {
  const std::vector<uint8_t> rgb = Smooth(8, 8);
  EXPECT_EQ(EncodeAv1(0, 8, {}, 50, 6).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeAv1(8, 7, rgb, 50, 6).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeAv1(8, 8, rgb, 0, 6).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeAv1(8, 8, rgb, 50, 10).status().code(), StatusCode::kInvalidArgument);
}

TEST_F(Av1CodecTest, HostileStreamsAreRefusedCleanly) {
  const std::vector<uint8_t> rgb = Smooth(32, 32);
  const std::vector<uint8_t> stream = *EncodeAv1(32, 32, rgb, 50, 6);
  auto code = [](std::span<const uint8_t> bytes, uint64_t max_pixels = 32 * 32) {
    return DecodeAv1(bytes, max_pixels).status().code();
  };
  EXPECT_EQ(code({}), StatusCode::kTruncated);
  // Every cut is an error, never a picture.
  for (size_t n = 1; n < stream.size(); n += std::max<size_t>(1, stream.size() / 97)) {
    const StatusCode c = code(std::span(stream).first(n));
    EXPECT_TRUE(c == StatusCode::kTruncated || c == StatusCode::kCorrupt) << n << " bytes: " << int(c);
  }
  std::vector<uint8_t> garbage(300);
  for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<uint8_t>(i * 37 + 11);
  EXPECT_EQ(code(garbage), StatusCode::kCorrupt);
  // Two pictures where one belongs: two temporal units, or two frames in one.
  std::vector<uint8_t> two = stream;
  two.insert(two.end(), stream.begin(), stream.end());
  auto twice = DecodeAv1(two, 32 * 32);
  EXPECT_EQ(twice.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(twice.status().message().find("a second temporal unit"), std::string::npos)
      << twice.status().ToString();
  ASSERT_EQ(stream[0], 0x12);  // the temporal delimiter OBU, 2 bytes
  std::vector<uint8_t> one_unit = stream;
  one_unit.insert(one_unit.end(), stream.begin() + 2, stream.end());
  auto frames = DecodeAv1(one_unit, 32 * 32);
  EXPECT_EQ(frames.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(frames.status().message().find("more than one frame"), std::string::npos)
      << frames.status().ToString();
  // Bytes after the frame: a padding OBU is allowed, anything else is not.
  std::vector<uint8_t> padded = stream;
  padded.insert(padded.end(), {0x7A, 0x02, 0x00, 0x00});  // OBU_PADDING with its size field, 2 bytes
  EXPECT_TRUE(DecodeAv1(padded, 32 * 32).ok());
  for (const std::vector<uint8_t>& tail : {std::vector<uint8_t>{0x00}, std::vector<uint8_t>{0x01, 0x02, 0x03},
                                           std::vector<uint8_t>{0x12, 0x00}}) {
    std::vector<uint8_t> trailing = stream;
    trailing.insert(trailing.end(), tail.begin(), tail.end());
    EXPECT_EQ(code(trailing), StatusCode::kCorrupt) << int{tail[0]};
  }
  // A cut inside an OBU is Truncated.
  EXPECT_EQ(code(std::span(stream).first(stream.size() - 1)), StatusCode::kTruncated);
  // Larger than the caller allows: refused from the sequence header, before any picture.
  auto large = DecodeAv1(stream, 32 * 31);
  EXPECT_EQ(large.status().code(), StatusCode::kLimitExceeded);
  EXPECT_NE(large.status().message().find("32x32"), std::string::npos) << large.status().ToString();
  // A PNG is no AV1 stream.
  const std::vector<uint8_t> png = *EncodePng(32, 32, 3, rgb);
  EXPECT_EQ(code(png), StatusCode::kCorrupt);
}

TEST(Av1NameTest, CodecName) { EXPECT_STREQ(ImageCodecName(ImageCodec::kAv1), "AV1"); }

}  // namespace
}  // namespace oic
