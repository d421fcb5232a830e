// The layered rig of voxel views (docs/bitstream.md §5, "Voxel views"): orthographic cameras on the six faces
// of the cube whose near planes may lie inside the object, chosen until few voxels are left that no camera
// sees. An outside view of a thick or folded surface sees only its outer layer; a view whose near plane
// cuts through the object sees, in every column of voxels, the first voxel behind that plane, so the inner
// layers and concavities get views of their own, within the DepthImage camera as AFX defines it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/camera.h"

namespace oic {

struct LayerRigOptions {
  // Cameras stop when the next would newly show fewer than this fraction of the voxels (and at least one),
  // or at max_cameras. 1/500 keeps the cameras that pay on a body scan: sarah9_vox9 stops at 19 cameras with
  // about 8 % of its voxels unseen, against 4 % at 48 (docs/performance.md, colour rate-distortion).
  double min_gain = 1.0 / 500;
  int max_cameras = 48;
  bool layers = true;  // false: the six outside views only (box6 at one pixel per voxel)
};

// One camera of the rig: on the side `face` of the cube (0..5: +X, -X, +Y, -Y, +Z, -Z, as Box6Rig), its
// near plane `layer` voxel sides in from that face (0: the outside view), one pixel per voxel side over the
// whole face (resolution x resolution pixels).
Camera LayerCamera(const CubeMapping& mapping, uint32_t resolution, int face, uint32_t layer);

// The rig for `voxels` (any order) in the cube [0, resolution)^3 under `mapping`, greedily: each next camera
// is the (face, layer) that newly shows the most voxels (a camera shows, in every column of voxels along its
// axis, the first voxel at or behind its near plane), ties to the lower layer, then the lower face. The
// outside views come first wherever they are worth it. Empty for no voxels.
std::vector<Camera> LayerRig(std::span<const Voxel> voxels, const CubeMapping& mapping, uint32_t resolution,
                             const LayerRigOptions& options = {}, uint64_t* unseen = nullptr);

}  // namespace oic
