// startup_bench: what an oicdec or oicenc run costs before it does any real work (issue 14, item 5). Runs the
// built tools as child processes on tiny inputs made here (through bench/startup_probe.c, which measures each
// run) and reports, per command, the wall time (median and minimum of the runs), the CPU time (user + system,
// median) and the peak resident set (wait4's ru_maxrss), against the targets: oicdec under 10 ms and 5 MiB
// for
// --version, --info and decoding to PLY; oicenc under 20 ms. A bare /bin/true run the same way is the
// baseline (the ratio column), since absolute times on a shared machine move.
//
//   build/bench/startup_bench [--runs N]
// The tools are the build's (paths from CMake); the environment variables OIC_OICDEC and OIC_OICENC name
// others (another build, for a before/after comparison). A tool that is absent is skipped with a note.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "codec/encoders/image_encoder.h"

namespace {

namespace fs = std::filesystem;

struct Sample {
  double wall_ms = 0, cpu_ms = 0;
  long max_rss_kib = 0;
  int status = -1;
};

// One run of argv through startup_probe, which measures it (bench/startup_probe.c says why).
Sample RunOnce(const std::string& probe, const std::vector<std::string>& argv) {
  std::string command = "'" + probe + "'";
  for (const std::string& a : argv) command += " '" + a + "'";
  Sample sample;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return sample;
  long long wall_ns = 0, cpu_ns = 0;
  if (std::fscanf(pipe, "%lld %lld %ld %d", &wall_ns, &cpu_ns, &sample.max_rss_kib, &sample.status) != 4) {
    sample.status = -1;
  }
  pclose(pipe);
  sample.wall_ms = static_cast<double>(wall_ns) / 1e6;
  sample.cpu_ms = static_cast<double>(cpu_ns) / 1e6;
  return sample;
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

struct Result {
  double median_ms = 0, min_ms = 0, cpu_ms = 0;
  long max_rss_kib = 0;
  bool ok = false;
};

Result Measure(const std::string& probe, const std::vector<std::string>& argv, int runs) {
  RunOnce(probe, argv);  // warm the page cache
  std::vector<double> wall, cpu;
  Result result;
  result.ok = true;
  for (int i = 0; i < runs; ++i) {
    const Sample s = RunOnce(probe, argv);
    result.ok = result.ok && s.status == 0;
    wall.push_back(s.wall_ms);
    cpu.push_back(s.cpu_ms);
    result.max_rss_kib = std::max(result.max_rss_kib, s.max_rss_kib);
  }
  result.median_ms = Median(wall);
  result.min_ms = *std::min_element(wall.begin(), wall.end());
  result.cpu_ms = Median(cpu);
  return result;
}

std::string ToolPath(const char* variable, const char* built) {
  const char* named = std::getenv(variable);
  return named != nullptr && named[0] != '\0' ? named : built;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The inputs: a 1,000-point cloud, a textured quad (OBJ + MTL + 16x16 PNG).
void MakeInputs(const fs::path& dir) {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  for (int i = 0; i < 1000; ++i) {
    ply += std::to_string(i % 10) + " " + std::to_string(i / 10 % 10) + " " + std::to_string(i / 100) + "\n";
  }
  WriteText(dir / "small.ply", ply);
  WriteText(dir / "quad.obj",
            "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
            "usemtl textured\nf 1/1 2/2 3/3 4/4\n");
  WriteText(dir / "quad.mtl", "newmtl textured\nKd 1 1 1\nmap_Kd tex.png\n");
  std::vector<uint8_t> pixels(16 * 16 * 3);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<uint8_t>(i * 37);
  const std::vector<uint8_t> png = oic::EncodePng(16, 16, 3, pixels).value();
  std::ofstream(dir / "tex.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
}

struct Row {
  std::string label;
  std::vector<std::string> argv;
  double target_ms;   // 0: none
  double target_mib;  // 0: none
};

}  // namespace

int main(int argc, char** argv) {
  int runs = 21;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::max(1, std::atoi(argv[i + 1]));
  }
  const std::string oicdec = ToolPath("OIC_OICDEC", OIC_BENCH_OICDEC);
  const std::string oicenc = ToolPath("OIC_OICENC", OIC_BENCH_OICENC);
  if (!fs::exists(oicdec) || !fs::exists(oicenc)) {
    std::printf("startup_bench: skipped: no %s or %s (build the tools, or set OIC_OICDEC and OIC_OICENC)\n",
                oicdec.c_str(), oicenc.c_str());
    return 0;
  }
  const fs::path dir = fs::temp_directory_path() / ("oic_startup_bench_" + std::to_string(getpid()));
  fs::create_directories(dir);
  MakeInputs(dir);
  const std::string small = (dir / "small.oic").string();
  // The small stream: a torus at R = 64 with its six 64x64 JPEG views.
  if (RunOnce(OIC_BENCH_PROBE, {oicenc, "--example", "torus", "-r", "64", "-q", "-o", small}).status != 0) {
    std::printf("startup_bench: %s cannot make %s\n", oicenc.c_str(), small.c_str());
    return 1;
  }
  std::printf(
      "oicdec %s\noicenc %s\nsmall.oic: %ju bytes; %d runs each (after one warm-up), wall time median and "
      "minimum, peak RSS the largest of the runs\n\n",
      oicdec.c_str(), oicenc.c_str(), static_cast<uintmax_t>(fs::file_size(small)), runs);
  const std::string out = (dir / "x").string();
  const std::vector<Row> rows = {
      {"/bin/true (baseline)", {"/bin/true"}, 0, 0},
      {"oicdec --version", {oicdec, "--version"}, 10, 5},
      {"oicdec --info small.oic", {oicdec, "--info", small}, 10, 5},
      {"oicdec small.oic -o x.ply --no-colour",
       {oicdec, small, "-o", out + ".ply", "--no-colour", "-q"},
       10,
       5},
      // With colour the voxels' best views are found first: work, not start-up; no target.
      {"oicdec small.oic -o x.ply (coloured from the 6 views)",
       {oicdec, small, "-o", out + ".ply", "-q"},
       0,
       0},
      {"oicenc --version", {oicenc, "--version"}, 20, 0},
      {"oicenc small.ply -o x.oic --no-images",
       {oicenc, (dir / "small.ply").string(), "-o", out + ".oic", "--no-images", "-q"},
       20,
       0},
      {"oicenc quad.obj (PNG texture) -r 32 --image-size 32",
       {oicenc, (dir / "quad.obj").string(), "-r", "32", "--image-size", "32", "-o", out + "t.oic", "-q"},
       20,
       0},
  };
  // Issue 14 item 6: the whole decode of a large geometry-only stream to a binary PLY.
  const fs::path bunny10 = fs::path(OIC_SHARED_MODELS_DIR) / ".." / "voxelized" / "bunny10.oic";
  std::vector<Row> all_rows = rows;
  if (fs::exists(bunny10)) {
    all_rows.push_back({"oicdec bunny10.oic -o x.ply (3,231,367 voxels, 38.8 MB PLY)",
                        {oicdec, bunny10.string(), "-o", out + "b.ply", "-q"},
                        150,
                        0});
  } else {
    std::printf("(no %s: the bunny10 row is skipped)\n", bunny10.string().c_str());
  }
  std::printf(
      "| command | wall median ms | wall min ms | CPU median ms | wall ratio to baseline | peak RSS MiB | "
      "target | met (min wall, RSS) |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  double baseline = 0;
  bool all_met = true;
  for (const Row& row : all_rows) {
    const Result r = Measure(OIC_BENCH_PROBE, row.argv, runs);
    if (baseline == 0) baseline = r.median_ms;
    const double mib = static_cast<double>(r.max_rss_kib) / 1024.0;
    std::string target = "-", met = "-";
    if (row.target_ms > 0) {
      target = "< " + std::to_string(static_cast<int>(row.target_ms)) + " ms";
      // The minimum is the run least disturbed by the rest of a shared machine.
      bool ok = r.min_ms < row.target_ms;
      if (row.target_mib > 0) {
        target += ", < " + std::to_string(static_cast<int>(row.target_mib)) + " MiB";
        ok = ok && mib < row.target_mib;
      }
      met = !r.ok ? "FAILED (exit status)" : ok ? "yes" : "no";
      all_met = all_met && ok && r.ok;
    }
    std::printf("| `%s` | %.2f | %.2f | %.2f | %.1f | %.2f | %s | %s |\n", row.label.c_str(), r.median_ms,
                r.min_ms, r.cpu_ms, r.median_ms / baseline, mib, target.c_str(), met.c_str());
  }
  std::printf("\n%s\n", all_met ? "every target met" : "some target missed");
  std::error_code ec;
  fs::remove_all(dir, ec);
  return 0;
}
