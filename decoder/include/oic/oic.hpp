// oic: C++ RAII wrappers over the C API (oic/oic.h). Header-only; needs C++20 (std::span).
//
//   oic::api::Object object = oic::api::Object::DecodeFile("model.oic");   // throws oic::api::Error
//   for (const oic::api::Voxel& v : object.voxels()) ...
//   std::span<const uint8_t> rgba = object.image_rgba(0);                 // valid while object lives
//
// Errors are exceptions: every failure of the C API becomes an oic::api::Error carrying its oic_status and
// message (an index out of range too). Object is a move-only owner of one oic_object*; a moved-from Object is
// empty, and every query on an empty Object throws. Arrays the object owns come back as spans valid while it
// lives; computed ones (voxels, level counts, cameras, voxel colours) as vectors. The namespace oic::api
// keeps these apart from the library's internal C++ types in namespace oic.
#ifndef OIC_OIC_HPP_
#define OIC_OIC_HPP_

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "oic/oic.h"

namespace oic::api {

class Error : public std::runtime_error {
 public:
  Error(oic_status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  oic_status status() const noexcept { return status_; }

 private:
  oic_status status_;
};

// The defaults (oic_limits_init), to lower before a decode.
inline oic_limits DefaultLimits() {
  oic_limits limits{};
  oic_limits_init(&limits, sizeof limits);
  return limits;
}

struct Voxel {
  uint32_t x = 0, y = 0, z = 0;
  friend bool operator==(const Voxel&, const Voxel&) = default;
};

struct CubeMapping {
  std::array<double, 3> origin = {0, 0, 0};  // voxel i's centre is origin + (i + 0.5) * scale
  double scale = 1;
};

struct FormatVersion {
  uint32_t major = 0, minor = 0;
};

struct ImageInfo {
  uint32_t width = 0, height = 0;
  bool has_alpha = false;
  oic_image_codec codec = OIC_IMAGE_CODEC_PNG;
};

class Object {
 public:
  Object() noexcept = default;                                       // empty
  explicit Object(oic_object* object) noexcept : object_(object) {}  // adopts
  Object(Object&& other) noexcept : object_(std::exchange(other.object_, nullptr)) {}
  Object& operator=(Object&& other) noexcept {
    if (this != &other) {
      oic_object_destroy(object_);
      object_ = std::exchange(other.object_, nullptr);
    }
    return *this;
  }
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;
  ~Object() { oic_object_destroy(object_); }

  // limits: nullptr for the defaults.
  static Object Decode(std::span<const uint8_t> data, const oic_limits* limits = nullptr) {
    return Checked([&](oic_object** out, char* error, size_t size) {
      return oic_decode(data.data(), data.size(), limits, out, error, size);
    });
  }
  static Object DecodeFile(const std::string& path, const oic_limits* limits = nullptr) {
    return Checked([&](oic_object** out, char* error, size_t size) {
      return oic_decode_file(path.c_str(), limits, out, error, size);
    });
  }

  explicit operator bool() const noexcept { return object_ != nullptr; }
  oic_object* get() const noexcept { return object_; }
  oic_object* release() noexcept { return std::exchange(object_, nullptr); }

  FormatVersion format_version() const {
    FormatVersion v;
    Check(oic_format_version(Get(), &v.major, &v.minor), "oic_format_version");
    return v;
  }
  oic_profile profile() const { return oic_object_profile(Get()); }
  uint32_t resolution() const { return oic_resolution(Get()); }
  uint32_t depth() const { return oic_depth(Get()); }
  CubeMapping cube_mapping() const {
    CubeMapping m;
    oic_cube_mapping(Get(), m.origin.data(), &m.scale);
    return m;
  }
  uint32_t image_count() const { return oic_image_count(Get()); }
  bool has_voxel_image_index() const { return oic_has_voxel_image_index(Get()) != 0; }

  uint64_t voxel_count() const { return oic_voxel_count(Get()); }
  uint64_t node_count() const { return oic_node_count(Get()); }
  std::span<const uint8_t> node_bytes() const {
    return {oic_node_bytes(Get()), static_cast<size_t>(node_count())};
  }
  std::vector<uint64_t> level_counts() const {
    std::vector<uint64_t> counts(size_t{depth()} + 1);
    Check(oic_level_counts(Get(), counts.data(), counts.size()), "oic_level_counts");
    return counts;
  }
  std::vector<Voxel> voxels() const { return VoxelsAtLevel(depth(), voxel_count()); }
  // The level-of-detail cut: the occupied cells of level 0..depth() in that level's grid.
  std::vector<Voxel> voxels_at_level(uint32_t level) const {
    if (level > depth()) Check(OIC_ERROR_INVALID_ARGUMENT, "oic_voxels_at_level: level beyond the depth");
    return VoxelsAtLevel(level, level_counts()[level]);
  }

