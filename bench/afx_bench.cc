// `afx` BVO entropy coding (codec/encoders/afx_bvo_encoder.h, decoder/afx_bvo_decoder.h): encode and decode
// throughput, and beside it the machine-independent figures: achieved bits per occupied voxel (bpov), the KT
// ideal of the same (final-stage) context model, the staged integer model's own cost, the range coder's
// overhead, raw node bytes and zlib -9 of the raw node bytes. Run: build/bench/afx_bench   (figures in
// docs/afx-coding.md)
#include <benchmark/benchmark.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "codec/encoders/afx_bvo_encoder.h"
#include "codec/ingest/ingest.h"
#include "decoder/afx_bvo_decoder.h"
#include "decoder/bvo.h"

namespace {

// Voxels whose centre lies at distance [r - 1, r) from the cube's centre (distances doubled: integers only).
std::vector<oic::Voxel> SphereShell(uint32_t resolution, uint32_t radius) {
  const int64_t n = resolution;
  const int64_t lo = 4 * int64_t{radius - 1} * (radius - 1);
  const int64_t hi = 4 * int64_t{radius} * radius;
  std::vector<oic::Voxel> voxels;
  for (int64_t x = 0; x < n; ++x) {
    for (int64_t y = 0; y < n; ++y) {
      const int64_t dx = 2 * x + 1 - n, dy = 2 * y + 1 - n;
      const int64_t a = dx * dx + dy * dy;
      if (a >= hi) continue;
      // |dz| in [sqrt(lo - a), sqrt(hi - a)); scan the two short runs near the roots.
      const auto root = [](int64_t v) {
        return v <= 0 ? int64_t{0} : static_cast<int64_t>(std::sqrt(static_cast<double>(v)));
      };
      const int64_t dz_lo = std::max<int64_t>(0, root(lo - a) - 2), dz_hi = root(hi - a) + 2;
      for (int64_t dz = dz_lo; dz <= dz_hi; ++dz) {
        const int64_t d = a + dz * dz;
        if (d < lo || d >= hi || ((dz + n + 1) & 1)) continue;  // dz = 2z + 1 - n has the parity of n + 1
        for (const int64_t s : {dz, -dz}) {
          const int64_t z = (s + n - 1) / 2;
          if (s == -dz && dz == 0) continue;
          voxels.push_back({static_cast<uint32_t>(x), static_cast<uint32_t>(y), static_cast<uint32_t>(z)});
        }
      }
    }
  }
  return voxels;
}

struct Dataset {
  oic::Bvo bvo;
  std::vector<uint8_t> stream;
  std::string error;  // empty when the data set was built
};

struct DatasetSpec {
  const char* model;  // a file in OIC_SHARED_MODELS_DIR, or nullptr for a procedural sphere shell
  uint32_t resolution;
  oic::Placement placement;
};

// The data sets, by id; the real models go through the encoder's own ingest (oicenc's voxels exactly).
constexpr DatasetSpec kDatasets[] = {
    {nullptr, 256, oic::Placement::kFit},
    {nullptr, 1024, oic::Placement::kFit},
    {"sarah9_frame0000_cwi9.ply", 512, oic::Placement::kIntegerGrid},
    {"stanford-bunny.obj", 256, oic::Placement::kFit},
    {"stanford-bunny.obj", 1024, oic::Placement::kFit},
    {"fandisk.obj", 256, oic::Placement::kFit},
    {"fandisk.obj", 1024, oic::Placement::kFit},
};

const Dataset& GetDataset(int id) {
  static std::map<int, Dataset> datasets;
  auto [it, inserted] = datasets.try_emplace(id);
  Dataset& d = it->second;
  if (!inserted) return d;
  const DatasetSpec& spec = kDatasets[id];
  oic::StatusOr<oic::Bvo> bvo = oic::Status::Ok();
  if (!spec.model) {
    bvo = oic::Bvo::FromVoxels(spec.resolution, SphereShell(spec.resolution, spec.resolution * 115 / 256));
  } else {
    oic::IngestOptions options;
    options.resolution = spec.resolution;
    options.placement = spec.placement;
    auto scene = oic::LoadSceneFile(std::string(OIC_SHARED_MODELS_DIR) + "/" + spec.model, options);
    if (!scene.ok()) {
      d.error = scene.status().ToString();
      return d;
    }
    bvo = oic::Bvo::FromMortonCodes(scene->voxels.resolution, std::move(scene->voxels.codes));
  }
  if (!bvo.ok()) {
    d.error = bvo.status().ToString();
    return d;
  }
  d.bvo = std::move(bvo).value();
  d.stream = oic::EncodeAfxBvo(d.bvo.nodes(), d.bvo.depth());
  return d;
}

void SetCounters(benchmark::State& state, const Dataset& d) {
  const double voxels = static_cast<double>(d.bvo.voxel_count());
  const double nodes = static_cast<double>(d.bvo.node_count());
  const double coded = 8.0 * static_cast<double>(d.stream.size());
  const double kt = oic::AfxIdealCodeLengthBits(d.bvo.nodes(), d.bvo.depth());
  const double model = oic::AfxModelCodeLengthBits(d.bvo.nodes(), d.bvo.depth());
  uLongf zlib_size = compressBound(static_cast<uLong>(d.bvo.node_count()));
  std::vector<Bytef> z(zlib_size);
  compress2(z.data(), &zlib_size, d.bvo.nodes().data(), static_cast<uLong>(d.bvo.node_count()), 9);
  state.counters["nodes/s"] = benchmark::Counter(nodes, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["voxels/s"] = benchmark::Counter(voxels, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["voxels"] = voxels;
  state.counters["nodes"] = nodes;
  state.counters["bpov"] = coded / voxels;
  state.counters["kt_bpov"] = kt / voxels;
  state.counters["model_bpov"] = model / voxels;
  state.counters["vs_kt_%"] = 100.0 * (coded / kt - 1.0);         // coded size over the KT ideal
  state.counters["coder_ovh_%"] = 100.0 * (coded / model - 1.0);  // range coder over its own model's cost
  state.counters["raw_bpov"] = 8.0 * nodes / voxels;
  state.counters["zlib9_bpov"] = 8.0 * static_cast<double>(zlib_size) / voxels;
}

// The dataset, or nullptr once the benchmark is skipped with its error.
const Dataset* DatasetOrSkip(benchmark::State& state, int id) {
  const Dataset& d = GetDataset(id);
  if (d.error.empty()) return &d;
  state.SkipWithError(d.error.c_str());
  return nullptr;
}

void BM_AfxEncode(benchmark::State& state, int id) {
  const Dataset* dataset = DatasetOrSkip(state, id);
  if (dataset == nullptr) return;
  const Dataset& d = *dataset;
  for (auto _ : state) {
    std::vector<uint8_t> stream = oic::EncodeAfxBvo(d.bvo.nodes(), d.bvo.depth());
    benchmark::DoNotOptimize(stream.data());
  }
  SetCounters(state, d);
}

void BM_AfxDecode(benchmark::State& state, int id) {
  const Dataset* dataset = DatasetOrSkip(state, id);
  if (dataset == nullptr) return;
  const Dataset& d = *dataset;
  for (auto _ : state) {
    auto nodes = oic::DecodeAfxBvo(d.stream, d.bvo.depth(), d.bvo.node_count(), oic::DecodeLimits{});
    if (!nodes.ok()) {
      state.SkipWithError(nodes.status().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(nodes->data());
  }
  SetCounters(state, d);
}

#define OIC_AFX_BENCHMARKS(name, id)                                        \
  BENCHMARK_CAPTURE(BM_AfxEncode, name, id)->Unit(benchmark::kMillisecond); \
  BENCHMARK_CAPTURE(BM_AfxDecode, name, id)->Unit(benchmark::kMillisecond)
OIC_AFX_BENCHMARKS(shell_R256, 0);
OIC_AFX_BENCHMARKS(shell_R1024, 1);
OIC_AFX_BENCHMARKS(sarah9_R512_integer_grid, 2);
OIC_AFX_BENCHMARKS(bunny_R256, 3);
OIC_AFX_BENCHMARKS(bunny_R1024, 4);
OIC_AFX_BENCHMARKS(fandisk_R256, 5);
OIC_AFX_BENCHMARKS(fandisk_R1024, 6);

}  // namespace

BENCHMARK_MAIN();
