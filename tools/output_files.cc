#include "tools/output_files.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

namespace oic {
namespace {

namespace fs = std::filesystem;

// The paths to remove on a fatal signal. The one piece of process-wide state in the tools: a signal handler
// can reach nothing else. Slots hold heap copies of paths, set and cleared outside the handler; the handler
// only loads them and calls unlink, which is async-signal-safe. A run with more live temporaries than slots
// (a turntable of thousands of frames) leaves the rest to the next run's sweep.
class CleanupList {
 public:
  static CleanupList& Get() {
    static CleanupList list;
    return list;
  }
  // The slot holding a copy of `path`, or -1 when all are taken.
  int Add(const std::string& path) {
    char* copy = new char[path.size() + 1];
    std::memcpy(copy, path.c_str(), path.size() + 1);
    for (size_t i = 0; i < kSlots; ++i) {
      char* expected = nullptr;
      if (slots_[i].compare_exchange_strong(expected, copy)) return static_cast<int>(i);
    }
    delete[] copy;
    return -1;
  }
  void Remove(int slot) {
    if (slot < 0) return;
    delete[] slots_[static_cast<size_t>(slot)].exchange(nullptr);
  }
  void UnlinkAll() {  // from the signal handler
    for (auto& slot : slots_) {
      if (const char* path = slot.load()) ::unlink(path);
    }
  }

 private:
  static constexpr size_t kSlots = 8192;
  std::atomic<char*> slots_[kSlots] = {};
};

// A temporary or kept-aside file: its path, registered for removal on a fatal signal while it exists.
struct TrackedPath {
  std::string path;
  int slot = -1;
  void Track(std::string p) {
    path = std::move(p);
    slot = CleanupList::Get().Add(path);
  }
  void Forget() {
    CleanupList::Get().Remove(slot);
    slot = -1;
    path.clear();
  }
};

void OnFatalSignal(int signal_number) {
  CleanupList::Get().UnlinkAll();
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

// A fresh name beside `target`: "<name>.<tag>.<pid>.<random>".
std::string SideName(const fs::path& target, const char* tag, std::random_device& random) {
  return (target.parent_path() / (target.filename().string() + "." + tag + "." + std::to_string(::getpid()) +
                                  "." + std::to_string(random())))
      .string();
}

// Removes what a killed run left beside `target`: "<name>.tmp.<pid>.<n>" and "<name>.bak.<pid>.<n>" of a
// process that no longer exists. Anything else, and the files of live processes, stay.
void SweepStaleSideFiles(const fs::path& target) {
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string name = target.filename().string();
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const std::string entry = it->path().filename().string();
    if (entry.size() <= name.size() + 5 || entry.compare(0, name.size(), name) != 0) continue;
    const std::string_view rest = std::string_view(entry).substr(name.size());
    if (rest.substr(0, 5) != ".tmp." && rest.substr(0, 5) != ".bak.") continue;
    const std::string_view numbers = rest.substr(5);
    const size_t dot = numbers.find('.');
    if (dot == std::string_view::npos || dot + 1 >= numbers.size()) continue;
    long pid = 0;
    unsigned long long n = 0;
    const auto [p, pe] = std::from_chars(numbers.data(), numbers.data() + dot, pid);
    const auto [q, qe] = std::from_chars(numbers.data() + dot + 1, numbers.data() + numbers.size(), n);
    if (pe != std::errc() || p != numbers.data() + dot || qe != std::errc() ||
        q != numbers.data() + numbers.size() || pid <= 0) {
      continue;
    }
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) fs::remove(it->path(), error);
  }
}

Status WriteAll(int fd, std::span<const uint8_t> bytes, const std::string& name) {
  const uint8_t* data = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return IoError("cannot write ", name, ": ", std::strerror(n < 0 ? errno : EIO));
    data += n;
    left -= static_cast<size_t>(n);
  }
  return Status::Ok();
}

std::string Quoted(const std::string& path) { return "'" + path + "'"; }

}  // namespace

StagedOutput::StagedOutput(Kind kind, std::string path, std::string temp, int fd)
    : kind_(kind), path_(std::move(path)), temp_(std::move(temp)), fd_(fd) {}