  uint32_t camera_count() const { return oic_camera_count(Get()); }
  oic_camera camera(uint32_t index) const {
    oic_camera c{};
    Check(oic_camera_at(Get(), index, &c), "oic_camera_at: no such camera");
    return c;
  }
  std::vector<oic_camera> cameras() const {
    std::vector<oic_camera> all(camera_count());
    for (uint32_t i = 0; i < all.size(); ++i) all[i] = camera(i);
    return all;
  }
  ImageInfo image_info(uint32_t index) const {
    ImageInfo info;
    int alpha = 0;
    Check(oic_image_info(Get(), index, &info.width, &info.height, &alpha, &info.codec),
          "oic_image_info: no such image");
    info.has_alpha = alpha != 0;
    return info;
  }
  // width * height * 4 bytes of RGBA, rows top to bottom.
  std::span<const uint8_t> image_rgba(uint32_t index) const {
    const ImageInfo info = image_info(index);
    return {oic_image_rgba(Get(), index), size_t{info.width} * info.height * 4};
  }
  // Per voxel (voxels() order) the image that colours it; empty when the stream has no TBVO.
  std::span<const uint8_t> voxel_image_index() const {
    const uint8_t* index = oic_voxel_image_index(Get());
    if (!index) return {};
    return {index, static_cast<size_t>(voxel_count())};
  }

  // Voxel colours from the reference images, as `oicdec -o x.ply` writes them (oic_voxel_colours): 4 bytes of
  // RGBA per voxel, voxels() order. Without a TBVO each call searches the best views anew.
  std::vector<uint8_t> voxel_colours() const { return ColoursAtLevel(depth(), voxel_count()); }
  // The same for the cells of level 0..depth(), voxels_at_level() order.
  std::vector<uint8_t> voxel_colours_at_level(uint32_t level) const {
    if (level > depth())
      Check(OIC_ERROR_INVALID_ARGUMENT, "oic_voxel_colours_at_level: level beyond the depth");
    return ColoursAtLevel(level, level_counts()[level]);
  }
  // The image each voxel's colour comes from (-1: none sees any voxel), voxels() order.
  std::vector<int32_t> voxel_chosen_images() const { return ChosenImagesAtLevel(depth(), voxel_count()); }
  std::vector<int32_t> voxel_chosen_images_at_level(uint32_t level) const {
    if (level > depth()) {
      Check(OIC_ERROR_INVALID_ARGUMENT, "oic_voxel_chosen_images_at_level: level beyond the depth");
    }
    return ChosenImagesAtLevel(level, level_counts()[level]);
  }

 private:
  static void Check(oic_status status, const char* what) {
    if (status != OIC_OK) throw Error(status, std::string(oic_status_string(status)) + ": " + what);
  }
  template <class F>
  static Object Checked(F&& decode) {
    oic_object* out = nullptr;
    char error[512] = "";
    const oic_status status = decode(&out, error, sizeof error);
    if (status != OIC_OK) throw Error(status, error);
    return Object(out);
  }
  const oic_object* Get() const {
    if (!object_) throw Error(OIC_ERROR_INVALID_ARGUMENT, "invalid argument: an empty oic::api::Object");
    return object_;
  }
  std::vector<Voxel> VoxelsAtLevel(uint32_t level, uint64_t count) const {
    std::vector<uint32_t> xyz(static_cast<size_t>(count) * 3);
    Check(oic_voxels_at_level(Get(), level, xyz.data(), xyz.size()), "oic_voxels_at_level");
    std::vector<Voxel> out(static_cast<size_t>(count));
    for (size_t i = 0; i < out.size(); ++i) out[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
    return out;
  }

  std::vector<uint8_t> ColoursAtLevel(uint32_t level, uint64_t count) const {
    std::vector<uint8_t> rgba(static_cast<size_t>(count) * 4);
    Check(oic_voxel_colours_at_level(Get(), level, rgba.data(), rgba.size()), "oic_voxel_colours_at_level");
    return rgba;
  }
  std::vector<int32_t> ChosenImagesAtLevel(uint32_t level, uint64_t count) const {
    std::vector<int32_t> images(static_cast<size_t>(count));
    Check(oic_voxel_chosen_images_at_level(Get(), level, images.data(), images.size()),
          "oic_voxel_chosen_images_at_level");
    return images;
  }

  oic_object* object_ = nullptr;
};

}  // namespace oic::api

#endif  // OIC_OIC_HPP_
