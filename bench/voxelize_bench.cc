// Surface voxelization speed on the shared real models: bunny at R = 256 and 1024, fandisk at 1024.
// Reports voxels, voxels/s and triangles/s (wall time: the voxelizer uses worker threads), plus hits per
// voxel and candidates per hit (machine-independent).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "codec/ingest/mesh_import.h"
#include "codec/ingest/voxelizer.h"

namespace {

// Imports each model once per process; nullptr (after reporting) when it cannot be read.
const oic::Mesh* LoadModel(const std::string& file, benchmark::State& state) {
  static std::map<std::string, oic::StatusOr<oic::Mesh>> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    const std::string path = std::string(OIC_SHARED_MODELS_DIR) + "/" + file;
    if (!std::filesystem::exists(path)) {
      state.SkipWithError(("model not found: " + path).c_str());
      return nullptr;
    }
    it = cache.emplace(file, oic::ImportMeshFile(path)).first;
  }
  if (!it->second.ok()) {
    state.SkipWithError(it->second.status().ToString().c_str());
    return nullptr;
  }
  return &it->second.value();
}

void BM_Voxelize(benchmark::State& state, const std::string& file) {
  const oic::Mesh* mesh = LoadModel(file, state);
  if (mesh == nullptr) return;
  const auto resolution = static_cast<uint32_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const oic::CubeMapping mapping = oic::FitCubeMapping(oic::Bounds(*mesh), resolution);
  oic::VoxelizeOptions options;
  options.threads = threads;
  oic::VoxelizeStats stats;
  size_t voxels = 0;
  for (auto _ : state) {
    oic::StatusOr<oic::VoxelSet> set = oic::VoxelizeMesh(*mesh, resolution, mapping, options, &stats);
    if (!set.ok()) {
      state.SkipWithError(set.status().ToString().c_str());
      return;
    }
    voxels = set->codes.size();
    benchmark::DoNotOptimize(set->codes.data());
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["voxels"] = static_cast<double>(voxels);
  state.counters["voxels/s"] =
      benchmark::Counter(static_cast<double>(voxels) * iterations, benchmark::Counter::kIsRate);
  state.counters["triangles/s"] = benchmark::Counter(static_cast<double>(mesh->triangles.size()) * iterations,
                                                     benchmark::Counter::kIsRate);
  state.counters["hits/voxel"] = static_cast<double>(stats.hits) / static_cast<double>(voxels);
  state.counters["cand/hit"] = static_cast<double>(stats.candidates) / static_cast<double>(stats.hits);
}

// Args: {resolution, threads (0 = all hardware threads)}.
BENCHMARK_CAPTURE(BM_Voxelize, bunny, std::string("stanford-bunny.obj"))
    ->ArgNames({"R", "threads"})
    ->Args({256, 0})
    ->Args({1024, 1})
    ->Args({1024, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Voxelize, fandisk, std::string("fandisk.obj"))
    ->ArgNames({"R", "threads"})
    ->Args({1024, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
