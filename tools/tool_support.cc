#include "tools/tool_support.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

namespace oic {

StatusOr<std::vector<uint8_t>> ReadInput(const std::string& path) {
  FILE* file = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
  if (!file) return IoError("cannot open '", path, "': ", std::strerror(errno));
  std::vector<uint8_t> bytes;
  uint8_t buffer[1 << 16];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) bytes.insert(bytes.end(), buffer, buffer + n);
  const bool failed = std::ferror(file) != 0;
  const int error = errno;
  if (file != stdin) std::fclose(file);
  if (failed) return IoError("cannot read '", path, "': ", std::strerror(error));
  return bytes;
}

Status WriteOutputAtomically(const std::string& path, std::span<const uint8_t> bytes) {
  if (path == "-") {
    if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size() || std::fflush(stdout) != 0) {
      return IoError("cannot write standard output: ", std::strerror(errno));
    }
    return Status::Ok();
  }
  const std::filesystem::path target(path);
  std::random_device random;
  const std::filesystem::path temp =
      target.parent_path() / (target.filename().string() + ".tmp." + std::to_string(getpid()) + "." +
                              std::to_string(random() % 1000000));
  FILE* file = std::fopen(temp.c_str(), "wb");
  if (!file) return IoError("cannot create '", temp.string(), "': ", std::strerror(errno));
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  const int write_error = errno;
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::filesystem::remove(temp);
    return IoError("cannot write '", path, "': ", std::strerror(written ? errno : write_error));
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::filesystem::remove(temp);
    return IoError("cannot rename the temporary file to '", path, "': ", ec.message());
  }
  return Status::Ok();
}

int ReportError(const char* tool, const Status& status) {
  std::fprintf(stderr, "%s: error: %s\n", tool, status.ToString().c_str());
  return 1;
}

std::string WithThousands(uint64_t value) {
  std::string digits = std::to_string(value), out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

ProgressBar::ProgressBar(int stage_count, bool quiet)
    : stage_count_(stage_count), enabled_(!quiet && isatty(STDERR_FILENO) == 1) {
  if (enabled_) thread_ = std::thread([this] { Run(); });
}

ProgressBar::~ProgressBar() { Done(); }

void ProgressBar::Stage(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++stage_;
  name_ = name;
}

void ProgressBar::Done() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_) return;
    done_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (drawn_) std::fputs("\r\033[K", stderr);
}

void ProgressBar::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (wake_.wait_for(lock, std::chrono::seconds(1), [this] { return done_; })) return;
  while (!done_) {
    Draw();
    wake_.wait_for(lock, std::chrono::milliseconds(200), [this] { return done_; });
  }
}

void ProgressBar::Draw() {
  constexpr int kWidth = 24;
  const int filled = stage_count_ > 0 ? kWidth * std::max(stage_ - 1, 0) / stage_count_ : 0;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r\033[K[%s] %d/%d %s  %.1fs", bar.c_str(), stage_, stage_count_, name_.c_str(), seconds);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace oic
