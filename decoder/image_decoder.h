// Reference-image decoding (PNG, JPEG) behind one interface, so an embedder can supply its own codecs and the
// rest of the decoder never sees libpng or libjpeg-turbo. The encoder half is codec/encoders/image_encoder.h.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/status.h"

namespace oic {

// The codec tag of a reference-image chunk; the numbers are part of the bitstream.
// kAv1 is oic's extension (not an AFX codec): decoder/av1_decoder.h.
enum class ImageCodec : uint8_t { kPng = 1, kJpeg = 2, kAv1 = 3 };

// "PNG", "JPEG", "AV1", or "unknown" for a value outside the enum.
const char* ImageCodecName(ImageCodec codec);

struct DecodedImage {
  uint32_t width = 0, height = 0;
  uint8_t channels = 0;  // 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
  uint8_t bits = 8;      // per sample: 8, or 16 (DecodeImageFile with keep_16_bit; two bytes, host order)
  std::vector<uint8_t> pixels;  // rows top to bottom, width * channels samples each, no padding
};

// The embedder's seam: the decoder reaches image codecs only through this interface. An implementation must
// be safe on hostile bytes and must check width * height against max_pixels (LimitExceeded) before it
// allocates the pixels; a zero-size image is an error.
class ImageDecoder {
 public:
  virtual ~ImageDecoder() = default;
  virtual StatusOr<DecodedImage> Decode(ImageCodec codec, std::span<const uint8_t> bytes,
                                        uint64_t max_pixels) const = 0;
};

// libpng + libjpeg-turbo (TurboJPEG API), and dav1d for AV1 (decoder/av1_decoder.h). Stateless and
// thread-safe.
//  PNG: palette expanded to RGB (an index past the PLTE is Corrupt), tRNS turned into an alpha channel,
//  16-bit
//       samples cut to their high byte, low bit depths scaled to 8, interlacing undone; grey stays 1 channel,
//       grey+alpha 2, RGB 3, RGBA 4. Ancillary chunks other than tRNS (gamma, ICC, text) are ignored, but
//       their CRCs are checked; every libpng warning and "benign" error is an error (Corrupt).
//  JPEG: grey -> 1 channel, colour -> 3 (RGB), accurate IDCT; every libjpeg warning (premature end of data,
//        corrupt entropy data) is an error; CMYK/YCCK is Corrupt (not a form docs/bitstream.md §5 allows);
//        progressive scans are limited.
// Both are strict about the ends: a cut stream is Truncated, and bytes after IEND / EOI are Corrupt.
// Error messages start with "PNG: " or "JPEG: ".
const ImageDecoder& DefaultImageDecoder();

// Image files for the encoder's ingest (mesh textures, DIBR colour and depth), through the same libpng and
// libjpeg-turbo code with the choices reference-image chunks do not allow. Default options decode exactly as
// DefaultImageDecoder does.
struct ImageFileOptions {
  bool keep_16_bit =
      false;  // PNG: 16-bit samples stay 16-bit (DecodedImage::bits 16) instead of their high byte
  bool allow_trailing_bytes = false;  // bytes after IEND / EOI are ignored (files carry such appendices)
  bool header_only = false;  // stop after the header and the max_pixels check: everything but the pixels
  // A CMYK or YCCK JPEG is Unsupported (a file this decoder leaves to another reader) rather than Corrupt (a
  // reference image the format does not allow).
  bool four_component_jpeg_unsupported = false;
};
StatusOr<DecodedImage> DecodeImageFile(ImageCodec codec, std::span<const uint8_t> bytes, uint64_t max_pixels,
                                       const ImageFileOptions& options);

}  // namespace oic
