// Image files for ingest (mesh textures, DIBR colour and depth images), read into typed samples.
//
// The format comes from the file's first bytes. PNG (every colour type and bit depth, palette, tRNS, 16-bit
// kept) and JPEG go through the decoder's libpng / libjpeg-turbo code (decoder/image_decoder.h, tolerating
// bytes after the end marker), OpenEXR (scanline and tiled, half / float / uint channels, the first part's
// data window) through OpenEXRCore. Every other format goes to OpenImageIO in the module oic_oiio.so, loaded
// the first time a file needs it (codec/ingest/oiio_module.h), so programs that meet none start without
// OpenImageIO. It is looked for at the path in the environment variable OIC_OIIO_MODULE if that is set, else
// beside the running program, else in the install's lib/oic folder next to its bin folder. A file named .png,
// .jpg / .jpeg or .exr whose bytes are none of the three is an error, not a trip to OpenImageIO; a JPEG that
// libjpeg-turbo refuses as unsupported (CMYK) does go there.
//
// Errors name the image only when the caller cannot (the module's): callers put the file's name in front.
// IoError (no such file, cannot read or decode: the library's reason), LimitExceeded (more pixels than
// asked), Unsupported (a sample type or layout oic does not read, or a format that needs OpenImageIO when the
// module cannot be loaded: "reading 'x.tga' needs OpenImageIO: cannot load oic_oiio.so (...)"). Nothing
// throws.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "decoder/image.h"
#include "decoder/status.h"

namespace oic {

// The values are oic_oiio.so's too (codec/ingest/oiio_module.h).
enum class SampleType : uint8_t { kU8 = 0, kU16 = 1, kU32 = 2, kF32 = 3 };

// "uint8", "uint16", "uint", "float" (OpenImageIO's names).
const char* SampleTypeName(SampleType type);

struct ImageHeader {
  uint32_t width = 0, height = 0;
  // One name per channel, colour first: Y (grey), or R, G, B; then A. PNG and JPEG channels are named so; an
  // OpenEXR file's are put in the order R, G, B, Y, A, then the rest as the file lists them (alphabetically).
  std::vector<std::string> channels;
  int alpha_channel = -1;  // index into channels, -1 for none; colour is never premultiplied by it
  // Every channel's: OpenEXR half and float become kF32, uint kU32 (kF32 when the file mixes uint with
  // floats).
  SampleType type = SampleType::kU8;
};

struct SampleImage : ImageHeader {
  // width * height * channels.size() samples, interleaved, rows top to bottom; the alternative is `type`'s.
  std::variant<std::vector<uint8_t>, std::vector<uint16_t>, std::vector<uint32_t>, std::vector<float>>
      samples;
};

// max_pixels bounds width * height (LimitExceeded before any pixel is allocated).
StatusOr<ImageHeader> ReadImageHeader(const std::string& path);
StatusOr<SampleImage> ReadImage(const std::string& path, uint64_t max_pixels);
// Encoded bytes in memory; format_hint is the file extension they would have ("png", "tga"): it matters only
// for what OpenImageIO reads.
StatusOr<SampleImage> ReadImageFromMemory(std::span<const uint8_t> bytes, const std::string& format_hint,
                                          uint64_t max_pixels);

// 8-bit RGBA: fewer than 3 channels are grey (channel 0), else channels 0..2 are R, G, B; alpha from
// alpha_channel, 255 without. 16- and 32-bit integers are scaled to 8 bits and rounded, floats clamped to [0,
// 1] and rounded (NaN is 0).
RgbaImage ToRgba8(const SampleImage& image);

}  // namespace oic
