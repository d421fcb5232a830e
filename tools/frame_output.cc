#include "tools/frame_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "codec/encoders/image_encoder.h"
#include "tools/tool_support.h"
#include "codec/ingest/oiio.h"

namespace oic {

StatusOr<FrameFormat> FrameFormatFromName(const std::string& path) {
  OIC_RETURN_IF_ERROR(CheckOutputName("--render", path, {".png", ".jpg", ".jpeg", ".exr"}, "frames are PNG, JPEG or EXR"));
  const std::string ext = LowerExtension(path);
  return ext == ".exr" ? FrameFormat::kExr : ext == ".jpg" || ext == ".jpeg" ? FrameFormat::kJpeg : FrameFormat::kPng;
}

StatusOr<std::vector<std::string>> FrameFileNames(const std::string& pattern, size_t count) {
  // The one directive, if any: [begin, end) of the text and its zero-padded width.
  size_t begin = std::string::npos, end = 0;
  int width = 0;
  for (size_t i = pattern.find('%'); i != std::string::npos; i = pattern.find('%', end)) {
    size_t j = i + 1;
    int w = 0;
    if (j < pattern.size() && pattern[j] == '0') {
      ++j;
      if (j < pattern.size() && pattern[j] >= '1' && pattern[j] <= '9') w = pattern[j++] - '0';
    }
    const bool directive = j < pattern.size() && pattern[j] == 'd' && (pattern[i + 1] == 'd' || w > 0);
    if (!directive || begin != std::string::npos) {
      return InvalidArgument("output name '", pattern, "': frame numbers go where one %d or %0Nd (N 1 to 9) is");
    }
    begin = i;
    end = j + 1;
    width = w;
  }
  std::string prefix, suffix;
  if (begin != std::string::npos) {
    prefix = pattern.substr(0, begin);
    suffix = pattern.substr(end);
  } else {
    const std::filesystem::path path(pattern);
    const std::string ext = path.filename().extension().string();
    prefix = pattern.substr(0, pattern.size() - ext.size()) + "_";
    suffix = ext;
    width = 4;
  }
  std::vector<std::string> names;
  names.reserve(count);
  for (size_t k = 0; k < count; ++k) {
    std::string number = std::to_string(k);
    if (number.size() < static_cast<size_t>(width)) number.insert(0, static_cast<size_t>(width) - number.size(), '0');
    names.push_back(prefix + number + suffix);
  }
  return names;
}

StatusOr<std::vector<uint8_t>> EncodeFramePng(const Frame& frame) {
  const RgbaImage image = FrameToRgba8(frame);
  return EncodePng(image.width, image.height, 4, image.rgba);
}

StatusOr<std::vector<uint8_t>> EncodeFrameJpeg(const Frame& frame, std::array<double, 3> background, int quality) {
  const size_t pixels = size_t{frame.width} * frame.height;
  std::vector<uint8_t> rgb(3 * pixels);
  for (size_t p = 0; p < pixels; ++p) {
    const float* in = &frame.rgba[4 * p];
    const double alpha = std::clamp(in[3], 0.0f, 1.0f);
    for (int k = 0; k < 3; ++k) {
      const double c = std::clamp(static_cast<double>(in[k]), 0.0, 1.0) * alpha + background[k] * (1 - alpha);
      rgb[3 * p + k] = static_cast<uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
    }
  }
  return EncodeJpeg(frame.width, frame.height, 3, rgb, quality);
}

StatusOr<std::vector<uint8_t>> EncodeFrameExr(const Frame& frame, bool depth) {
  const int channels = depth ? 5 : 4;
  const size_t pixels = size_t{frame.width} * frame.height;
  std::vector<float> data(pixels * static_cast<size_t>(channels));
  for (size_t p = 0; p < pixels; ++p) {
    const float* in = &frame.rgba[4 * p];
    float* out = &data[p * static_cast<size_t>(channels)];
    const float alpha = in[3];
    for (int k = 0; k < 3; ++k) out[k] = in[k] * alpha;
    out[3] = alpha;
    if (depth) out[4] = frame.depth[p];
  }
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  // The name only tells OIIO the format; everything goes to the proxy.
  const std::string name = "frame.exr";
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(name, &proxy);
  if (!out || !out->supports("ioproxy")) return IoError("OpenImageIO cannot write OpenEXR to memory: ", OIIO::geterror());
  OIIO::ImageSpec spec(static_cast<int>(frame.width), static_cast<int>(frame.height), channels, OIIO::TypeFloat);
  spec.channelnames = {"R", "G", "B", "A"};
  if (depth) spec.channelnames.push_back("Z");
  spec.alpha_channel = 3;
  spec.z_channel = depth ? 4 : -1;
  spec.attribute("compression", "zip");
  if (!out->open(name, spec) || !out->write_image(OIIO::TypeFloat, data.data()) || !out->close()) {
    return IoError("cannot encode OpenEXR: ", out->geterror());
  }
  return std::vector<uint8_t>(bytes.begin(), bytes.end());
}

}  // namespace oic
