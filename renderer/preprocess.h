// Preprocessing of a decoded OctreeImage for rendering (DESIGN.md §5, the seed paper's section 3), once per
// object:
// 1. Visibility: every voxel splatted into every reference camera with a z-buffer -> a depth map D_i per
//    camera (the splat of decoder/voxel_views.h, so the TBVO choice and the renderer agree on who sees what).
// 2. Oriented samples: voxel v gets a sample from camera i when v lies near the surface D_i shows at its
//    pixel (ρ_coord <= max_position_distance) and the pixel's alpha is not 0. The sample holds the pixel's
//    colour and alpha, the direction towards the camera, and the weight k * δ_coord(ρ_coord) / δ_coord(0),
//    where ρ_coord = |depth(v) - D_i(pixel)| in sample spacings, from the unsmoothed map, and k = 1 / (1 +
//    |g|^2) = cos^2 θ with g = tan θ, θ the angle between the smoothed surface's normal at that pixel and the
//    ray to the camera (for an orthographic camera |g| is exactly the depth change per pixel over the pixel
//    side): grazing views count less. Where the slope is unknown (an isolated pixel, or steeper than a
//    discontinuity) k = 10^-3.
// 3. Normals: each D_i adaptively smoothed (the voxel staircase goes, real depth discontinuities stay),
//    central differences of the unprojected points (one-sided at silhouettes and discontinuities), their
//    cross product turned towards the camera; each camera's unit normal weighted by 1 / (2 + |g|), summed in
//    world space over the cameras that have a sample of v, normalised.
// 4. Inner nodes: samples merged per camera (weights summed, colour and direction weight-averaged), sorted by
//    camera. Colour and alpha are Σ w f / Σ w over all the samples below (children count by their
//    sample-weight sums), the normal the children's unit normals weighted by their sample-weight sums. Unseen
//    children add nothing: they take the node's own colour (below), so counting them would not change it. A
//    level-of-detail cut thus draws the average of what it covers. Nodes no camera sees (flags 0) take the
//    colour and normal of their nearest seen ancestor (grey 128,128,128,255 and no normal when nothing is
//    seen); a seen node without a normal takes its nearest ancestor's.
// The result does not depend on the number of threads. Memory beyond the model while it is built: 16 bytes
// per reference pixel, 12 per pixel of the largest image per thread, 12 per voxel.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/octree_image.h"
#include "decoder/status.h"
#include "renderer/kernel.h"
#include "renderer/render_model.h"

namespace oic {

struct PreprocessOptions {
  // δ_coord over ρ_coord in sample spacings (max of the voxel side and the pixel side at that depth).
  Kernel position_kernel = {2.0, 1.0, 1.0};
  double max_position_distance = 1.5;  // ρ_coord beyond this: the camera does not see the voxel
  int smoothing_iterations = 8;        // adaptive smoothing passes over each depth map
  unsigned threads = 0;                // 0: all cores
};

// A reference camera's depth map: depth along its viewing axis per pixel, +infinity where no voxel projects.
struct DepthMap {
  uint32_t width = 0, height = 0;
  std::vector<float> depth;
};

// The z-buffered splat of the voxels into one camera (step 1).
DepthMap SplatVoxelDepth(std::span<const Voxel> voxels, const CubeMapping& mapping, const Camera& camera);

// Step 3's smoothing, exposed for tests: edge-stopping (adaptive) smoothing in place. `step` is the depth
// change per pixel that counts as a discontinuity's scale (the sample spacing): neighbours 3 steps (per pixel
// of distance) or more apart do not mix. Empty (+infinity) pixels stay empty and never contribute.
void SmoothDepthMapAdaptively(DepthMap& map, double step, int iterations);

// Builds the render model. A geometry-only object (no cameras) is seen by six orthographic cameras on the
// faces of its cube with plain grey (200) images instead, so that it still has normals; model.cameras then
// lists those. InvalidArgument for inconsistent input (camera and image counts or sizes differ,
// an invalid camera, kernel or option, more than 65536 cameras); LimitExceeded for more (voxel, camera) pairs
// than kMaxViewPairs (decoder/voxel_views.h). An empty octree gives a model with no nodes (level_begin all 0,
// sample_begin = {0}).
StatusOr<RenderModel> PreprocessOctreeImage(const OctreeImage& object, const PreprocessOptions& options = {});

}  // namespace oic
