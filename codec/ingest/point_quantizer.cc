#include "codec/ingest/point_quantizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "decoder/morton.h"

namespace oic {

std::array<std::array<double, 3>, 2> Bounds(const PointCloud& cloud) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<std::array<double, 3>, 2> b = {{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}}};
  for (const auto& p : cloud.positions) {
    for (int a = 0; a < 3; ++a) {
      b[0][a] = std::min(b[0][a], p[a]);
      b[1][a] = std::max(b[1][a], p[a]);
    }
  }
  if (cloud.positions.empty()) b = {};
  return b;
}

StatusOr<VoxelSet> QuantizePointCloud(const PointCloud& cloud, uint32_t resolution,
                                      const CubeMapping& mapping, Placement placement) {
  OIC_RETURN_IF_ERROR(CheckResolution(resolution));
  if (!(mapping.scale > 0)) return InvalidArgument("the cube mapping's scale must be positive");
  const bool coloured = !cloud.colours.empty();
  if (coloured && cloud.colours.size() != cloud.positions.size()) {
    return InvalidArgument("point cloud has ", cloud.positions.size(), " positions but ",
                           cloud.colours.size(), " colours");
  }
  const double inverse_scale = 1.0 / mapping.scale;
  const double top = static_cast<double>(resolution - 1);
  VoxelSetBuilder builder(resolution, mapping);
  builder.Reserve(cloud.positions.size());
  for (size_t i = 0; i < cloud.positions.size(); ++i) {
    const auto& p = cloud.positions[i];
    uint32_t index[3];
    for (int a = 0; a < 3; ++a) {
      double v = std::floor((p[a] - mapping.origin[a]) * inverse_scale);
      if (!(v >= 0 && v <= top)) {  // also catches NaN
        // Fit placement only ever lands a hair outside (the far faces, rounding); anything more is an error.
        if (placement == Placement::kIntegerGrid || !(v >= -1.0 && v <= top + 1.0)) {
          return InvalidArgument("point ", i, " (", p[0], ", ", p[1], ", ", p[2],
                                 ") lies outside the voxel grid [0, ", resolution, ")",
                                 placement == Placement::kIntegerGrid ? " (--integer-grid)" : "");
        }
        v = std::clamp(v, 0.0, top);
      }
      index[a] = static_cast<uint32_t>(v);
    }
    const uint64_t code = MortonEncode(index[0], index[1], index[2]);
    if (coloured) {
      builder.Add(code, cloud.colours[i]);
    } else {
      builder.Add(code);
    }
  }
  return builder.Finish();
}

}  // namespace oic