StatusOr<StagedOutput> StagedOutput::Create(const std::string& path) {
  if (path == "-") {
    std::fflush(stdout);  // what stdio holds goes first
    return StagedOutput(Kind::kStandardOutput, path, "", STDOUT_FILENO);
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return InvalidArgument(Quoted(path), " is a folder");
    if (!S_ISREG(st.st_mode)) {
      // A device, FIFO or socket cannot be replaced by a file: written directly (a FIFO waits for its
      // reader).
      const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
      if (fd < 0) return IoError("cannot open ", Quoted(path), ": ", std::strerror(errno));
      return StagedOutput(Kind::kDirect, path, "", fd);
    }
  }
  const fs::path target(path);
  SweepStaleSideFiles(target);
  // Created exclusively, so a planted file or link of that name is never followed.
  // Each name is listed for removal before the file exists, so a signal never finds a file it does not know.
  std::random_device random;
  std::string temp;
  int fd = -1, slot = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temp = SideName(target, "tmp", random);
    slot = CleanupList::Get().Add(temp);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
      const int error = errno;
      CleanupList::Get().Remove(slot);
      errno = error;
      if (error != EEXIST) break;
    }
  }
  if (fd < 0)
    return IoError("cannot create a temporary file beside ", Quoted(path), ": ", std::strerror(errno));
  StagedOutput output(Kind::kFile, path, temp, fd);
  output.temp_slot_ = slot;
  return output;
}

StagedOutput::StagedOutput(StagedOutput&& other) noexcept
    : kind_(other.kind_),
      path_(std::move(other.path_)),
      temp_(std::exchange(other.temp_, {})),
      fd_(std::exchange(other.fd_, -1)),
      held_(std::move(other.held_)),
      committed_(std::exchange(other.committed_, true)),
      temp_slot_(std::exchange(other.temp_slot_, -1)) {}

StagedOutput::~StagedOutput() {
  if (!committed_) Discard();
}

void StagedOutput::Discard() {
  if (fd_ >= 0 && kind_ != Kind::kStandardOutput) ::close(fd_);
  fd_ = -1;
  held_.clear();
  if (!temp_.empty()) {
    std::error_code ignored;
    fs::remove(temp_, ignored);
    temp_.clear();
  }
  CleanupList::Get().Remove(std::exchange(temp_slot_, -1));
}

Status StagedOutput::WriteThrough(std::span<const uint8_t> bytes) {
  return WriteAll(fd_, bytes,
                  kind_ == Kind::kStandardOutput ? std::string("standard output") : Quoted(path_));
}

Status StagedOutput::Write(std::span<const uint8_t> bytes) {
  if (fd_ < 0) return IoError("cannot write ", Quoted(path_), ": already closed");
  if (kind_ == Kind::kFile) return WriteThrough(bytes);
  if (held_.size() + bytes.size() <= kDirectHold) {
    held_.insert(held_.end(), bytes.begin(), bytes.end());
    return Status::Ok();
  }
  OIC_RETURN_IF_ERROR(WriteThrough(held_));
  held_.clear();
  held_.shrink_to_fit();
  return WriteThrough(bytes);
}

Status StagedOutput::Close() {
  if (kind_ != Kind::kFile || fd_ < 0) return Status::Ok();
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) return IoError("cannot write ", Quoted(path_), ": ", std::strerror(errno));
  return Status::Ok();
}

Status StagedOutput::Commit() { return CommitOutputs(std::span<StagedOutput>(this, 1)); }

