#include "codec/encoders/image_encoder.h"

#include <jpeglib.h>
#include <png.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>

namespace oic {
namespace {

// Checks the shape shared by both encoders; codec names the format in the message, unit the samples
// ("bytes", or "16-bit samples").
Status CheckShape(const char* codec, uint32_t width, uint32_t height, int channels, size_t samples,
                  const char* unit = "bytes") {
  if (width == 0 || height == 0) return InvalidArgument(codec, ": zero-size image ", width, "x", height);
  const uint64_t row_samples = uint64_t{width} * static_cast<uint64_t>(channels);
  // Division first: width * channels * height can overflow 64 bits, samples cannot be that large.
  if (row_samples > samples / height || row_samples * height != samples) {
    return InvalidArgument(codec, ": ", samples, " ", unit, " for a ", width, "x", height, "x", channels,
                           " image");
  }
  return Status::Ok();
}

// ---- PNG ----

constexpr int kPngZlibLevel = 9;

// Everything libpng's callbacks touch. Plain data only: a longjmp may pass over the frames that use it.
struct PngWriteState {
  std::vector<uint8_t>* out;
  char message[200];
};

[[noreturn]] void PngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngWriteState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  png_longjmp(png, 1);
}

void PngWarning(png_structp, png_const_charp) {}

void PngWrite(png_structp png, png_bytep data, size_t length) {
  auto* state = static_cast<PngWriteState*>(png_get_io_ptr(png));
  bool stored = true;
  try {
    state->out->insert(state->out->end(), data, data + length);
  } catch (const std::bad_alloc&) {
    stored = false;
  }
  if (!stored) png_error(png, "out of memory");  // outside the catch: png_error leaves by longjmp
}

void PngFlush(png_structp) {}

struct PngImageRef {
  uint32_t width, height;
  int channels;
  int bit_depth;          // 8 or 16
  const uint8_t* pixels;  // 16-bit samples in host order
};

// C-style (no destructors): libpng may longjmp out of it.
void WritePngBody(png_structp png, png_infop info, const PngImageRef* image) {
  static constexpr int kColorTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                        PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_user_limits(png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
  png_set_IHDR(png, info, image->width, image->height, image->bit_depth, kColorTypes[image->channels - 1],
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, kPngZlibLevel);
  png_set_compression_strategy(png, Z_FILTERED);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
  png_write_info(png, info);
  // PNG stores 16-bit samples big-endian.
  if (image->bit_depth == 16 && std::endian::native == std::endian::little) png_set_swap(png);
  const size_t row_bytes = size_t{image->width} * static_cast<size_t>(image->channels * image->bit_depth / 8);
  for (size_t y = 0; y < image->height; ++y) png_write_row(png, image->pixels + row_bytes * y);
  png_write_end(png, nullptr);
}

bool WritePngGuarded(png_structp png, png_infop info, const PngImageRef* image) {
  if (setjmp(png_jmpbuf(png))) return false;
  WritePngBody(png, info, image);
  return true;
}

// Either bit depth, the shape already checked (CheckPngShape).
StatusOr<std::vector<uint8_t>> WritePng(const PngImageRef& image) {
  std::vector<uint8_t> out;
  PngWriteState state{&out, {}};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, PngError, PngWarning);
  if (!png) return InvalidArgument("PNG: cannot create the libpng writer");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return InvalidArgument("PNG: cannot create the libpng writer");
  }
  png_set_write_fn(png, &state, PngWrite, PngFlush);
  const bool written = WritePngGuarded(png, info, &image);
  png_destroy_write_struct(&png, &info);
  if (!written) return InvalidArgument("PNG: libpng failed to encode the image: ", state.message);
  return out;
}

Status CheckPngShape(uint32_t width, uint32_t height, int channels, size_t samples, const char* unit) {
  if (channels < 1 || channels > 4) return InvalidArgument("PNG: ", channels, " channels (1 to 4 allowed)");
  OIC_RETURN_IF_ERROR(CheckShape("PNG", width, height, channels, samples, unit));
  if (width > PNG_UINT_31_MAX || height > PNG_UINT_31_MAX) {
    return InvalidArgument("PNG: ", width, "x", height, " is larger than PNG allows");
  }
  return Status::Ok();
}

// ---- JPEG ----

constexpr int kJpegMaxDimension = 65500;  // libjpeg's JPEG_MAX_DIMENSION
constexpr int kJpegFullChromaQuality = 90;

}  // namespace

StatusOr<std::vector<uint8_t>> EncodePng(uint32_t width, uint32_t height, int channels,
                                         std::span<const uint8_t> pixels) {
  OIC_RETURN_IF_ERROR(CheckPngShape(width, height, channels, pixels.size(), "bytes"));
  return WritePng({width, height, channels, 8, pixels.data()});
}

