#include "codec/ingest/file_io.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>

namespace oic {

StatusOr<std::vector<uint8_t>> ReadStreamBytes(std::FILE* file, const std::string& name) {
  std::vector<uint8_t> bytes;
  // The size is only a hint (it fails on pipes); the read loop is what counts.
  if (std::fseek(file, 0, SEEK_END) == 0) {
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
