#include "tools/tool_support.h"

#include "codec/ingest/file_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

namespace oic {

StatusOr<std::vector<uint8_t>> ReadInput(const std::string& path) {
  return path == "-" ? ReadStreamBytes(stdin, "standard input") : ReadFileBytes(path);
}

int ReportError(const char* tool, const Status& status) {
  std::fprintf(stderr, "%s: error: %s\n", tool, status.ToString().c_str());
  return 1;
}

void ReportWarning(const char* tool, const std::string& message) {
  std::fprintf(stderr, "%s: warning: %s\n", tool, message.c_str());
}

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).filename().extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

Status CheckOutputName(const std::string& option, const std::string& path,
                       std::initializer_list<const char*> extensions, const std::string& what) {
  const std::string ext = LowerExtension(path);
  if (path == "-" || ext.empty()) return Status::Ok();
  std::string names;
  for (const char* e : extensions) {
    if (ext == e) return Status::Ok();
    names += names.empty() ? "" : e == *(extensions.end() - 1) ? " or " : ", ";
    names += e;
  }
  return InvalidArgument(option, " '", path, "': ", what, "; expected a name ending in ", names);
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
  std::fprintf(stderr, "\r\033[K[%s] %d/%d %s  %.1fs", bar.c_str(), stage_, stage_count_, name_.c_str(),
               seconds);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace oic
