#include "codec/ingest/image_reader.h"

#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <new>

#include "codec/ingest/file_io.h"
#include "codec/ingest/oiio_module.h"
#include "codec/ingest/openexr.h"
#include "decoder/enum_names.h"
#include "decoder/image_decoder.h"

namespace oic {
namespace {

namespace fs = std::filesystem;

// What the bytes are, by their first bytes or by the name they go under.
enum class Container { kPng, kJpeg, kExr, kOther };

const char* ContainerName(Container container) {
  static constexpr std::array<const char*, 4> kNames = {"PNG", "JPEG", "OpenEXR", "other"};
  static_assert(kNames.size() == static_cast<size_t>(Container::kOther) + 1);
  return EnumName(container, kNames, "other");
}

constexpr size_t kSniffBytes = 8;

Container Sniff(std::span<const uint8_t> bytes) {
  static constexpr uint8_t kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  static constexpr uint8_t kJpeg[] = {0xFF, 0xD8, 0xFF};
  static constexpr uint8_t kExr[] = {0x76, 0x2F, 0x31, 0x01};
  auto starts_with = [&](std::span<const uint8_t> magic) {
    return bytes.size() >= magic.size() && std::equal(magic.begin(), magic.end(), bytes.begin());
  };
  if (starts_with(kPng)) return Container::kPng;
  if (starts_with(kJpeg)) return Container::kJpeg;
  if (starts_with(kExr)) return Container::kExr;
  return Container::kOther;
}

// The container a file extension (with or without its dot, any case) promises.
Container NamedContainer(std::string extension) {
  if (!extension.empty() && extension[0] == '.') extension.erase(0, 1);
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == "png") return Container::kPng;
  if (extension == "jpg" || extension == "jpeg" || extension == "jpe" || extension == "jfif")
    return Container::kJpeg;
  if (extension == "exr") return Container::kExr;
  return Container::kOther;
}

struct ReadRequest {
  uint64_t max_pixels = 0;
  bool header_only = false;
};

Status CheckPixels(uint64_t width, uint64_t height, uint64_t max_pixels) {
  if (width * height > max_pixels) {
    return LimitExceeded("image of ", width, "x", height, " pixels exceeds the limit of ", max_pixels);
  }
  return Status::Ok();
}

template <class T>
std::vector<T>& Allocate(SampleImage& image, SampleType type) {
  image.type = type;
  image.samples = std::vector<T>(size_t{image.width} * image.height * image.channels.size());
  return std::get<std::vector<T>>(image.samples);
}

// ---- PNG and JPEG: the decoder's code ----

StatusOr<SampleImage> ReadPngOrJpeg(ImageCodec codec, std::span<const uint8_t> bytes,
                                    const ReadRequest& request) {
  ImageFileOptions options;
  options.keep_16_bit = true;
  options.allow_trailing_bytes = true;
  options.four_component_jpeg_unsupported = true;  // left to OpenImageIO, which converts it
  options.header_only = request.header_only;
  StatusOr<DecodedImage> decoded = DecodeImageFile(codec, bytes, request.max_pixels, options);
  if (!decoded.ok()) {
    const Status& s = decoded.status();
    if (s.code() == StatusCode::kLimitExceeded || s.code() == StatusCode::kUnsupported) return s;
    return IoError("cannot read image: ", s.message());
  }
  static constexpr const char* kNames[4][4] = {{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  const int n = decoded->channels;
  if (n < 1 || n > 4) return IoError("cannot read image: ", n, " channels");
  SampleImage image;
  image.width = decoded->width;
  image.height = decoded->height;
  image.channels.assign(kNames[n - 1], kNames[n - 1] + n);
  image.alpha_channel = n == 2 ? 1 : n == 4 ? 3 : -1;
  image.type = decoded->bits == 16 ? SampleType::kU16 : SampleType::kU8;
  if (request.header_only) return image;
  if (decoded->bits == 16) {
    std::vector<uint16_t>& samples = Allocate<uint16_t>(image, SampleType::kU16);
    std::memcpy(samples.data(), decoded->pixels.data(), samples.size() * sizeof(uint16_t));
  } else {
    image.samples = std::move(decoded->pixels);
  }
  return image;
}

// ---- OpenEXR: OpenEXRCore ----

// Everything OpenEXRCore's callbacks touch; the context's user data points at its ExrMessage.
struct ExrReadState : ExrMessage {
  explicit ExrReadState(std::span<const uint8_t> b) : bytes(b) {}
  std::span<const uint8_t> bytes;
};

const ExrReadState* ReadState(void* user) {
  return static_cast<const ExrReadState*>(static_cast<ExrMessage*>(user));
}

int64_t ExrRead(exr_const_context_t, void* user, void* buffer, uint64_t size, uint64_t offset,
                exr_stream_error_func_ptr_t) {
  const ExrReadState* state = ReadState(user);
  if (offset >= state->bytes.size()) return 0;
  const uint64_t n = std::min<uint64_t>(size, state->bytes.size() - offset);
  std::memcpy(buffer, state->bytes.data() + offset, n);
  return static_cast<int64_t>(n);
}

int64_t ExrSize(exr_const_context_t, void* user) {
  return static_cast<int64_t>(ReadState(user)->bytes.size());
}

Status ExrFailure(const ExrReadState& state, exr_result_t result, const char* stage) {
  return IoError(stage, ": OpenEXR: ", ExrReason(state, result));
}

// R, G, B, Y, A first, in that order; the rest as the file lists them.
int ExrChannelRank(const char* name) {
  static constexpr const char* kFirst[] = {"R", "G", "B", "Y", "A"};
  for (int k = 0; k < 5; ++k) {
    if (std::strcmp(name, kFirst[k]) == 0) return k;
  }
  return 5;
}

struct ExrLayout {
  int64_t x0, y0;               // the data window's corner
  std::vector<int> file_index;  // per output channel, its index in the file's channel list
  std::vector<bool> is_uint;    // per output channel
};

// Decodes one chunk (scanlines or a tile, at pixel (x, y) of the image) into the interleaved samples: uint
// channels as uint32, half and float ones as float, 4 bytes each.
Status DecodeExrChunk(exr_const_context_t context, const exr_chunk_info_t& chunk, int64_t x, int64_t y,
                      const SampleImage& image, uint8_t* samples, ExrReadState& state) {
  const size_t n = image.channels.size();
  exr_decode_pipeline_t decode = {};
  exr_result_t result = exr_decoding_initialize(context, 0, &chunk, &decode);
  if (result == EXR_ERR_SUCCESS) {
    for (int16_t c = 0; c < decode.channel_count; ++c) {
      exr_coding_channel_info_t& channel = decode.channels[c];
      const auto it = std::find(image.channels.begin(), image.channels.end(), channel.channel_name);
      if (it == image.channels.end() || x < 0 || y < 0 || x + channel.width > image.width ||
          y + channel.height > image.height) {
        exr_decoding_destroy(context, &decode);
        return IoError("cannot decode image: OpenEXR: chunk ", chunk.idx, " lies outside the data window");
      }
      const size_t k = static_cast<size_t>(it - image.channels.begin());
      channel.decode_to_ptr =
          samples + ((static_cast<size_t>(y) * image.width + static_cast<size_t>(x)) * n + k) * 4;
      channel.user_pixel_stride = static_cast<int32_t>(n * 4);
      channel.user_line_stride = static_cast<int32_t>(size_t{image.width} * n * 4);
      channel.user_bytes_per_element = 4;
      channel.user_data_type = channel.data_type == EXR_PIXEL_UINT ? EXR_PIXEL_UINT : EXR_PIXEL_FLOAT;
    }
    result = exr_decoding_choose_default_routines(context, 0, &decode);
  }
  if (result == EXR_ERR_SUCCESS) result = exr_decoding_run(context, 0, &decode);
  exr_decoding_destroy(context, &decode);
  if (result != EXR_ERR_SUCCESS) return ExrFailure(state, result, "cannot decode image");
  return Status::Ok();
}

Status DecodeExrPixels(exr_const_context_t context, exr_storage_t storage, const ExrLayout& layout,
                       SampleImage& image, uint8_t* samples, ExrReadState& state) {
  exr_chunk_info_t chunk;
  if (storage == EXR_STORAGE_SCANLINE) {
    int32_t lines = 0;
    exr_result_t result = exr_get_scanlines_per_chunk(context, 0, &lines);
    if (result != EXR_ERR_SUCCESS || lines <= 0) return ExrFailure(state, result, "cannot decode image");
    for (int64_t y = 0; y < image.height; y += lines) {
      result = exr_read_scanline_chunk_info(context, 0, static_cast<int>(layout.y0 + y), &chunk);
      if (result != EXR_ERR_SUCCESS) return ExrFailure(state, result, "cannot decode image");
      OIC_RETURN_IF_ERROR(
          DecodeExrChunk(context, chunk, 0, chunk.start_y - layout.y0, image, samples, state));
    }
    return Status::Ok();
  }
  // Tiled: the full-resolution level's tiles.
  int32_t tile_width = 0, tile_height = 0;
  exr_result_t result = exr_get_tile_sizes(context, 0, 0, 0, &tile_width, &tile_height);
  if (result != EXR_ERR_SUCCESS || tile_width <= 0 || tile_height <= 0) {
    return ExrFailure(state, result, "cannot decode image");
  }
  for (int64_t ty = 0; ty * tile_height < image.height; ++ty) {
    for (int64_t tx = 0; tx * tile_width < image.width; ++tx) {
      result = exr_read_tile_chunk_info(context, 0, static_cast<int>(tx), static_cast<int>(ty), 0, 0, &chunk);
      if (result != EXR_ERR_SUCCESS) return ExrFailure(state, result, "cannot decode image");
      OIC_RETURN_IF_ERROR(
          DecodeExrChunk(context, chunk, tx * tile_width, ty * tile_height, image, samples, state));
    }
  }
  return Status::Ok();
}

StatusOr<SampleImage> ReadExr(std::span<const uint8_t> bytes, const ReadRequest& request) {
  ExrReadState state(bytes);
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = KeepExrMessage;
  init.user_data = static_cast<ExrMessage*>(&state);
  init.read_fn = ExrRead;
  init.size_fn = ExrSize;
  // A damaged offset table is an error, not something to search around.
  init.flags = EXR_CONTEXT_FLAG_DISABLE_CHUNK_RECONSTRUCTION;
  ExrContext context;
  exr_result_t result = exr_start_read(context.out(), "image.exr", &init);
  if (result != EXR_ERR_SUCCESS) return ExrFailure(state, result, "cannot read image");

  exr_storage_t storage = EXR_STORAGE_SCANLINE;
  exr_attr_box2i_t window;
  const exr_attr_chlist_t* list = nullptr;
  if ((result = exr_get_storage(context.get(), 0, &storage)) != EXR_ERR_SUCCESS ||
      (result = exr_get_data_window(context.get(), 0, &window)) != EXR_ERR_SUCCESS ||
      (result = exr_get_channels(context.get(), 0, &list)) != EXR_ERR_SUCCESS) {
    return ExrFailure(state, result, "cannot read image");
  }
  if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED) {
    return Unsupported("OpenEXR: deep images are not read");
  }
  const int64_t width = int64_t{window.max.x} - window.min.x + 1,
                height = int64_t{window.max.y} - window.min.y + 1;
  if (width <= 0 || height <= 0 || list == nullptr || list->num_channels <= 0) {
    return IoError("cannot read image: OpenEXR: data window of ", width, "x", height, " pixels with ",
                   list != nullptr ? list->num_channels : 0, " channels");
  }
  OIC_RETURN_IF_ERROR(
      CheckPixels(static_cast<uint64_t>(width), static_cast<uint64_t>(height), request.max_pixels));

  ExrLayout layout{window.min.x, window.min.y, {}, {}};
  for (int c = 0; c < list->num_channels; ++c) layout.file_index.push_back(c);
  std::stable_sort(layout.file_index.begin(), layout.file_index.end(), [&](int a, int b) {
    return ExrChannelRank(list->entries[a].name.str) < ExrChannelRank(list->entries[b].name.str);
  });
  SampleImage image;
  image.width = static_cast<uint32_t>(width);
  image.height = static_cast<uint32_t>(height);
  bool all_uint = true;
  for (const int c : layout.file_index) {
    const exr_attr_chlist_entry_t& entry = list->entries[c];
    if (entry.x_sampling != 1 || entry.y_sampling != 1) {
      return Unsupported("OpenEXR: channel ", entry.name.str, " is subsampled (", entry.x_sampling, "x",
                         entry.y_sampling, "), which oic does not read");
    }
    if (std::strcmp(entry.name.str, "A") == 0) image.alpha_channel = static_cast<int>(image.channels.size());
    image.channels.push_back(entry.name.str);
    layout.is_uint.push_back(entry.pixel_type == EXR_PIXEL_UINT);
    all_uint = all_uint && layout.is_uint.back();
  }
  image.type = all_uint ? SampleType::kU32 : SampleType::kF32;
  if (request.header_only) return image;

  uint8_t* samples = all_uint ? reinterpret_cast<uint8_t*>(Allocate<uint32_t>(image, SampleType::kU32).data())
                              : reinterpret_cast<uint8_t*>(Allocate<float>(image, SampleType::kF32).data());
  OIC_RETURN_IF_ERROR(DecodeExrPixels(context.get(), storage, layout, image, samples, state));
  if (!all_uint) {
    // uint channels of a float image were decoded as uint32; they become floats in place.
    std::vector<float>& floats = std::get<std::vector<float>>(image.samples);
    const size_t n = image.channels.size();
    for (size_t k = 0; k < n; ++k) {
      if (!layout.is_uint[k]) continue;
      for (size_t i = k; i < floats.size(); i += n) {
        uint32_t v;
        std::memcpy(&v, &floats[i], sizeof v);
        floats[i] = static_cast<float>(v);
      }
    }
  }
  return image;
}

// ---- everything else: OpenImageIO, in oic_oiio.so ----

struct OiioModule {
  oic_oiio_read_v1_fn read = nullptr;
  std::string problem;  // why it could not be loaded
};

// OIC_OIIO_MODULE, else beside the program, else the install's module folder relative to the program's.
OiioModule LoadOiioModule() {
  std::vector<std::string> candidates;
  const char* variable = std::getenv("OIC_OIIO_MODULE");
  const bool named = variable != nullptr && variable[0] != '\0';
  if (named) {
    candidates.push_back(variable);
  } else {
    std::error_code ec;
    const fs::path folder = fs::read_symlink("/proc/self/exe", ec).parent_path();
    if (ec) return {nullptr, StrCat("cannot find the running program: ", ec.message())};
    candidates.push_back((folder / OIC_OIIO_MODULE_FILE).string());
    candidates.push_back(
        (folder / OIC_OIIO_MODULE_RELATIVE_DIR / OIC_OIIO_MODULE_FILE).lexically_normal().string());
  }
  for (const std::string& path : candidates) {
    std::error_code ec;
    if (!named && !fs::exists(path, ec)) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* error = dlerror();
      return {nullptr, error != nullptr ? error : path};
    }
    void* entry = dlsym(handle, OIC_OIIO_READ_SYMBOL);
    if (entry == nullptr) {
      dlclose(handle);
      return {nullptr,
              StrCat(path, " has no ", OIC_OIIO_READ_SYMBOL, ": it belongs to another version of oic")};
    }
    return {reinterpret_cast<oic_oiio_read_v1_fn>(entry), ""};
  }
  return {nullptr, StrCat("not found as ", candidates[0], " or ", candidates[1],
                          "; the environment variable OIC_OIIO_MODULE can name it")};
}

const OiioModule& Module() {
  static const OiioModule module = LoadOiioModule();
  return module;
}

// What the module's pixel callback fills.
struct OiioTarget {
  SampleImage* image;
  const ReadRequest* request;
  Status status;
};

void* OiioPixels(void* context, const oic_oiio_header_v1* header) {
  auto* target = static_cast<OiioTarget*>(context);
  SampleImage& image = *target->image;
  // Nothing may throw through the module's frames.
  try {
    image.width = header->width;
    image.height = header->height;
    image.alpha_channel =
        header->alpha_channel < static_cast<int32_t>(header->channel_count) ? header->alpha_channel : -1;
    for (uint32_t c = 0; c < header->channel_count; ++c)
      image.channels.emplace_back(header->channel_names[c]);
    if (header->sample_type > OIC_OIIO_F32 || header->channel_count == 0) {
      target->status = IoError("cannot read image: OpenImageIO module gave sample type ", header->sample_type,
                               " with ", header->channel_count, " channels");
      return nullptr;
    }
    image.type = static_cast<SampleType>(header->sample_type);
    if (target->request->header_only) return nullptr;
    target->status = CheckPixels(header->width, header->height, target->request->max_pixels);
    if (!target->status.ok()) return nullptr;
    switch (image.type) {
      case SampleType::kU8:
        return Allocate<uint8_t>(image, image.type).data();
      case SampleType::kU16:
        return Allocate<uint16_t>(image, image.type).data();
      case SampleType::kU32:
        return Allocate<uint32_t>(image, image.type).data();
      case SampleType::kF32:
        return Allocate<float>(image, image.type).data();
    }
  } catch (const std::bad_alloc&) {
    target->status =
        OutOfMemory("an image of ", header->width, "x", header->height, "x", header->channel_count);
  }
  return nullptr;
}

// path names the file; without it, bytes are the image and hint their extension.
StatusOr<SampleImage> ReadThroughOiio(const std::string& path, std::span<const uint8_t> bytes,
                                      const std::string& hint, const ReadRequest& request) {
  const OiioModule& module = Module();
  if (module.read == nullptr) {
    // The caller names the whole path.
    const std::string what =
        path.empty() ? StrCat("a .", hint, " image") : StrCat("'", fs::path(path).filename().string(), "'");
    return Unsupported("reading ", what, " needs OpenImageIO: cannot load " OIC_OIIO_MODULE_FILE " (",
                       module.problem, ")");
  }
  SampleImage image;
  OiioTarget target{&image, &request, Status::Ok()};
  char error[512] = {};
  const int result = module.read(path.empty() ? nullptr : path.c_str(), bytes.data(), bytes.size(),
                                 hint.c_str(), OiioPixels, &target, error, sizeof error);
  if (result == OIC_OIIO_UNSUPPORTED) return Unsupported(error);
  if (result != OIC_OIIO_OK) return IoError("cannot read image: ", error);
  OIC_RETURN_IF_ERROR(target.status);
  return image;
}

// ---- dispatch ----

StatusOr<SampleImage> ReadNative(Container container, std::span<const uint8_t> bytes,
                                 const ReadRequest& request) {
  switch (container) {
    case Container::kPng:
      return ReadPngOrJpeg(ImageCodec::kPng, bytes, request);
    case Container::kJpeg:
      return ReadPngOrJpeg(ImageCodec::kJpeg, bytes, request);
    case Container::kExr:
      return ReadExr(bytes, request);
    case Container::kOther:
      break;
  }
  return Unsupported("not a PNG, JPEG or OpenEXR image");
}

Status NotWhatItsNameSays(Container named) {
  return IoError("cannot read image: the name says ", ContainerName(named), " but the data is not ",
                 ContainerName(named));
}

// Exceptions (bad_alloc, std::filesystem) become an error like any other.
template <class F>
StatusOr<SampleImage> Guarded(F&& f) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return OutOfMemory("reading the image");
  } catch (const std::exception& e) {
    return IoError("cannot read image: ", e.what());
  }
}

