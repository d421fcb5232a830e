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
//    cross product turned towards the camera: a pixel normal per camera, weighted by 1 / (2 + |g|). The
//    octree's own geometry (renderer/voxel_geometry.h) gives every voxel a plane, the least-squares plane
//    through the occupied voxels within 2.5 voxel sides (refitted to one side where they bend, at creases),
//    its normal turned to the side from which 32 exterior probes (orthographic z-buffers of the octree, on a
//    grid of at most 128 cells, from directions all around) see the voxel or, where its own probes are
//    split, its neighbours. Where the probes are unclear (|Σ a·n| < Σ |a·n| / 2) the reference cameras
//    that see v overrule them if they see the other side 4 times more (by their weights times the cosine
//    of their direction to that side), and where the probes nearly tie (an open sheet seen from both sides,
//    under a tenth) if they see it more at all. v's normal is the plane's normal n blended towards the
//    normalised sum of the pixel normals of the cameras on n's side, by t = ramp(cos of the smallest angle
//    between n and the direction to one of them: 70 degrees 0, 45 degrees 1) * ramp(agreement of that sum
//    with n: 25 degrees 0, 10 degrees 1). So the views refine the plane where both agree, and a voxel no
//    camera sees, or sees only at a grazing angle, from both sides of a thin shell or through a hole, still
//    has its plane's normal, as does one beside a crease that a camera sees through the neighbouring face. A
//    voxel whose neighbourhood fits no plane (a solid's inside, a line of voxels) takes the normalised sum of
//    all its cameras' pixel normals; one that nothing orients (no probe and no camera sees it) its plane's
//    normal turned towards its parent's.
// 4. Inner nodes: samples merged per camera (weights summed, colour and direction weight-averaged), sorted by
//    camera. Colour and alpha are Σ w f / Σ w over all the samples below (children count by their
//    sample-weight sums), the normal the children's unit normals weighted by their sample-weight sums plus
//    10^-6 (so that a node no camera sees has the mean of its children's geometric normals). Unseen
//    children add no colour: they take the node's own (below), so counting them would not change it. A
//    level-of-detail cut thus draws the average of what it covers. Nodes no camera sees (flags 0) take the
//    colour of their nearest seen ancestor (grey 128,128,128,255 when nothing is seen); a node left without
//    a normal takes its nearest ancestor's.
// The result does not depend on the number of threads. Memory beyond the model while it is built: 16 bytes
// per reference pixel, 12 per pixel of the largest image per thread, 20 per voxel (their coordinates and
// geometric normals), and while those are computed 80 per occupied block of 8^3 voxels.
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

// An estimate, from the octree and the cameras alone, of the memory PreprocessOctreeImage holds at its peak,
// for callers that refuse work up front (oicdec --memory-limit): per node 20 bytes (shade, sample index) and
// per inner node 9 more (mask, first child); per voxel 20 (the expanded voxels and their geometric normals)
// and the samples, 2 + 16 bytes per camera that sees it, taken as half the cameras (at least one; an object
// is seen from about half the directions), and 1/3 as many again for the inner nodes'; per reference pixel
// 16, and 12 per pixel of the largest image per thread. A stream without cameras counts its six stand-in face
// cameras (PreprocessOctreeImage).
uint64_t EstimatePreprocessBytes(const OctreeImage& object, unsigned threads);

}  // namespace oic
