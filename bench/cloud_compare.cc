// cloud_compare: another codec's decoded point cloud (TMC13's, say) against its reference, with the metrics
// oicdec --compare prints (tools/cloud_metrics.h, docs/quality-metrics.md), so that oic and G-PCC are
// measured by the same code.
//
//   build/bench/cloud_compare REFERENCE.ply DECODED.ply [--peak P] [--threads N]
//
// The coordinates of both files are voxel indices, rounded to the nearest integer. D1's peak is P, by default
// 2^k - 1 for the smallest 2^k above every coordinate of both clouds (511 for clouds in [0, 512)). The report
// goes to standard output, the times of reading and comparing to standard error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "codec/ingest/ply_reader.h"
#include "tools/cloud_metrics.h"

namespace {

int Fail(const std::string& message) {
  std::fprintf(stderr, "cloud_compare: error: %s\n", message.c_str());
  return 1;
}

// 2^k - 1 for the smallest 2^k above every |coordinate|.
double DefaultPeak(const oic::VoxelCloud& a, const oic::VoxelCloud& b) {
  int64_t largest = 1;
  for (const oic::VoxelCloud* cloud : {&a, &b}) {
    for (const auto& p : cloud->points) {
      for (const int32_t c : p) largest = std::max<int64_t>(largest, std::abs(int64_t{c}));
    }
  }
  int64_t side = 2;
  while (side <= largest) side *= 2;
  return static_cast<double>(side - 1);
}

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace oic;
  std::string paths[2];
  int given = 0;
  double peak = 0;
  unsigned threads = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    char* end = nullptr;
    if (arg == "--peak" && i + 1 < argc) {
      peak = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(peak > 0) || !std::isfinite(peak))
        return Fail("--peak: expected a positive number");
    } else if (arg == "--threads" && i + 1 < argc) {
      threads = static_cast<unsigned>(std::strtoul(argv[++i], &end, 10));
      if (*end != '\0') return Fail("--threads: expected a number");
    } else if (arg == "--help" || arg == "-h") {
      std::printf("usage: cloud_compare REFERENCE.ply DECODED.ply [--peak P] [--threads N]\n");
      return 0;
    } else if (given < 2 && (arg.empty() || arg[0] != '-')) {
      paths[given++] = arg;
    } else {
      return Fail("unexpected argument '" + arg +
                  "' (usage: cloud_compare REFERENCE.ply DECODED.ply [--peak P])");
    }
  }
  if (given != 2) return Fail("usage: cloud_compare REFERENCE.ply DECODED.ply [--peak P] [--threads N]");

  const auto read_start = std::chrono::steady_clock::now();
  VoxelCloud clouds[2];
  for (int k = 0; k < 2; ++k) {
    auto read = ReadPlyPointCloudFile(paths[k]);
    if (!read.ok()) return Fail(read.status().ToString());
    if (read->positions.empty()) return Fail("'" + paths[k] + "': the file holds no points");
    auto rounded = RoundToVoxels(read->positions, read->colours);
    if (!rounded.ok()) return Fail("'" + paths[k] + "': " + rounded.status().ToString());
    clouds[k] = std::move(rounded).value();
  }
  const double read_ms = MillisecondsSince(read_start);

  const auto compare_start = std::chrono::steady_clock::now();
  CloudCompareOptions options;
  options.peak = peak > 0 ? peak : DefaultPeak(clouds[0], clouds[1]);
  options.threads = threads;
  auto result = CompareClouds(clouds[0], clouds[1], options);
  if (!result.ok()) return Fail(result.status().ToString());
  const double compare_ms = MillisecondsSince(compare_start);

  std::printf(
      "compare: %s against %s, %llu reference points in %llu voxels; decoded %llu points in %llu voxels\n",
      paths[1].c_str(), paths[0].c_str(), static_cast<unsigned long long>(result->reference_points),
      static_cast<unsigned long long>(result->reference_voxels),
      static_cast<unsigned long long>(result->decoded_points),
      static_cast<unsigned long long>(result->decoded_voxels));
  std::fputs(FormatComparison(*result).c_str(), stdout);
  std::fprintf(stderr, "cloud_compare: read %.0f ms, compared %.0f ms\n", read_ms, compare_ms);
  return 0;
}