StatusOr<std::vector<uint8_t>> EncodePng16(uint32_t width, uint32_t height, int channels,
                                           std::span<const uint16_t> samples) {
  OIC_RETURN_IF_ERROR(CheckPngShape(width, height, channels, samples.size(), "16-bit samples"));
  return WritePng({width, height, channels, 16, reinterpret_cast<const uint8_t*>(samples.data())});
}

namespace {

// libjpeg leaves by longjmp through error_exit: the landing pad and the message, plain data only.
struct JpegErrorPad {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void JpegErrorExit(j_common_ptr info) {
  JpegErrorPad* pad = reinterpret_cast<JpegErrorPad*>(info->err);
  (*info->err->format_message)(info, pad->message);
  std::longjmp(pad->jump, 1);
}

// Compresses with libjpeg; false (and pad.message) on its error. No object with a destructor lives in this
// frame, as a longjmp may leave it.
bool CompressJpeg(jpeg_compress_struct& info, JpegErrorPad& pad, uint32_t width, uint32_t height,
                  int channels, const uint8_t* pixels, int quality, bool subsample, bool optimize, bool flat,
                  unsigned char** buffer, unsigned long* size) {
  info.err = jpeg_std_error(&pad.manager);
  pad.manager.error_exit = JpegErrorExit;
  if (setjmp(pad.jump)) return false;
  jpeg_create_compress(&info);
  jpeg_mem_dest(&info, buffer, size);
  info.image_width = width;
  info.image_height = height;
  info.input_components = channels;
  info.in_color_space = channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, quality, TRUE);
  if (flat) {
    // The same step for every coefficient, 16 for luma and 24 for chroma at quality 50 (the IJG tables' DC
    // steps), scaled by quality as IJG's are: error spread evenly over frequencies, which is what a PSNR of
    // the decoded samples rewards (the IJG tables spend it where eyes do not look).
    unsigned int luma[DCTSIZE2], chroma[DCTSIZE2];
    std::fill_n(luma, DCTSIZE2, 16u);
    std::fill_n(chroma, DCTSIZE2, 24u);
    const int scale = jpeg_quality_scaling(quality);
    jpeg_add_quant_table(&info, 0, luma, scale, TRUE);
    jpeg_add_quant_table(&info, 1, chroma, scale, TRUE);
  }
  info.dct_method = JDCT_ISLOW;
  info.optimize_coding = optimize ? TRUE : FALSE;
  if (channels == 3) {
    info.comp_info[0].h_samp_factor = info.comp_info[0].v_samp_factor = subsample ? 2 : 1;
    for (int c = 1; c < 3; ++c) info.comp_info[c].h_samp_factor = info.comp_info[c].v_samp_factor = 1;
  }
  jpeg_start_compress(&info, TRUE);
  const size_t stride = size_t{width} * static_cast<size_t>(channels);
  while (info.next_scanline < info.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(pixels + info.next_scanline * stride);
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  return true;
}

}  // namespace

StatusOr<std::vector<uint8_t>> EncodeJpeg(uint32_t width, uint32_t height, int channels,
                                          std::span<const uint8_t> pixels, int quality, bool optimized_tables,
                                          JpegChroma chroma, JpegQuantization quantization) {
  if (channels != 1 && channels != 3)
    return InvalidArgument("JPEG: ", channels, " channels (1 or 3 allowed)");
  if (quality < 1 || quality > 100) return InvalidArgument("JPEG: quality ", quality, " is outside 1..100");
  OIC_RETURN_IF_ERROR(CheckShape("JPEG", width, height, channels, pixels.size()));
  if (width > kJpegMaxDimension || height > kJpegMaxDimension) {
    return InvalidArgument("JPEG: ", width, "x", height, " is larger than JPEG allows (", kJpegMaxDimension,
                           ")");
  }
  jpeg_compress_struct info{};
  JpegErrorPad pad{};
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const bool ok = CompressJpeg(
      info, pad, width, height, channels, pixels.data(), quality,
      chroma == JpegChroma::k420 || (chroma == JpegChroma::kAuto && quality < kJpegFullChromaQuality),
      optimized_tables, quantization == JpegQuantization::kFlat, &buffer, &size);
  jpeg_destroy_compress(&info);
  const std::unique_ptr<unsigned char, decltype(&std::free)> owned(buffer, &std::free);
  if (!ok) return InvalidArgument("JPEG: libjpeg failed to encode the image: ", pad.message);
  return std::vector<uint8_t>(buffer, buffer + size);
}

double Psnr(std::span<const uint8_t> a, std::span<const uint8_t> b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::quiet_NaN();
  uint64_t squared_error = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const int d = int{a[i]} - int{b[i]};
    squared_error += static_cast<uint64_t>(d * d);
  }
  if (squared_error == 0) return std::numeric_limits<double>::infinity();
  const double mse = static_cast<double>(squared_error) / static_cast<double>(a.size());
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace oic