StatusOr<SampleImage> ReadFile(const std::string& path, const ReadRequest& request) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) return IoError("no such file");
  if (fs::is_directory(status)) return IoError("cannot read image: it is a folder");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return IoError("cannot open '", path, "': ", std::strerror(errno));
  uint8_t prefix[kSniffBytes] = {};
  const size_t got = std::fread(prefix, 1, sizeof prefix, file.get());
  const Container container = Sniff(std::span<const uint8_t>(prefix, got));
  const Container named = NamedContainer(fs::path(path).extension().string());
  if (container == Container::kOther) {
    if (named != Container::kOther) return NotWhatItsNameSays(named);
    return ReadThroughOiio(path, {}, "", request);
  }
  std::rewind(file.get());
  OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadStreamBytes(file.get(), path));
  StatusOr<SampleImage> image = ReadNative(container, bytes, request);
  // CMYK JPEG and the like: OpenImageIO converts what libjpeg-turbo will not.
  if (!image.ok() && image.status().code() == StatusCode::kUnsupported && container == Container::kJpeg) {
    return ReadThroughOiio(path, {}, "", request);
  }
  return image;
}

}  // namespace

const char* SampleTypeName(SampleType type) {
  static constexpr std::array<const char*, 4> kNames = {"uint8", "uint16", "uint", "float"};
  static_assert(kNames.size() == static_cast<size_t>(SampleType::kF32) + 1);
  return EnumName(type, kNames, "unknown");
}

