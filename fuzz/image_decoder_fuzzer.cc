// libFuzzer target: the reference-image adapters: oic::DefaultImageDecoder() (PNG through libpng, JPEG
// through libjpeg-turbo, AV1 through dav1d and decoder/ycbcr.h; decoder/image_decoder.h) and the IMAG chunk
// decoder above them (colour plus a separate PNG alpha plane, checked against the camera's size).
// Input: byte 0 picks the mode by its value mod 4:
//   1  PNG: the rest is a PNG stream          2  JPEG: the rest is a JPEG stream
//   3  AV1: the rest is an AV1 stream (low-overhead OBUs, decoder/av1_decoder.h)
//   0  IMAG chunk: bytes 1-2 and 3-4 (little endian) the camera's width - 1 and height - 1, byte 5 the
//      chunk's ordinal; the rest is the IMAG chunk payload (docs/bitstream.md section 5).
// A custom mutator rewrites the length and CRC of a mutated PNG chunk (PNG mode), so IHDR, PLTE, tRNS and the
// adapter's transforms are reached past libpng's CRC checks. Pixel limit 2^16 (oic::fuzz::Limits()).
// Seeds: fuzz/make_seeds: the colour and alpha streams and the IMAG payloads of the streams with images, and
// small PNGs, JPEGs and AV1 streams of every layout the adapter handles (grey, grey+alpha, RGB, RGBA, palette
// with tRNS, 1/2/4/16-bit, interlaced; baseline, 4:2:0, 4:4:4, grey and progressive JPEG; AV1 4:2:0 from 1 x
// 1 up, odd sizes, lossless to coarse). Checks: a decoded image is exactly the size and layout it says,
// within the pixel limit, and refused (LimitExceeded) with a limit one pixel smaller; PNG pixels survive
// EncodePng and decoding again exactly; a JPEG or AV1 image re-encoded (EncodeJpeg, EncodeAv1) decodes to the
// same size (and, for JPEG, the same channels; AV1 is always coded as colour). An IMAG chunk that decodes is
// its camera's size, opaque when it has no alpha, and re-encoded (EncodeImageChunk) as PNG decodes to the
// same pixels; in its own lossy codec (JPEG, AV1) to the same size and the same alpha plane (alpha is always
// lossless). Build: see fuzz/decode_fuzzer.cc or scripts/fuzz. Run:
//   build-fuzz/fuzz/image_decoder_fuzzer -max_total_time=60 -timeout=5 -malloc_limit_mb=128 CORPUS_DIR
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "codec/encoders/av1_encoder.h"
#include "codec/encoders/byte_writer.h"
#include "codec/encoders/image_encoder.h"
#include "codec/encoders/octree_image_encoder.h"
#include "decoder/container.h"
#include "decoder/image_decoder.h"
#include "fuzz/fuzz_common.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace {

constexpr uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
// libaom's fastest speed: the re-encoding checks sizes, not compression.
constexpr int kAv1Speed = 9;

// Byte 0 of an input, mod 4: which decoder it drives.
constexpr int kModes = 4;
constexpr int kModeImageChunk = 0;
oic::ImageCodec ModeCodec(int mode) {
  return mode == 1 ? oic::ImageCodec::kPng : mode == 2 ? oic::ImageCodec::kJpeg : oic::ImageCodec::kAv1;
}

uint32_t Be32(const uint8_t* p) {
  return uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | uint32_t{p[3]};
}
void PutBe32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

// PNG mode: mutate the data of one PNG chunk and write its length and CRC back; false when the input is not
// a well-framed PNG.
bool MutatePngChunk(uint8_t* data, size_t& size, size_t max_size, unsigned int seed) {
  if (size < 1 + 8 || std::memcmp(data + 1, kPngSignature, 8) != 0) return false;
  struct Chunk {
    uint8_t type[4];
    std::vector<uint8_t> body;
  };
  std::vector<Chunk> chunks;
  size_t pos = 9;
  while (pos + 12 <= size) {
    const uint32_t length = Be32(data + pos);
    if (length > size - pos - 12) return false;
    Chunk c;
    std::memcpy(c.type, data + pos + 4, 4);
    c.body.assign(data + pos + 8, data + pos + 8 + length);
    chunks.push_back(std::move(c));
    pos += 12 + length;
  }
  if (pos != size || chunks.empty()) return false;
  Chunk& chunk = chunks[seed % chunks.size()];
  const size_t old_size = chunk.body.size();
  chunk.body.resize(old_size + 16);
  chunk.body.resize(old_size == 0 ? 0 : LLVMFuzzerMutate(chunk.body.data(), old_size, chunk.body.size()));
  std::vector<uint8_t> out(data, data + 9);
  for (const Chunk& c : chunks) {
    PutBe32(out, static_cast<uint32_t>(c.body.size()));
    out.insert(out.end(), c.type, c.type + 4);
    out.insert(out.end(), c.body.begin(), c.body.end());
    PutBe32(out, oic::Crc32(std::span<const uint8_t>(c.type, 4), c.body));
  }
  if (out.size() > max_size) return false;
  std::memcpy(data, out.data(), out.size());
  size = out.size();
  return true;
}

