// oic_oiio.so: every image format ingest does not read itself, through OpenImageIO, behind the C entry point
// of codec/ingest/oiio_module.h. A module of its own so that only a run that meets such a file pays
// OpenImageIO's start-up (some 260 shared libraries on Debian 12; docs/performance.md).
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "codec/ingest/oiio.h"
#include "codec/ingest/oiio_module.h"

namespace {

int Fail(int code, const std::string& message, char* error, size_t error_size) {
  if (error != nullptr && error_size > 0) std::snprintf(error, error_size, "%s", message.c_str());
  return code;
}

std::string OiioError(const std::string& error) { return error.empty() ? "unknown error" : error; }

// The sample type the pixels are read as; false for types oic does not take (signed and 64-bit integers).
bool SampleTypeOf(OIIO::TypeDesc format, uint32_t* type, OIIO::TypeDesc* as) {
  switch (format.basetype) {
    case OIIO::TypeDesc::UINT8:
      *type = OIC_OIIO_U8;
      *as = OIIO::TypeUInt8;
      break;
    case OIIO::TypeDesc::UINT16:
      *type = OIC_OIIO_U16;
      *as = OIIO::TypeUInt16;
      break;
    case OIIO::TypeDesc::UINT32:
      *type = OIC_OIIO_U32;
      *as = OIIO::TypeUInt32;
      break;
    case OIIO::TypeDesc::HALF:
    case OIIO::TypeDesc::FLOAT:
    case OIIO::TypeDesc::DOUBLE:
      *type = OIC_OIIO_F32;
      *as = OIIO::TypeFloat;
      break;
    default:
      return false;
  }
  return true;
}

int Read(const char* path, const void* bytes, size_t size, const char* format_hint, oic_oiio_pixels_fn pixels,
         void* context, char* error, size_t error_size) {
  // Colour as stored: OIIO would otherwise premultiply PNG and TIFF colour by alpha.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::Filesystem::IOMemReader> proxy;
  std::string name;
  if (path != nullptr) {
    name = path;
  } else {
    proxy = std::make_unique<OIIO::Filesystem::IOMemReader>(const_cast<void*>(bytes), size);
    OIIO::Filesystem::IOProxy* p = proxy.get();
    // With a config, OIIO 2.4 takes the proxy from it rather than from the third argument.
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &p);
    // The name only selects the format by its extension.
    name = std::string("image.") + (format_hint != nullptr ? format_hint : "");
  }
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(name, &config, proxy.get());
  if (!in) return Fail(OIC_OIIO_READ_ERROR, "OpenImageIO: " + OiioError(OIIO::geterror()), error, error_size);
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1) {
    return Fail(OIC_OIIO_READ_ERROR,
                "OpenImageIO: image has size " + std::to_string(spec.width) + "x" +
                    std::to_string(spec.height) + "x" + std::to_string(spec.depth) + " with " +
                    std::to_string(spec.nchannels) + " channels",
                error, error_size);
  }
  oic_oiio_header_v1 header{};
  OIIO::TypeDesc as;
  if (!SampleTypeOf(spec.format, &header.sample_type, &as)) {
    return Fail(OIC_OIIO_UNSUPPORTED,
                std::string("image has ") + spec.format.c_str() +
                    " samples; oic reads 8-, 16- and 32-bit unsigned integer and floating-point images",
                error, error_size);
  }
  header.width = static_cast<uint32_t>(spec.width);
  header.height = static_cast<uint32_t>(spec.height);
  header.channel_count = static_cast<uint32_t>(spec.nchannels);
  header.alpha_channel =
      spec.alpha_channel >= 0 && spec.alpha_channel < spec.nchannels ? spec.alpha_channel : -1;
  std::vector<const char*> names;
  for (int c = 0; c < spec.nchannels; ++c) {
    names.push_back(c < static_cast<int>(spec.channelnames.size())
                        ? spec.channelnames[static_cast<size_t>(c)].c_str()
                        : "");
  }
  header.channel_names = names.data();
  void* out = pixels(context, &header);
  if (out == nullptr) return OIC_OIIO_OK;
  if (!in->read_image(0, 0, 0, spec.nchannels, as, out)) {
    return Fail(OIC_OIIO_READ_ERROR, "OpenImageIO: " + OiioError(in->geterror()), error, error_size);
  }
  in->close();
  return OIC_OIIO_OK;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int oic_oiio_read_v1(const char* path, const void* bytes,
                                                                       size_t size, const char* format_hint,
                                                                       oic_oiio_pixels_fn pixels,
                                                                       void* context, char* error,
                                                                       size_t error_size) {
  // OpenImageIO reports errors by return value but may still throw (bad_alloc, its own exceptions).
  try {
    return Read(path, bytes, size, format_hint, pixels, context, error, error_size);
  } catch (const std::exception& e) {
    return Fail(OIC_OIIO_READ_ERROR, std::string("OpenImageIO: ") + e.what(), error, error_size);
  } catch (...) {
    return Fail(OIC_OIIO_READ_ERROR, "OpenImageIO: unknown exception", error, error_size);
  }
}

// The loader checks the entry point's type against the header's.
static_assert(std::is_same_v<decltype(&oic_oiio_read_v1), oic_oiio_read_v1_fn>);
