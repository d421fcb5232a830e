// How the tools write their outputs (docs/reliability.md, "What the tools promise"):
// - a regular file, or a path that does not exist yet, is written to a temporary file beside it (created
//   exclusively, on the same file system) and renamed over it only when everything the run writes is ready;
// - what exists and is not a regular file (a character device such as /dev/null, a FIFO, a socket) cannot be
//   replaced, so it is written directly, after every file has been renamed into place;
// - '-' is standard output, written directly like a device.
// Several outputs commit together (CommitOutputs): if one fails, the files already renamed are put back as
// they were (a replaced file from a hard link kept aside until the end, a new one removed), so a failing run
// changes nothing it can take back. Temporaries and kept-aside links are removed when the process gets
// SIGINT, SIGTERM or SIGHUP (InstallOutputCleanup), and a later run removes the ones a killed run left beside
// its targets.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "decoder/status.h"

namespace oic {

class StagedOutput {
 public:
  enum class Kind { kFile, kDirect, kStandardOutput };

  // Opens `path` for writing as above. InvalidArgument for a folder; IoError naming the path when the
  // temporary file or the device cannot be opened.
  static StatusOr<StagedOutput> Create(const std::string& path);
  StagedOutput(StagedOutput&& other) noexcept;
  StagedOutput& operator=(StagedOutput&&) = delete;
  StagedOutput(const StagedOutput&) = delete;
  ~StagedOutput();  // removes the temporary file unless committed

  Kind kind() const { return kind_; }
  const std::string& path() const { return path_; }

  // Files: written now. Devices and standard output: held in memory up to kDirectHold bytes, so that they go
  // out after the files are in place; beyond that, written as they come.
  Status Write(std::span<const uint8_t> bytes);
  // Ends the writing of a file (its descriptor is closed, reporting a late write error); Commit does it too.
  Status Close();
  // This output alone: CommitOutputs of one.
  Status Commit();

  static constexpr size_t kDirectHold = size_t{64} << 20;

 private:
  friend Status CommitOutputs(std::span<StagedOutput> outputs);
  StagedOutput(Kind kind, std::string path, std::string temp, int fd);
  Status WriteThrough(std::span<const uint8_t> bytes);
  void Discard();

  Kind kind_ = Kind::kFile;
  std::string path_, temp_;  // temp_: the temporary file of a kFile output, "" once renamed or removed
  int fd_ = -1;
  std::vector<uint8_t> held_;  // kDirect and kStandardOutput: bytes not yet written
  bool committed_ = false;
  int temp_slot_ = -1;  // temp_'s place in the list of paths removed on a fatal signal
};

// Every output committed together: the files renamed over their targets (each replaced target kept aside by a
// hard link), then the direct outputs flushed; on the first failure everything renamed is put back, the rest
// discarded, and that failure returned. On success the kept-aside links are removed.
Status CommitOutputs(std::span<StagedOutput> outputs);

// StagedOutput in one piece.
Status WriteOutputAtomically(const std::string& path, std::span<const uint8_t> bytes);

// Checks, before any work is done, that `path` can be written: '-', an existing device or FIFO, or a path
// whose folder exists and can be written to and which is not itself a folder. InvalidArgument or IoError
// naming the option and the path ("--render '/nonexist/x.png': folder '/nonexist' does not exist").
Status CheckOutputDestination(const std::string& option, const std::string& path);

// Removes the temporaries and kept-aside links of StagedOutput when the process gets SIGINT, SIGTERM or
// SIGHUP, then dies of that signal as it would have. Call once, from main.
void InstallOutputCleanup();

}  // namespace oic
