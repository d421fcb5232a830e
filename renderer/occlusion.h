// The opaque modes' occlusion tests: whether pixels of the surface planes already show a nearer surface.
#pragma once

#include <cstddef>
#include <cstdint>

#include "renderer/frame_setup.h"
#include "renderer/lanes.h"

namespace oic::render_internal {

// Every pixel of [i0, i1] x [j0, j1] (inside the band) shows a core nearer than `limit`. (Forced inline, as
// are the other helpers of the band renderer's loops: out of line, a frame runs more instructions.)
[[gnu::always_inline]] inline bool AllNearer(const SurfacePlanes& surface, int i0, int i1, int j0, int j1,
                                             float limit) {
  const Mask lane = {0, 1, 2, 3};
  const size_t stride = surface.stride;
  const float* const z = surface.z;
  const int32_t* const core = surface.core;
  for (int i = i0; i <= i1; i += kLanes) {
    const Mask outside = (i + lane) > i1;  // the lanes past the box pass
    const size_t end = static_cast<size_t>(j1) * stride + i;
    for (size_t q = static_cast<size_t>(j0) * stride + i; q <= end; q += stride) {
      if (!AllLanes(outside | ((LoadLanes(z + q) < limit) & LoadLanes(core + q)))) return false;
    }
  }
  return true;
}

// Front to back, a node is hidden when every pixel its splats could reach (its projected box, widened as
// Splat widens) already shows a surface (a core) nearer than the node's nearest point by more than the depth
// tolerance: nothing below it can then pass the depth test, so the traversal skips it (the opaque modes'
// early-out). Half-extent limit: a visible node fails the test at its first uncovered pixels, a hidden one
// reads its box four pixels at a time; larger nodes are hardly ever hidden whole.
inline constexpr double kOcclusionTestPixels = 64;

// The node whose projected box is centred at (px, py) with half-extents (ex, ey) and whose nearest point lies
// at depth `nearest` is hidden (false when the box reaches outside the band). The box tested is every pixel
// the node's box overlaps: a descendant drawn under a pixel draws the pixel holding its centre, which lies in
// the box but may be the neighbour of the one a centre test would pick. The skip is then exact (the image is
// the same as without it), so it cannot depend on the bands.
[[gnu::always_inline]] inline bool NodeOccluded(const SurfacePlanes& surface, const BandEdges& band,
                                                double px, double py, double ex, double ey, double nearest,
                                                float eps) {
  if (!(px - ex >= band.x0 && px + ex < band.x1 && py - ey >= band.y0 && py + ey < band.y1)) return false;
  // (Inside the band the ends are >= 0, so truncation is the floor.)
  return AllNearer(surface, static_cast<int>(px - ex), static_cast<int>(px + ex), static_cast<int>(py - ey),
                   static_cast<int>(py + ey), static_cast<float>(nearest) - eps);
}

}  // namespace oic::render_internal
