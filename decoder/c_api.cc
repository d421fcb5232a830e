// The C API of include/oic/oic.h over the C++ decoder: Status -> oic_status, no exception crosses it.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <new>
#include <string>
#include <system_error>

#include "decoder/octree_image_decoder.h"
#include "decoder/voxel_colours.h"
#include "decoder/voxel_views.h"
#include "oic/oic.h"

struct oic_object {
  oic::OctreeImage image;  // image.header keeps the format version
};

namespace {

// The first (and so far only) layout of oic_limits. Fields appended later are read only when a caller's
// struct_size covers them; fields it does not cover keep their defaults.
constexpr size_t kLimitsSizeV0 = 48;
static_assert(sizeof(oic_limits) == kLimitsSizeV0 && offsetof(oic_limits, reserved) == 44,
              "oic_limits is ABI: fields are only appended");
static_assert(sizeof(oic_camera) == 56, "oic_camera is ABI: frozen");
static_assert(static_cast<int>(OIC_IMAGE_CODEC_PNG) == static_cast<int>(oic::ImageCodec::kPng) &&
              static_cast<int>(OIC_IMAGE_CODEC_JPEG) == static_cast<int>(oic::ImageCodec::kJpeg) &&
              static_cast<int>(OIC_IMAGE_CODEC_AV1) == static_cast<int>(oic::ImageCodec::kAv1));
static_assert(static_cast<int>(OIC_PROFILE_RAW) == static_cast<int>(oic::Profile::kRaw) &&
              static_cast<int>(OIC_PROFILE_AFX) == static_cast<int>(oic::Profile::kAfx) &&
              static_cast<int>(OIC_PROFILE_CM) == static_cast<int>(oic::Profile::kCm));

// The C codes are the C++ ones, value for value (and so are their names: oic_status_string).
constexpr bool SameCode(oic_status c, oic::StatusCode cxx) {
  return static_cast<int>(c) == static_cast<int>(cxx);
}
static_assert(SameCode(OIC_OK, oic::StatusCode::kOk) &&
              SameCode(OIC_ERROR_INVALID_ARGUMENT, oic::StatusCode::kInvalidArgument) &&
              SameCode(OIC_ERROR_TRUNCATED, oic::StatusCode::kTruncated) &&
              SameCode(OIC_ERROR_CORRUPT, oic::StatusCode::kCorrupt) &&
              SameCode(OIC_ERROR_LIMIT_EXCEEDED, oic::StatusCode::kLimitExceeded) &&
              SameCode(OIC_ERROR_UNSUPPORTED, oic::StatusCode::kUnsupported) &&
              SameCode(OIC_ERROR_IO, oic::StatusCode::kIoError) &&
              SameCode(OIC_ERROR_OUT_OF_MEMORY, oic::StatusCode::kOutOfMemory) &&
              SameCode(OIC_ERROR_INTERNAL, oic::StatusCode::kInternal));

oic_status ToCStatus(oic::StatusCode code) { return static_cast<oic_status>(code); }

void WriteError(const std::string& message, char* error, size_t error_size) noexcept {
  if (!error || error_size == 0) return;
  const size_t n = std::min(message.size(), error_size - 1);
  std::memcpy(error, message.data(), n);
  error[n] = '\0';
}

// Returns the status after writing its message; the one exit of every decode entry point.
oic_status Fail(const oic::Status& status, char* error, size_t error_size) {
  WriteError(status.ToString(), error, error_size);
  return ToCStatus(status.code());
}

oic::Status ToDecodeLimits(const oic_limits* limits, oic::DecodeLimits& out) {
  out = oic::DecodeLimits{};
  if (!limits) return oic::Status::Ok();
  if (limits->struct_size < kLimitsSizeV0 || limits->struct_size > sizeof(oic_limits)) {
    return oic::InvalidArgument("oic_limits.struct_size is ", limits->struct_size,
                                ", not one of this library's (", kLimitsSizeV0, " to ", sizeof(oic_limits),
                                " bytes): fill the limits with oic_default_limits or oic_limits_init");
  }
  out.max_depth = static_cast<int>(std::min<uint32_t>(limits->max_depth, oic::kMaxDepth));
  out.max_nodes = limits->max_nodes;
  out.max_voxels = limits->max_voxels;
  out.max_image_pixels = limits->max_image_pixels;
  out.max_memory_bytes = limits->max_memory_bytes;
  out.max_images = limits->max_images;
  return oic::Status::Ok();
}

// The whole of a file, refused before it is read when it is larger than max_bytes. Files whose size fstat
// does not know (pipes) are read in pieces and refused as soon as they pass max_bytes.
oic::Status ReadFileBounded(const char* path, uint64_t max_bytes, std::vector<uint8_t>& bytes) {
  auto io_error = [path](const char* what, int error) {
    return oic::IoError(what, " '", path, "': ", std::generic_category().message(error));
  };
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return io_error("cannot open", errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return io_error("cannot stat", errno);
  if (S_ISDIR(st.st_mode)) return io_error("cannot read", EISDIR);
  auto too_large = [&](uint64_t size) {
    return oic::LimitExceeded("file '", path, "' is ", size, " bytes, more than the memory limit of ",
                              max_bytes, " bytes");
  };
  if (S_ISREG(st.st_mode)) {
    const uint64_t size = static_cast<uint64_t>(st.st_size);
    if (size > max_bytes) return too_large(size);
    bytes.reserve(static_cast<size_t>(size) + 1);  // + 1: room for the read that sees the end
  }
  constexpr size_t kPiece = size_t{1} << 16;
  for (;;) {
    if (bytes.size() == bytes.capacity()) bytes.reserve(bytes.size() + std::max(kPiece, bytes.size() / 2));
    const size_t used = bytes.size();
    // Never more than one byte past max_bytes: that byte is enough to refuse the file.
    size_t room = bytes.capacity() - used;
    if (max_bytes - used < room) room = static_cast<size_t>(max_bytes - used) + 1;
    bytes.resize(used + room);
    const ssize_t n = ::read(fd, bytes.data() + used, room);
    const int read_error = errno;
    bytes.resize(used + static_cast<size_t>(std::max<ssize_t>(n, 0)));
    if (n < 0) {
      if (read_error == EINTR) continue;
      return io_error("cannot read", read_error);
    }
    if (n == 0) break;
    if (bytes.size() > max_bytes) return too_large(bytes.size());  // a file that grew, or a pipe
  }
  return oic::Status::Ok();
}

// context goes in front of an error's message ("'model.oic': ").
oic_status DecodeInto(std::span<const uint8_t> data, const oic::DecodeLimits& limits,
                      const std::string& context, oic_object** out, char* error, size_t error_size) {
  auto image = oic::DecodeOctreeImage(data, limits);
  if (!image.ok()) return Fail(image.status().WithContext(context), error, error_size);
  *out = new oic_object{std::move(image).value()};
  return OIC_OK;
}

// Runs a decode entry point's body with every exception turned into a status: nothing may unwind into C.
template <class F>
oic_status Guarded(char* error, size_t error_size, F&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    WriteError("out of memory", error, error_size);
    return OIC_ERROR_OUT_OF_MEMORY;
  } catch (...) {
    WriteError("internal error: an unexpected exception (a bug in oic: please report it)", error, error_size);
    return OIC_ERROR_INTERNAL;
  }
}

// The frame of both decode entry points: *out cleared, the pointers checked (`what` names them), the limits
// converted, every exception caught; `decode` gets the limits.
template <class F>
oic_status DecodeEntry(bool arguments_ok, const char* what, const oic_limits* limits, oic_object** out,
                       char* error, size_t error_size, F&& decode) noexcept {
  if (out) *out = nullptr;
  return Guarded(error, error_size, [&] {
    if (!out || !arguments_ok) {
      WriteError(oic::StrCat("invalid argument: ", what, " must not be NULL"), error, error_size);
      return OIC_ERROR_INVALID_ARGUMENT;
    }
    oic::DecodeLimits decode_limits;
    const oic::Status valid = ToDecodeLimits(limits, decode_limits);
    if (!valid.ok()) return Fail(valid, error, error_size);
    return decode(decode_limits);
  });
}

void CopyVoxels(const std::vector<oic::Voxel>& voxels, uint32_t* xyz) {
  for (size_t i = 0; i < voxels.size(); ++i) {
    xyz[3 * i] = voxels[i].x;
    xyz[3 * i + 1] = voxels[i].y;
    xyz[3 * i + 2] = voxels[i].z;
  }
}

}  // namespace

