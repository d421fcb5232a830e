// What oicenc and oicdec share: whole-file input ('-' is stdin), atomic output ('-' is stdout), the one-line
// error report, and a progress bar on a terminal.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "decoder/status.h"

namespace oic {

StatusOr<std::vector<uint8_t>> ReadInput(const std::string& path);

// Writes to a temporary file beside `path`, then renames it over `path`: readers never see a partial file and
// an error leaves nothing behind. '-' writes standard output in one go at the end.
Status WriteOutputAtomically(const std::string& path, std::span<const uint8_t> bytes);

// "oicenc: error: corrupt: ..." on stderr; returns the exit code to use.
int ReportError(const char* tool, const Status& status);

// 1234567 -> "1,234,567".
std::string WithThousands(uint64_t value);

// A stage-by-stage progress bar on stderr. It stays silent unless stderr is a terminal, the caller did not ask
// for quiet, and the work has lasted more than a second; it erases itself when done.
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
