#include "codec/encoders/av1_encoder.h"

#include <algorithm>
#include <cmath>

#if OIC_HAVE_AOM
#include <aom/aom_encoder.h>
#include <aom/aomcx.h>

#include <cstring>
#endif

namespace oic {

// 2^16 times BT.709's full-range forward matrix, rounded: the luma row sums to 2^16, the chroma rows to 0.
// Integers, so that the planes (and with them libaom's bytes) are the same on every machine.
constexpr int32_t kYr = 13933, kYg = 46871, kYb = 4732;
constexpr int32_t kCbR = -7509, kCbG = -25259, kCbB = 32768;
constexpr int32_t kCrR = 32768, kCrG = -29763, kCrB = -3005;

Ycbcr420 RgbToYcbcr420(uint32_t width, uint32_t height, std::span<const uint8_t> rgb) {
  Ycbcr420 out;
  out.width = width;
  out.height = height;
  const uint32_t cw = (width + 1) / 2, ch = (height + 1) / 2;
  out.y.resize(size_t{width} * height);
  std::vector<int64_t> cb(size_t{cw} * ch, 0), cr(cb.size(), 0), count(cb.size(), 0);
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      const size_t i = size_t{y} * width + x;
      const int32_t r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
      out.y[i] = static_cast<uint8_t>((kYr * r + kYg * g + kYb * b + 32768) >> 16);
      const size_t c = size_t{y / 2} * cw + x / 2;
      cb[c] += kCbR * r + kCbG * g + kCbB * b;
      cr[c] += kCrR * r + kCrG * g + kCrB * b;
      ++count[c];
    }
  }
  // 128 + the mean, rounded half up: with 128 folded in the sum is positive, so integer division floors it.
  auto chroma = [](int64_t sum, int64_t n) {
    const int64_t unit = n * 65536;
    return static_cast<uint8_t>(std::min<int64_t>(255, (sum + 128 * unit + unit / 2) / unit));
  };
  out.cb.resize(cb.size());
  out.cr.resize(cr.size());
  for (size_t c = 0; c < cb.size(); ++c) {
    out.cb[c] = chroma(cb[c], count[c]);
    out.cr[c] = chroma(cr[c], count[c]);
  }
  return out;
}

int Av1QuantizerForQuality(int quality) {
  return static_cast<int>(std::lround((100 - std::clamp(quality, 1, 100)) * 63.0 / 100.0));
}

#if OIC_HAVE_AOM

bool Av1EncodingAvailable() { return true; }

std::string Av1EncoderVersion() { return std::string("libaom ") + aom_codec_version_str(); }

namespace {

class Encoder {
 public:
  ~Encoder() {
    if (open_) aom_codec_destroy(&context_);
  }
  aom_codec_err_t Open(const aom_codec_enc_cfg_t& config) {
    const aom_codec_err_t e = aom_codec_enc_init(&context_, aom_codec_av1_cx(), &config, 0);
    open_ = e == AOM_CODEC_OK;
    return e;
  }
  aom_codec_ctx_t* get() { return &context_; }

 private:
  aom_codec_ctx_t context_{};
  bool open_ = false;
};

Status AomFailure(aom_codec_ctx_t* context, const char* what) {
  const char* detail = aom_codec_error_detail(context);
  return Internal("AV1: libaom ", what, ": ", aom_codec_error(context), detail ? " (" : "",
                  detail ? detail : "", detail ? ")" : "");
}

}  // namespace

