// PLY point-cloud reading speed: 1M points of float xyz + uchar rgb (binary little endian and ascii), and a
// real scanned model. The memcpy of the same bytes runs in the same process as the machine-independent
// yardstick.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "codec/ingest/ply_reader.h"
#include "tools/ply_writer.h"

namespace oic {
namespace {

constexpr size_t kPoints = 1'000'000;

// A Fibonacci sphere of radius 100 coloured by position: every point distinct, like a scan.
const std::vector<uint8_t>& SpherePly(bool ascii) {
  static const auto make = [](bool as_ascii) {
    std::vector<std::array<double, 3>> positions(kPoints);
    std::vector<Rgba8> colours(kPoints);
    const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
    for (size_t i = 0; i < kPoints; ++i) {
      const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / kPoints;
      const double r = std::sqrt(1.0 - z * z);
      const double phi = golden * static_cast<double>(i);
      positions[i] = {100.0 * r * std::cos(phi), 100.0 * r * std::sin(phi), 100.0 * z};
      colours[i] = {static_cast<uint8_t>(127.5 * (1 + r * std::cos(phi))),
                    static_cast<uint8_t>(127.5 * (1 + r * std::sin(phi))),
                    static_cast<uint8_t>(127.5 * (1 + z)), 255};
    }
    PlyWriteOptions options;
    options.ascii = as_ascii;
    return WritePly(positions, colours, options);
  };
  static const std::vector<uint8_t> binary = make(false);
  static const std::vector<uint8_t> text = make(true);
  return ascii ? text : binary;
}

void Report(benchmark::State& state, size_t points, size_t bytes) {
  state.counters["points/s"] =
      benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsIterationInvariantRate);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes));
}

void ReadSphere(benchmark::State& state, bool ascii) {
  const std::vector<uint8_t>& bytes = SpherePly(ascii);
  size_t points = 0;
  for (auto _ : state) {
    StatusOr<PointCloud> cloud = ReadPlyPointCloud(bytes);
    if (!cloud.ok()) {
      state.SkipWithError(cloud.status().ToString().c_str());
      return;
    }
    points = cloud->positions.size();
    benchmark::DoNotOptimize(cloud->positions.data());
  }
  Report(state, points, bytes.size());
}

void BM_ReadPlyBinary1M(benchmark::State& state) { ReadSphere(state, false); }
void BM_ReadPlyAscii1M(benchmark::State& state) { ReadSphere(state, true); }

// The floor: touching the same bytes once.
void BM_MemcpyBinary1M(benchmark::State& state) {
  const std::vector<uint8_t>& bytes = SpherePly(false);
  std::vector<uint8_t> copy(bytes.size());
  for (auto _ : state) {
    std::memcpy(copy.data(), bytes.data(), bytes.size());
    benchmark::DoNotOptimize(copy.data());
    benchmark::ClobberMemory();
  }
  Report(state, kPoints, bytes.size());
}

void BM_WritePlyBinary1M(benchmark::State& state) {
  StatusOr<PointCloud> cloud = ReadPlyPointCloud(SpherePly(false));
  if (!cloud.ok()) {
    state.SkipWithError(cloud.status().ToString().c_str());
    return;
  }
  size_t size = 0;
  for (auto _ : state) {
    const std::vector<uint8_t> bytes = WritePly(cloud->positions, cloud->colours);
    size = bytes.size();
    benchmark::DoNotOptimize(bytes.data());
  }
  Report(state, cloud->positions.size(), size);
}

// From disk (page cache after the first run), the path ingest takes.
void BM_ReadPlyFileSarah9(benchmark::State& state) {
  const std::string path = std::string(OIC_SHARED_MODELS_DIR) + "/sarah9_frame0000_cwi9.ply";
  std::error_code error;
  const auto file_size = std::filesystem::file_size(path, error);
  if (error) {
    state.SkipWithError((path + " is absent").c_str());
    return;
  }
  size_t points = 0;
  for (auto _ : state) {
    StatusOr<PointCloud> cloud = ReadPlyPointCloudFile(path);
    if (!cloud.ok()) {
      state.SkipWithError(cloud.status().ToString().c_str());
      return;
    }
    points = cloud->positions.size();
    benchmark::DoNotOptimize(cloud->positions.data());
  }
  Report(state, points, static_cast<size_t>(file_size));
}

BENCHMARK(BM_ReadPlyBinary1M)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyAscii1M)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MemcpyBinary1M)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WritePlyBinary1M)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyFileSarah9)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace oic

BENCHMARK_MAIN();
