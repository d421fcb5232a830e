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

#include "codec/encoders/image_encoder.h"
#include "codec/ingest/camera_json.h"
#include "codec/ingest/file_io.h"
#include "codec/ingest/oiio.h"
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

bool IsFloatType(OIIO::TypeDesc type) {
  return type.basetype == OIIO::TypeDesc::HALF || type.basetype == OIIO::TypeDesc::FLOAT ||
         type.basetype == OIIO::TypeDesc::DOUBLE;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// An image opened and its header checked, no pixel read yet. `what` names it in every message.
struct OpenedImage {
  std::unique_ptr<OIIO::ImageInput> in;
  uint32_t width = 0, height = 0;
  std::string what;

  const OIIO::ImageSpec& spec() const { return in->spec(); }
  Status ReadError() const {
    const std::string error = in->geterror();
    return IoError(what, ": cannot decode image: ", error.empty() ? "unknown error" : error);
  }
};

StatusOr<OpenedImage> OpenImage(const std::string& path, std::string what, const DecodeLimits& limits) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return IoError(what, ": no such file");
  // Colour and alpha exactly as stored: OIIO would otherwise premultiply PNG and TIFF colour by alpha.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  OpenedImage image;
  image.in = OIIO::ImageInput::open(path, &config);
  if (!image.in) {
    const std::string error = OIIO::geterror();
    return IoError(what, ": cannot read image: ", error.empty() ? "unknown error" : error);
  }
  const OIIO::ImageSpec& spec = image.in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1) {
    return InvalidArgument(what, ": image has size ", spec.width, "x", spec.height, "x", spec.depth, " with ",
                           spec.nchannels, " channels");
  }
  image.width = static_cast<uint32_t>(spec.width);
  image.height = static_cast<uint32_t>(spec.height);
  if (uint64_t{image.width} * image.height > limits.max_image_pixels) {
    return LimitExceeded(what, ": image of ", image.width, "x", image.height, " pixels exceeds the limit of ",
                         limits.max_image_pixels);
  }
  image.what = std::move(what);
  return image;
}

uint8_t FloatToByte(float f) {
  if (!(f > 0)) return 0;  // NaN too
  if (!(f < 1)) return 255;
  return static_cast<uint8_t>(std::lround(f * 255.0));
}

// Grey, grey + alpha, RGB, RGBA (alpha where the file says it is), to 8-bit RGBA; float samples clamped.
StatusOr<RgbaImage> ReadColour(OpenedImage& image) {
  const OIIO::ImageSpec& spec = image.spec();
  const int n = spec.nchannels;
  const bool grey = n < 3;
  const int alpha =
      spec.alpha_channel >= 0 && spec.alpha_channel < n ? spec.alpha_channel : (n == 2 ? 1 : -1);
  const int colour_channels = grey ? 1 : 3;
  const bool has_alpha = alpha >= colour_channels;
  const int end = has_alpha ? alpha + 1 : colour_channels;
  bool is_float = false;
  for (int c = 0; c < end; ++c) is_float = is_float || IsFloatType(spec.channelformat(c));

  const size_t count = size_t{image.width} * image.height;
  const size_t stride = static_cast<size_t>(end);
  std::vector<uint8_t> bytes;
  if (is_float) {
    std::vector<float> data(count * stride);
    if (!image.in->read_image(0, 0, 0, end, OIIO::TypeFloat, data.data())) return image.ReadError();
    bytes.resize(data.size());
    std::transform(data.begin(), data.end(), bytes.begin(), FloatToByte);
  } else {
    bytes.resize(count * stride);
    if (!image.in->read_image(0, 0, 0, end, OIIO::TypeUInt8, bytes.data())) return image.ReadError();
  }
  RgbaImage out(image.width, image.height);
  for (size_t i = 0; i < count; ++i) {
    const uint8_t* p = &bytes[i * stride];
    uint8_t* q = &out.rgba[i * 4];
    q[0] = p[0];
    q[1] = grey ? p[0] : p[1];
    q[2] = grey ? p[0] : p[2];
    q[3] = has_alpha ? p[alpha] : uint8_t{255};
  }
  return out;
}

// The channel named Z or depth (any case), else the first.
int DepthChannel(const OIIO::ImageSpec& spec) {
  if (spec.z_channel >= 0 && spec.z_channel < spec.nchannels) return spec.z_channel;
  for (int c = 0; c < spec.nchannels && c < static_cast<int>(spec.channelnames.size()); ++c) {
    const std::string name = Lower(spec.channelnames[static_cast<size_t>(c)]);
    if (name == "z" || name == "depth") return c;
  }
  return 0;
}

