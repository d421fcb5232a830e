// What oicenc and oicdec share: whole-file input ('-' is stdin), atomic output ('-' is stdout), the one-line
// error report, and a progress bar on a terminal.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <initializer_list>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "decoder/status.h"
#include "tools/output_files.h"

namespace oic {

StatusOr<std::vector<uint8_t>> ReadInput(const std::string& path);

// "oicenc: error: corrupt: ..." on stderr; returns the exit code to use.
int ReportError(const char* tool, const Status& status);

// "oicenc: warning: ..." on stderr.
void ReportWarning(const char* tool, const std::string& message);

// The extension of a file name, lower case, with its dot ("" when there is none): "a/B.PLY" -> ".ply".
std::string LowerExtension(const std::string& path);

// An output name must say what is written in it: `path` ends in one of `extensions` (any case), or has no
// extension at all, or is '-'. Otherwise InvalidArgument: "-o 'dec.obj': oicdec writes PLY point clouds;
// expected a name ending in .ply".
Status CheckOutputName(const std::string& option, const std::string& path,
                       std::initializer_list<const char*> extensions, const std::string& what);

// 1234567 -> "1,234,567".
std::string WithThousands(uint64_t value);

// A stage-by-stage progress bar on stderr. It stays silent unless stderr is a terminal, the caller did not
// ask for quiet, and the work has lasted more than a second; it erases itself when done.
class ProgressBar {
 public:
  ProgressBar(int stage_count, bool quiet);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void Stage(const std::string& name);
  // One line on stderr, on a line of its own even while the bar is drawn.
  void Print(const std::string& line);
  void Done();

 private:
  void Run();
  void Draw();

  const int stage_count_;
  const bool enabled_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::mutex mutex_;
  std::condition_variable wake_;
  int stage_ = 0;
  std::string name_;
  bool done_ = false;
  bool drawn_ = false;
  std::thread thread_;
};

}  // namespace oic
