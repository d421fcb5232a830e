// Point-cloud quality metrics in the manner of MPEG's pc_error, for users coming from G-PCC: a decoded cloud
// against its reference, both in voxel units. Missing and extra voxels, D1 (point-to-point) PSNR and Y'CbCr
// (BT.709) colour PSNR, symmetric, and the share of reference points whose voxel kept their colour exactly.
// docs/quality-metrics.md defines every number; oicdec --compare and bench/cloud_compare print them.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/encoders/voxel_set.h"
#include "decoder/bvo.h"
#include "decoder/status.h"

namespace oic {

// Voxel indices lie in [-kCloudCoordinateLimit, kCloudCoordinateLimit): 16 cubes of the largest resolution
// either side, so a voxel's key fits 63 bits and squared distances stay exact.
inline constexpr int32_t kCloudCoordinateLimit = int32_t{1} << 20;

// Points in voxel units: integer voxel indices (several points may share a voxel) and, optionally, a colour
// per point (alpha is not compared).
struct VoxelCloud {
  std::vector<std::array<int32_t, 3>> points;
  std::vector<Rgba8> colours;  // empty, or parallel to points
};

// Model-space points -> the voxels of a stream's cube: floor((p - origin) / scale) per axis, in the encoder's
// arithmetic (codec/ingest/point_quantizer.cc), and like its fit placement a point within one voxel outside
// [0, resolution) (the far faces, rounding) is taken into the cube; points farther out keep their index.
// InvalidArgument for a point beyond kCloudCoordinateLimit voxels or colours that are not parallel.
StatusOr<VoxelCloud> VoxelizeReference(std::span<const std::array<double, 3>> positions,
                                       std::span<const Rgba8> colours, const CubeMapping& mapping,
                                       uint32_t resolution);

// Coordinates that already are voxel indices (another codec's decoded cloud), rounded to the nearest integer.
StatusOr<VoxelCloud> RoundToVoxels(std::span<const std::array<double, 3>> positions,
                                   std::span<const Rgba8> colours);

struct CloudCompareOptions {
  double peak = 1;       // D1's peak p, in voxels (pc_error's resolution): R - 1 for an octree of side R
  unsigned threads = 0;  // ResolveThreads; the results do not depend on it
};

// What CompareClouds measures. "a -> b" sums over the points of a the distance (or colour difference) to b's
// nearest voxel; the symmetric value is the larger of the two directions' MSEs (pc_error's rule).
struct CloudComparison {
  uint64_t reference_points = 0, reference_voxels = 0;  // points, and the distinct voxels they fall in
  uint64_t decoded_points = 0, decoded_voxels = 0;
  uint64_t missing = 0;  // reference voxels that are not decoded
  uint64_t extra = 0;    // decoded voxels that are not in the reference
  double peak = 1;
  // D1: the mean squared distance, in voxels squared, to the nearest voxel of the other cloud.
  double d1_mse_reference = 0, d1_mse_decoded = 0, d1_mse = 0;  // reference -> decoded, back, symmetric
  bool reference_colour = false, decoded_colour = false;
  // With colour on both sides: MSE per Y', Cb, Cr channel (0..255 scale), same three as D1.
  std::array<double, 3> colour_mse_reference{}, colour_mse_decoded{}, colour_mse{};
  uint64_t exact_points = 0;  // reference points whose voxel is decoded with exactly their RGB

  bool colour() const { return reference_colour && decoded_colour; }
};

// 10 log10(3 peak^2 / MSE) and 10 log10(255^2 / MSE); +infinity for an MSE of 0.
double D1Psnr(double mse, double peak);
double ColourPsnr(double mse);

// Both clouds must hold points (InvalidArgument otherwise, as for colours that are not parallel or a
// coordinate outside the limit). The nearest voxel is exact (a hash lookup, else a k-d tree search); when
// several are equally near, the colour is the mean of all the points in them, as pc_error averages ties.
StatusOr<CloudComparison> CompareClouds(const VoxelCloud& reference, const VoxelCloud& decoded,
                                        const CloudCompareOptions& options = {});

// Bytes CompareClouds holds at most for clouds of these sizes (both with colour), the clouds themselves
// left out: for a tool's memory check.
uint64_t EstimateCompareBytes(uint64_t reference_points, uint64_t decoded_points);

// The report after the caller's own first line, each line ending in '\n':
//   geometry: 0 missing, 0 extra, D1 PSNR inf dB (peak 511)
//   colour: Y-PSNR 35.52 dB, U-PSNR 40.10 dB, V-PSNR 41.20 dB (BT.709, symmetric)
//   exact: 81.00 % of reference points
// Without colour on both sides the last two are one line, "colour: not compared (REASON)", the reason
// naming the side without: `decoded_without_colour` for the decoded one ("the stream has no reference
// images").
std::string FormatComparison(const CloudComparison& comparison,
                             const std::string& decoded_without_colour = "the decoded cloud has no colour");

}  // namespace oic