extern "C" {

const char* oic_version_string(void) { return OIC_VERSION; }

const char* oic_status_string(oic_status status) {
  if (status < OIC_OK || status > OIC_ERROR_INTERNAL) return "unknown";
  return oic::StatusCodeName(static_cast<oic::StatusCode>(status));
}

oic_status oic_limits_init(oic_limits* limits, size_t struct_size) {
  if (!limits || struct_size < kLimitsSizeV0 || struct_size > sizeof(oic_limits))
    return OIC_ERROR_INVALID_ARGUMENT;
  const oic::DecodeLimits d;
  limits->struct_size = static_cast<uint32_t>(struct_size);
  limits->max_depth = static_cast<uint32_t>(d.max_depth);
  limits->max_nodes = d.max_nodes;
  limits->max_voxels = d.max_voxels;
  limits->max_image_pixels = d.max_image_pixels;
  limits->max_memory_bytes = d.max_memory_bytes;
  limits->max_images = d.max_images;
  limits->reserved = 0;
  return OIC_OK;
}

void oic_default_limits(oic_limits* limits) { (void)oic_limits_init(limits, kLimitsSizeV0); }

oic_status oic_decode(const uint8_t* data, size_t size, const oic_limits* limits, oic_object** out,
                      char* error, size_t error_size) {
  return DecodeEntry(data || size == 0, "oic_decode: data and out", limits, out, error, error_size,
                     [&](const oic::DecodeLimits& decode_limits) {
                       return DecodeInto(std::span<const uint8_t>(data, size), decode_limits, "", out, error,
                                         error_size);
                     });
}

oic_status oic_decode_file(const char* path, const oic_limits* limits, oic_object** out, char* error,
                           size_t error_size) {
  return DecodeEntry(path != nullptr, "oic_decode_file: path and out", limits, out, error, error_size,
                     [&](const oic::DecodeLimits& decode_limits) {
                       std::vector<uint8_t> bytes;
                       const oic::Status read = ReadFileBounded(path, decode_limits.max_memory_bytes, bytes);
                       if (!read.ok()) return Fail(read, error, error_size);
                       return DecodeInto(bytes, decode_limits, oic::StrCat("'", path, "': "), out, error,
                                         error_size);
                     });
}

void oic_object_destroy(oic_object* object) { delete object; }

oic_status oic_format_version(const oic_object* object, uint32_t* major, uint32_t* minor) {
  if (!object) return OIC_ERROR_INVALID_ARGUMENT;
  if (major) *major = object->image.header.version_major;
  if (minor) *minor = object->image.header.version_minor;
  return OIC_OK;
}

oic_profile oic_object_profile(const oic_object* object) {
  return object ? static_cast<oic_profile>(object->image.profile) : OIC_PROFILE_RAW;
}

uint32_t oic_resolution(const oic_object* object) { return object ? object->image.bvo.resolution() : 0; }
uint32_t oic_depth(const oic_object* object) {
  return object ? static_cast<uint32_t>(object->image.bvo.depth()) : 0;
}

void oic_cube_mapping(const oic_object* object, double origin[3], double* scale) {
  if (!object) return;
  const oic::CubeMapping& m = object->image.bvo.mapping();
  if (origin) std::copy(m.origin.begin(), m.origin.end(), origin);
  if (scale) *scale = m.scale;
}

uint32_t oic_image_count(const oic_object* object) {
  return object ? static_cast<uint32_t>(object->image.images.size()) : 0;
}

int oic_has_voxel_image_index(const oic_object* object) {
  return object && !object->image.voxel_image_index.empty() ? 1 : 0;
}

uint64_t oic_voxel_count(const oic_object* object) { return object ? object->image.bvo.voxel_count() : 0; }
uint64_t oic_node_count(const oic_object* object) { return object ? object->image.bvo.node_count() : 0; }
const uint8_t* oic_node_bytes(const oic_object* object) {
  return object ? object->image.bvo.nodes().data() : nullptr;
}

oic_status oic_level_counts(const oic_object* object, uint64_t* counts, size_t capacity) {
  if (!object || !counts) return OIC_ERROR_INVALID_ARGUMENT;
  const oic::Bvo& bvo = object->image.bvo;
  const int depth = bvo.depth();
  if (capacity < static_cast<size_t>(depth) + 1) return OIC_ERROR_INVALID_ARGUMENT;
  for (int level = 0; level <= depth; ++level) counts[level] = bvo.LevelNodeCount(level);
  return OIC_OK;
}

oic_status oic_voxels(const oic_object* object, uint32_t* xyz, size_t capacity) {
  if (!object) return OIC_ERROR_INVALID_ARGUMENT;
  const oic::Bvo& bvo = object->image.bvo;
  if (capacity / 3 < bvo.voxel_count() || (!xyz && bvo.voxel_count() > 0)) return OIC_ERROR_INVALID_ARGUMENT;
  return Guarded(nullptr, 0, [&] {
    CopyVoxels(bvo.ToVoxels(), xyz);
    return OIC_OK;
  });
}

oic_status oic_voxels_at_level(const oic_object* object, uint32_t level, uint32_t* xyz, size_t capacity) {
  if (!object) return OIC_ERROR_INVALID_ARGUMENT;
  const oic::Bvo& bvo = object->image.bvo;
  if (level > static_cast<uint32_t>(bvo.depth())) return OIC_ERROR_INVALID_ARGUMENT;
  const int l = static_cast<int>(level);
  const uint64_t cells = bvo.LevelNodeCount(l);
  if (capacity / 3 < cells || (!xyz && cells > 0)) return OIC_ERROR_INVALID_ARGUMENT;
  return Guarded(nullptr, 0, [&] {
    CopyVoxels(l == bvo.depth() ? bvo.ToVoxels() : bvo.CutToLevel(l).ToVoxels(), xyz);
    return OIC_OK;
  });
}

uint32_t oic_camera_count(const oic_object* object) {
  return object ? static_cast<uint32_t>(object->image.cameras.size()) : 0;
}

oic_status oic_camera_at(const oic_object* object, uint32_t index, oic_camera* camera) {
  if (!object || !camera || index >= object->image.cameras.size()) return OIC_ERROR_INVALID_ARGUMENT;
  const oic::Camera& c = object->image.cameras[index];
  oic_camera out{};
  std::copy(c.position.begin(), c.position.end(), out.position);
  std::copy(c.orientation.begin(), c.orientation.end(), out.orientation);
  std::copy(c.field_of_view.begin(), c.field_of_view.end(), out.field_of_view);
  out.near_plane = c.near_plane;
  out.far_plane = c.far_plane;
  out.orthographic = c.orthographic ? 1 : 0;
  out.width = c.width;
  out.height = c.height;
  *camera = out;
  return OIC_OK;
}

oic_status oic_image_info(const oic_object* object, uint32_t index, uint32_t* width, uint32_t* height,
                          int* has_alpha, oic_image_codec* codec) {
  if (!object || index >= object->image.images.size()) return OIC_ERROR_INVALID_ARGUMENT;
  const oic::ReferenceImage& image = object->image.images[index];
  if (width) *width = image.pixels.width;
  if (height) *height = image.pixels.height;
  if (has_alpha) *has_alpha = image.has_alpha ? 1 : 0;
  if (codec) *codec = static_cast<oic_image_codec>(image.codec);
  return OIC_OK;
}

const uint8_t* oic_image_rgba(const oic_object* object, uint32_t index) {
  if (!object || index >= object->image.images.size()) return nullptr;
  return object->image.images[index].pixels.rgba.data();
}

const uint8_t* oic_voxel_image_index(const oic_object* object) {
  if (!object || object->image.voxel_image_index.empty()) return nullptr;
  return object->image.voxel_image_index.data();
}

}  // extern "C"

