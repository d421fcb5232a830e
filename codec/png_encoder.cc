#include "codec/png_encoder.h"

#include <png.h>

#include <csetjmp>

namespace oic {
namespace {

void AppendToVector(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

void NoFlush(png_structp) {}

}  // namespace

StatusOr<std::vector<uint8_t>> EncodePng(int width, int height, int channels, std::span<const uint8_t> pixels) {
  if (width <= 0 || height <= 0 || (channels != 3 && channels != 4)) {
    return InvalidArgument("PNG: bad image shape ", width, "x", height, "x", channels);
  }
  const size_t stride = static_cast<size_t>(width) * channels;
  if (pixels.size() != stride * height) {
    return InvalidArgument("PNG: ", pixels.size(), " bytes for a ", width, "x", height, "x", channels, " image");
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return InvalidArgument("PNG: cannot create the libpng writer");
  png_infop info = png_create_info_struct(png);
  std::vector<uint8_t> out;
  std::vector<png_const_bytep> rows(static_cast<size_t>(height));
  for (int y = 0; y < height; ++y) rows[y] = pixels.data() + stride * y;
  // libpng reports errors by longjmp; nothing with a destructor is created between here and the writes.
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return InvalidArgument("PNG: libpng failed to encode the image");
  }
  png_set_write_fn(png, &out, AppendToVector, NoFlush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               channels == 4 ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_rows(png, info, const_cast<png_bytepp>(rows.data()));
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace oic
