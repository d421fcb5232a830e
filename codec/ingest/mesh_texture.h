// What the two mesh readers share (codec/ingest/mesh_import.h, assimp's formats; codec/ingest/obj_reader.h,
// OBJ): texture images read into Mesh textures, and material and vertex colours in [0, 1] made bytes.
// Internal to codec/ingest.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>

#include "codec/ingest/image_reader.h"
#include "codec/ingest/mesh.h"
#include "decoder/status.h"

namespace oic {

// Textures larger than this are refused rather than allocated (16 k x 16 k).
inline constexpr uint64_t kMaxTexturePixels = uint64_t{1} << 28;

// A colour channel in [0, 1] (clamped) as a byte, rounded.
inline uint8_t UnitToByte(double f) { return static_cast<uint8_t>(std::clamp(f, 0.0, 1.0) * 255.0 + 0.5); }

Texture ToTexture(const SampleImage& image);

// The image file at path through codec/ingest/image_reader.h, at most kMaxTexturePixels; errors start with
// "texture <path>: ".
StatusOr<Texture> ReadTextureFile(const std::string& path);

}  // namespace oic
