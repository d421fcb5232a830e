#include "tools/frame_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>

#include "codec/encoders/image_encoder.h"
#include "codec/ingest/openexr.h"
#include "tools/tool_support.h"

namespace oic {
namespace {

// Everything OpenEXRCore's callbacks touch: the file as it is written, at the offsets the library asks for.
// The context's user data points at its ExrMessage.
struct ExrWriteState : ExrMessage {
  explicit ExrWriteState(std::vector<uint8_t>* b) : bytes(b) {}
  std::vector<uint8_t>* bytes;
  bool out_of_memory = false;
};

int64_t ExrWrite(exr_const_context_t, void* user, const void* buffer, uint64_t size, uint64_t offset,
                 exr_stream_error_func_ptr_t) {
  auto* state = static_cast<ExrWriteState*>(static_cast<ExrMessage*>(user));
  std::vector<uint8_t>& bytes = *state->bytes;
  try {
    if (bytes.size() < offset + size) bytes.resize(offset + size);
  } catch (const std::bad_alloc&) {
    state->out_of_memory = true;
    return -1;
  }
  std::memcpy(bytes.data() + offset, buffer, size);
  return static_cast<int64_t>(size);
}

// The EXR's channels, in the order of the interleaved floats.
constexpr const char* kFrameChannels[] = {"R", "G", "B", "A", "Z"};

int FrameChannel(const char* name) {
  for (int k = 0; k < 5; ++k) {
    if (std::strcmp(name, kFrameChannels[k]) == 0) return k;
  }
  return -1;
}

// The scanline chunk starting at row y, from the interleaved floats (`channels` a pixel).
exr_result_t WriteExrChunk(exr_context_t context, int y, const std::vector<float>& data, uint32_t width,
                           int channels) {
  exr_chunk_info_t chunk;
  exr_result_t result = exr_write_scanline_chunk_info(context, 0, y, &chunk);
  if (result != EXR_ERR_SUCCESS) return result;
  exr_encode_pipeline_t encode = {};
  result = exr_encoding_initialize(context, 0, &chunk, &encode);
  if (result != EXR_ERR_SUCCESS) return result;
  for (int16_t c = 0; c < encode.channel_count; ++c) {
    exr_coding_channel_info_t& channel = encode.channels[c];
    const int k = FrameChannel(channel.channel_name);
    if (k < 0 || k >= channels) {
      exr_encoding_destroy(context, &encode);
      return EXR_ERR_INVALID_ARGUMENT;
    }
    channel.encode_from_ptr =
        reinterpret_cast<const uint8_t*>(&data[(static_cast<size_t>(chunk.start_y) * width) * channels + k]);
    channel.user_pixel_stride = channels * static_cast<int32_t>(sizeof(float));
    channel.user_line_stride = static_cast<int32_t>(width) * channel.user_pixel_stride;
    channel.user_bytes_per_element = sizeof(float);
    channel.user_data_type = EXR_PIXEL_FLOAT;
  }
  result = exr_encoding_choose_default_routines(context, 0, &encode);
  if (result == EXR_ERR_SUCCESS) result = exr_encoding_run(context, 0, &encode);
  exr_encoding_destroy(context, &encode);
  return result;
}

}  // namespace

StatusOr<FrameFormat> FrameFormatFromName(const std::string& path) {
  OIC_RETURN_IF_ERROR(
      CheckOutputName("--render", path, {".png", ".jpg", ".jpeg", ".exr"}, "frames are PNG, JPEG or EXR"));
  const std::string ext = LowerExtension(path);
  return ext == ".exr"                     ? FrameFormat::kExr
         : ext == ".jpg" || ext == ".jpeg" ? FrameFormat::kJpeg
                                           : FrameFormat::kPng;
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
      return InvalidArgument("output name '", pattern,
                             "': frame numbers go where one %d or %0Nd (N 1 to 9) is");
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
    if (number.size() < static_cast<size_t>(width))
      number.insert(0, static_cast<size_t>(width) - number.size(), '0');
    names.push_back(prefix + number + suffix);
  }
  return names;
}

StatusOr<std::vector<uint8_t>> EncodeFramePng(const Frame& frame) {
  const RgbaImage image = FrameToRgba8(frame);
  return EncodePng(image.width, image.height, 4, image.rgba);
}

StatusOr<std::vector<uint8_t>> EncodeFrameJpeg(const Frame& frame, std::array<double, 3> background,
                                               int quality) {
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
  std::vector<uint8_t> bytes;
  ExrWriteState state(&bytes);
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = KeepExrMessage;
  init.user_data = static_cast<ExrMessage*>(&state);
  init.write_fn = ExrWrite;  // to memory: the name below only appears in messages
  ExrContext writer;
  int part = 0;
  exr_result_t result = exr_start_write(writer.out(), "frame.exr", EXR_WRITE_FILE_DIRECTLY, &init);
  if (result == EXR_ERR_SUCCESS) result = exr_add_part(writer.get(), nullptr, EXR_STORAGE_SCANLINE, &part);
  if (result == EXR_ERR_SUCCESS) {
    result = exr_initialize_required_attr_simple(writer.get(), part, static_cast<int32_t>(frame.width),
                                                 static_cast<int32_t>(frame.height), EXR_COMPRESSION_ZIP);
  }
  for (int k = 0; k < channels && result == EXR_ERR_SUCCESS; ++k) {
    // Colour and alpha are perceptually logarithmic to lossy compressors, depth linear; ZIP ignores it.
    result = exr_add_channel(writer.get(), part, kFrameChannels[k], EXR_PIXEL_FLOAT,
                             k < 4 ? EXR_PERCEPTUALLY_LOGARITHMIC : EXR_PERCEPTUALLY_LINEAR, 1, 1);
  }
  if (result == EXR_ERR_SUCCESS) result = exr_write_header(writer.get());
  int32_t lines = 0;
  if (result == EXR_ERR_SUCCESS) result = exr_get_scanlines_per_chunk(writer.get(), part, &lines);
  for (int64_t y = 0; y < frame.height && result == EXR_ERR_SUCCESS; y += lines) {
    result = WriteExrChunk(writer.get(), static_cast<int>(y), data, frame.width, channels);
  }
  if (result == EXR_ERR_SUCCESS) result = writer.Finish();
  if (state.out_of_memory) return LimitExceeded("out of memory encoding OpenEXR");
  if (result != EXR_ERR_SUCCESS) {
    return IoError("cannot encode OpenEXR: ", ExrReason(state, result));
  }
  return bytes;
}

}  // namespace oic