void CheckDecoded(oic::ImageCodec codec, std::span<const uint8_t> bytes, const oic::DecodedImage& image,
                  uint64_t max_pixels) {
  const oic::ImageDecoder& decoder = oic::DefaultImageDecoder();
  const uint64_t pixels = uint64_t{image.width} * image.height;
  OIC_FUZZ_CHECK(image.width > 0 && image.height > 0 && pixels <= max_pixels);
  if (codec == oic::ImageCodec::kPng) {
    OIC_FUZZ_CHECK(image.channels >= 1 && image.channels <= 4);
  } else {
    OIC_FUZZ_CHECK(image.channels == 1 || image.channels == 3);
  }
  OIC_FUZZ_CHECK(image.pixels.size() == pixels * image.channels);
  // The limit is checked against the stream's own size, before the pixels are decoded.
  auto refused = decoder.Decode(codec, bytes, pixels - 1);
  OIC_FUZZ_CHECK(!refused.ok() && refused.status().code() == oic::StatusCode::kLimitExceeded);

  if (codec == oic::ImageCodec::kPng) {
    auto png = oic::EncodePng(image.width, image.height, image.channels, image.pixels);
    OIC_FUZZ_CHECK(png.ok());
    auto again = decoder.Decode(codec, *png, max_pixels);
    OIC_FUZZ_CHECK(again.ok() && again->width == image.width && again->height == image.height &&
                   again->channels == image.channels && again->pixels == image.pixels);
  } else if (codec == oic::ImageCodec::kJpeg && image.width <= 65500 && image.height <= 65500) {
    auto jpeg = oic::EncodeJpeg(image.width, image.height, image.channels, image.pixels, 90);
    OIC_FUZZ_CHECK(jpeg.ok());
    auto again = decoder.Decode(codec, *jpeg, max_pixels);
    OIC_FUZZ_CHECK(again.ok() && again->width == image.width && again->height == image.height &&
                   again->channels == image.channels);
  } else if (codec == oic::ImageCodec::kAv1) {
    // EncodeAv1 takes RGB: grey (4:0:0) is widened.
    std::vector<uint8_t> rgb;
    for (size_t i = 0; i < pixels; ++i) {
      for (int k = 0; k < 3; ++k)
        rgb.push_back(image.pixels[i * image.channels + (image.channels == 3 ? k : 0)]);
    }
    auto av1 = oic::EncodeAv1(image.width, image.height, rgb, 90, kAv1Speed);
    OIC_FUZZ_CHECK(av1.ok());
    auto again = decoder.Decode(codec, *av1, max_pixels);
    OIC_FUZZ_CHECK(again.ok() && again->width == image.width && again->height == image.height &&
                   again->channels == 3);
  }
}

void CheckImageChunk(std::span<const uint8_t> payload, uint32_t ordinal, const oic::Camera& camera,
                     const oic::DecodeLimits& limits) {
  const oic::ImageDecoder& decoder = oic::DefaultImageDecoder();
  auto image = oic::DecodeImageChunk(payload, ordinal, camera, decoder, limits);
  if (!image.ok()) return;
  oic::fuzz::CheckImage(*image, camera, limits);
  OIC_FUZZ_CHECK(image->coded_bytes == payload.size() - oic::kImageChunkHeaderSize);
  OIC_FUZZ_CHECK(static_cast<uint8_t>(image->codec) == payload[4]);

  oic::EncodeOptions png;
  png.image_codec = oic::ImageCodec::kPng;
  auto chunk = oic::EncodeImageChunk(image->pixels, image->has_alpha, ordinal, png);
  OIC_FUZZ_CHECK(chunk.ok());
  auto again = oic::DecodeImageChunk(*chunk, ordinal, camera, decoder, limits);
  OIC_FUZZ_CHECK(again.ok() && again->pixels == image->pixels && again->has_alpha == image->has_alpha);
  if (image->codec == oic::ImageCodec::kPng) return;
  // JPEG and AV1 colour is lossy and the stream does not record its quality: only the size and alpha can
  // match.
  oic::EncodeOptions lossy;
  lossy.image_codec = image->codec;
  lossy.av1_speed = kAv1Speed;
  chunk = oic::EncodeImageChunk(image->pixels, image->has_alpha, ordinal, lossy);
  OIC_FUZZ_CHECK(chunk.ok());
  again = oic::DecodeImageChunk(*chunk, ordinal, camera, decoder, limits);
  OIC_FUZZ_CHECK(again.ok() && again->has_alpha == image->has_alpha && again->codec == image->codec);
  for (size_t i = 3; i < image->pixels.rgba.size(); i += 4) {
    OIC_FUZZ_CHECK(again->pixels.rgba[i] == image->pixels.rgba[i]);
  }
}

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  if (size > 0 && data[0] % kModes == 1 && (seed & 1) != 0 &&
      MutatePngChunk(data, size, max_size, seed >> 1)) {
    return size;
  }
  return LLVMFuzzerMutate(data, size, max_size);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const oic::DecodeLimits limits = oic::fuzz::Limits();
  const int mode = data[0] % kModes;
  if (mode != kModeImageChunk) {
    const oic::ImageCodec codec = ModeCodec(mode);
    const std::span<const uint8_t> bytes(data + 1, size - 1);
    auto image = oic::DefaultImageDecoder().Decode(codec, bytes, limits.max_image_pixels);
    if (image.ok()) CheckDecoded(codec, bytes, *image, limits.max_image_pixels);
    return 0;
  }
  if (size < 6 + oic::kImageChunkHeaderSize) return 0;
  oic::Camera camera;
  camera.width = 1u + (uint32_t{data[1]} | uint32_t{data[2]} << 8);
  camera.height = 1u + (uint32_t{data[3]} | uint32_t{data[4]} << 8);
  if (!oic::CheckCamera(camera, limits).ok()) return 0;
  CheckImageChunk(std::span<const uint8_t>(data + 6, size - 6), data[5], camera, limits);
  return 0;
}
