#include "tools/tool_support.h"

#include "codec/ingest/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

namespace oic {

StatusOr<std::vector<uint8_t>> ReadInput(const std::string& path) {
  return path == "-" ? ReadStreamBytes(stdin, "standard input") : ReadFileBytes(path);
}

Status WriteOutputAtomically(const std::string& path, std::span<const uint8_t> bytes) {
  if (path == "-") {
    if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size() || std::fflush(stdout) != 0) {
      return IoError("cannot write standard output: ", std::strerror(errno));
    }
    return Status::Ok();
  }
  const std::filesystem::path target(path);
  // A fresh name beside the target (same file system, so the rename is atomic), created exclusively so a
  // planted file or link of that name is never followed.
  std::random_device random;
  std::filesystem::path temp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temp = target.parent_path() / (target.filename().string() + ".tmp." + std::to_string(getpid()) + "." +
                                   std::to_string(random()));
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) return IoError("cannot create a temporary file beside '", path, "': ", std::strerror(errno));
  std::error_code ignored;
  const uint8_t* data = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = errno;
      ::close(fd);
      std::filesystem::remove(temp, ignored);
      return IoError("cannot write '", path, "': ", std::strerror(error));
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  if (::close(fd) != 0) {
    const int error = errno;
    std::filesystem::remove(temp, ignored);
    return IoError("cannot write '", path, "': ", std::strerror(error));
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::filesystem::remove(temp, ignored);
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

void ProgressBar::Print(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  // The bar is drawn again at its next tick.
  std::fprintf(stderr, "%s%s\n", drawn_ ? "\r\033[K" : "", line.c_str());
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
