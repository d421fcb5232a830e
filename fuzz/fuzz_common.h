// What every oic fuzz target shares: the decode limits an embedder of small objects would set, an invariant
// check that names what failed before it traps, and the checks a decoded OctreeImage must pass.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/limits.h"
#include "decoder/octree_image.h"
#include "decoder/octree_image_decoder.h"

// A broken invariant is a crash for libFuzzer: print which one, then trap (an artifact is written).
#define OIC_FUZZ_CHECK(condition)                                                                 \
  do {                                                                                            \
    if (!(condition)) {                                                                           \
      std::fprintf(stderr, "%s:%d: fuzz invariant failed: %s\n", __FILE__, __LINE__, #condition); \
      __builtin_trap();                                                                           \
    }                                                                                             \
  } while (0)

namespace oic::fuzz {

// The profiles a target that re-encodes a decoded octree converts it to, besides its own: every other one,
// except cm for an octree of another profile. Coding in cm costs each execution the set-up of the cm model,
// so that direction (any octree in cm) has a target of its own, cm_roundtrip_fuzzer; a cm octree goes to both
// others.
inline std::vector<Profile> ConversionProfiles(Profile from) {
  std::vector<Profile> to;
  for (const Profile p : {Profile::kRaw, Profile::kAfx, Profile::kCm}) {
    if (p != from && p != Profile::kCm) to.push_back(p);
  }
  return to;
}

// Tight limits, well below the defaults: what a decoder embedded in a viewer of small objects would accept.
// They keep every execution small (no false timeouts or OOMs) and put the limit checks themselves within
// the fuzzers' reach. max_memory_bytes is far below libFuzzer's -malloc_limit_mb (scripts/fuzz), so a
// decoder allocation that escapes it is caught as an out-of-memory crash.
inline DecodeLimits Limits() {
  DecodeLimits limits;
  limits.max_nodes = uint64_t{1} << 18;
  limits.max_voxels = uint64_t{1} << 20;
  limits.max_images = 16;
  limits.max_image_pixels = uint64_t{1} << 16;  // 256 x 256
  limits.max_memory_bytes = uint64_t{48} << 20;
  limits.max_depth = 12;  // R <= 4096
  return limits;
}

// The octree is what its node bytes say, and within the limits it was decoded with.
inline void CheckBvo(const Bvo& bvo, const DecodeLimits& limits) {
  OIC_FUZZ_CHECK(bvo.depth() == DepthForResolution(bvo.resolution()));
  OIC_FUZZ_CHECK(bvo.depth() <= limits.max_depth);
  OIC_FUZZ_CHECK(bvo.node_count() <= limits.max_nodes);
  OIC_FUZZ_CHECK(bvo.voxel_count() <= limits.max_voxels);
  OIC_FUZZ_CHECK(bvo.node_count() + 16 * bvo.voxel_count() <= limits.max_memory_bytes);
  auto counts = ValidateNodeBytes(bvo.resolution(), bvo.nodes());
  OIC_FUZZ_CHECK(counts.ok());
  OIC_FUZZ_CHECK(counts->back() == bvo.voxel_count() || (bvo.depth() == 0 && bvo.node_count() == 0));
  // Node bytes are canonical: the voxels they mark rebuild exactly the same bytes.
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  OIC_FUZZ_CHECK(voxels.size() == bvo.voxel_count());
  for (const Voxel& v : voxels) {
    OIC_FUZZ_CHECK(v.x < bvo.resolution() && v.y < bvo.resolution() && v.z < bvo.resolution());
  }
  auto rebuilt = Bvo::FromVoxels(bvo.resolution(), voxels);
  OIC_FUZZ_CHECK(rebuilt.ok());
  OIC_FUZZ_CHECK(std::ranges::equal(rebuilt->nodes(), bvo.nodes()));
  OIC_FUZZ_CHECK(rebuilt->voxel_count() == bvo.voxel_count());
  // Every level-of-detail cut (oicdec --level, the renderer) is itself a valid octree of the level's nodes.
  for (int level = 0; level <= bvo.depth(); ++level) {
    const Bvo cut = bvo.CutToLevel(level);
    OIC_FUZZ_CHECK(cut.depth() == level && cut.depth() == DepthForResolution(cut.resolution()));
    OIC_FUZZ_CHECK(cut.voxel_count() == (bvo.empty() ? 0 : bvo.LevelNodeCount(level)));
    auto cut_counts = ValidateNodeBytes(cut.resolution(), cut.nodes());
    OIC_FUZZ_CHECK(cut_counts.ok());
    OIC_FUZZ_CHECK(cut_counts->back() == cut.voxel_count() || (level == 0 && cut.node_count() == 0));
  }
}

// One reference image is exactly its camera's size; without alpha every pixel is opaque.
inline void CheckImage(const ReferenceImage& image, const Camera& camera, const DecodeLimits& limits) {
  OIC_FUZZ_CHECK(image.pixels.width == camera.width && image.pixels.height == camera.height);
  OIC_FUZZ_CHECK(image.pixels.rgba.size() == image.pixels.pixel_count() * 4);
  OIC_FUZZ_CHECK(image.pixels.pixel_count() >= 1 && image.pixels.pixel_count() <= limits.max_image_pixels);
  OIC_FUZZ_CHECK(image.codec == ImageCodec::kPng || image.codec == ImageCodec::kJpeg ||
                 image.codec == ImageCodec::kAv1);
  if (!image.has_alpha) OIC_FUZZ_CHECK(!image.pixels.HasTransparency());
}

// Everything a successful DecodeOctreeImage promises.
inline void CheckOctreeImage(const OctreeImage& image, const DecodeLimits& limits) {
  OIC_FUZZ_CHECK(image.profile == Profile::kRaw || image.profile == Profile::kAfx ||
                 image.profile == Profile::kCm);
  CheckBvo(image.bvo, limits);
  OIC_FUZZ_CHECK(image.cameras.size() <= limits.max_images);
  OIC_FUZZ_CHECK(image.images.size() == image.cameras.size());
  for (size_t i = 0; i < image.cameras.size(); ++i) {
    OIC_FUZZ_CHECK(CheckCamera(image.cameras[i], limits).ok());
    CheckImage(image.images[i], image.cameras[i], limits);
  }
  if (!image.voxel_image_index.empty()) {
    OIC_FUZZ_CHECK(image.voxel_image_index.size() == image.bvo.voxel_count());
    for (uint8_t index : image.voxel_image_index) OIC_FUZZ_CHECK(index < image.cameras.size());
  }
  OIC_FUZZ_CHECK(CheckDecodedMemory(image.bvo.node_count(), image.bvo.voxel_count(), image.cameras,
                                    !image.voxel_image_index.empty(), limits)
                     .ok());
}

}  // namespace oic::fuzz