StatusOr<std::vector<float>> ReadDepth(OpenedImage& image, const Camera& camera) {
  const OIIO::ImageSpec& spec = image.spec();
  const int channel = DepthChannel(spec);
  const OIIO::TypeDesc type = spec.channelformat(channel);
  const size_t count = size_t{image.width} * image.height;
  std::vector<float> depths(count);
  if (IsFloatType(type)) {
    if (!image.in->read_image(0, 0, channel, channel + 1, OIIO::TypeFloat, depths.data()))
      return image.ReadError();
    for (float& d : depths) {
      if (!IsSurfaceDepth(camera, d)) d = kNoSurface;
    }
    return depths;
  }
  const double near = camera.near_plane, range = static_cast<double>(camera.far_plane) - near;
  auto convert = [&](auto sample, double vmax) -> Status {
    std::vector<decltype(sample)> data(count);
    const OIIO::TypeDesc as = sizeof(sample) == 1 ? OIIO::TypeUInt8 : OIIO::TypeUInt16;
    if (!image.in->read_image(0, 0, channel, channel + 1, as, data.data())) return image.ReadError();
    for (size_t i = 0; i < count; ++i) {
      // Rounding to float is monotone and near, far are floats: the result stays inside [near, far].
      depths[i] = data[i] == 0 ? kNoSurface : static_cast<float>(near + range * (data[i] / vmax));
    }
    return Status::Ok();
  };
  if (type.basetype == OIIO::TypeDesc::UINT8) {
    OIC_RETURN_IF_ERROR(convert(uint8_t{}, 255.0));
  } else if (type.basetype == OIIO::TypeDesc::UINT16) {
    OIC_RETURN_IF_ERROR(convert(uint16_t{}, 65535.0));
  } else {
    return InvalidArgument(image.what, ": has ", type.c_str(), " samples; depth needs 8- or 16-bit unsigned ",
                           "integers or floats");
  }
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
  OIC_ASSIGN_OR_RETURN(std::vector<CameraJsonEntry> entries,
                       ParseCameraEntriesJson(text, rig_path, RigExtension()));
  if (entries.empty()) return InvalidArgument(rig_path, ": the rig has no cameras");
  if (entries.size() > limits.max_images) {
    return LimitExceeded(rig_path, ": ", entries.size(), " cameras exceed the limit of ", limits.max_images);
  }
  const fs::path folder = fs::path(rig_path).parent_path();
  DibrRig rig;
  uint64_t memory = 0;
  for (size_t i = 0; i < entries.size(); ++i) {
    Camera& camera = entries[i].camera;
    const std::string prefix = StrCat(rig_path, ": camera ", i, ": ");
    const std::string colour_path = ResolvePath(folder, entries[i].strings[0]);
    const std::string depth_path = ResolvePath(folder, entries[i].strings[1]);
    OIC_ASSIGN_OR_RETURN(OpenedImage colour,
                         OpenImage(colour_path, StrCat(prefix, "colour image '", colour_path, "'"), limits));
    OIC_ASSIGN_OR_RETURN(OpenedImage depth,
                         OpenImage(depth_path, StrCat(prefix, "depth image '", depth_path, "'"), limits));
    if ((camera.width != 0 && camera.width != colour.width) ||
        (camera.height != 0 && camera.height != colour.height)) {
      return InvalidArgument(colour.what, ": is ", colour.width, "x", colour.height, " but the camera says ",
                             camera.width ? StrCat(camera.width) : "?", "x",
                             camera.height ? StrCat(camera.height) : "?");
    }
    if (depth.width != colour.width || depth.height != colour.height) {
      return InvalidArgument(depth.what, ": is ", depth.width, "x", depth.height, " but the colour image is ",
                             colour.width, "x", colour.height);
    }
    camera.width = colour.width;
    camera.height = colour.height;
    const Status camera_status = CheckCamera(camera, limits);
    if (!camera_status.ok()) return CameraError(camera_status, prefix);
    memory += uint64_t{camera.width} * camera.height * kBytesPerPixel;
    if (memory > limits.max_memory_bytes) {
      return LimitExceeded(prefix, "the rig's images need more than the memory limit of ",
                           limits.max_memory_bytes, " bytes");
    }
    OIC_ASSIGN_OR_RETURN(RgbaImage colour_pixels, ReadColour(colour));
    OIC_ASSIGN_OR_RETURN(std::vector<float> depth_values, ReadDepth(depth, camera));
    rig.cameras.push_back(camera);
    rig.colours.push_back(std::move(colour_pixels));
    rig.depths.push_back(std::move(depth_values));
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
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  if (!out) return IoError("cannot write '", path, "': ", OIIO::geterror());
  const OIIO::ImageSpec spec(static_cast<int>(camera.width), static_cast<int>(camera.height), 1,
                             OIIO::TypeUInt16);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeUInt16, values.data()) || !out->close()) {
    return IoError("cannot write '", path, "': ", out->geterror());
  }
  return Status::Ok();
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

// OIIO and std::filesystem report errors by return value but may still throw (bad_alloc, their own
// exceptions).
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
