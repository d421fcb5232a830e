#include "codec/ingest/dibr_ingest.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <span>
#include <string_view>
#include <type_traits>
#include <variant>

#include "codec/encoders/image_encoder.h"
#include "codec/ingest/camera_json.h"
#include "codec/ingest/file_io.h"
#include "codec/ingest/image_reader.h"
#include "codec/ingest/point_quantizer.h"
#include "codec/ingest/voxelizer.h"

namespace oic {
namespace {

namespace fs = std::filesystem;

constexpr float kNoSurface = std::numeric_limits<float>::infinity();
constexpr uint64_t kBytesPerPixel = 8;  // 4 of colour, 4 of depth

CameraJsonExtension RigExtension() {
  CameraJsonExtension extension;
  extension.string_keys = {{"colour", "color"}, {"depth"}};
  extension.strings_required = true;
  extension.size_optional = true;
  return extension;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// An image's header, read and checked, no pixel read yet. `what` names it in every message.
struct OpenedImage {
  std::string path;
  ImageHeader header;
  std::string what;
};

StatusOr<OpenedImage> OpenImage(const std::string& path, std::string what, const DecodeLimits& limits) {
  StatusOr<ImageHeader> header = ReadImageHeader(path);
  if (!header.ok()) return header.status().WithContext(what + ": ");
  if (uint64_t{header->width} * header->height > limits.max_image_pixels) {
    return LimitExceeded(what, ": image of ", header->width, "x", header->height,
                         " pixels exceeds the limit of ", limits.max_image_pixels);
  }
  return OpenedImage{path, std::move(header).value(), std::move(what)};
}

StatusOr<SampleImage> ReadPixels(const OpenedImage& image, const DecodeLimits& limits) {
  StatusOr<SampleImage> pixels = ReadImage(image.path, limits.max_image_pixels);
  if (!pixels.ok()) return pixels.status().WithContext(image.what + ": ");
  // The file may have changed since its header was read.
  if (pixels->width != image.header.width || pixels->height != image.header.height) {
    return IoError(image.what, ": changed while it was read");
  }
  return pixels;
}

// The channel named Z or depth (any case), else the first.
size_t DepthChannel(const ImageHeader& header) {
  for (size_t c = 0; c < header.channels.size(); ++c) {
    const std::string name = Lower(header.channels[c]);
    if (name == "z" || name == "depth") return c;
  }
  return 0;
}

Status CheckDepthType(const OpenedImage& image) {
  if (image.header.type == SampleType::kU32) {
    return InvalidArgument(image.what, ": has ", SampleTypeName(image.header.type),
                           " samples; depth needs 8- or ", "16-bit unsigned integers or floats");
  }
  return Status::Ok();
}

// Float depths as they are (no surface: +inf); 8- and 16-bit values v map to near + (far - near) v / vmax, 0
// to no surface (docs/dibr-rig.md).
std::vector<float> Depths(const SampleImage& image, const Camera& camera) {
  const size_t channel = DepthChannel(image), n = image.channels.size();
  const double near = camera.near_plane, range = static_cast<double>(camera.far_plane) - near;
  std::vector<float> depths(size_t{image.width} * image.height, kNoSurface);
  std::visit(
      [&](const auto& samples) {
        using T = std::decay_t<decltype(samples[0])>;
        for (size_t i = 0; i < depths.size() && i * n + channel < samples.size(); ++i) {
          const T v = samples[i * n + channel];
          if constexpr (std::is_floating_point_v<T>) {
            depths[i] = IsSurfaceDepth(camera, v) ? v : kNoSurface;
          } else {
            // Rounding to float is monotone and near, far are floats: the result stays inside [near, far].
            const double vmax = static_cast<double>(std::numeric_limits<T>::max());
            if (v != 0) depths[i] = static_cast<float>(near + range * (static_cast<double>(v) / vmax));
          }
        }
      },
      image.samples);
  return depths;
}

// Cameras as CheckCamera reports them, but as this file's error: its members are the caller's input.
Status CameraError(const Status& status, const std::string& prefix) {
  return Status(status.code() == StatusCode::kCorrupt ? StatusCode::kInvalidArgument : status.code(),
                prefix + status.message());
}

std::string ResolvePath(const fs::path& folder, const std::string& path) {
  const fs::path p(path);
  return (p.is_absolute() || folder.empty() ? p : folder / p).string();
}

StatusOr<DibrRig> LoadRigUnguarded(const std::string& rig_path, const DecodeLimits& limits) {
  OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(rig_path));
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const std::string name = StrCat("'", rig_path, "'");  // messages name the file as the tools do
  OIC_ASSIGN_OR_RETURN(std::vector<CameraJsonEntry> entries,
                       ParseCameraEntriesJson(text, name, RigExtension()));
  if (entries.empty()) return InvalidArgument(name, ": the rig has no cameras");
  if (entries.size() > limits.max_images) {
    return LimitExceeded(name, ": ", entries.size(), " cameras exceed the limit of ", limits.max_images);
  }
  const fs::path folder = fs::path(rig_path).parent_path();
  DibrRig rig;
  uint64_t memory = 0;
  for (size_t i = 0; i < entries.size(); ++i) {
    Camera& camera = entries[i].camera;
    const std::string prefix = StrCat(name, ": camera ", i, ": ");
    const std::string colour_path = ResolvePath(folder, entries[i].strings[0]);
    const std::string depth_path = ResolvePath(folder, entries[i].strings[1]);
    OIC_ASSIGN_OR_RETURN(OpenedImage colour,
                         OpenImage(colour_path, StrCat(prefix, "colour image '", colour_path, "'"), limits));
    OIC_ASSIGN_OR_RETURN(OpenedImage depth,
                         OpenImage(depth_path, StrCat(prefix, "depth image '", depth_path, "'"), limits));
    const ImageHeader& c = colour.header;
    const ImageHeader& d = depth.header;
    if ((camera.width != 0 && camera.width != c.width) || (camera.height != 0 && camera.height != c.height)) {
      return InvalidArgument(colour.what, ": is ", c.width, "x", c.height, " but the camera says ",
                             camera.width ? StrCat(camera.width) : "?", "x",
                             camera.height ? StrCat(camera.height) : "?");
    }
    if (d.width != c.width || d.height != c.height) {
      return InvalidArgument(depth.what, ": is ", d.width, "x", d.height, " but the colour image is ",
                             c.width, "x", c.height);
    }
    camera.width = c.width;
    camera.height = c.height;
    const Status camera_status = CheckCamera(camera, limits);
    if (!camera_status.ok()) return CameraError(camera_status, prefix);
    memory += uint64_t{camera.width} * camera.height * kBytesPerPixel;
    if (memory > limits.max_memory_bytes) {
      return LimitExceeded(prefix, "the rig's images need more than the memory limit of ",
                           limits.max_memory_bytes, " bytes");
    }
    OIC_RETURN_IF_ERROR(CheckDepthType(depth));
    OIC_ASSIGN_OR_RETURN(const SampleImage colour_pixels, ReadPixels(colour, limits));
    OIC_ASSIGN_OR_RETURN(const SampleImage depth_pixels, ReadPixels(depth, limits));
    rig.cameras.push_back(camera);
    rig.colours.push_back(ToRgba8(colour_pixels));
    rig.depths.push_back(Depths(depth_pixels, camera));
  }
  return rig;
}

bool ImagesMatch(const DibrRig& rig, size_t k) {
  const Camera& c = rig.cameras[k];
  const size_t count = size_t{c.width} * c.height;
  const RgbaImage& colour = rig.colours[k];
  return colour.width == c.width && colour.height == c.height && colour.rgba.size() == count * 4 &&
         rig.depths[k].size() == count;
}

Status WriteBytes(const std::string& path, std::span<const uint8_t> bytes) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!file) return IoError("cannot create '", path, "': ", std::strerror(errno));
  if (std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size() ||
      std::fflush(file.get()) != 0) {
    return IoError("cannot write '", path, "': ", std::strerror(errno));
  }
  return Status::Ok();
}

