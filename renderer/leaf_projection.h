// The voxels of a node one level above them, projected four at a time (BandRenderer's DrawLeaves): the
// per-voxel arithmetic is a good part of a frame.
#pragma once

#include <cstdint>

#include "decoder/vec3.h"
#include "renderer/frame_setup.h"
#include "renderer/lanes.h"

namespace oic::render_internal {

// A node one level above the voxels, lying wholly beyond the near plane: its centre in camera coordinates in
// float, from which its voxels are projected (ProjectLeaves). Unless its voxels may be widened, they share
// one footprint shape, the one at its centre's depth (under 2 pixels, the few thousandths it differs from
// theirs do not show).
struct LeafParent {
  float x, y, z;
  bool shared_shape;
  Footprint shape;
  [[gnu::always_inline]] LeafParent(const FrameSetup& s, const Vec3& camera, bool widening)
      : x(static_cast<float>(camera[0])),
        y(static_cast<float>(camera[1])),
        z(static_cast<float>(camera[2])),
        shared_shape(!widening || s.orthographic) {
    if (s.orthographic) {
      shape = s.leaf_shape_orthographic;
    } else if (shared_shape) {
      const float inv = 1.0f / z;
      shape = FootprintShape(s.leaf_half_x * inv, s.leaf_half_y * inv, s.leaf_side * inv);
    }
  }
};

// A LeafParent's eight voxels, projected (ProjectLeaves), by child.
struct LeafProjections {
  float px[8], py[8], z[8];  // centre in pixels, depth
  float inv[8];              // 1 / depth (perspective), 1 (orthographic)
  int32_t in_depth[8];       // non-zero: between the near and far planes
  // The pixels a shared footprint shape covers (unclipped, for the nodes whose splats land inside the band).
  int32_t i0[8], i1[8], j0[8], j1[8];
};

// The voxels' centres, in pixels, and depths, in float and four at a time: pixel coordinates need no more.
// All eight children are projected, occupied or not, which costs less than projecting the occupied ones
// (about four) one by one, and spares each voxel its wait for a division. Every band projects a voxel this
// way, whether its footprint needs clipping or not, so the image does not depend on the bands. kRanges: also
// the pixels of the parent's shared footprint shape. (Forced inline: out of line, a frame runs more
// instructions.)
template <bool kRanges>
[[gnu::always_inline]] inline void ProjectLeaves(const FrameSetup& s, const LeafParent& parent,
                                                 LeafProjections& out) {
  const auto& offsets = s.leaf_offsets;
  for (int c = 0; c < 8; c += kLanes) {
    const Lanes x = parent.x + LoadLanes(&offsets[0][c]), y = parent.y + LoadLanes(&offsets[1][c]);
    const Lanes z = parent.z + LoadLanes(&offsets[2][c]);
    Lanes inv;
    Mask in_depth;
    if (s.orthographic) {
      inv = Lanes{} + 1.0f;
      in_depth = (z >= s.near_plane_f) & (z <= s.far_plane_f);
    } else {
      inv = 1.0f / z;
      in_depth = ~(z > s.far_plane_f);  // (the node lies beyond the near plane)
    }
    const Lanes px = s.half_width_f + x * (s.fx_f * inv), py = s.half_height_f - y * (s.fy_f * inv);
    StoreLanes(&out.px[c], px);
    StoreLanes(&out.py[c], py);
    StoreLanes(&out.z[c], z);
    StoreLanes(&out.inv[c], inv);
    StoreLanes(&out.in_depth[c], in_depth);
    if constexpr (kRanges) {
      // Pixel centres within the footprint: |i + 0.5 - px| <= ex. Inside the band the ends are positive, so
      // truncation is the floor, and ceil(a) = trunc(a) + (a > trunc(a)).
      const Footprint& f = parent.shape;
      const Lanes left = px - f.ex - 0.5f, top = py - f.ey - 0.5f;
      const Mask left_t = __builtin_convertvector(left, Mask), top_t = __builtin_convertvector(top, Mask);
      StoreLanes(&out.i0[c], left_t - (left > __builtin_convertvector(left_t, Lanes)));
      StoreLanes(&out.j0[c], top_t - (top > __builtin_convertvector(top_t, Lanes)));
      StoreLanes(&out.i1[c], __builtin_convertvector(px + f.ex - 0.5f, Mask));
      StoreLanes(&out.j1[c], __builtin_convertvector(py + f.ey - 0.5f, Mask));
    }
  }
}

}  // namespace oic::render_internal
