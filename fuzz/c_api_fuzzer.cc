// libFuzzer target: the embedded decoder's C API (decoder/include/oic/oic.h) on any bytes, with the fuzzers'
// tight limits passed as an oic_limits. Checks, beyond "no sanitizer report": the C API agrees with the C++
// decoder (same status, same octree, same views); a refused stream leaves the output NULL and a one-line,
// NUL-terminated message; on a decoded object every query answers within its buffer (exact-size buffers, so
// AddressSanitizer sees a write past them), a buffer one entry short and an index past the end are refused;
// voxel colours and chosen images answer at the full depth and at level 0 (or refuse, without images).
// Run: scripts/fuzz c_api_fuzzer (seeds: whole files, as decode_fuzzer's).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz/fuzz_common.h"
#include "oic/oic.h"

namespace {

oic_limits CLimits() {
  const oic::DecodeLimits d = oic::fuzz::Limits();
  oic_limits limits;
  oic_default_limits(&limits);
  limits.max_nodes = d.max_nodes;
  limits.max_voxels = d.max_voxels;
  limits.max_images = d.max_images;
  limits.max_image_pixels = d.max_image_pixels;
  limits.max_memory_bytes = d.max_memory_bytes;
  limits.max_depth = static_cast<uint32_t>(d.max_depth);
  return limits;
}

// Voxel colours and chosen images at the full depth and the coarsest level: exact buffers, refused one short
// (or without images); a chosen image is -1 or an image, and with a TBVO the stream's index at full depth.
void CheckVoxelColours(const oic_object* object, const std::vector<uint64_t>& counts, uint32_t images,
                       const uint8_t* index) {
  const uint32_t depth = static_cast<uint32_t>(counts.size() - 1);
  for (const uint32_t level : {depth, 0u}) {
    const uint64_t n = counts[level];
    std::vector<uint8_t> rgba(4 * n);
    std::vector<int32_t> chosen(n);
    const oic_status colours = oic_voxel_colours_at_level(object, level, rgba.data(), rgba.size());
    const oic_status chose = oic_voxel_chosen_images_at_level(object, level, chosen.data(), chosen.size());
    if (images == 0) {
      OIC_FUZZ_CHECK(colours == OIC_ERROR_INVALID_ARGUMENT && chose == OIC_ERROR_INVALID_ARGUMENT);
      continue;
    }
    OIC_FUZZ_CHECK(colours == chose && (colours == OIC_OK || colours == OIC_ERROR_LIMIT_EXCEEDED));
    if (colours != OIC_OK) continue;
    for (uint64_t v = 0; v < n; ++v) {
      OIC_FUZZ_CHECK(chosen[v] >= -1 && chosen[v] < static_cast<int32_t>(images));
      if (index && level == depth) OIC_FUZZ_CHECK(chosen[v] == index[v]);
    }
    if (n > 0) {
      OIC_FUZZ_CHECK(oic_voxel_colours_at_level(object, level, rgba.data(), rgba.size() - 1) ==
                     OIC_ERROR_INVALID_ARGUMENT);
      OIC_FUZZ_CHECK(oic_voxel_chosen_images_at_level(object, level, chosen.data(), chosen.size() - 1) ==
                     OIC_ERROR_INVALID_ARGUMENT);
    }
  }
}

void CheckObject(const oic_object* object, const oic::OctreeImage& want) {
  const uint32_t depth = oic_depth(object);
  OIC_FUZZ_CHECK(oic_resolution(object) == want.bvo.resolution());
  OIC_FUZZ_CHECK(static_cast<int>(depth) == want.bvo.depth());
  OIC_FUZZ_CHECK(oic_node_count(object) == want.bvo.node_count());
  const uint64_t voxels = oic_voxel_count(object);
  OIC_FUZZ_CHECK(voxels == want.bvo.voxel_count());
  const uint8_t* nodes = oic_node_bytes(object);
  OIC_FUZZ_CHECK(want.bvo.node_count() == 0 ||
                 (nodes && std::memcmp(nodes, want.bvo.nodes().data(), want.bvo.node_count()) == 0));

  std::vector<uint64_t> counts(depth + 1);
  OIC_FUZZ_CHECK(oic_level_counts(object, counts.data(), counts.size()) == OIC_OK);
  OIC_FUZZ_CHECK(counts.back() == voxels);
  OIC_FUZZ_CHECK(oic_level_counts(object, counts.data(), counts.size() - 1) == OIC_ERROR_INVALID_ARGUMENT);
  for (uint32_t level = 0; level <= depth; ++level) {
    std::vector<uint32_t> xyz(3 * counts[level]);
    OIC_FUZZ_CHECK(oic_voxels_at_level(object, level, xyz.data(), xyz.size()) == OIC_OK);
    const uint32_t side = (want.bvo.resolution() + (1u << (depth - level)) - 1) >> (depth - level);
    for (uint32_t v : xyz) OIC_FUZZ_CHECK(v < side);
    if (!xyz.empty()) {
      OIC_FUZZ_CHECK(oic_voxels_at_level(object, level, xyz.data(), xyz.size() - 1) ==
                     OIC_ERROR_INVALID_ARGUMENT);
    }
  }
  OIC_FUZZ_CHECK(oic_voxels_at_level(object, depth + 1, nullptr, 0) == OIC_ERROR_INVALID_ARGUMENT);

  const uint32_t images = oic_image_count(object);
  OIC_FUZZ_CHECK(images == want.images.size() && oic_camera_count(object) == want.cameras.size());
  for (uint32_t i = 0; i < images; ++i) {
    oic_camera camera;
    OIC_FUZZ_CHECK(oic_camera_at(object, i, &camera) == OIC_OK);
    OIC_FUZZ_CHECK(camera.width == want.cameras[i].width && camera.height == want.cameras[i].height);
    uint32_t width = 0, height = 0;
    OIC_FUZZ_CHECK(oic_image_info(object, i, &width, &height, nullptr, nullptr) == OIC_OK);
    const uint8_t* rgba = oic_image_rgba(object, i);
    const auto& pixels = want.images[i].pixels.rgba;
    OIC_FUZZ_CHECK(rgba && size_t{width} * height * 4 == pixels.size());
    OIC_FUZZ_CHECK(std::memcmp(rgba, pixels.data(), pixels.size()) == 0);
  }
  oic_camera camera;
  OIC_FUZZ_CHECK(oic_camera_at(object, images, &camera) != OIC_OK);
  OIC_FUZZ_CHECK(oic_image_info(object, images, nullptr, nullptr, nullptr, nullptr) != OIC_OK);
  OIC_FUZZ_CHECK(oic_image_rgba(object, images) == nullptr);
  const uint8_t* index = oic_voxel_image_index(object);
  OIC_FUZZ_CHECK((index != nullptr) == (oic_has_voxel_image_index(object) != 0));
  if (index) {
    OIC_FUZZ_CHECK(std::memcmp(index, want.voxel_image_index.data(), voxels) == 0);
    for (uint64_t v = 0; v < voxels; ++v) OIC_FUZZ_CHECK(index[v] < images);
  }
  CheckVoxelColours(object, counts, images, index);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const oic_limits limits = CLimits();
  const auto want = oic::DecodeOctreeImage(std::span<const uint8_t>(data, size), oic::fuzz::Limits());
  oic_object* object = reinterpret_cast<oic_object*>(&object);  // must come back NULL on failure
  char error[256];
  std::memset(error, 'x', sizeof error);
  const oic_status status = oic_decode(data, size, &limits, &object, error, sizeof error);
  OIC_FUZZ_CHECK((status == OIC_OK) == want.ok());
  if (status != OIC_OK) {
    OIC_FUZZ_CHECK(object == nullptr);
    OIC_FUZZ_CHECK(std::memchr(error, '\0', sizeof error) != nullptr);
    OIC_FUZZ_CHECK(std::strchr(error, '\n') == nullptr);
    return 0;
  }
  CheckObject(object, *want);
  oic_object_destroy(object);
  return 0;
}
