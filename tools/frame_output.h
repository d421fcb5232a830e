// Rendered frames as files: 8-bit RGBA PNG, or float RGBA OpenEXR (with an optional Z channel) through
// OpenEXRCore, both encoded in memory so that WriteOutputAtomically (tools/tool_support.h) can write them;
// and the file names of a sequence of frames.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "decoder/status.h"
#include "renderer/frame_renderer.h"

namespace oic {

enum class FrameFormat { kPng, kJpeg, kExr };

// From the output name's extension, in any case: .png, .jpg or .jpeg, .exr; a name without an extension (and
// '-') is PNG. InvalidArgument naming the extension otherwise.
StatusOr<FrameFormat> FrameFormatFromName(const std::string& path);

// `count` names for frames 0 .. count - 1. A pattern with one printf-style %d or %0Nd (N 1..9) takes the
// frame number there; otherwise _0000, _0001, ... (at least 4 digits) go before the extension of the file
// name. InvalidArgument for any other '%' or more than one directive.
StatusOr<std::vector<std::string>> FrameFileNames(const std::string& pattern, size_t count);

// 8-bit RGBA with straight alpha (FrameToRgba8).
StatusOr<std::vector<uint8_t>> EncodeFramePng(const Frame& frame);

// 8-bit RGB baseline JPEG at `quality`: JPEG has no alpha, so the frame is composited over `background` (RGB
// in 0..1) first.
StatusOr<std::vector<uint8_t>> EncodeFrameJpeg(const Frame& frame, std::array<double, 3> background,
                                               int quality);

// 32-bit float R, G, B, A (+ Z, the depth along the viewing axis, +inf where no surface, when `depth`),
// colour premultiplied by alpha as OpenEXR expects, ZIP-compressed.
StatusOr<std::vector<uint8_t>> EncodeFrameExr(const Frame& frame, bool depth);

}  // namespace oic
