// One band of rows of a frame drawn: its own traversal of the octree, clipped to the band (FrameRenderer
// splits a frame into bands, one task each).
#pragma once

#include "renderer/frame_renderer.h"
#include "renderer/frame_setup.h"

namespace oic::render_internal {

// What a band's traversal counted and the pixels it wrote.
struct DrawnBand {
  RenderStats stats;
  WrittenBox written;
};

// Draws the band into `surface` (opaque modes) or `layers` (transparent), in the frame's modes.
using DrawBandFunction = DrawnBand (*)(const FrameSetup&, const Band&, const SurfacePlanes&, LayerPixel*);
DrawBandFunction DrawBandIn(const RenderMode& mode);

}  // namespace oic::render_internal