StatusOr<std::vector<uint8_t>> EncodeAv1(uint32_t width, uint32_t height, std::span<const uint8_t> rgb,
                                         int quality, int speed) {
  if (width == 0 || height == 0 || width > 65536 || height > 65536) {
    return InvalidArgument("AV1: image size ", width, "x", height, " (each side 1..65536)");
  }
  if (rgb.size() != size_t{3} * width * height) {
    return InvalidArgument("AV1: ", rgb.size(), " bytes for a ", width, "x", height, " RGB image");
  }
  if (quality < 1 || quality > 100) return InvalidArgument("AV1: quality ", quality, " (1..100)");
  if (speed < 0 || speed > 9) return InvalidArgument("AV1: speed ", speed, " (0..9)");
  const Ycbcr420 planes = RgbToYcbcr420(width, height, rgb);
  const unsigned quantizer = static_cast<unsigned>(Av1QuantizerForQuality(quality));

  aom_codec_enc_cfg_t config;
  if (aom_codec_enc_config_default(aom_codec_av1_cx(), &config, AOM_USAGE_ALL_INTRA) != AOM_CODEC_OK) {
    return Internal("AV1: libaom has no all-intra configuration");
  }
  config.g_w = width;
  config.g_h = height;
  config.g_bit_depth = AOM_BITS_8;
  config.g_input_bit_depth = 8;
  config.g_profile = 0;  // main: 8-bit 4:2:0
  config.g_threads = 1;  // the same bytes on every machine
  config.g_limit = 1;    // one frame: a still picture with the reduced sequence header
  config.g_lag_in_frames = 0;
  config.kf_max_dist = 0;
  config.full_still_picture_hdr = 0;
  config.rc_end_usage = AOM_Q;
  config.rc_min_quantizer = quantizer;
  config.rc_max_quantizer = quantizer;
  Encoder encoder;
  if (encoder.Open(config) != AOM_CODEC_OK) return AomFailure(encoder.get(), "cannot start");
  aom_codec_ctx_t* c = encoder.get();
  const bool controls_ok =
      aom_codec_control(c, AOME_SET_CPUUSED, speed) == AOM_CODEC_OK &&
      aom_codec_control(c, AOME_SET_CQ_LEVEL, quantizer) == AOM_CODEC_OK &&
      aom_codec_control(c, AV1E_SET_COLOR_PRIMARIES, AOM_CICP_CP_BT_709) == AOM_CODEC_OK &&
      aom_codec_control(c, AV1E_SET_TRANSFER_CHARACTERISTICS, AOM_CICP_TC_SRGB) == AOM_CODEC_OK &&
      aom_codec_control(c, AV1E_SET_MATRIX_COEFFICIENTS, AOM_CICP_MC_BT_709) == AOM_CODEC_OK &&
      aom_codec_control(c, AV1E_SET_COLOR_RANGE, AOM_CR_FULL_RANGE) == AOM_CODEC_OK &&
      aom_codec_control(c, AV1E_SET_CHROMA_SAMPLE_POSITION, AOM_CSP_UNKNOWN) == AOM_CODEC_OK &&
      aom_codec_control(c, AV1E_SET_ROW_MT, 0u) == AOM_CODEC_OK;
  if (!controls_ok) return AomFailure(c, "refused a setting");

  aom_image_t image;
  std::memset(&image, 0, sizeof image);
  if (aom_img_wrap(&image, AOM_IMG_FMT_I420, width, height, 1, const_cast<uint8_t*>(planes.y.data())) ==
      nullptr) {
    return Internal("AV1: libaom cannot wrap a ", width, "x", height, " picture");
  }
  // aom_img_wrap lays the chroma planes out after luma; point them at ours instead.
  image.planes[AOM_PLANE_Y] = const_cast<uint8_t*>(planes.y.data());
  image.planes[AOM_PLANE_U] = const_cast<uint8_t*>(planes.cb.data());
  image.planes[AOM_PLANE_V] = const_cast<uint8_t*>(planes.cr.data());
  image.stride[AOM_PLANE_Y] = static_cast<int>(width);
  image.stride[AOM_PLANE_U] = image.stride[AOM_PLANE_V] = static_cast<int>((width + 1) / 2);
  image.range = AOM_CR_FULL_RANGE;
  image.mc = AOM_CICP_MC_BT_709;
  image.cp = AOM_CICP_CP_BT_709;
  image.tc = AOM_CICP_TC_SRGB;
  image.csp = AOM_CSP_UNKNOWN;

  std::vector<uint8_t> out;
  auto drain = [&] {
    aom_codec_iter_t iter = nullptr;
    while (const aom_codec_cx_pkt_t* packet = aom_codec_get_cx_data(c, &iter)) {
      if (packet->kind != AOM_CODEC_CX_FRAME_PKT) continue;
      const auto* bytes = static_cast<const uint8_t*>(packet->data.frame.buf);
      out.insert(out.end(), bytes, bytes + packet->data.frame.sz);
    }
  };
  if (aom_codec_encode(c, &image, 0, 1, 0) != AOM_CODEC_OK) return AomFailure(c, "failed");
  drain();
  if (aom_codec_encode(c, nullptr, 0, 0, 0) != AOM_CODEC_OK) return AomFailure(c, "failed to flush");
  drain();
  if (out.empty()) return Internal("AV1: libaom wrote no frame");
  return out;
}

#else

bool Av1EncodingAvailable() { return false; }

std::string Av1EncoderVersion() { return ""; }

StatusOr<std::vector<uint8_t>> EncodeAv1(uint32_t, uint32_t, std::span<const uint8_t>, int, int) {
  return Unsupported("AV1: this build of oic has no AV1 encoder (configured with OIC_WITH_AV1=OFF)");
}

#endif

}  // namespace oic