Status WriteDepthPng(const std::string& path, const Camera& camera, const std::vector<float>& depths) {
  const double near = camera.near_plane, range = static_cast<double>(camera.far_plane) - near;
  std::vector<uint16_t> values(depths.size());
  for (size_t i = 0; i < depths.size(); ++i) {
    if (!IsSurfaceDepth(camera, depths[i])) continue;  // 0: no surface
    const double v = std::round((depths[i] - near) / range * 65535.0);
    values[i] = static_cast<uint16_t>(std::clamp(v, 1.0, 65535.0));
  }
  OIC_ASSIGN_OR_RETURN(const std::vector<uint8_t> png, EncodePng16(camera.width, camera.height, 1, values));
  return WriteBytes(path, png);
}

Status WriteRigUnguarded(const std::string& folder, const DibrRig& rig) {
  OIC_RETURN_IF_ERROR(CheckDibrRig(rig));
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return IoError("cannot create folder '", folder, "': ", ec.message());
  const fs::path dir(folder);
  const CameraJsonExtension extension = RigExtension();
  std::vector<CameraJsonEntry> entries;
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    char index[24];
    std::snprintf(index, sizeof(index), "%03zu", k);
    const std::string colour_name = StrCat("colour_", index, ".png"),
                      depth_name = StrCat("depth_", index, ".png");
    const Camera& camera = rig.cameras[k];
    const RgbaImage& colour = rig.colours[k];
    const bool alpha = colour.HasTransparency();
    std::vector<uint8_t> pixels;
    if (alpha) {
      pixels = colour.rgba;
    } else {
      pixels.reserve(colour.pixel_count() * 3);
      for (size_t i = 0; i < colour.rgba.size(); i += 4)
        pixels.insert(pixels.end(), &colour.rgba[i], &colour.rgba[i + 3]);
    }
    OIC_ASSIGN_OR_RETURN(
        const std::vector<uint8_t> png,
        EncodePng(static_cast<int>(colour.width), static_cast<int>(colour.height), alpha ? 4 : 3, pixels));
    OIC_RETURN_IF_ERROR(WriteBytes((dir / colour_name).string(), png));
    OIC_RETURN_IF_ERROR(WriteDepthPng((dir / depth_name).string(), camera, rig.depths[k]));
    entries.push_back({camera, {colour_name, depth_name}});
  }
  const std::string text = CameraEntriesToJson(entries, extension);
  return WriteBytes((dir / "rig.json").string(),
                    std::span(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

// std::filesystem and the allocations may still throw (bad_alloc, filesystem_error).
template <class F>
auto Guarded(F&& f, const std::string& context) -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {
    return IoError(context, ": ", e.what());
  } catch (...) {
    return IoError(context, ": unknown exception");
  }
}

}  // namespace

