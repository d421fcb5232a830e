// The reference renderer on the Stanford bunny at about 10^5, 10^6 and 10^7 voxels (R = 180, 560, 1800; six
// box views at 512 x 512): preprocessing, and frames per second at 512^2 and 1024^2 in every mode, on one
// thread and on all cores. The view is the default orbit (azimuth 30, elevation 20, perspective, the object's
// bounding sphere filling the frame), so the 10^7 model is drawn mostly at a level-of-detail cut.
// Run: build/bench/render_bench   (figures in docs/performance.md; --benchmark_filter=R560 for one model)
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <string>

#include "codec/ingest/ingest.h"
#include "codec/views/octree_image_builder.h"
#include "decoder/parallel_for.h"
#include "renderer/frame_renderer.h"
#include "renderer/preprocess.h"
#include "renderer/view_camera.h"

namespace {

struct Prepared {
  std::string error;
  oic::OctreeImage image;
  oic::RenderModel model;
  double build_ms = 0, preprocess_ms = 0;
};

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

const Prepared& GetPrepared(uint32_t resolution) {
  static std::map<uint32_t, Prepared> cache;
  auto [it, inserted] = cache.try_emplace(resolution);
  Prepared& p = it->second;
  if (!inserted) return p;
  oic::IngestOptions ingest;
  ingest.resolution = resolution;
  auto scene = oic::LoadSceneFile(std::string(OIC_SHARED_MODELS_DIR) + "/stanford-bunny.obj", ingest);
  if (!scene.ok()) {
    p.error = scene.status().ToString();
    return p;
  }
  oic::ViewOptions views;
  views.image_size = 512;
  auto start = std::chrono::steady_clock::now();
  auto image = oic::BuildOctreeImage(*scene, views);
  p.build_ms = MsSince(start);
  if (!image.ok()) {
    p.error = image.status().ToString();
    return p;
  }
  p.image = std::move(image).value();
  start = std::chrono::steady_clock::now();
  auto model = oic::PreprocessOctreeImage(p.image);
  p.preprocess_ms = MsSince(start);
  if (!model.ok()) {
    p.error = model.status().ToString();
    return p;
  }
  p.model = std::move(model).value();
  return p;
}

void BM_Preprocess(benchmark::State& state, uint32_t resolution, unsigned threads) {
  const Prepared& p = GetPrepared(resolution);
  if (!p.error.empty()) {
    state.SkipWithError(p.error.c_str());
    return;
  }
  oic::PreprocessOptions options;
  options.threads = threads;
  for (auto _ : state) {
    auto model = oic::PreprocessOctreeImage(p.image, options);
    benchmark::DoNotOptimize(model.ok());
  }
  state.counters["voxels"] = static_cast<double>(p.image.bvo.voxel_count());
  state.counters["cameras"] = static_cast<double>(p.image.cameras.size());
  state.counters["samples_per_voxel"] =
      static_cast<double>(p.model.samples.size()) / static_cast<double>(p.model.node_count());
}

void BM_Frame(benchmark::State& state, uint32_t resolution, uint32_t size, oic::RenderMode mode,
              unsigned threads) {
  const Prepared& p = GetPrepared(resolution);
  if (!p.error.empty()) {
    state.SkipWithError(p.error.c_str());
    return;
  }
  oic::OrbitView orbit;
  orbit.width = orbit.height = size;
  oic::RenderOptions options;
  options.camera = oic::OrbitCamera(oic::BoundsOf(p.model), orbit);
  options.mode = mode;
  options.threads = threads;
  oic::RenderStats stats;
  // One renderer for all the frames, as an animation or a turntable draws them: its buffers are allocated
  // (and their pages touched) once, which on this VM costs about 3 ms per MB.
  oic::FrameRenderer renderer;
  oic::Frame frame;
  for (auto _ : state) {
    const oic::Status status = renderer.Render(p.model, options, frame, &stats);
    if (!status.ok()) {
      state.SkipWithError(status.ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(frame.rgba.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["voxels"] = static_cast<double>(p.image.bvo.voxel_count());
  state.counters["splats"] = static_cast<double>(stats.splats);
  state.counters["covered"] = static_cast<double>(stats.covered_pixels);
  state.counters["nodes"] = static_cast<double>(stats.nodes_visited);
  state.counters["occluded"] = static_cast<double>(stats.occluded);
}

struct NamedMode {
  const char* name;
  oic::RenderMode mode;
};

const int kRegistered = [] {
  const unsigned all = oic::ResolveThreads(0);
  const NamedMode modes[] = {{"diffuse", {}},
                             {"view", {true, false, false}},
                             {"lit", {false, false, true}},
                             {"transparent", {false, true, false}}};
  for (uint32_t r : {180u, 560u, 1800u}) {
    for (unsigned threads : {1u, all}) {
      benchmark::RegisterBenchmark(
          ("BM_Preprocess/R" + std::to_string(r) + "/threads:" + std::to_string(threads)).c_str(),
          BM_Preprocess, r, threads)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(r > 1000 ? 1 : 3)
          ->UseRealTime();
    }
    for (uint32_t size : {512u, 1024u}) {
      for (const NamedMode& m : modes) {
        for (unsigned threads : {1u, all}) {
          const std::string name = "BM_Frame/R" + std::to_string(r) + "/" + std::to_string(size) + "/" +
                                   m.name + "/threads:" + std::to_string(threads);
          benchmark::RegisterBenchmark(name.c_str(), BM_Frame, r, size, m.mode, threads)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
        }
      }
    }
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
