// The whole OctreeImage stream of the shared models: where the bytes go (BVO, TBVO, images, alpha planes) for
// the box6 and sphere:24 rigs at two JPEG qualities, and how long building (render + TBVO choice) and
// encoding take. Every configuration is what `oicenc MODEL -r R --cameras RIG --quality Q --tbvo` writes.
// Run: build/bench/octree_image_bench   (figures in docs/performance.md)
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <string>

#include "codec/encoders/octree_image_encoder.h"
#include "codec/ingest/ingest.h"
#include "codec/views/octree_image_builder.h"

namespace {

struct Config {
  const char* model;
  uint32_t resolution;
  oic::Placement placement;
  const char* rig;
  int quality;
};

struct Built {
  std::string error;
  oic::OctreeImage image;
  double build_ms = 0;
};

// Built once per (model, resolution, rig): the quality only changes the encoding.
const Built& GetBuilt(const Config& c) {
  static std::map<std::string, Built> cache;
  const std::string key = std::string(c.model) + std::to_string(c.resolution) + c.rig;
  auto [it, inserted] = cache.try_emplace(key);
  Built& b = it->second;
  if (!inserted) return b;
  oic::IngestOptions ingest;
  ingest.resolution = c.resolution;
  ingest.placement = c.placement;
  auto scene = oic::LoadSceneFile(std::string(OIC_SHARED_MODELS_DIR) + "/" + c.model, ingest);
  if (!scene.ok()) {
    b.error = scene.status().ToString();
    return b;
  }
  oic::ViewOptions views;
  views.rig = oic::ParseRigSpec(c.rig).value();
  views.tbvo = true;
  const auto start = std::chrono::steady_clock::now();
  auto image = oic::BuildOctreeImage(*scene, views);
  b.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!image.ok()) {
    b.error = image.status().ToString();
    return b;
  }
  b.image = std::move(image).value();
  return b;
}

void BM_Stream(benchmark::State& state, Config c) {
  const Built& b = GetBuilt(c);
  if (!b.error.empty()) {
    state.SkipWithError(b.error.c_str());
    return;
  }
  oic::EncodeOptions options;
  options.jpeg_quality = c.quality;
  oic::EncodeStats stats;
  for (auto _ : state) {
    auto stream = oic::EncodeOctreeImage(b.image, options, &stats);
    if (!stream.ok()) {
      state.SkipWithError(stream.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(stream->data());
  }
  const double voxels = static_cast<double>(b.image.bvo.voxel_count());
  state.counters["voxels"] = voxels;
  state.counters["images"] = static_cast<double>(b.image.cameras.size());
  state.counters["total_KiB"] = static_cast<double>(stats.total_bytes) / 1024.0;
  state.counters["bvo_KiB"] = static_cast<double>(stats.bvo_bytes) / 1024.0;
  state.counters["tbvo_KiB"] = static_cast<double>(stats.tbvo_bytes) / 1024.0;
  state.counters["images_KiB"] = static_cast<double>(stats.image_bytes) / 1024.0;
  state.counters["alpha_KiB"] = static_cast<double>(stats.alpha_bytes) / 1024.0;
  state.counters["total_bpov"] = 8.0 * static_cast<double>(stats.total_bytes) / voxels;
  state.counters["tbvo_bpov"] = 8.0 * static_cast<double>(stats.tbvo_bytes) / voxels;
  state.counters["build_ms"] = b.build_ms;
}

#define OIC_STREAM(name, ...) \
  BENCHMARK_CAPTURE(BM_Stream, name, Config{__VA_ARGS__})->Unit(benchmark::kMillisecond)->Iterations(1)
OIC_STREAM(bunny_R1024_box6_q90, "stanford-bunny.obj", 1024, oic::Placement::kFit, "box6", 90);
OIC_STREAM(bunny_R1024_box6_q75, "stanford-bunny.obj", 1024, oic::Placement::kFit, "box6", 75);
OIC_STREAM(bunny_R1024_sphere24_q90, "stanford-bunny.obj", 1024, oic::Placement::kFit, "sphere:24", 90);
OIC_STREAM(bunny_R1024_sphere24_q75, "stanford-bunny.obj", 1024, oic::Placement::kFit, "sphere:24", 75);
OIC_STREAM(fandisk_R1024_box6_q90, "fandisk.obj", 1024, oic::Placement::kFit, "box6", 90);
OIC_STREAM(fandisk_R1024_box6_q75, "fandisk.obj", 1024, oic::Placement::kFit, "box6", 75);
OIC_STREAM(fandisk_R1024_sphere24_q90, "fandisk.obj", 1024, oic::Placement::kFit, "sphere:24", 90);
OIC_STREAM(fandisk_R1024_sphere24_q75, "fandisk.obj", 1024, oic::Placement::kFit, "sphere:24", 75);
OIC_STREAM(sarah9_R512_box6_q90, "sarah9_frame0000_cwi9.ply", 512, oic::Placement::kIntegerGrid, "box6", 90);
OIC_STREAM(sarah9_R512_box6_q75, "sarah9_frame0000_cwi9.ply", 512, oic::Placement::kIntegerGrid, "box6", 75);
OIC_STREAM(sarah9_R512_sphere24_q90, "sarah9_frame0000_cwi9.ply", 512, oic::Placement::kIntegerGrid,
           "sphere:24", 90);
OIC_STREAM(sarah9_R512_sphere24_q75, "sarah9_frame0000_cwi9.ply", 512, oic::Placement::kIntegerGrid,
           "sphere:24", 75);

}  // namespace

BENCHMARK_MAIN();
