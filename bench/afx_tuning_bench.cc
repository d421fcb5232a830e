// The sweeps behind the `afx` constants (docs/afx-coding.md §4), on the data the encoder actually produces:
// the staged model's ideal cost (AfxModelCodeLengthBits, within 0.03 % of the coded size) for a grid of
// increments x rescale limits, and for several stage schedules. Prints markdown tables in a few seconds.
// Run: build/bench/afx_tuning_bench
#include <cstdio>
#include <initializer_list>
#include <string>
#include <vector>

#include "codec/encoders/afx_bvo_encoder.h"
#include "codec/ingest/ingest.h"
#include "decoder/afx_context_model.h"

namespace {

struct Data {
  std::string name;
  oic::Bvo bvo;
};

bool Load(const std::string& name, const std::string& file, uint32_t resolution, oic::Placement placement,
          std::vector<Data>& out) {
  oic::IngestOptions options;
  options.resolution = resolution;
  options.placement = placement;
  auto scene = oic::LoadSceneFile(std::string(OIC_SHARED_MODELS_DIR) + "/" + file, options);
  if (!scene.ok()) {
    std::fprintf(stderr, "skipping %s: %s\n", name.c_str(), scene.status().ToString().c_str());
    return false;
  }
  out.push_back(
      {name, oic::Bvo::FromMortonCodes(scene->voxels.resolution, std::move(scene->voxels.codes)).value()});
  return true;
}

void Row(const char* label, const oic::AfxModelConfig& config, const std::vector<Data>& data) {
  std::printf("| %s |", label);
  double sum = 0;
  for (const Data& d : data) {
    const double bpov = oic::AfxModelCodeLengthBits(d.bvo.nodes(), d.bvo.depth(), config) /
                        static_cast<double>(d.bvo.voxel_count());
    sum += bpov;
    std::printf(" %.4f |", bpov);
  }
  std::printf(" %.4f |\n", sum / static_cast<double>(data.size()));
}

void Header(const char* first, const std::vector<Data>& data) {
  std::printf("| %s |", first);
  for (const Data& d : data) std::printf(" %s |", d.name.c_str());
  std::printf(" mean |\n|---|");
  for (size_t i = 0; i <= data.size(); ++i) std::printf("---|");
  std::printf("\n");
}

}  // namespace

int main() {
  std::vector<Data> data;
  Load("sarah9 R=512", "sarah9_frame0000_cwi9.ply", 512, oic::Placement::kIntegerGrid, data);
  Load("bunny R=1024", "stanford-bunny.obj", 1024, oic::Placement::kFit, data);
  Load("fandisk R=1024", "fandisk.obj", 1024, oic::Placement::kFit, data);
  Load("bunny R=256", "stanford-bunny.obj", 256, oic::Placement::kFit, data);
  if (data.empty()) {
    std::fprintf(stderr, "no models in %s\n", OIC_SHARED_MODELS_DIR);
    return 1;
  }
  std::printf(
      "Increment x rescale limit (stages %llu / %llu, initial count %d), bits per occupied voxel:\n\n",
      static_cast<unsigned long long>(oic::kAfxStage1End),
      static_cast<unsigned long long>(oic::kAfxStage2End), oic::kAfxInitialCount);
  Header("increment / limit", data);
  for (const uint16_t increment : std::initializer_list<uint16_t>{16, 32, 64, 128}) {
    for (const uint16_t limit : std::initializer_list<uint16_t>{4096, 8192, 16384, 32768}) {
      oic::AfxModelConfig config = oic::kAfxModelConfig;
      config.frequency.increment = increment;
      config.frequency.limit = limit;
      const std::string label =
          std::to_string(increment) + " / " + std::to_string(limit) +
          (increment == oic::kAfxIncrement && limit == oic::kAfxRescaleLimit ? " (chosen)" : "");
      Row(label.c_str(), config, data);
    }
  }
  std::printf("\nStage schedule (increment %d, limit %d):\n\n", oic::kAfxIncrement, oic::kAfxRescaleLimit);
  Header("stage 1 / stage 2 end", data);
  const std::pair<uint64_t, uint64_t> schedules[] = {{1, 1},      {256, 1024},  {512, 512},
                                                     {512, 2560}, {1024, 5120}, {2048, 10240}};
  for (const auto& [stage1, stage2] : schedules) {
    oic::AfxModelConfig config = oic::kAfxModelConfig;
    config.stage1_end = stage1;
    config.stage2_end = stage2;
    const std::string label =
        std::to_string(stage1) + " / " + std::to_string(stage2) +
        (stage1 == oic::kAfxStage1End && stage2 == oic::kAfxStage2End ? " (chosen)" : "");
    Row(label.c_str(), config, data);
  }
  return 0;
}
