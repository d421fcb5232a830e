// AV1 still images through libaom: the encoder half of decoder/av1_decoder.h (oic's extension, colour_codec
// 3, docs/bitstream.md §5). The RGB to Y'CbCr step is ours: BT.709 matrix, full range, 4:2:0 with each chroma
// sample the mean of the 2x2 pixels it covers (centred, as decoder/ycbcr.h's triangle filter reads it back).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "decoder/status.h"

namespace oic {

// True when this build encodes AV1 (OIC_WITH_AV1).
bool Av1EncodingAvailable();
// The AV1 encoder library and its version, as "libaom v3.6.0"; empty without AV1.
std::string Av1EncoderVersion();

// The Y'CbCr 4:2:0 planes of `rgb` (width * height RGB triples), as EncodeAv1 codes them.
struct Ycbcr420 {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> y, cb, cr;  // y: width x height; cb, cr: (width + 1) / 2 x (height + 1) / 2
};
Ycbcr420 RgbToYcbcr420(uint32_t width, uint32_t height, std::span<const uint8_t> rgb);

// The quantizer (0..63, libaom's scale; 0 is lossless coding of the planes) for an oic --quality (1..100):
// round((100 - quality) * 63 / 100), as libavif maps its quality.
int Av1QuantizerForQuality(int quality);

// One still picture in the low-overhead OBU format: a reduced still-picture sequence header and one key
// frame, 8-bit 4:2:0 with BT.709 full-range colour signalled, libaom's all-intra mode at a fixed quantizer.
// speed is libaom's cpu-used (0 slowest and smallest .. 9). Deterministic for a given libaom build. width and
// height 1..65536; InvalidArgument for bad arguments, Unsupported without AV1, Internal when libaom fails.
StatusOr<std::vector<uint8_t>> EncodeAv1(uint32_t width, uint32_t height, std::span<const uint8_t> rgb,
                                         int quality, int speed);

}  // namespace oic
