#include "codec/ingest/file_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>

namespace oic {

StatusOr<std::vector<uint8_t>> ReadStreamBytes(std::FILE* file, const std::string& name) {
  std::vector<uint8_t> bytes;
  struct stat status {};
  const bool known = fstat(fileno(file), &status) == 0;
  // fopen opens a folder, whose end (on ext4 2^63 - 1) is no size to reserve.
  if (known && S_ISDIR(status.st_mode)) return IoError("cannot read '", name, "': ", std::strerror(EISDIR));
  // The size is only a hint (a pipe has none); the read loop is what counts.
  if (known && S_ISREG(status.st_mode) && std::fseek(file, 0, SEEK_END) == 0) {
    const long size = std::ftell(file);
    if (size > 0) bytes.reserve(static_cast<size_t>(size) + 1);  // + 1: the first read then sees the end
    std::rewind(file);
  }
  constexpr size_t kChunk = size_t{1} << 20;
  while (true) {
    const size_t old_size = bytes.size();
    // What is reserved, else another megabyte: resize touches every byte, and a small file must not cost a
    // megabyte of memory (start-up, docs/performance.md).
    const size_t want = bytes.capacity() > old_size ? bytes.capacity() - old_size : kChunk;
    bytes.resize(old_size + want);
    const size_t got = std::fread(bytes.data() + old_size, 1, want, file);
    bytes.resize(old_size + got);
    if (got < want) break;
  }
  if (std::ferror(file)) return IoError("cannot read '", name, "': ", std::strerror(errno));
  return bytes;
}

StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return IoError("cannot open '", path, "': ", std::strerror(errno));
  return ReadStreamBytes(file.get(), path);
}

}  // namespace oic