namespace {

// The body of oic_voxel_colours* and oic_voxel_chosen_images*: the cut at `level` (the octree itself at its
// depth, as oicdec colours it without --level), refused before anything is expanded when the choice cannot be
// made or the buffer is too small; then write(voxels, mapping, chosen) fills the caller's buffer.
template <class T, class Write>
oic_status ColourCut(const oic_object* object, uint32_t level, T* out, size_t capacity, size_t per_voxel,
                     Write&& write) {
  if (!object) return OIC_ERROR_INVALID_ARGUMENT;
  const oic::OctreeImage& image = object->image;
  if (level > static_cast<uint32_t>(image.bvo.depth())) return OIC_ERROR_INVALID_ARGUMENT;
  const int l = static_cast<int>(level);
  return Guarded(nullptr, 0, [&] {
    const oic::Status choice = oic::CheckVoxelImageChoice(image, l);
    if (!choice.ok()) return ToCStatus(choice.code());
    const uint64_t cells = image.bvo.LevelNodeCount(l);
    if (capacity / per_voxel < cells || (!out && cells > 0)) return OIC_ERROR_INVALID_ARGUMENT;
    const oic::Bvo cut = l == image.bvo.depth() ? oic::Bvo() : image.bvo.CutToLevel(l);
    const oic::Bvo& bvo = l == image.bvo.depth() ? image.bvo : cut;
    const std::vector<oic::Voxel> voxels = bvo.ToVoxels();
    auto chosen = oic::ChooseVoxelImages(image, l, voxels, bvo.mapping());
    if (!chosen.ok()) return ToCStatus(chosen.status().code());
    write(voxels, bvo.mapping(), *chosen);
    return OIC_OK;
  });
}

oic_status ColoursAtLevel(const oic_object* object, uint32_t level, uint8_t* rgba, size_t capacity) {
  return ColourCut(object, level, rgba, capacity, 4,
                   [&](const std::vector<oic::Voxel>& voxels, const oic::CubeMapping& mapping,
                       const std::vector<int32_t>& chosen) {
                     const std::vector<uint8_t> colours =
                         oic::ColourVoxels(object->image, static_cast<int>(level), voxels, mapping, chosen);
                     std::copy(colours.begin(), colours.end(), rgba);
                   });
}

// The octree's depth L, the level of the voxels themselves (0 for NULL, which the callee refuses).
uint32_t FullDepth(const oic_object* object) {
  return object ? static_cast<uint32_t>(object->image.bvo.depth()) : 0;
}

oic_status ChosenImagesAtLevel(const oic_object* object, uint32_t level, int32_t* images, size_t capacity) {
  return ColourCut(
      object, level, images, capacity, 1,
      [&](const std::vector<oic::Voxel>&, const oic::CubeMapping&, const std::vector<int32_t>& chosen) {
        std::copy(chosen.begin(), chosen.end(), images);
      });
}

}  // namespace

extern "C" {

oic_status oic_voxel_colours(const oic_object* object, uint8_t* rgba, size_t capacity) {
  return ColoursAtLevel(object, FullDepth(object), rgba, capacity);
}

oic_status oic_voxel_colours_at_level(const oic_object* object, uint32_t level, uint8_t* rgba,
                                      size_t capacity) {
  return ColoursAtLevel(object, level, rgba, capacity);
}

oic_status oic_voxel_chosen_images(const oic_object* object, int32_t* images, size_t capacity) {
  return ChosenImagesAtLevel(object, FullDepth(object), images, capacity);
}

oic_status oic_voxel_chosen_images_at_level(const oic_object* object, uint32_t level, int32_t* images,
                                            size_t capacity) {
  return ChosenImagesAtLevel(object, level, images, capacity);
}

}  // extern "C"