bool IsSurfaceDepth(const Camera& camera, float depth) {
  return std::isfinite(depth) && depth > 0 && depth >= camera.near_plane && depth <= camera.far_plane;
}

Status CheckDibrRig(const DibrRig& rig, const DecodeLimits& limits) {
  if (rig.colours.size() != rig.cameras.size() || rig.depths.size() != rig.cameras.size()) {
    return InvalidArgument("DIBR rig has ", rig.cameras.size(), " cameras but ", rig.colours.size(),
                           " colour images and ", rig.depths.size(), " depth images");
  }
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    const std::string prefix = StrCat("DIBR rig camera ", k, ": ");
    const Status status = CheckCamera(rig.cameras[k], limits);
    if (!status.ok()) return CameraError(status, prefix);
    if (!ImagesMatch(rig, k)) {
      const Camera& c = rig.cameras[k];
      return InvalidArgument(prefix, "camera is ", c.width, "x", c.height, " but its colour image is ",
                             rig.colours[k].width, "x", rig.colours[k].height, " (",
                             rig.colours[k].rgba.size(), " bytes) and its depth image has ",
                             rig.depths[k].size(), " values");
    }
  }
  return Status::Ok();
}

StatusOr<DibrRig> LoadDibrRig(const std::string& rig_path, const DecodeLimits& limits) {
  return Guarded([&] { return LoadRigUnguarded(rig_path, limits); }, rig_path);
}

PointCloud BackProjectDibr(const DibrRig& rig) {
  PointCloud cloud;
  if (rig.colours.size() != rig.cameras.size() || rig.depths.size() != rig.cameras.size()) return cloud;
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    const Camera& camera = rig.cameras[k];
    if (!CheckCamera(camera).ok() || !ImagesMatch(rig, k)) continue;
    const CameraModel model(camera);
    const RgbaImage& colour = rig.colours[k];
    const std::vector<float>& depths = rig.depths[k];
    for (uint32_t y = 0; y < camera.height; ++y) {
      for (uint32_t x = 0; x < camera.width; ++x) {
        const float depth = depths[size_t{y} * camera.width + x];
        const uint8_t* c = colour.at(x, y);
        if (c[3] == 0 || !IsSurfaceDepth(camera, depth)) continue;
        cloud.positions.push_back(model.Unproject({x + 0.5, y + 0.5, depth}));
        cloud.colours.push_back({c[0], c[1], c[2], c[3]});
        cloud.has_alpha = cloud.has_alpha || c[3] != 255;
      }
    }
  }
  return cloud;
}

StatusOr<VoxelSet> VoxelizeDibr(const DibrRig& rig, uint32_t resolution) {
  OIC_RETURN_IF_ERROR(CheckResolution(resolution));
  OIC_RETURN_IF_ERROR(CheckDibrRig(rig));
  const PointCloud cloud = BackProjectDibr(rig);
  return QuantizePointCloud(cloud, resolution, FitCubeMapping(Bounds(cloud), resolution), Placement::kFit);
}

Status WriteDibrRig(const std::string& folder, const DibrRig& rig) {
  return Guarded([&] { return WriteRigUnguarded(folder, rig); }, StrCat("DIBR rig folder '", folder, "'"));
}

}  // namespace oic