Status CommitOutputs(std::span<StagedOutput> outputs) {
  // What was renamed into place, to put back on a failure: the target's kept-aside link, or none when the
  // target did not exist.
  struct Renamed {
    StagedOutput* output;
    TrackedPath kept;
  };
  std::vector<Renamed> renamed;
  renamed.reserve(outputs.size());
  auto roll_back = [&](const Status& failure) {
    for (auto it = renamed.rbegin(); it != renamed.rend(); ++it) {
      std::error_code ignored;
      if (!it->kept.path.empty()) {
        fs::rename(it->kept.path, it->output->path_, ignored);
      } else {
        fs::remove(it->output->path_, ignored);
      }
      it->kept.Forget();
    }
    for (StagedOutput& output : outputs) {
      output.committed_ = false;
      output.Discard();
      output.committed_ = true;
    }
    return failure;
  };

  std::random_device random;
  for (StagedOutput& output : outputs) {
    if (output.kind_ != StagedOutput::Kind::kFile) continue;
    if (const Status closed = output.Close(); !closed.ok()) return roll_back(closed);
    Renamed entry{&output, {}};
    // The target as it was stays reachable under a second name until every output is in place.
    struct stat st {};
    if (::lstat(output.path_.c_str(), &st) == 0 && (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode))) {
      // link() does not follow a symbolic link: the link itself is what is kept and put back.
      entry.kept.Track(SideName(fs::path(output.path_), "bak", random));
      if (::link(output.path_.c_str(), entry.kept.path.c_str()) != 0) entry.kept.Forget();
    }
    std::error_code error;
    fs::rename(output.temp_, output.path_, error);
    if (error) {
      const Status failure =
          IoError("cannot rename the temporary file to ", Quoted(output.path_), ": ", error.message());
      std::error_code ignored;
      if (!entry.kept.path.empty()) fs::remove(entry.kept.path, ignored);
      entry.kept.Forget();
      return roll_back(failure);
    }
    output.temp_.clear();
    CleanupList::Get().Remove(std::exchange(output.temp_slot_, -1));
    renamed.push_back(std::move(entry));
  }
  // Devices and standard output last: what goes out there cannot be taken back.
  for (StagedOutput& output : outputs) {
    if (output.kind_ == StagedOutput::Kind::kFile) continue;
    Status written = output.WriteThrough(output.held_);
    output.held_.clear();
    if (written.ok() && output.kind_ == StagedOutput::Kind::kDirect) {
      if (::close(std::exchange(output.fd_, -1)) != 0) {
        written = IoError("cannot write ", Quoted(output.path_), ": ", std::strerror(errno));
      }
    }
    if (!written.ok()) return roll_back(written);
  }
  for (Renamed& entry : renamed) {
    std::error_code ignored;
    if (!entry.kept.path.empty()) fs::remove(entry.kept.path, ignored);
    entry.kept.Forget();
  }
  for (StagedOutput& output : outputs) output.committed_ = true;
  return Status::Ok();
}

Status WriteOutputAtomically(const std::string& path, std::span<const uint8_t> bytes) {
  OIC_ASSIGN_OR_RETURN(StagedOutput output, StagedOutput::Create(path));
  OIC_RETURN_IF_ERROR(output.Write(bytes));
  return output.Commit();
}

Status CheckOutputDestination(const std::string& option, const std::string& path) {
  if (path == "-") return Status::Ok();
  const std::string what = option + " " + Quoted(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return InvalidArgument(what, ": is a folder");
    if (!S_ISREG(st.st_mode)) {
      if (::access(path.c_str(), W_OK) != 0) return IoError(what, ": cannot write: ", std::strerror(errno));
      return Status::Ok();
    }
  } else if (errno != ENOENT) {
    return IoError(what, ": ", std::strerror(errno));
  }
  const fs::path parent = fs::path(path).parent_path();
  const std::string folder = parent.empty() ? "." : parent.string();
  if (::stat(folder.c_str(), &st) != 0) {
    return errno == ENOENT ? IoError(what, ": folder ", Quoted(folder), " does not exist")
                           : IoError(what, ": folder ", Quoted(folder), ": ", std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode)) return IoError(what, ": ", Quoted(folder), " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    return IoError(what, ": cannot write in folder ", Quoted(folder), ": ", std::strerror(errno));
  }
  return Status::Ok();
}

void InstallOutputCleanup() {
  CleanupList::Get();  // made now, not inside the handler
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction action {};
    action.sa_handler = OnFatalSignal;
    sigemptyset(&action.sa_mask);
    ::sigaction(signal_number, &action, nullptr);
  }
}

}  // namespace oic
