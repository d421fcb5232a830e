// Tests only: voxel shapes that tests of every layer build.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/bvo.h"

namespace oic {

// Every voxel of the box [0, nx) x [0, ny) x [0, nz), in z, y, x order.
std::vector<Voxel> SolidBoxVoxels(uint32_t nx, uint32_t ny, uint32_t nz);
inline std::vector<Voxel> SolidCubeVoxels(uint32_t n) { return SolidBoxVoxels(n, n, n); }

// How far the centre of voxel v lies from the centre of the cube [0, resolution)^3 of unit voxels.
double DistanceToCubeCentre(const Voxel& v, uint32_t resolution);

// The side of the cube a voxel's centre faces from the cube's centre (its largest coordinate, the first on a
// tie), in box6 order: 0 +X, 1 -X, 2 +Y, 3 -Y, 4 +Z, 5 -Z.
int DominantFace(const Voxel& v, uint32_t resolution);

// The voxels whose centres lie within half_thickness of the sphere of `radius` about the cube's centre
// (|distance - radius| <= half_thickness), in z, y, x order. 0.87 (just over sqrt(3) / 2) gives a thin,
// 26-connected shell.
std::vector<Voxel> SphereShellVoxels(uint32_t resolution, double radius, double half_thickness);
// The same as an octree, with `mapping` (the default: unit voxels at the origin).
Bvo SphereShell(uint32_t resolution, double radius, double half_thickness, const CubeMapping& mapping = {});

// The voxels whose centres lie at distance [radius - 1, radius) from the cube's centre, in x, y, z order, in
// integer arithmetic only (distances doubled): the same set on every build, for golden streams.
std::vector<Voxel> IntegerSphereShellVoxels(uint32_t resolution, uint32_t radius);

}  // namespace oic
