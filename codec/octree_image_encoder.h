// OctreeImage -> bitstream: the mirror of decoder/octree_image_decoder.h.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/container.h"
#include "decoder/status.h"

namespace oic {

struct EncodeOptions {
  Profile profile = Profile::kAfx;
};

StatusOr<std::vector<uint8_t>> EncodeOctreeImage(const Bvo& bvo, const EncodeOptions& options);

// The BVO chunk's payload alone (fixed fields + node data in the given profile).
std::vector<uint8_t> EncodeBvoChunk(const Bvo& bvo, Profile profile);

}  // namespace oic
