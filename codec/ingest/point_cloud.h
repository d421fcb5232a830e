// A point cloud as read from a file: model-space positions and, optionally, one colour per point.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "codec/encoders/voxel_set.h"

namespace oic {

struct PointCloud {
  std::vector<std::array<double, 3>> positions;
  std::vector<Rgba8> colours;  // parallel to positions, or empty when the input had no colour
  bool has_alpha = false;      // false: the input had rgb only and every alpha is 255
  // Points of the file left out for a NaN coordinate: the holes of an organized PCD cloud.
  uint64_t nan_points_skipped = 0;
};

}  // namespace oic
