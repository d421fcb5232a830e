// Reference-image codecs: codec/encoders/image_encoder.h against decoder/image_decoder.h, hand-built PNGs for
// the decoder's transforms, and hostile input (truncation sweeps, garbage, oversized headers, wrong codec
// tags).
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "codec/encoders/image_encoder.h"
#include "codec/encoders/test_cmyk_jpeg.h"
#include "decoder/image_decoder.h"

// The largest single operator-new request while g_track_allocations is set: proves that an oversized header
// is refused before the pixel buffer is allocated. Replacing the global operators affects the whole test
// binary, so they stay plain malloc/free.
namespace {
std::atomic<bool> g_track_allocations{false};
std::atomic<size_t> g_largest_allocation{0};

void* CountedAllocate(size_t size) {
  if (g_track_allocations.load(std::memory_order_relaxed)) {
    size_t seen = g_largest_allocation.load(std::memory_order_relaxed);
    while (size > seen && !g_largest_allocation.compare_exchange_weak(seen, size)) {
    }
  }
  return std::malloc(size == 0 ? 1 : size);
}
}  // namespace

// noinline: inlined into a caller, GCC pairs the malloc/free with the standard operators and warns of a
// mismatch.
[[gnu::noinline]] void* operator new(size_t size) {
  void* p = CountedAllocate(size);
  if (!p) throw std::bad_alloc();
  return p;
}
[[gnu::noinline]] void* operator new[](size_t size) {
  void* p = CountedAllocate(size);
  if (!p) throw std::bad_alloc();
  return p;
}
[[gnu::noinline]] void* operator new(size_t size, const std::nothrow_t&) noexcept {
  return CountedAllocate(size);
}
[[gnu::noinline]] void* operator new[](size_t size, const std::nothrow_t&) noexcept {
  return CountedAllocate(size);
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace oic {
namespace {

constexpr uint64_t kManyPixels = uint64_t{1} << 26;

StatusOr<DecodedImage> Decode(ImageCodec codec, const std::vector<uint8_t>& bytes,
                              uint64_t max_pixels = kManyPixels) {
  return DefaultImageDecoder().Decode(codec, bytes, max_pixels);
}

// Bytes that hit every value 0..255 in any 256 consecutive positions (167 is odd, so i * 167 permutes mod
// 256).
std::vector<uint8_t> ProceduralPixels(uint32_t width, uint32_t height, int channels) {
  std::vector<uint8_t> pixels(size_t{width} * height * static_cast<size_t>(channels));
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<uint8_t>((i * 167 + 91) ^ (i >> 8));
  return pixels;
}

// Smooth gradients and slow waves: what a rendered reference view looks like to a JPEG coder.
std::vector<uint8_t> SmoothPixels(uint32_t width, uint32_t height, int channels) {
  std::vector<uint8_t> pixels;
  pixels.reserve(size_t{width} * height * static_cast<size_t>(channels));
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      const double u = x / double(width), v = y / double(height);
      const double values[3] = {128 + 100 * std::sin(6.0 * u + 2.0 * v), 40 + 180 * u * v,
                                128 + 90 * std::cos(5.0 * v - 3.0 * u * u)};
      for (int c = 0; c < channels; ++c) pixels.push_back(static_cast<uint8_t>(std::lround(values[c])));
    }
  }
  return pixels;
}

void Put32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

void AppendChunk(std::vector<uint8_t>& png, const char* type, const std::vector<uint8_t>& data) {
  Put32(png, static_cast<uint32_t>(data.size()));
  std::vector<uint8_t> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  png.insert(png.end(), body.begin(), body.end());
  Put32(png, static_cast<uint32_t>(crc32(0, body.data(), static_cast<uInt>(body.size()))));
}

// A PNG written by hand (zlib + CRC, no libpng), so the decoder's transforms are checked against an
// independent writer: any colour type, bit depth and Adam7 interlacing; samples in row order, one value per
// sample.
struct PngSpec {
  uint32_t width = 0, height = 0;
  int bit_depth = 8;
  int color_type = 0;  // 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
  bool interlaced = false;
  std::vector<uint16_t> samples;
  std::vector<uint8_t> plte, trns;
};

int SamplesPerPixel(int color_type) {
  switch (color_type) {
    case 0:
      return 1;
    case 2:
      return 3;
    case 3:
      return 1;
    case 4:
      return 2;
    default:
      return 4;
  }
}

PngSpec Spec(uint32_t width, uint32_t height, int bit_depth, int color_type, bool interlaced = false) {
  PngSpec spec;
  spec.width = width;
  spec.height = height;
  spec.bit_depth = bit_depth;
  spec.color_type = color_type;
  spec.interlaced = interlaced;
  return spec;
}

std::vector<uint8_t> MakePng(const PngSpec& spec) {
  const int spp = SamplesPerPixel(spec.color_type);
  std::vector<uint8_t> raw;
  auto append_row = [&](uint32_t y, uint32_t x0, uint32_t dx) {
    raw.push_back(0);  // filter: none
    uint32_t bits = 0, acc = 0;
    for (uint32_t x = x0; x < spec.width; x += dx) {
      for (int s = 0; s < spp; ++s) {
        const uint16_t value = spec.samples[(size_t{y} * spec.width + x) * static_cast<size_t>(spp) + s];
        if (spec.bit_depth == 16) {
          raw.push_back(static_cast<uint8_t>(value >> 8));
          raw.push_back(static_cast<uint8_t>(value));
        } else if (spec.bit_depth == 8) {
          raw.push_back(static_cast<uint8_t>(value));
        } else {
          acc = (acc << spec.bit_depth) | value;
          bits += static_cast<uint32_t>(spec.bit_depth);
          if (bits == 8) {
            raw.push_back(static_cast<uint8_t>(acc));
            acc = bits = 0;
          }
        }
      }
    }
    if (bits > 0) raw.push_back(static_cast<uint8_t>(acc << (8 - bits)));
  };
  if (spec.interlaced) {
    static constexpr uint32_t kX0[7] = {0, 4, 0, 2, 0, 1, 0}, kY0[7] = {0, 0, 4, 0, 2, 0, 1};
    static constexpr uint32_t kDx[7] = {8, 8, 4, 4, 2, 2, 1}, kDy[7] = {8, 8, 8, 4, 4, 2, 2};
    for (int pass = 0; pass < 7; ++pass) {
      if (kX0[pass] >= spec.width || kY0[pass] >= spec.height) continue;  // empty passes have no rows at all
      for (uint32_t y = kY0[pass]; y < spec.height; y += kDy[pass]) append_row(y, kX0[pass], kDx[pass]);
    }
  } else {
    for (uint32_t y = 0; y < spec.height; ++y) append_row(y, 0, 1);
  }
  uLongf z_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<uint8_t> z(z_size);
  EXPECT_EQ(compress2(z.data(), &z_size, raw.data(), static_cast<uLong>(raw.size()), 6), Z_OK);
  z.resize(z_size);

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  Put32(ihdr, spec.width);
  Put32(ihdr, spec.height);
  ihdr.insert(ihdr.end(), {static_cast<uint8_t>(spec.bit_depth), static_cast<uint8_t>(spec.color_type), 0, 0,
                           static_cast<uint8_t>(spec.interlaced ? 1 : 0)});
  AppendChunk(png, "IHDR", ihdr);
  if (!spec.plte.empty()) AppendChunk(png, "PLTE", spec.plte);
  if (!spec.trns.empty()) AppendChunk(png, "tRNS", spec.trns);
  AppendChunk(png, "IDAT", z);
  AppendChunk(png, "IEND", {});
  return png;
}

std::vector<uint16_t> SampleRamp(size_t count, uint32_t modulus, uint32_t step) {
  std::vector<uint16_t> samples(count);
  for (size_t i = 0; i < count; ++i) samples[i] = static_cast<uint16_t>((i * step + i / 7) % modulus);
  return samples;
}

void ExpectDecodesTo(const std::vector<uint8_t>& png, uint32_t width, uint32_t height, int channels,
                     const std::vector<uint8_t>& expected) {
  auto decoded = Decode(ImageCodec::kPng, png);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(decoded->width, width);
  EXPECT_EQ(decoded->height, height);
  EXPECT_EQ(decoded->channels, channels);
  EXPECT_EQ(decoded->pixels, expected);
}

// Every prefix, each in its own exact-size allocation so the sanitizer sees any overread, is Truncated; the
// whole stream decodes; one byte more is Corrupt.
void ExpectEveryTruncationFails(ImageCodec codec, const std::vector<uint8_t>& bytes) {
  for (size_t length = 0; length < bytes.size(); ++length) {
    auto prefix = std::make_unique<uint8_t[]>(std::max<size_t>(length, 1));
    std::copy_n(bytes.begin(), length, prefix.get());
    auto decoded =
        DefaultImageDecoder().Decode(codec, std::span<const uint8_t>(prefix.get(), length), kManyPixels);
    ASSERT_FALSE(decoded.ok()) << ImageCodecName(codec) << " prefix of " << length << " of " << bytes.size()
                               << " bytes decoded";
    EXPECT_EQ(decoded.status().code(), StatusCode::kTruncated)
        << length << ": " << decoded.status().ToString();
  }
  ASSERT_TRUE(Decode(codec, bytes).ok());
  std::vector<uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_EQ(Decode(codec, longer).status().code(), StatusCode::kCorrupt);
}

// Host-order 16-bit samples out of DecodedImage::pixels.
std::vector<uint16_t> Samples16(const DecodedImage& image) {
  std::vector<uint16_t> samples(image.pixels.size() / 2);
  std::memcpy(samples.data(), image.pixels.data(), samples.size() * 2);
  return samples;
}

ImageFileOptions Keep16() {
  ImageFileOptions options;
  options.keep_16_bit = true;
  return options;
}

// ---- PNG round trips ----

TEST(ImagePng, ExactRoundTripEveryChannelCountAndSize) {
  const std::pair<uint32_t, uint32_t> sizes[] = {{1, 1}, {3, 7}, {64, 48}};
  for (int channels = 1; channels <= 4; ++channels) {
    for (const auto& [width, height] : sizes) {
      SCOPED_TRACE(testing::Message() << width << "x" << height << "x" << channels);
      const std::vector<uint8_t> pixels = ProceduralPixels(width, height, channels);
      if (pixels.size() >= 256) {
        EXPECT_EQ(std::vector<bool>(256, true), [&] {
          std::vector<bool> seen(256, false);
          for (uint8_t p : pixels) seen[p] = true;
          return seen;
        }());
      }
      auto png = EncodePng(width, height, channels, pixels);
      ASSERT_TRUE(png.ok()) << png.status().ToString();
      ExpectDecodesTo(*png, width, height, channels, pixels);
    }
  }
}

TEST(ImagePng, EncodingIsDeterministicAndCarriesOnlyCriticalChunks) {
  const std::vector<uint8_t> rgb = SmoothPixels(64, 48, 3);
  for (int channels = 1; channels <= 4; ++channels) {
    // Smooth colour (or its red as grey), and a ramp alpha where the format has one.
    std::vector<uint8_t> pixels;
    for (size_t i = 0; i < size_t{64} * 48; ++i) {
      const int colours = channels >= 3 ? 3 : 1;
      for (int c = 0; c < colours; ++c) pixels.push_back(rgb[3 * i + c]);
      if (channels % 2 == 0) pixels.push_back(static_cast<uint8_t>(i));
    }
    auto first = EncodePng(64, 48, channels, pixels);
    auto second = EncodePng(64, 48, channels, pixels);
    ASSERT_TRUE(first.ok() && second.ok());
    EXPECT_EQ(*first, *second);
    // Signature, IHDR (25 bytes), then only IDAT chunks, then IEND: no tIME, gAMA or text.
    size_t at = 8 + 25;
    EXPECT_EQ(std::string(first->begin() + 12, first->begin() + 16), "IHDR");
    while (at + 8 <= first->size()) {
      const uint32_t length = uint32_t((*first)[at]) << 24 | uint32_t((*first)[at + 1]) << 16 |
                              uint32_t((*first)[at + 2]) << 8 | (*first)[at + 3];
      const std::string type(first->begin() + static_cast<ptrdiff_t>(at + 4),
                             first->begin() + static_cast<ptrdiff_t>(at + 8));
      EXPECT_TRUE(type == "IDAT" || type == "IEND") << type;
      at += 12 + length;
    }
    EXPECT_EQ(at, first->size());
  }
}

TEST(ImagePng, EncoderRejectsBadArguments) {
  const std::vector<uint8_t> pixels(4 * 3 * 3);
  EXPECT_TRUE(EncodePng(4, 3, 3, pixels).ok());
  for (int channels : {0, 5, -1}) {
    EXPECT_EQ(EncodePng(4, 3, channels, pixels).status().code(), StatusCode::kInvalidArgument) << channels;
  }
  EXPECT_EQ(EncodePng(4, 3, 4, pixels).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodePng(4, 3, 3, std::span(pixels).first(pixels.size() - 1)).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodePng(0, 3, 3, {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodePng(4, 0, 3, {}).status().code(), StatusCode::kInvalidArgument);
  // width * channels * height overflows 64 bits: must be a size mismatch, not a wrapped product.
  EXPECT_EQ(EncodePng(0xFFFFFFFFu, 0xFFFFFFFFu, 4, pixels).status().code(), StatusCode::kInvalidArgument);
}

// ---- PNG decoder transforms, on hand-built files ----

TEST(ImagePng, PaletteWithTransparencyExpandsToRgba) {
  PngSpec spec = Spec(5, 3, 8, 3);
  spec.samples = SampleRamp(15, 4, 3);
  spec.plte = {10, 20, 30, 40, 50, 60, 70, 80, 90, 200, 210, 220};
  spec.trns = {0, 128};  // entries 2 and 3 stay opaque
  std::vector<uint8_t> expected;
  for (uint16_t index : spec.samples) {
    expected.insert(expected.end(), spec.plte.begin() + 3 * index, spec.plte.begin() + 3 * index + 3);
    expected.push_back(index < spec.trns.size() ? spec.trns[index] : 255);
  }
  ExpectDecodesTo(MakePng(spec), 5, 3, 4, expected);
}

TEST(ImagePng, LowBitPaletteWithoutTransparencyExpandsToRgb) {
  PngSpec spec = Spec(7, 2, 2, 3);
  spec.samples = SampleRamp(14, 4, 1);
  spec.plte = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  std::vector<uint8_t> expected;
  for (uint16_t index : spec.samples) {
    expected.insert(expected.end(), spec.plte.begin() + 3 * index, spec.plte.begin() + 3 * index + 3);
  }
  ExpectDecodesTo(MakePng(spec), 7, 2, 3, expected);
}

// docs/bitstream.md §5: what libpng would only warn about, or decode as black, is an error.
TEST(ImagePng, InvalidPalettesAreCorrupt) {
  PngSpec past = Spec(4, 2, 2, 3, true);
  past.samples = {0, 1, 0, 1, 1, 0, 2, 0};  // index 2 of a 2-entry palette
  past.plte = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(Decode(ImageCodec::kPng, MakePng(past)).status().code(), StatusCode::kCorrupt);
  past.samples[6] = 1;
  ExpectDecodesTo(MakePng(past), 4, 2, 3,
                  {1, 2, 3, 4, 5, 6, 1, 2, 3, 4, 5, 6, 4, 5, 6, 1, 2, 3, 4, 5, 6, 1, 2, 3});
  PngSpec long_trns = past;
  long_trns.trns = {1, 2, 3};  // more entries than the palette
  EXPECT_EQ(Decode(ImageCodec::kPng, MakePng(long_trns)).status().code(), StatusCode::kCorrupt);
}

TEST(ImagePng, LowBitGreyScalesToEightBits) {
  for (int bit_depth : {1, 2, 4}) {
    SCOPED_TRACE(bit_depth);
    const uint32_t levels = 1u << bit_depth;
    PngSpec spec = Spec(11, 3, bit_depth, 0);
    spec.samples = SampleRamp(33, levels, 5);
    std::vector<uint8_t> expected;
    for (uint16_t v : spec.samples) expected.push_back(static_cast<uint8_t>(v * 255 / (levels - 1)));
    ExpectDecodesTo(MakePng(spec), 11, 3, 1, expected);
  }
}

// The reference-image decoder keeps the high byte; ingest's DecodeImageFile every bit when asked.
TEST(ImagePng, SixteenBitKeepsTheHighByteOrEverySample) {
  for (int color_type : {0, 2, 4, 6}) {
    SCOPED_TRACE(color_type);
    const int spp = SamplesPerPixel(color_type);
    PngSpec spec = Spec(6, 4, 16, color_type);
    spec.samples = SampleRamp(size_t{24} * spp, 65536, 2741);
    std::vector<uint8_t> expected;
    for (uint16_t v : spec.samples) expected.push_back(static_cast<uint8_t>(v >> 8));
    ExpectDecodesTo(MakePng(spec), 6, 4, spp, expected);
    auto decoded = DecodeImageFile(ImageCodec::kPng, MakePng(spec), kManyPixels, Keep16());
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->bits, 16);
    EXPECT_EQ(decoded->channels, spp);
    EXPECT_EQ(Samples16(*decoded), spec.samples);
    // An 8-bit file stays 8-bit with the option.
    PngSpec eight = Spec(6, 4, 8, color_type);
    eight.samples = SampleRamp(size_t{24} * spp, 256, 37);
    auto narrow = DecodeImageFile(ImageCodec::kPng, MakePng(eight), kManyPixels, Keep16());
    ASSERT_TRUE(narrow.ok());
    EXPECT_EQ(narrow->bits, 8);
    EXPECT_EQ(narrow->pixels, std::vector<uint8_t>(eight.samples.begin(), eight.samples.end()));
  }
}

TEST(ImagePng, GreyAndRgbTransparencyBecomeAlpha) {
  PngSpec grey = Spec(4, 4, 8, 0);
  grey.samples = SampleRamp(16, 5, 1);
  grey.trns = {0, 3};  // grey 3 is transparent
  std::vector<uint8_t> expected;
  for (uint16_t v : grey.samples) expected.insert(expected.end(), {uint8_t(v), uint8_t(v == 3 ? 0 : 255)});
  ExpectDecodesTo(MakePng(grey), 4, 4, 2, expected);

  PngSpec rgb = Spec(3, 2, 8, 2);
  rgb.samples = {1, 2, 3, 9, 9, 9, 1, 2, 3, 4, 5, 6, 9, 9, 9, 9, 9, 8};
  rgb.trns = {0, 9, 0, 9, 0, 9};  // RGB (9, 9, 9) is transparent
  expected.clear();
  for (size_t i = 0; i < rgb.samples.size(); i += 3) {
    const bool key = rgb.samples[i] == 9 && rgb.samples[i + 1] == 9 && rgb.samples[i + 2] == 9;
    for (int c = 0; c < 3; ++c) expected.push_back(static_cast<uint8_t>(rgb.samples[i + c]));
    expected.push_back(key ? 0 : 255);
  }
  ExpectDecodesTo(MakePng(rgb), 3, 2, 4, expected);
}

TEST(ImagePng, InterlacedMatchesProgressiveOrder) {
  for (int color_type : {0, 2, 4, 6}) {
    for (const auto& [width, height] : {std::pair<uint32_t, uint32_t>{13, 11}, {1, 1}, {2, 9}, {9, 2}}) {
      SCOPED_TRACE(testing::Message() << color_type << " " << width << "x" << height);
      const int spp = SamplesPerPixel(color_type);
      PngSpec spec = Spec(width, height, 8, color_type, true);
      spec.samples = SampleRamp(size_t{width} * height * spp, 256, 37);
      std::vector<uint8_t> expected(spec.samples.begin(), spec.samples.end());
      ExpectDecodesTo(MakePng(spec), width, height, spp, expected);
    }
  }
}

// ---- PNG hostile input ----

TEST(ImagePng, EveryTruncationIsAnError) {
  auto png = EncodePng(5, 4, 3, ProceduralPixels(5, 4, 3));
  ASSERT_TRUE(png.ok());
  ExpectEveryTruncationFails(ImageCodec::kPng, *png);
  PngSpec interlaced = Spec(9, 7, 8, 6, true);
  interlaced.samples = SampleRamp(9 * 7 * 4, 256, 91);
  ExpectEveryTruncationFails(ImageCodec::kPng, MakePng(interlaced));
}

TEST(ImagePng, BadCrcIsCorrupt) {
  auto png = EncodePng(5, 4, 3, ProceduralPixels(5, 4, 3));
  ASSERT_TRUE(png.ok());
  // Flip one byte inside the IDAT data (after signature 8 + IHDR 25 + IDAT length and type 8).
  std::vector<uint8_t> flipped = *png;
  flipped[8 + 25 + 8 + 2] ^= 0x40;
  auto decoded = Decode(ImageCodec::kPng, flipped);
  ASSERT_FALSE(decoded.ok());
  EXPECT_EQ(decoded.status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(decoded.status().message().rfind("PNG: ", 0), 0u) << decoded.status().message();
}

TEST(ImagePng, HugeHeaderIsRefusedBeforeAllocating) {
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  Put32(ihdr, 100000);
  Put32(ihdr, 100000);
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
  AppendChunk(png, "IHDR", ihdr);
  AppendChunk(png, "IDAT", {0x78, 0x9C, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01});
  AppendChunk(png, "IEND", {});
  g_largest_allocation = 0;
  g_track_allocations = true;
  auto decoded = Decode(ImageCodec::kPng, png, 1 << 20);
  g_track_allocations = false;
  ASSERT_FALSE(decoded.ok());
  EXPECT_EQ(decoded.status().code(), StatusCode::kLimitExceeded) << decoded.status().ToString();
  EXPECT_LT(g_largest_allocation.load(), size_t{1} << 16);
  // The same header is refused by the limit alone: with a limit just above 10^10 it gets to the data.
  EXPECT_EQ(Decode(ImageCodec::kPng, png, 10'000'000'000 - 1).status().code(), StatusCode::kLimitExceeded);
}

TEST(ImagePng, ZeroSizeHeaderIsAnError) {
  for (const auto& [width, height] : {std::pair<uint32_t, uint32_t>{0, 4}, {4, 0}}) {
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    std::vector<uint8_t> ihdr;
    Put32(ihdr, width);
    Put32(ihdr, height);
    ihdr.insert(ihdr.end(), {8, 0, 0, 0, 0});
    AppendChunk(png, "IHDR", ihdr);
    AppendChunk(png, "IEND", {});
    auto decoded = Decode(ImageCodec::kPng, png);
    EXPECT_EQ(decoded.status().code(), StatusCode::kCorrupt) << decoded.status().ToString();
  }
}

// ---- JPEG ----

TEST(ImageJpeg, ColourRoundTripIsAbovePsnrFloorsThatRiseWithQuality) {
  constexpr uint32_t kWidth = 128, kHeight = 96;
  const std::vector<uint8_t> pixels = SmoothPixels(kWidth, kHeight, 3);
  // Floors 1 dB below the PSNR measured with libjpeg-turbo 2.1.5 (39.94, 42.86, 47.58, 49.91 dB); the jump
  // from 75 to 90 is partly the switch to 4:4:4 chroma.
  const std::pair<int, double> floors[] = {{50, 38.9}, {75, 41.8}, {90, 46.5}, {95, 48.9}};
  double previous = 0;
  for (const auto& [quality, floor] : floors) {
    auto jpeg = EncodeJpeg(kWidth, kHeight, 3, pixels, quality);
    ASSERT_TRUE(jpeg.ok()) << jpeg.status().ToString();
    auto decoded = Decode(ImageCodec::kJpeg, *jpeg);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->width, kWidth);
    EXPECT_EQ(decoded->height, kHeight);
    EXPECT_EQ(decoded->channels, 3);
    const double psnr = Psnr(pixels, decoded->pixels);
    std::printf("colour q%d: %zu bytes, PSNR %.2f dB\n", quality, jpeg->size(), psnr);
    EXPECT_GT(psnr, floor) << "quality " << quality;
    EXPECT_GT(psnr, previous) << "quality " << quality;
    previous = psnr;
  }
}

TEST(ImageJpeg, GreyRoundTripIsAbovePsnrFloorsThatRiseWithQuality) {
  constexpr uint32_t kWidth = 128, kHeight = 96;
  const std::vector<uint8_t> pixels = SmoothPixels(kWidth, kHeight, 1);
  // Floors 1 dB below the measured 45.50, 49.70, 53.44, 55.62 dB.
  const std::pair<int, double> floors[] = {{50, 44.5}, {75, 48.7}, {90, 52.4}, {95, 54.6}};
  double previous = 0;
  for (const auto& [quality, floor] : floors) {
    auto jpeg = EncodeJpeg(kWidth, kHeight, 1, pixels, quality);
    ASSERT_TRUE(jpeg.ok()) << jpeg.status().ToString();
    auto decoded = Decode(ImageCodec::kJpeg, *jpeg);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->channels, 1);
    const double psnr = Psnr(pixels, decoded->pixels);
    std::printf("grey q%d: %zu bytes, PSNR %.2f dB\n", quality, jpeg->size(), psnr);
    EXPECT_GT(psnr, floor) << "quality " << quality;
    EXPECT_GT(psnr, previous) << "quality " << quality;
    previous = psnr;
  }
}

TEST(ImageJpeg, EncodingIsDeterministic) {
  const std::vector<uint8_t> colour = SmoothPixels(40, 24, 3), grey = SmoothPixels(40, 24, 1);
  for (int quality : {1, 50, 89, 90, 100}) {
    EXPECT_EQ(*EncodeJpeg(40, 24, 3, colour, quality), *EncodeJpeg(40, 24, 3, colour, quality)) << quality;
    EXPECT_EQ(*EncodeJpeg(40, 24, 1, grey, quality), *EncodeJpeg(40, 24, 1, grey, quality)) << quality;
  }
}

// The sampling factors of the first component in SOF0, for the subsampling choice.
int LumaSamplingFactors(const std::vector<uint8_t>& jpeg) {
  for (size_t i = 2; i + 11 < jpeg.size(); ++i) {
    if (jpeg[i] == 0xFF && jpeg[i + 1] == 0xC0) return jpeg[i + 11];
  }
  return -1;
}

TEST(ImageJpeg, ChromaIsSubsampledBelowQuality90Only) {
  const std::vector<uint8_t> pixels = SmoothPixels(32, 32, 3);
  EXPECT_EQ(LumaSamplingFactors(*EncodeJpeg(32, 32, 3, pixels, 89)), 0x22);  // 4:2:0
  EXPECT_EQ(LumaSamplingFactors(*EncodeJpeg(32, 32, 3, pixels, 90)), 0x11);  // 4:4:4
  EXPECT_EQ(LumaSamplingFactors(*EncodeJpeg(32, 32, 3, pixels, 95, true, JpegChroma::k420)), 0x22);
  EXPECT_EQ(LumaSamplingFactors(*EncodeJpeg(32, 32, 3, pixels, 50, true, JpegChroma::k444)), 0x11);
}

// The quantization steps of table `id` (DQT, 8-bit precision, natural order or zigzag alike), or empty.
std::vector<int> QuantTable(const std::vector<uint8_t>& jpeg, int id) {
  for (size_t i = 2; i + 4 < jpeg.size(); ++i) {
    if (jpeg[i] != 0xFF || jpeg[i + 1] != 0xDB) continue;
    const size_t end = i + 2 + (size_t{jpeg[i + 2]} << 8 | jpeg[i + 3]);
    for (size_t t = i + 4; t + 65 <= end && t + 65 <= jpeg.size(); t += 65) {
      if ((jpeg[t] & 0x0F) == id && (jpeg[t] >> 4) == 0)
        return std::vector<int>(jpeg.begin() + static_cast<ptrdiff_t>(t) + 1,
                                jpeg.begin() + static_cast<ptrdiff_t>(t) + 65);
    }
  }
  return {};
}

TEST(ImageJpeg, FlatQuantizationHasOneLumaStepAndIjgChroma) {
  const std::vector<uint8_t> pixels = SmoothPixels(32, 32, 3);
  const std::vector<uint8_t> flat =
      *EncodeJpeg(32, 32, 3, pixels, 50, true, JpegChroma::kAuto, JpegQuantization::kFlat);
  const std::vector<uint8_t> ijg =
      *EncodeJpeg(32, 32, 3, pixels, 50, true, JpegChroma::kAuto, JpegQuantization::kIjg);
  const std::vector<int> flat_luma = QuantTable(flat, 0), ijg_luma = QuantTable(ijg, 0);
  ASSERT_EQ(flat_luma.size(), 64u);
  ASSERT_EQ(ijg_luma.size(), 64u);
  EXPECT_TRUE(std::all_of(flat_luma.begin(), flat_luma.end(), [](int q) { return q == 16; }));  // quality 50
  EXPECT_FALSE(std::all_of(ijg_luma.begin(), ijg_luma.end(), [&](int q) { return q == ijg_luma[0]; }));
  EXPECT_EQ(QuantTable(flat, 1), QuantTable(ijg, 1));  // chroma: IJG's in both
  // Quality scales the flat step as IJG's: 5000 / 25 = 200 % at quality 25.
  const std::vector<int> coarse =
      QuantTable(*EncodeJpeg(32, 32, 3, pixels, 25, true, JpegChroma::kAuto, JpegQuantization::kFlat), 0);
  ASSERT_EQ(coarse.size(), 64u);
  EXPECT_EQ(coarse[0], 32);
}

TEST(ImageJpeg, OddSizesRoundTrip) {
  for (const auto& [width, height] : {std::pair<uint32_t, uint32_t>{1, 1}, {3, 7}, {17, 9}}) {
    for (int channels : {1, 3}) {
      const std::vector<uint8_t> pixels = SmoothPixels(width, height, channels);
      auto jpeg = EncodeJpeg(width, height, channels, pixels, 95);
      ASSERT_TRUE(jpeg.ok());
      auto decoded = Decode(ImageCodec::kJpeg, *jpeg);
      ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
      EXPECT_EQ(decoded->width, width);
      EXPECT_EQ(decoded->height, height);
      EXPECT_EQ(decoded->pixels.size(), pixels.size());
      EXPECT_GT(Psnr(pixels, decoded->pixels), 35.0);
    }
  }
}

TEST(ImageJpeg, EncoderRejectsBadArguments) {
  const std::vector<uint8_t> pixels(8 * 8 * 3);
  EXPECT_TRUE(EncodeJpeg(8, 8, 3, pixels, 75).ok());
  for (int channels : {0, 2, 4}) {
    EXPECT_EQ(EncodeJpeg(8, 8, channels, pixels, 75).status().code(), StatusCode::kInvalidArgument)
        << channels;
  }
  for (int quality : {0, 101, -5}) {
    EXPECT_EQ(EncodeJpeg(8, 8, 3, pixels, quality).status().code(), StatusCode::kInvalidArgument) << quality;
  }
  EXPECT_EQ(EncodeJpeg(8, 8, 1, pixels, 75).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeJpeg(0, 8, 3, {}, 75).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodeJpeg(8, 0, 3, {}, 75).status().code(), StatusCode::kInvalidArgument);
  const std::vector<uint8_t> wide(70000);
  EXPECT_EQ(EncodeJpeg(70000, 1, 1, wide, 75).status().code(), StatusCode::kInvalidArgument);
}

TEST(ImageJpeg, EveryTruncationIsAnError) {
  for (int channels : {1, 3}) {
    for (int quality : {80, 95}) {  // 4:2:0 and 4:4:4
      auto jpeg = EncodeJpeg(16, 16, channels, SmoothPixels(16, 16, channels), quality);
      ASSERT_TRUE(jpeg.ok());
      ExpectEveryTruncationFails(ImageCodec::kJpeg, *jpeg);
    }
  }
}

// EncodeJpeg writes baseline only; progressive streams (many scans, where libjpeg is most forgiving about a
// cut) come straight from TurboJPEG.
std::vector<uint8_t> ProgressiveJpeg(uint32_t width, uint32_t height, const std::vector<uint8_t>& rgb) {
  tjhandle tj = tjInitCompress();
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const int failed = tjCompress2(tj, rgb.data(), int(width), int(width * 3), int(height), TJPF_RGB, &buffer,
                                 &size, TJSAMP_420, 85, TJFLAG_PROGRESSIVE | TJFLAG_ACCURATEDCT);
  std::vector<uint8_t> jpeg;
  if (failed == 0) jpeg.assign(buffer, buffer + size);
  tjFree(buffer);
  tjDestroy(tj);
  return jpeg;
}

TEST(ImageJpeg, ProgressiveDecodesAndEveryTruncationIsAnError) {
  const std::vector<uint8_t> pixels = SmoothPixels(24, 16, 3);
  const std::vector<uint8_t> jpeg = ProgressiveJpeg(24, 16, pixels);
  ASSERT_FALSE(jpeg.empty());
  auto decoded = Decode(ImageCodec::kJpeg, jpeg);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  // Same quantized coefficients as the baseline stream, only sent in several scans: the same pixels come out.
  auto baseline = Decode(ImageCodec::kJpeg, *EncodeJpeg(24, 16, 3, pixels, 85));
  ASSERT_TRUE(baseline.ok());
  EXPECT_EQ(decoded->pixels, baseline->pixels);
  EXPECT_GT(Psnr(pixels, decoded->pixels), 30.0);
  ExpectEveryTruncationFails(ImageCodec::kJpeg, jpeg);
}

TEST(ImageJpeg, TruncatedEntropyDataIsReportedAsTruncated) {
  auto jpeg = EncodeJpeg(64, 64, 3, SmoothPixels(64, 64, 3), 80);
  ASSERT_TRUE(jpeg.ok());
  const std::vector<uint8_t> half(jpeg->begin(), jpeg->end() - static_cast<ptrdiff_t>(jpeg->size() / 4));
  auto decoded = Decode(ImageCodec::kJpeg, half);
  ASSERT_FALSE(decoded.ok());
  EXPECT_EQ(decoded.status().code(), StatusCode::kTruncated) << decoded.status().ToString();
  EXPECT_EQ(decoded.status().message().rfind("JPEG: ", 0), 0u) << decoded.status().message();
}

TEST(ImageJpeg, WarningInTheEntropyDataIsAnError) {
  // An RST marker where none belongs cuts the entropy-coded segment short: libjpeg only warns and fills the
  // rest with grey, so a lenient decoder would return a damaged picture.
  auto jpeg = EncodeJpeg(64, 64, 3, SmoothPixels(64, 64, 3), 80);
  ASSERT_TRUE(jpeg.ok());
  size_t sos = 0;
  for (size_t i = 2; i + 3 < jpeg->size() && sos == 0; ++i) {
    if ((*jpeg)[i] == 0xFF && (*jpeg)[i + 1] == 0xDA) sos = i;
  }
  ASSERT_NE(sos, 0u);
  const size_t scan_start = sos + 2 + (size_t((*jpeg)[sos + 2]) << 8 | (*jpeg)[sos + 3]);
  size_t cut = scan_start + (jpeg->size() - 2 - scan_start) / 2;
  if ((*jpeg)[cut - 1] == 0xFF) ++cut;  // keep a stuffed FF 00 pair together
  std::vector<uint8_t> damaged = *jpeg;
  damaged.insert(damaged.begin() + static_cast<ptrdiff_t>(cut), {0xFF, 0xD0});
  auto decoded = Decode(ImageCodec::kJpeg, damaged);
  ASSERT_FALSE(decoded.ok());
  EXPECT_EQ(decoded.status().code(), StatusCode::kCorrupt) << decoded.status().ToString();
}

TEST(ImageJpeg, HugeHeaderIsRefusedBeforeAllocating) {
  auto jpeg = EncodeJpeg(16, 16, 3, SmoothPixels(16, 16, 3), 80);
  ASSERT_TRUE(jpeg.ok());
  std::vector<uint8_t> huge = *jpeg;
  size_t sof = 0;
  for (size_t i = 2; i + 9 < huge.size() && sof == 0; ++i) {
    if (huge[i] == 0xFF && huge[i + 1] == 0xC0) sof = i;
  }
  ASSERT_NE(sof, 0u);
  // SOF0: FF C0, length (2), precision (1), height (2), width (2).
  huge[sof + 5] = 0xEA, huge[sof + 6] = 0x60;  // 60000
  huge[sof + 7] = 0xEA, huge[sof + 8] = 0x60;
  g_largest_allocation = 0;
  g_track_allocations = true;
  auto decoded = Decode(ImageCodec::kJpeg, huge, 1 << 20);
  g_track_allocations = false;
  ASSERT_FALSE(decoded.ok());
  EXPECT_EQ(decoded.status().code(), StatusCode::kLimitExceeded) << decoded.status().ToString();
  EXPECT_LT(g_largest_allocation.load(), size_t{1} << 16);
}

TEST(ImageJpeg, CmykIsCorrupt) {
  const std::vector<uint8_t> jpeg = TestCmykJpeg(7);
  ASSERT_FALSE(jpeg.empty());
  auto decoded = Decode(ImageCodec::kJpeg, jpeg);
  EXPECT_EQ(decoded.status().code(), StatusCode::kCorrupt) << decoded.status().ToString();
}

// ---- image files for ingest: DecodeImageFile, EncodePng16 ----

TEST(ImageFile, SixteenBitTransparencyBecomesSixteenBitAlpha) {
  PngSpec grey = Spec(4, 2, 16, 0);
  grey.samples = {0, 1000, 65535, 1000, 7, 1000, 1001, 999};
  grey.trns = {0x03, 0xE8};  // grey 1000 is transparent
  auto decoded = DecodeImageFile(ImageCodec::kPng, MakePng(grey), kManyPixels, Keep16());
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(decoded->channels, 2);
  std::vector<uint16_t> expected;
  for (uint16_t v : grey.samples) expected.insert(expected.end(), {v, uint16_t(v == 1000 ? 0 : 65535)});
  EXPECT_EQ(Samples16(*decoded), expected);
}

TEST(ImageFile, EncodePng16RoundTripsEveryChannelCount) {
  for (int channels = 1; channels <= 4; ++channels) {
    SCOPED_TRACE(channels);
    const std::vector<uint16_t> samples = SampleRamp(size_t{5} * 3 * channels, 65536, 40503);
    auto png = EncodePng16(5, 3, channels, samples);
    ASSERT_TRUE(png.ok()) << png.status().ToString();
    auto decoded = DecodeImageFile(ImageCodec::kPng, *png, kManyPixels, Keep16());
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->width, 5u);
    EXPECT_EQ(decoded->height, 3u);
    EXPECT_EQ(decoded->channels, channels);
    EXPECT_EQ(Samples16(*decoded), samples);
    // The reference-image decoder reads the same file as its high bytes.
    auto high = Decode(ImageCodec::kPng, *png);
    ASSERT_TRUE(high.ok());
    for (size_t i = 0; i < samples.size(); ++i) ASSERT_EQ(high->pixels[i], samples[i] >> 8) << i;
  }
  const std::vector<uint16_t> six(6);
  EXPECT_EQ(EncodePng16(2, 2, 1, six).status().message(), "PNG: 6 16-bit samples for a 2x2x1 image");
  EXPECT_EQ(EncodePng16(1, 1, 5, six).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodePng16(0, 6, 1, six).status().code(), StatusCode::kInvalidArgument);
}

TEST(ImageFile, HeaderOnlyStopsBeforeThePixels) {
  PngSpec spec = Spec(7, 5, 16, 6);
  spec.samples = SampleRamp(size_t{35} * 4, 65536, 11);
  ImageFileOptions options = Keep16();
  options.header_only = true;
  auto png = DecodeImageFile(ImageCodec::kPng, MakePng(spec), kManyPixels, options);
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  EXPECT_EQ(png->width, 7u);
  EXPECT_EQ(png->height, 5u);
  EXPECT_EQ(png->channels, 4);
  EXPECT_EQ(png->bits, 16);
  EXPECT_TRUE(png->pixels.empty());
  EXPECT_EQ(DecodeImageFile(ImageCodec::kPng, MakePng(spec), 34, options).status().code(),
            StatusCode::kLimitExceeded);
  auto jpeg = DecodeImageFile(ImageCodec::kJpeg, EncodeJpeg(9, 4, 1, SmoothPixels(9, 4, 1), 80).value(),
                              kManyPixels, options);
  ASSERT_TRUE(jpeg.ok()) << jpeg.status().ToString();
  EXPECT_EQ(jpeg->width, 9u);
  EXPECT_EQ(jpeg->channels, 1);
  EXPECT_TRUE(jpeg->pixels.empty());
}

TEST(ImageFile, TrailingBytesAreAllowedOnlyWhenAsked) {
  ImageFileOptions lenient;
  lenient.allow_trailing_bytes = true;
  const std::vector<uint8_t> pixels = SmoothPixels(16, 8, 3);
  for (ImageCodec codec : {ImageCodec::kPng, ImageCodec::kJpeg}) {
    SCOPED_TRACE(ImageCodecName(codec));
    std::vector<uint8_t> bytes = codec == ImageCodec::kPng ? EncodePng(16, 8, 3, pixels).value()
                                                           : EncodeJpeg(16, 8, 3, pixels, 90).value();
    const std::vector<uint8_t> clean = Decode(codec, bytes).value().pixels;
    bytes.insert(bytes.end(), {'m', 'o', 'r', 'e', 0, 1, 2});
    EXPECT_EQ(DecodeImageFile(codec, bytes, kManyPixels, {}).status().code(), StatusCode::kCorrupt);
    auto decoded = DecodeImageFile(codec, bytes, kManyPixels, lenient);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->pixels, clean);
  }
}

// ---- both codecs ----

TEST(ImageCodecs, WrongCodecTagIsAnError) {
  auto png = EncodePng(8, 8, 3, ProceduralPixels(8, 8, 3));
  auto jpeg = EncodeJpeg(8, 8, 3, SmoothPixels(8, 8, 3), 75);
  ASSERT_TRUE(png.ok() && jpeg.ok());
  EXPECT_EQ(Decode(ImageCodec::kJpeg, *png).status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(Decode(ImageCodec::kPng, *jpeg).status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(Decode(static_cast<ImageCodec>(7), *png).status().code(), StatusCode::kUnsupported);
  EXPECT_STREQ(ImageCodecName(ImageCodec::kPng), "PNG");
  EXPECT_STREQ(ImageCodecName(ImageCodec::kJpeg), "JPEG");
  EXPECT_STREQ(ImageCodecName(static_cast<ImageCodec>(7)), "unknown");
}

TEST(ImageCodecs, RandomGarbageIsAnError) {
  std::mt19937 rng(20240611);
  const std::vector<uint8_t> png_signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  const std::vector<uint8_t> jpeg_soi = {0xFF, 0xD8};
  for (int trial = 0; trial < 600; ++trial) {
    std::vector<uint8_t> bytes(rng() % 400);
    for (uint8_t& b : bytes) b = static_cast<uint8_t>(rng());
    // A third plain garbage, the rest behind a valid signature so the libraries' parsers are reached.
    if (trial % 3 == 1) bytes.insert(bytes.begin(), png_signature.begin(), png_signature.end());
    if (trial % 3 == 2) bytes.insert(bytes.begin(), jpeg_soi.begin(), jpeg_soi.end());
    for (ImageCodec codec : {ImageCodec::kPng, ImageCodec::kJpeg}) {
      auto decoded = Decode(codec, bytes);
      EXPECT_FALSE(decoded.ok()) << trial;
    }
  }
}

TEST(ImageCodecs, CorruptedBytesNeverCrash) {
  // Single-byte damage everywhere in valid files: may decode (a changed pixel) or fail, but must stay in
  // bounds.
  auto png = EncodePng(6, 5, 4, ProceduralPixels(6, 5, 4));
  auto jpeg = EncodeJpeg(16, 16, 3, SmoothPixels(16, 16, 3), 80);
  ASSERT_TRUE(png.ok() && jpeg.ok());
  for (const auto& [codec, original] :
       {std::pair{ImageCodec::kPng, *png}, std::pair{ImageCodec::kJpeg, *jpeg}}) {
    for (size_t i = 0; i < original.size(); ++i) {
      std::vector<uint8_t> damaged = original;
      damaged[i] ^= static_cast<uint8_t>(0x5A);
      auto decoded = Decode(codec, damaged);
      if (decoded.ok()) {
        EXPECT_EQ(decoded->pixels.size(), size_t{decoded->width} * decoded->height * decoded->channels);
      }
    }
  }
}

// ---- PSNR ----

TEST(ImagePsnr, HandWorkedValues) {
  const std::vector<uint8_t> a = {0, 0, 0, 0}, b = {0, 0, 0, 10};
  // SSE 100 over 4 bytes: MSE 25, PSNR 10 log10(65025 / 25) = 10 log10(2601) = 34.1514 dB.
  EXPECT_NEAR(Psnr(a, b), 34.1514, 1e-4);
  EXPECT_DOUBLE_EQ(Psnr(a, b), Psnr(b, a));
  const std::vector<uint8_t> black(6, 0), white(6, 255);
  EXPECT_DOUBLE_EQ(Psnr(black, white), 0.0);
  EXPECT_EQ(Psnr(a, a), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(Psnr(a, black)));
}

}  // namespace
}  // namespace oic
