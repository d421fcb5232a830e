// Reference-view rasterizer speed (codec/views/rasterizer.h): the bunny mesh at 512^2 and 1024^2 seen by the
// first box6 camera (orthographic, +X) and the first sphere:24 camera (perspective), unlit and with specular;
// the sarah9 point cloud with splats one lattice cell wide. Wall time per view in ms (the mesh rasterizer
// uses two workers on large images); "covered" = pixels drawn. Run: build/bench/rasterizer_bench
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "codec/ingest/mesh_import.h"
#include "codec/ingest/ply_reader.h"
#include "codec/ingest/point_quantizer.h"
#include "codec/ingest/voxelizer.h"
#include "codec/views/camera_rig.h"
#include "codec/views/rasterizer.h"

namespace {

std::string ModelPath(const std::string& file) { return std::string(OIC_SHARED_MODELS_DIR) + "/" + file; }

// Loads each model once per process; nullptr (after reporting) when it cannot be read.
template <class T, class Load>
const T* LoadOnce(const std::string& file, benchmark::State& state, Load load) {
  static std::map<std::string, oic::StatusOr<T>> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    if (!std::filesystem::exists(ModelPath(file))) {
      state.SkipWithError(("model not found: " + ModelPath(file)).c_str());
      return nullptr;
    }
    it = cache.emplace(file, load(ModelPath(file))).first;
  }
  if (!it->second.ok()) {
    state.SkipWithError(it->second.status().ToString().c_str());
    return nullptr;
  }
  return &it->second.value();
}

enum Rig { kBox6 = 0, kSphere = 1 };

// The rig's first camera around the cube FitCubeMapping puts around the bounds (the BVO's cube).
oic::Camera FirstCamera(const std::array<std::array<double, 3>, 2>& bounds, int rig, uint32_t size) {
  const uint32_t resolution = 1024;
  const oic::CubeMapping mapping = oic::FitCubeMapping(bounds, resolution);
  const double side = mapping.scale * resolution;
  return rig == kBox6 ? oic::Box6Rig(mapping.origin, side, size)[0]
                      : oic::SphereRig(24, mapping.origin, side, size)[0];
}

size_t Covered(const oic::RenderedView& view) {
  size_t n = 0;
  for (float d : view.depth) n += d < std::numeric_limits<float>::infinity() ? 1 : 0;
  return n;
}

// The timed loop: one view per iteration; "covered" from the last.
template <class Render>
void TimeRenders(benchmark::State& state, Render render) {
  size_t covered = 0;
  for (auto _ : state) {
    oic::RenderedView view = render();
    covered = Covered(view);
    benchmark::DoNotOptimize(view.colour.rgba.data());
  }
  state.counters["covered"] = static_cast<double>(covered);
}

// Args: {image size, rig (0 box6, 1 sphere), specular}.
void BM_RenderMesh(benchmark::State& state, const std::string& file) {
  const oic::Mesh* mesh =
      LoadOnce<oic::Mesh>(file, state, [](const std::string& path) { return oic::ImportMeshFile(path); });
  if (mesh == nullptr) return;
  const oic::Camera camera = FirstCamera(oic::Bounds(*mesh), static_cast<int>(state.range(1)),
                                         static_cast<uint32_t>(state.range(0)));
  oic::Shading shading;
  shading.specular = state.range(2) != 0;
  TimeRenders(state, [&] { return oic::RenderMesh(*mesh, camera, shading); });
  state.counters["triangles"] = static_cast<double>(mesh->triangles.size());
}

// Args: {image size, rig}.
void BM_RenderPointCloud(benchmark::State& state, const std::string& file) {
  const oic::PointCloud* cloud = LoadOnce<oic::PointCloud>(file, state, oic::ReadPlyPointCloudFile);
  if (cloud == nullptr) return;
  const auto bounds = oic::Bounds(*cloud);
  const oic::Camera camera =
      FirstCamera(bounds, static_cast<int>(state.range(1)), static_cast<uint32_t>(state.range(0)));
  // One cell of the cloud's own ~9-bit lattice.
  double extent = 0;
  for (int k = 0; k < 3; ++k) extent = std::max(extent, bounds[1][k] - bounds[0][k]);
  const double point_size = extent / 512;
  TimeRenders(state, [&] { return oic::RenderPointCloud(*cloud, camera, point_size); });
  state.counters["points"] = static_cast<double>(cloud->positions.size());
}

BENCHMARK_CAPTURE(BM_RenderMesh, bunny, std::string("stanford-bunny.obj"))
    ->ArgNames({"size", "rig", "specular"})
    ->Args({512, kBox6, 0})
    ->Args({1024, kBox6, 0})
    ->Args({512, kSphere, 0})
    ->Args({1024, kSphere, 0})
    ->Args({1024, kSphere, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderPointCloud, sarah9, std::string("sarah9_frame0000_cwi9.ply"))
    ->ArgNames({"size", "rig"})
    ->Args({512, kBox6})
    ->Args({1024, kBox6})
    ->Args({1024, kSphere})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
