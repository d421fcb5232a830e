#include "testing/test_shapes.h"

#include <cmath>

namespace oic {

std::vector<Voxel> SolidBoxVoxels(uint32_t nx, uint32_t ny, uint32_t nz) {
  std::vector<Voxel> voxels;
  voxels.reserve(size_t{nx} * ny * nz);
  for (uint32_t z = 0; z < nz; ++z) {
    for (uint32_t y = 0; y < ny; ++y) {
      for (uint32_t x = 0; x < nx; ++x) voxels.push_back({x, y, z});
    }
  }
  return voxels;
}

double DistanceToCubeCentre(const Voxel& v, uint32_t resolution) {
  const double c = resolution / 2.0;
  return std::hypot(v.x + 0.5 - c, v.y + 0.5 - c, v.z + 0.5 - c);
}

int DominantFace(const Voxel& v, uint32_t resolution) {
  const double c = resolution / 2.0;
  const double d[3] = {v.x + 0.5 - c, v.y + 0.5 - c, v.z + 0.5 - c};
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(d[k]) > std::abs(d[axis])) axis = k;
  }
  return 2 * axis + (d[axis] < 0 ? 1 : 0);
}

std::vector<Voxel> SphereShellVoxels(uint32_t resolution, double radius, double half_thickness) {
  std::vector<Voxel> voxels;
  for (uint32_t z = 0; z < resolution; ++z) {
    for (uint32_t y = 0; y < resolution; ++y) {
      for (uint32_t x = 0; x < resolution; ++x) {
        const Voxel v{x, y, z};
        if (std::abs(DistanceToCubeCentre(v, resolution) - radius) <= half_thickness) voxels.push_back(v);
      }
    }
  }
  return voxels;
}

Bvo SphereShell(uint32_t resolution, double radius, double half_thickness, const CubeMapping& mapping) {
  Bvo bvo = Bvo::FromVoxels(resolution, SphereShellVoxels(resolution, radius, half_thickness)).value();
  bvo.set_mapping(mapping);
  return bvo;
}

std::vector<Voxel> IntegerSphereShellVoxels(uint32_t resolution, uint32_t radius) {
  const int64_t n = resolution;
  const int64_t lo = 4 * int64_t{radius - 1} * (radius - 1);
  const int64_t hi = 4 * int64_t{radius} * radius;
  std::vector<Voxel> voxels;
  for (int64_t x = 0; x < n; ++x) {
    for (int64_t y = 0; y < n; ++y) {
      for (int64_t z = 0; z < n; ++z) {
        const int64_t dx = 2 * x + 1 - n, dy = 2 * y + 1 - n, dz = 2 * z + 1 - n;
        const int64_t d = dx * dx + dy * dy + dz * dz;
        if (d >= lo && d < hi) {
          voxels.push_back({static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(z)});
        }
      }
    }
  }
  return voxels;
}

}  // namespace oic
