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

// The depth splat behind the rule above, shared with the renderer's preprocessing (renderer/preprocess.h):
// every voxel centre in the camera's near..far range drawn as a square of the voxel's projected size (at
// least the pixel holding the centre, at most 16 pixels wide), keeping the nearest depth. depth becomes
// width * height depths along the viewing axis, rows top to bottom, +infinity where no voxel lands (its
// capacity is reused).
void SplatVoxelCentres(const CameraModel& camera, std::span<const Voxel> voxels, const CubeMapping& mapping,
                       std::vector<float>& depth);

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