StatusOr<ImageHeader> ReadImageHeader(const std::string& path) {
  OIC_ASSIGN_OR_RETURN(SampleImage image, Guarded([&] { return ReadFile(path, {~uint64_t{0}, true}); }));
  return static_cast<ImageHeader>(std::move(image));
}

StatusOr<SampleImage> ReadImage(const std::string& path, uint64_t max_pixels) {
  return Guarded([&] { return ReadFile(path, {max_pixels, false}); });
}

StatusOr<SampleImage> ReadImageFromMemory(std::span<const uint8_t> bytes, const std::string& format_hint,
                                          uint64_t max_pixels) {
  return Guarded([&]() -> StatusOr<SampleImage> {
    const ReadRequest request{max_pixels, false};
    const Container container = Sniff(bytes);
    const Container named = NamedContainer(format_hint);
    if (container == Container::kOther) {
      if (named != Container::kOther) return NotWhatItsNameSays(named);
      return ReadThroughOiio("", bytes, format_hint, request);
    }
    StatusOr<SampleImage> image = ReadNative(container, bytes, request);
    if (!image.ok() && image.status().code() == StatusCode::kUnsupported && container == Container::kJpeg) {
      return ReadThroughOiio("", bytes, "jpg", request);
    }
    return image;
  });
}

