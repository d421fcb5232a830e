// Which reference camera sees each voxel best, and the colour that camera gives it. The encoder uses this to
// choose the TBVO indices; a decoder without a TBVO uses the same rule to colour voxels, so both agree.
//
// The rule: per camera, splat every voxel centre into a depth map (a square of the voxel's projected size,
// keeping the nearest depth). A camera sees a voxel when the voxel lies within `depth_tolerance` voxel sides
// (or pixel sides, when a pixel is wider than a voxel) of that map at its pixel and, when an image is given,
// the pixel's alpha is not 0. Of the cameras that see it, the best is the one whose depth map is flattest
// there (the smallest depth gradient: the smallest angle between the viewing ray and the surface normal); the
// lower camera index wins a tie.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/camera.h"
#include "decoder/image.h"
#include "decoder/octree_image.h"

namespace oic {

// FindBestViews costs about 25 ns per (voxel, camera) pair on one core (measured: a solid 256^3 cube, 2^24
// voxels, with 256 cameras took 108 s); callers refuse more pairs than this (about 30 s) with a clear error
// rather than appear to hang. 4 M voxels with 256 cameras still fit.
inline constexpr uint64_t kMaxViewPairs = uint64_t{1} << 30;

struct VoxelViewOptions {
  double depth_tolerance = 1.5;  // in voxel sides
  // A preferred camera per voxel (empty: none) wins over the flattest one when it sees the voxel with a slope
  // within slope <= best * (1 + relative_slack) + absolute_slack. The encoder passes the majority camera of
  // each voxel's neighbourhood, so that nearly-equal views do not flicker from voxel to voxel.
  std::span<const int32_t> preferred;
  double relative_slack = 0.5;
  double absolute_slack = 0.15;
  // Threads to split the cameras over (0: all cores; fewer for small work); the result does not depend on it.
  unsigned threads = 2;
};

struct VoxelViews {
  std::vector<int32_t> best_camera;  // per voxel (Morton order): the camera index, or -1 when none sees it
  uint64_t unseen = 0;               // voxels no camera sees
};

// voxels: an octree's voxels (Bvo::ToVoxels, Morton order) under its mapping; the caller expands them once
// for all the calls below. images: empty, or one per camera (their alpha masks the views).
// Fails only when the system refuses memory or a thread's task breaks (OutOfMemory, Internal).
StatusOr<VoxelViews> FindBestViews(std::span<const Voxel> voxels, const CubeMapping& mapping,
                                   std::span<const Camera> cameras, std::span<const ReferenceImage> images,
                                   const VoxelViewOptions& options = {});

// Whether a point at `depth` along the camera's viewing axis lies in its near..far range (both ends
// included): the one clipping rule of every visibility test (the splat below, the best views, the voxel
// views, the renderer's preprocessing).
inline bool InDepthRange(const Camera& camera, double depth) {
  return depth >= camera.near_plane && depth <= camera.far_plane;
}

// The depth splat behind the rule above, shared with the renderer's preprocessing (renderer/preprocess.h)
// and the encoder's voxel views: every voxel centre in the camera's near..far range drawn as a square of the
// voxel's projected size (at least the pixel holding the centre, at most 16 pixels wide), keeping the
// nearest depth. depth becomes width * height depths along the viewing axis, rows top to bottom, +infinity
// where no voxel lands (its capacity is reused). winners, when given, becomes per pixel the index into
// `voxels` of the voxel whose depth the pixel keeps (of equal depths the first in order), -1 where none:
// the voxel that wins the pixel.
void SplatVoxelCentres(const CameraModel& camera, std::span<const Voxel> voxels, const CubeMapping& mapping,
                       std::vector<float>& depth, std::vector<int32_t>* winners = nullptr);

// Voxel views (docs/bitstream.md §5, "Voxel views"): the rule of a stream whose images show every voxel
// exactly where it wins a pixel. A camera sees a voxel when the voxel wins one pixel of its splat or more;
// the voxel's owner is, of those cameras, the one where it wins the most pixels, then the one whose depth
// map is flattest at the pixel holding its centre (Slope, as for the best views), then the lowest index.
// Per voxel the owner, or -1 when no camera sees it. Fails as FindBestViews.
StatusOr<VoxelViews> FindVoxelOwners(std::span<const Voxel> voxels, const CubeMapping& mapping,
                                     std::span<const Camera> cameras, unsigned threads = 2);

// The pixels of camera c that carry colour under voxel views: those won by a voxel that c owns (owner[w] ==
// c); 1 per pixel, rows top to bottom. The encoder paints exactly these and fills the rest.
std::vector<uint8_t> OwnedPixels(const CameraModel& camera, size_t c, std::span<const Voxel> voxels,
                                 const CubeMapping& mapping, std::span<const int32_t> owner);

// RGBA per voxel under voxel views: the rounded mean of the pixels the voxel wins in camera owner[i]; for a
// voxel that wins none there (a TBVO may name such a camera) the pixel under its centre; for a voxel no
// camera sees (-1), the mean of its nearest seen neighbours (FillUnseenColours). `voxels` in Morton order.
std::vector<uint8_t> ColourVoxelsFromOwnedPixels(std::span<const Voxel> voxels, const CubeMapping& mapping,
                                                 std::span<const Camera> cameras,
                                                 std::span<const ReferenceImage> images,
                                                 std::span<const int32_t> owner, unsigned threads = 2);

// Colours the voxels with known[i] == 0 (4 bytes each in rgba) ring by ring from the known ones: each takes
// the rounded mean of its 26 neighbours known before its ring; voxels sorted by Morton code. When more than
// kMaxUnseenFill voxels are unknown, or some stay unreached, they keep the colour they have.
inline constexpr size_t kMaxUnseenFill = size_t{1} << 20;
void FillUnseenColours(std::span<const Voxel> voxels, std::vector<uint8_t>& known,
                       std::vector<uint8_t>& rgba);

// Gives each unseen voxel (-1) the camera of the voxel before it in Morton order, or for leading unseen
// voxels the first seen one's: a neighbour's camera is the likeliest to see its colour. All -1 stays -1.
void FillUnseenFromNeighbours(std::vector<int32_t>& camera_per_voxel);

// RGBA per voxel (4 bytes each, Morton order): the pixel of image camera_per_voxel[i] under voxel i's centre;
// `fallback` for a voxel whose index is negative or out of range, or whose centre falls outside that image.
std::vector<uint8_t> ColourVoxelsFromImages(std::span<const Voxel> voxels, const CubeMapping& mapping,
                                            std::span<const Camera> cameras,
                                            std::span<const ReferenceImage> images,
                                            std::span<const int32_t> camera_per_voxel,
                                            std::array<uint8_t, 4> fallback = {128, 128, 128, 255});

}  // namespace oic
