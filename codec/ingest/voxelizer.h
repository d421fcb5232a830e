// Surface voxelization of a triangle mesh: every voxel that a triangle touches (exact closed triangle-box
// overlap, codec/ingest/triangle_box.h), each coloured by the mesh colour at the triangle points nearest its
// centre.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "codec/encoders/voxel_set.h"
#include "codec/ingest/mesh.h"
#include "decoder/bvo.h"
#include "decoder/status.h"

namespace oic {

// The cube mapping that fits bounds {min, max} into a grid of side `resolution`: one uniform scale so the
// longest side spans the R voxels, the shorter sides centred inside the cube. A side of zero extent (a flat
// or single-point model) is fine: the scale comes from the longest side, or is 1 when every side is zero. The
// scale is nudged up by a few ulps where needed so every point p of the bounds has grid coordinates
// (p - origin) / scale in [0, R): points on the maximum faces land in voxel R - 1, never outside.
// resolution must be >= 1 (CheckResolution is the caller's business).
CubeMapping FitCubeMapping(const std::array<std::array<double, 3>, 2>& bounds, uint32_t resolution);

struct VoxelizeOptions {
  int threads = 0;  // worker threads; 0 = one per hardware thread. The result does not depend on it.
  // Refuse, before the work, a mesh whose estimated peak memory (EstimateVoxelizeMemory) is above this; 0: no
  // limit.
  uint64_t max_memory_bytes = 0;
};

// The voxelizer's memory beyond the mesh, from what is known before the work: the vertices, the (triangle,
// block) pairs of its 64 work blocks, the estimated triangle-voxel contacts (hits: per triangle, its area
// across its dominant axis in voxels, plus twice its perimeter, plus 4, at most its bounding box's
// cross-section) in all and per block. Peak = 24 B per vertex (grid coordinates) + 4 B per (triangle, block)
// pair + 32 B per hit of the `threads` largest blocks (their hits and the sort's scratch, at once; at most
// the hits in all) + 24 B per hit in all (the blocks' voxel sets, then the merged set; each voxel is at least
// one hit). For a closed surface of area A voxels² made of T triangles that is about 24 (V) + 4 T + (32
// threads / 64 + 24) (A + 2 P + 4 T) bytes, with P the total perimeter in voxels; so it grows with the
// resolution squared and with the face count.
struct VoxelizeMemory {
  uint64_t hits = 0;
  uint64_t peak_bytes = 0;
};
VoxelizeMemory EstimateVoxelizeMemory(size_t vertices, size_t triangle_block_pairs, size_t hits,
                                      std::span<const size_t> task_hits, size_t threads);

struct VoxelizeStats {
  uint64_t triangles = 0;             // triangles in the mesh
  uint64_t degenerate_triangles = 0;  // zero area: voxelized as the segment or point they are
  uint64_t clipped_triangles =
      0;                    // triangles with some point strictly outside [0, R]^3; those parts are lost
  uint64_t candidates = 0;  // cells the exact overlap test ran on
  uint64_t hits = 0;        // triangle-voxel contacts inside the grid (before merging per voxel)
  VoxelizeMemory estimate;  // what was expected before the work (hits and peak bytes)
};

// Voxelizes the surface of the mesh on the grid of side `resolution` placed by `mapping`: a point p of the
// mesh has grid coordinates (p - origin) / scale, and voxel (i, j, k) is the closed cell [i, i + 1] x [j, j +
// 1] x [k, k + 1] there. Touching counts, so a surface lying exactly on a grid plane marks the voxels on both
// sides. Voxels outside [0, R)^3 are dropped (see VoxelizeStats::clipped_triangles). Colour of a voxel: the
// rounded mean over the triangles touching it of SurfaceColour (codec/ingest/mesh.h) at the triangle's point
// nearest the voxel centre; white when the mesh has no colour. Work is proportional to the surface area in
// voxels, not to the volume, and spread over threads; the result is deterministic. Errors: InvalidArgument
// for a bad resolution or mapping, out-of-range indices, mismatched attribute arrays, or a non-finite
// position; LimitExceeded naming the memory needed when it is over options.max_memory_bytes; OutOfMemory,
// naming the mesh, when the system refuses an allocation.
StatusOr<VoxelSet> VoxelizeMesh(const Mesh& mesh, uint32_t resolution, const CubeMapping& mapping,
                                const VoxelizeOptions& options = {}, VoxelizeStats* stats = nullptr);

}  // namespace oic
