// A depth-shaded preview of an octree: orthographic, hierarchical front-to-back traversal with level-of-detail
// stop and z-buffered square splats, then Lambert shading from normals of the depth buffer. It is the first
// piece of the reference renderer (DESIGN.md §5); colour from reference images and the view-dependent, lit and
// semi-transparent modes build on its traversal.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/image.h"

namespace oic {

struct PreviewOptions {
  int width = 512, height = 512;
  std::array<double, 3> view_direction = {-0.55, -0.45, -0.70};  // from the eye into the scene
  std::array<double, 3> up = {0, 1, 0};
  std::array<uint8_t, 3> colour = {200, 205, 220};
  std::array<uint8_t, 4> background = {0, 0, 0, 0};
};

struct PreviewStats {
  uint64_t splats = 0;         // nodes drawn (leaves, or inner nodes under a pixel)
  uint64_t covered_pixels = 0;
};

RgbaImage RenderPreview(const Bvo& bvo, const PreviewOptions& options, PreviewStats* stats = nullptr);

}  // namespace oic
