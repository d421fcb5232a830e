// `afx` BVO entropy coding (codec/afx_bvo_encoder.h, decoder/afx_bvo_decoder.h): encode and decode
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
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "codec/afx_bvo_encoder.h"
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

// A minimal binary little-endian PLY vertex reader: float x, y, z among the vertex properties.
std::vector<oic::Voxel> LoadPlyVoxels(const std::string& path, uint32_t resolution) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t end = data.find("end_header\n");
  if (end == std::string::npos) return {};
  size_t count = 0, stride = 0;
  int offset[3] = {-1, -1, -1};
  bool in_vertex = false;
  size_t pos = 0;
  while (pos < end) {
    const size_t eol = data.find('\n', pos);
    const std::string line = data.substr(pos, eol - pos);
    pos = eol + 1;
    char type[32] = {}, name[32] = {};
    unsigned long n = 0;
    if (std::sscanf(line.c_str(), "element %31s %lu", name, &n) == 2) {
      in_vertex = std::strcmp(name, "vertex") == 0;
      if (in_vertex) count = n;
    } else if (in_vertex && std::sscanf(line.c_str(), "property %31s %31s", type, name) == 2) {
      const std::string t = type;
      const size_t size = (t == "float" || t == "int" || t == "uint" || t == "float32") ? 4
                          : (t == "double" || t == "float64")                           ? 8
                          : (t == "short" || t == "ushort")                             ? 2
                                                                                        : 1;
      for (int k = 0; k < 3; ++k) {
        if (name[0] == "xyz"[k] && name[1] == 0 && size == 4) offset[k] = static_cast<int>(stride);
      }
      stride += size;
    }
  }
  const size_t body = end + 11;
  if (offset[0] < 0 || offset[1] < 0 || offset[2] < 0 || data.size() < body + count * stride) return {};
  std::vector<oic::Voxel> voxels;
  voxels.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    uint32_t c[3];
    for (int k = 0; k < 3; ++k) {
      float f;
      std::memcpy(&f, data.data() + body + i * stride + offset[k], 4);
      const double v = std::floor(static_cast<double>(f) + 0.5);
      c[k] = static_cast<uint32_t>(std::clamp(v, 0.0, static_cast<double>(resolution - 1)));
    }
    voxels.push_back({c[0], c[1], c[2]});
  }
  return voxels;
}

struct Dataset {
  oic::Bvo bvo;
  std::vector<uint8_t> stream;
  bool ok = false;
};

const Dataset& GetDataset(int id) {
  static Dataset datasets[3];
  static bool built[3] = {false, false, false};
  Dataset& d = datasets[id];
  if (!built[id]) {
    built[id] = true;
    std::vector<oic::Voxel> voxels;
    uint32_t resolution = 0;
    if (id == 0) {
      resolution = 256;
      voxels = SphereShell(256, 115);
    } else if (id == 1) {
      resolution = 1024;
      voxels = SphereShell(1024, 460);
    } else {
      resolution = 512;
      voxels = LoadPlyVoxels(std::string(OIC_SHARED_MODELS_DIR) + "/sarah9_frame0000_cwi9.ply", resolution);
    }
    if (!voxels.empty()) {
      auto bvo = oic::Bvo::FromVoxels(resolution, voxels);
      if (bvo.ok()) {
        d.bvo = std::move(bvo).value();
        d.stream = oic::EncodeAfxBvo(d.bvo.nodes(), d.bvo.depth());
        d.ok = true;
      }
    }
  }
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
  state.counters["bpov"] = coded / voxels;
  state.counters["kt_bpov"] = kt / voxels;
  state.counters["model_bpov"] = model / voxels;
  state.counters["vs_kt_%"] = 100.0 * (coded / kt - 1.0);         // coded size over the KT ideal
  state.counters["coder_ovh_%"] = 100.0 * (coded / model - 1.0);  // range coder over its own model's cost
  state.counters["raw_bpov"] = 8.0 * nodes / voxels;
  state.counters["zlib9_bpov"] = 8.0 * static_cast<double>(zlib_size) / voxels;
}

void BM_AfxEncode(benchmark::State& state, int id) {
  const Dataset& d = GetDataset(id);
  if (!d.ok) {
    state.SkipWithError("model not found (OIC_SHARED_MODELS_DIR)");
    return;
  }
  for (auto _ : state) {
    std::vector<uint8_t> stream = oic::EncodeAfxBvo(d.bvo.nodes(), d.bvo.depth());
    benchmark::DoNotOptimize(stream.data());
  }
  SetCounters(state, d);
}

void BM_AfxDecode(benchmark::State& state, int id) {
  const Dataset& d = GetDataset(id);
  if (!d.ok) {
    state.SkipWithError("model not found (OIC_SHARED_MODELS_DIR)");
    return;
  }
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

BENCHMARK_CAPTURE(BM_AfxEncode, shell_R256, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AfxEncode, shell_R1024, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AfxEncode, sarah9_R512, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AfxDecode, shell_R256, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AfxDecode, shell_R1024, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AfxDecode, sarah9_R512, 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
