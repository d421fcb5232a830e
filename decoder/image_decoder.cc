#include "decoder/image_decoder.h"

#include <png.h>
#include <turbojpeg.h>

#include <algorithm>
#include <array>
#include <bit>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>

#include "decoder/av1_decoder.h"
#include "decoder/enum_names.h"

namespace oic {
namespace {

// ---- PNG ----

constexpr uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

// Everything libpng's callbacks touch. Plain data only: a longjmp may pass over the frames that use it.
struct PngReadState {
  const uint8_t* data;
  size_t size;
  size_t position;
  bool truncated;
  bool warned;
  char message[200];
};

[[noreturn]] void PngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngReadState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  png_longjmp(png, 1);
}

// Strict, as for JPEG: what libpng only warns about (a CRC error in an ancillary chunk, which would silently
// drop a tRNS and with it the alpha channel) fails the decode once libpng returns (PngFailure).
void PngWarning(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngReadState*>(png_get_error_ptr(png));
  if (!state->warned) std::snprintf(state->message, sizeof state->message, "%s", message);
  state->warned = true;
}

// Reads only inside the caller's span; running off its end is reported as truncation.
void PngRead(png_structp png, png_bytep out, size_t length) {
  auto* state = static_cast<PngReadState*>(png_get_io_ptr(png));
  if (length > state->size - state->position) {
    state->truncated = true;
    png_error(png, "input ends early");
  }
  std::memcpy(out, state->data + state->position, length);
  state->position += length;
}

// Runs body with a libpng error landing pad. libpng leaves by longjmp, so body and everything it calls must
// be C-style (no object with a destructor); the C++ frames that own memory sit outside this one.
using PngBody = void (*)(png_structp png, png_infop info, void* context);
bool RunGuarded(png_structp png, png_infop info, PngBody body, void* context) {
  if (setjmp(png_jmpbuf(png))) return false;
  body(png, info, context);
  return true;
}

struct PngHeader {
  png_uint_32 width, height;
  int bit_depth, color_type, interlace;
  bool has_trns;
};

void ReadPngHeader(png_structp png, png_infop info, void* context) {
  // Our max_pixels check replaces libpng's 1M-per-side default, so the two never disagree.
  png_set_user_limits(png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
  // libpng's "benign" errors (too much image data, a tRNS the colour type does not allow, a PLTE in a grey
  // image) are errors: such a stream is not a valid PNG, and its pixels would be libpng's guess.
  png_set_benign_errors(png, 0);
  // Only IHDR, PLTE, tRNS, IDAT and IEND matter; skipping the rest (text, ICC, gamma) shrinks the attack
  // surface.
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
  png_read_info(png, info);
  auto* header = static_cast<PngHeader*>(context);
  png_get_IHDR(png, info, &header->width, &header->height, &header->bit_depth, &header->color_type,
               &header->interlace, nullptr, nullptr);
  header->has_trns = png_get_valid(png, info, PNG_INFO_tRNS) != 0;
}

struct PngPixelJob {
  const PngHeader* header;
  png_byte channels;
  png_byte bit_depth;  // of the output: 8, or 16 when the file's 16-bit samples are kept
  size_t row_bytes;
  png_bytepp rows;
};

// Palette indices (one byte each, at the start of every row) to RGB or RGBA in place, from the row's end so
// that no index is overwritten before it is read. libpng's own expansion turns an index past the PLTE into
// black, although the PNG specification (11.3.2) makes it an error; here it is one.
void ExpandPalette(png_structp png, png_infop info, const PngPixelJob& job) {
  png_colorp palette = nullptr;
  int palette_size = 0;
  if (png_get_PLTE(png, info, &palette, &palette_size) == 0) png_error(png, "no PLTE");
  png_bytep alpha = nullptr;
  int alpha_size = 0;
  if (job.header->has_trns) png_get_tRNS(png, info, &alpha, &alpha_size, nullptr);
  for (png_uint_32 y = 0; y < job.header->height; ++y) {
    png_bytep row = job.rows[y];
    for (png_uint_32 x = job.header->width; x-- > 0;) {
      const int index = row[x];
      if (index >= palette_size) png_error(png, "a palette index past the PLTE");
      png_bytep out = row + size_t{x} * job.channels;
      if (job.channels == 4) out[3] = index < alpha_size ? alpha[index] : 255;
      out[0] = palette[index].red;
      out[1] = palette[index].green;
      out[2] = palette[index].blue;
    }
  }
}

void ReadPngPixels(png_structp png, png_infop info, void* context) {
  const auto* job = static_cast<const PngPixelJob*>(context);
  const PngHeader& header = *job->header;
  const bool palette = header.color_type == PNG_COLOR_TYPE_PALETTE;
  if (palette) {
    if (header.bit_depth < 8) png_set_packing(png);  // one index a byte; ExpandPalette does the rest
  } else {
    if ((header.color_type & PNG_COLOR_MASK_COLOR) == 0 && header.bit_depth < 8)
      png_set_expand_gray_1_2_4_to_8(png);
    if (header.has_trns) png_set_tRNS_to_alpha(png);
    if (header.bit_depth == 16 && job->bit_depth == 8) png_set_strip_16(png);
    // PNG stores 16-bit samples big-endian; DecodedImage holds them in host order.
    if (job->bit_depth == 16 && std::endian::native == std::endian::little) png_set_swap(png);
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const size_t expected_row = palette ? job->row_bytes / job->channels : job->row_bytes;
  if (png_get_bit_depth(png, info) != (palette ? 8 : job->bit_depth) ||
      png_get_channels(png, info) != (palette ? 1 : job->channels) ||
      png_get_rowbytes(png, info) != expected_row) {
    png_error(png, "unexpected pixel layout after the transforms");
  }
  png_read_image(png, job->rows);
  if (palette) ExpandPalette(png, info, *job);
  png_read_end(png, nullptr);  // insists on a well-formed tail up to IEND
}

// Owns the libpng read structures; lives in a frame no longjmp crosses.
class PngReader {
 public:
  explicit PngReader(PngReadState* state)
      : png_(png_create_read_struct(PNG_LIBPNG_VER_STRING, state, PngError, PngWarning)),
        info_(png_ ? png_create_info_struct(png_) : nullptr) {
    if (png_) png_set_read_fn(png_, state, PngRead);
  }
  ~PngReader() { png_destroy_read_struct(&png_, &info_, nullptr); }
  PngReader(const PngReader&) = delete;
  PngReader& operator=(const PngReader&) = delete;

  bool ok() const { return png_ && info_; }
  bool Run(PngBody body, void* context) { return RunGuarded(png_, info_, body, context); }

 private:
  png_structp png_;
  png_infop info_;
};

Status PngFailure(const PngReadState& state) {
  if (state.truncated) return Truncated("PNG: the data ends early (", state.size, " bytes)");
  return Corrupt("PNG: ", state.message);
}

StatusOr<DecodedImage> DecodePng(std::span<const uint8_t> bytes, uint64_t max_pixels,
                                 const ImageFileOptions& options) {
  if (bytes.empty()) return Truncated("PNG: no bytes");
  const size_t signature_bytes = std::min(bytes.size(), sizeof kPngSignature);
  if (std::memcmp(bytes.data(), kPngSignature, signature_bytes) != 0) return Corrupt("PNG: no PNG signature");
  if (bytes.size() < sizeof kPngSignature) return Truncated("PNG: the data ends inside the signature");

  PngReadState state{bytes.data(), bytes.size(), 0, false, false, {}};
  PngReader reader(&state);
  if (!reader.ok()) return LimitExceeded("PNG: out of memory creating the libpng reader");
  PngHeader header{};
  if (!reader.Run(ReadPngHeader, &header) || state.warned) return PngFailure(state);

  if (header.width == 0 || header.height == 0) return Corrupt("PNG: zero-size image");
  const uint64_t pixel_count = uint64_t{header.width} * header.height;
  if (pixel_count > max_pixels) {
    return LimitExceeded("PNG: ", header.width, "x", header.height, " image exceeds the limit of ",
                         max_pixels, " pixels");
  }
  const bool colour = (header.color_type & PNG_COLOR_MASK_COLOR) != 0;
  const bool alpha = (header.color_type & PNG_COLOR_MASK_ALPHA) != 0 || header.has_trns;
  const auto channels = static_cast<png_byte>((colour ? 3 : 1) + (alpha ? 1 : 0));

  DecodedImage image;
  image.width = header.width;
  image.height = header.height;
  image.channels = channels;
  image.bits = header.bit_depth == 16 && options.keep_16_bit ? 16 : 8;
  if (options.header_only) return image;
  const size_t row_bytes = size_t{header.width} * channels * (image.bits / 8u);
  image.pixels.resize(row_bytes * header.height);
  std::vector<png_bytep> rows(header.height);
  for (size_t y = 0; y < rows.size(); ++y) rows[y] = image.pixels.data() + row_bytes * y;

  PngPixelJob job{&header, channels, image.bits, row_bytes, rows.data()};
  if (!reader.Run(ReadPngPixels, &job) || state.warned) return PngFailure(state);
  if (state.position != state.size && !options.allow_trailing_bytes) {
    return Corrupt("PNG: ", state.size - state.position, " bytes after the IEND chunk");
  }
  return image;
}

// ---- JPEG ----

struct TjDestroyer {
  void operator()(void* handle) const { tjDestroy(handle); }
};
using TjHandle = std::unique_ptr<void, TjDestroyer>;

bool EndsWithEoi(std::span<const uint8_t> bytes) {
  return bytes.size() >= 2 && bytes[bytes.size() - 2] == 0xFF && bytes.back() == 0xD9;
}

// Where the image of a stream libjpeg decoded ends: just after the EOI marker a walk over its marker segments
// and entropy-coded data reaches (libjpeg stops there and does not say). Past the data when there is none.
size_t JpegImageEnd(std::span<const uint8_t> bytes) {
  size_t at = 2;  // after SOI
  while (at + 1 < bytes.size()) {
    if (bytes[at] != 0xFF) return bytes.size();  // not a marker: libjpeg would not have decoded it
    const uint8_t marker = bytes[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD9) return at + 2;
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // TEM, RSTn: no length
      at += 2;
      continue;
    }
    if (at + 3 >= bytes.size()) return bytes.size();
    at += 2 + ((size_t{bytes[at + 2]} << 8) | bytes[at + 3]);
    if (marker != 0xDA) continue;
    // Entropy-coded data after SOS: a 0xFF in it is followed by 0x00 (a stuffed byte) or RSTn.
    while (at + 1 < bytes.size() && !(bytes[at] == 0xFF && bytes[at + 1] != 0x00 &&
                                      !(bytes[at + 1] >= 0xD0 && bytes[at + 1] <= 0xD7))) {
      ++at;
    }
  }
  return bytes.size();
}

// libjpeg meets the end of a cut stream with a fake EOI marker, so a truncated header surfaces as a structure
// error ("missing SOS marker"); the missing EOI at the real end tells the two apart.
Status JpegFailure(tjhandle tj, std::span<const uint8_t> bytes) {
  std::string_view message = tjGetErrorStr2(tj);
  // TurboJPEG prefixes its own messages with the function name; libjpeg's pass through unchanged.
  if (const size_t colon = message.find("(): "); colon != std::string_view::npos)
    message.remove_prefix(colon + 4);
  if (message.find("Premature end") != std::string_view::npos) return Truncated("JPEG: ", message);
  if (!EndsWithEoi(bytes)) return Truncated("JPEG: ", message, " (the data does not end with an EOI marker)");
  return Corrupt("JPEG: ", message);
}

StatusOr<DecodedImage> DecodeJpeg(std::span<const uint8_t> bytes, uint64_t max_pixels,
                                  const ImageFileOptions& options) {
  if (bytes.size() < 2) return Truncated("JPEG: the data ends before the SOI marker");
  if (bytes[0] != 0xFF || bytes[1] != 0xD8) return Corrupt("JPEG: no SOI marker");
  TjHandle tj(tjInitDecompress());
  if (!tj) return LimitExceeded("JPEG: out of memory creating the TurboJPEG decompressor");

  int width = 0, height = 0, subsampling = 0, colorspace = 0;
  if (tjDecompressHeader3(tj.get(), bytes.data(), bytes.size(), &width, &height, &subsampling, &colorspace) !=
      0) {
    return JpegFailure(tj.get(), bytes);
  }
  if (width <= 0 || height <= 0) {
    // What tjDecompressHeader3 returns for a tables-only stream, and for one cut before its frame header.
    if (!EndsWithEoi(bytes)) return Truncated("JPEG: the data ends before the frame header");
    return Corrupt("JPEG: no frame header (a tables-only stream or a zero-size image)");
  }
  // A colour stream is grey or colour (docs/bitstream.md §5); four components are not an .oic image.
  if (colorspace == TJCS_CMYK || colorspace == TJCS_YCCK) {
    if (options.four_component_jpeg_unsupported)
      return Unsupported("JPEG: a CMYK or YCCK image (4 components)");
    return Corrupt("JPEG: a CMYK or YCCK image (4 components); a colour stream has 1 or 3");
  }
  const uint64_t pixel_count = uint64_t(width) * uint64_t(height);
  if (pixel_count > max_pixels) {
    return LimitExceeded("JPEG: ", width, "x", height, " image exceeds the limit of ", max_pixels, " pixels");
  }
  const bool grey = colorspace == TJCS_GRAY;
  DecodedImage image;
  image.width = static_cast<uint32_t>(width);
  image.height = static_cast<uint32_t>(height);
  image.channels = grey ? 1 : 3;
  if (options.header_only) return image;
  const size_t row_bytes = size_t(width) * image.channels;
  image.pixels.resize(row_bytes * size_t(height));
  // Strict: after a warning (premature end, corrupt entropy data) the picture holds grey filler.
  // tjDecompress2 returns -1 for warnings too (tjGetErrorCode says TJERR_WARNING) and we never accept that;
  // STOPONWARNING stops at the first one instead of decoding on.
  const int flags = TJFLAG_ACCURATEDCT | TJFLAG_STOPONWARNING | TJFLAG_LIMITSCANS;
  if (tjDecompress2(tj.get(), bytes.data(), bytes.size(), image.pixels.data(), width,
                    static_cast<int>(row_bytes), height, grey ? TJPF_GRAY : TJPF_RGB, flags) != 0) {
    return JpegFailure(tj.get(), bytes);
  }
  // libjpeg stops reading at EOI; like PNG after IEND, nothing may follow it.
  if (const size_t end = JpegImageEnd(bytes); end != bytes.size() && !options.allow_trailing_bytes) {
    return Corrupt("JPEG: ", bytes.size() - end, " bytes follow the EOI marker");
  }
  return image;
}

class LibImageDecoder final : public ImageDecoder {
 public:
  StatusOr<DecodedImage> Decode(ImageCodec codec, std::span<const uint8_t> bytes,
                                uint64_t max_pixels) const override {
    return DecodeImageFile(codec, bytes, max_pixels, {});
  }
};

}  // namespace

StatusOr<DecodedImage> DecodeImageFile(ImageCodec codec, std::span<const uint8_t> bytes, uint64_t max_pixels,
                                       const ImageFileOptions& options) {
  switch (codec) {
    case ImageCodec::kPng:
      return DecodePng(bytes, max_pixels, options);
    case ImageCodec::kJpeg:
      return DecodeJpeg(bytes, max_pixels, options);
    case ImageCodec::kAv1:
      return DecodeAv1(bytes, max_pixels);
  }
  return Unsupported("image codec ", static_cast<int>(codec), " is not known");
}

const char* ImageCodecName(ImageCodec codec) {
  static constexpr std::array<const char*, 3> kNames = {"PNG", "JPEG", "AV1"};  // from kPng = 1
  static_assert(static_cast<int>(ImageCodec::kJpeg) == static_cast<int>(ImageCodec::kPng) + 1);
  static_assert(static_cast<int>(ImageCodec::kAv1) == static_cast<int>(ImageCodec::kPng) + 2);
  return EnumName(codec, kNames, "unknown", static_cast<int>(ImageCodec::kPng));
}

const ImageDecoder& DefaultImageDecoder() {
  static const LibImageDecoder decoder;
  return decoder;
}

}  // namespace oic
