// Reference-image encoding (PNG via libpng, JPEG via libjpeg-turbo's TurboJPEG API): the encoder half of
// decoder/image_decoder.h. Pixels are 8 bits per sample (EncodePng16: 16), rows top to bottom, width *
// channels samples each. Both encoders are deterministic: the same pixels give the same bytes on every run
// (with the same library builds). Bad arguments (zero size, wrong byte count, channels or quality out of
// range) are InvalidArgument.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/status.h"

namespace oic {

// channels: 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA. Lossless. zlib level 9 with libpng's adaptive per-row filter
// choice (a fixed heuristic, so deterministic), no interlacing, and no chunks beyond IHDR, IDAT and IEND (no
// time, gamma or text). width and height up to 2^31 - 1.
StatusOr<std::vector<uint8_t>> EncodePng(uint32_t width, uint32_t height, int channels,
                                         std::span<const uint8_t> pixels);
// The same with 16 bits per sample (host order in `samples`): DIBR depth images (docs/dibr-rig.md).
StatusOr<std::vector<uint8_t>> EncodePng16(uint32_t width, uint32_t height, int channels,
                                           std::span<const uint16_t> samples);

// Chroma resolution of an RGB JPEG: kAuto is 4:2:0 below quality 90 and 4:4:4 from 90 up.
enum class JpegChroma { kAuto, k420, k444 };
// Quantization tables: IJG's (Annex K, perceptual) or flat (one step for every coefficient: 16 for luma, 24
// for chroma at quality 50, both scaled by quality as IJG's are), which a PSNR of the samples rewards.
enum class JpegQuantization { kIjg, kFlat };

// channels: 1 grey or 3 RGB; quality 1..100 (the IJG scale). Baseline JPEG through libjpeg, accurate integer
// DCT, Huffman tables fitted to the image (optimized_tables; about a fifth smaller on reference views) or the
// standard ones (the bytes TurboJPEG's tjCompress2 writes). Chroma subsampling: 4:2:0 below quality 90, 4:4:4
// from 90 up (at high quality the halved chroma resolution, not quantization, becomes the largest error).
// width and height up to 65500.
StatusOr<std::vector<uint8_t>> EncodeJpeg(uint32_t width, uint32_t height, int channels,
                                          std::span<const uint8_t> pixels, int quality,
                                          bool optimized_tables = true, JpegChroma chroma = JpegChroma::kAuto,
                                          JpegQuantization quantization = JpegQuantization::kIjg);

// PSNR in dB between two equal-size 8-bit buffers, over every byte (all channels): 10 log10(255^2 / MSE).
// Infinity when the buffers are equal (also when both are empty), NaN when their sizes differ.
double Psnr(std::span<const uint8_t> a, std::span<const uint8_t> b);

}  // namespace oic
