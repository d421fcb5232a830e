// BVO build (Morton sort + level pass) and serialization (node bytes -> voxels) at 1M and 4M voxels.
// Run: build/bench/bvo_bench   (figures in docs/performance.md)
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "decoder/bvo.h"
#include "decoder/morton.h"

namespace {

// A noisy sphere shell at R = 4096 with about `count` voxels: surface-like data, in random order.
std::vector<oic::Voxel> ShellVoxels(size_t count) {
  const uint32_t r = 4096;
  std::mt19937 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<oic::Voxel> voxels;
  voxels.reserve(count);
  while (voxels.size() < count) {
    double x = n(rng), y = n(rng), z = n(rng);
    const double len = std::sqrt(x * x + y * y + z * z);
    const double radius = 1900.0 + 4.0 * n(rng);
    x = 2048 + radius * x / len;
    y = 2048 + radius * y / len;
    z = 2048 + radius * z / len;
    voxels.push_back(
        {static_cast<uint32_t>(x) % r, static_cast<uint32_t>(y) % r, static_cast<uint32_t>(z) % r});
  }
  return voxels;
}

void BM_BvoFromVoxels(benchmark::State& state) {
  const std::vector<oic::Voxel> voxels = ShellVoxels(static_cast<size_t>(state.range(0)));
  uint64_t occupied = 0;
  for (auto _ : state) {
    auto bvo = oic::Bvo::FromVoxels(4096, voxels);
    occupied = bvo->voxel_count();
    benchmark::DoNotOptimize(bvo->nodes().data());
  }
  state.counters["input_voxels/s"] =
      benchmark::Counter(static_cast<double>(voxels.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["occupied"] = static_cast<double>(occupied);
}
BENCHMARK(BM_BvoFromVoxels)->Arg(1 << 20)->Arg(4 << 20)->Unit(benchmark::kMillisecond);

void BM_BvoToVoxels(benchmark::State& state) {
  const auto bvo = oic::Bvo::FromVoxels(4096, ShellVoxels(static_cast<size_t>(state.range(0)))).value();
  for (auto _ : state) {
    auto voxels = bvo.ToVoxels();
    benchmark::DoNotOptimize(voxels.data());
  }
  state.counters["voxels/s"] = benchmark::Counter(static_cast<double>(bvo.voxel_count()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
  state.counters["nodes"] = static_cast<double>(bvo.node_count());
  state.counters["raw_bpov"] =
      8.0 * static_cast<double>(bvo.node_count()) / static_cast<double>(bvo.voxel_count());
}
BENCHMARK(BM_BvoToVoxels)->Arg(1 << 20)->Arg(4 << 20)->Unit(benchmark::kMillisecond);

void BM_ValidateNodeBytes(benchmark::State& state) {
  const auto bvo = oic::Bvo::FromVoxels(4096, ShellVoxels(static_cast<size_t>(state.range(0)))).value();
  for (auto _ : state) {
    auto counts = oic::ValidateNodeBytes(4096, bvo.nodes());
    benchmark::DoNotOptimize(counts);
  }
  state.counters["nodes/s"] = benchmark::Counter(static_cast<double>(bvo.node_count()),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ValidateNodeBytes)->Arg(4 << 20)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