namespace {

uint8_t SampleToByte(uint8_t v) { return v; }
uint8_t SampleToByte(uint16_t v) { return static_cast<uint8_t>((uint32_t{v} * 255 + 32767) / 65535); }
uint8_t SampleToByte(uint32_t v) {
  return static_cast<uint8_t>((uint64_t{v} * 255 + 2147483647) / 4294967295);
}
uint8_t SampleToByte(float f) {
  if (!(f > 0)) return 0;  // NaN too
  if (!(f < 1)) return 255;
  return static_cast<uint8_t>(std::lround(f * 255.0));
}

}  // namespace

RgbaImage ToRgba8(const SampleImage& image) {
  RgbaImage out(image.width, image.height);
  const size_t n = image.channels.size();
  const bool grey = n < 3;
  const int alpha =
      image.alpha_channel >= 0 && static_cast<size_t>(image.alpha_channel) < n ? image.alpha_channel : -1;
  std::visit(
      [&](const auto& samples) {
        if (n == 0 || samples.size() != out.pixel_count() * n) return;
        for (size_t i = 0; i < out.pixel_count(); ++i) {
          const auto* p = &samples[i * n];
          uint8_t* q = &out.rgba[i * 4];
          q[0] = SampleToByte(p[0]);
          q[1] = SampleToByte(p[grey ? 0 : 1]);
          q[2] = SampleToByte(p[grey ? 0 : 2]);
          q[3] = alpha >= 0 ? SampleToByte(p[alpha]) : uint8_t{255};
        }
      },
      image.samples);
  return out;
}

}  // namespace oic
