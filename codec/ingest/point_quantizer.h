// Point cloud -> voxel set: each point lands in the voxel of the cube mapping that contains it.
#pragma once

#include <array>
#include <cstdint>

#include "codec/encoders/voxel_set.h"
#include "codec/ingest/point_cloud.h"
#include "decoder/status.h"

namespace oic {

// How the input is placed in the cube of side R.
enum class Placement {
  kFit,          // uniform scale + origin so the longest side spans R (FitCubeMapping); both go in the stream
  kIntegerGrid,  // coordinates already are voxel indices: voxel = round(coordinate), lossless for integers
};

std::array<std::array<double, 3>, 2> Bounds(const PointCloud& cloud);

// Voxel index of p under the mapping: floor((p - origin) / scale). With fit placement, points on the cube's
// far faces (and rounding a hair past them) are clamped into [0, R); with an integer grid a point outside
// [-0.5, R - 0.5) is an error that names it.
StatusOr<VoxelSet> QuantizePointCloud(const PointCloud& cloud, uint32_t resolution,
                                      const CubeMapping& mapping, Placement placement);

}  // namespace oic
