// What the PLY and PCD readers share: the lines of a text header and their words, numbers written as text,
// scalar values stored in binary in either byte order, and the wording of their errors. Internal to
// codec/ingest.
#pragma once

#include <bit>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "codec/ingest/file_io.h"
#include "codec/ingest/ply_reader.h"
#include "decoder/status.h"

namespace oic {

// \r too: files written on Windows end their lines in "\r\n".
inline bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsBlank(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !IsBlank(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// The whole of s is one number of type T.
template <class T>
bool ParseWhole(std::string_view s, T* value) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *value);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// The lines of a text header, one at a time, each without its '\n' (a "\r" before it is left for IsBlank).
class HeaderLines {
 public:
  explicit HeaderLines(std::span<const uint8_t> bytes)
      : data_(reinterpret_cast<const char*>(bytes.data())), size_(bytes.size()) {}

  // The next line; false at the end of the bytes.
  bool Next(std::string_view* line) {
    if (pos_ >= size_) return false;
    line_start_ = pos_;
    const void* newline = std::memchr(data_ + pos_, '\n', size_ - pos_);
    const size_t line_end =
        newline != nullptr ? static_cast<size_t>(static_cast<const char*>(newline) - data_) : size_;
    *line = std::string_view(data_ + pos_, line_end - pos_);
    pos_ = newline != nullptr ? line_end + 1 : size_;
    ++line_number_;
    return true;
  }
  size_t line_number() const { return line_number_; }  // 1-based, of the line Next gave last
  size_t line_start() const { return line_start_; }    // its first byte
  size_t next_offset() const { return pos_; }          // the first byte after it

 private:
  const char* data_;
  size_t size_;
  size_t pos_ = 0;
  size_t line_start_ = 0;
  size_t line_number_ = 0;
};

// Past the blank lines at p (whitespace and empty lines), counting their newlines into *line.
inline const char* SkipBlankLines(const char* p, const char* end, size_t* line) {
  for (; p != end; ++p) {
    if (*p == '\n') {
      ++*line;
    } else if (!IsBlank(*p)) {
      break;
    }
  }
  return p;
}

// ---------------------------------------------------------------------------------------------------------------
// Numbers as text.

// The word that starts at p, cut at 40 characters: what an error message quotes.
inline std::string_view TokenAt(const char* p, const char* end) {
  const char* token_end = p;
  while (token_end != end && !IsBlank(*token_end) && *token_end != '\n' && token_end - p < 40) ++token_end;
  return std::string_view(p, static_cast<size_t>(token_end - p));
}

inline bool InRange(int64_t v, PlyType type) {
  switch (type) {
    case PlyType::kInt8:
      return v >= INT8_MIN && v <= INT8_MAX;
    case PlyType::kUint8:
      return v >= 0 && v <= UINT8_MAX;
    case PlyType::kInt16:
      return v >= INT16_MIN && v <= INT16_MAX;
    case PlyType::kUint16:
      return v >= 0 && v <= UINT16_MAX;
    case PlyType::kInt32:
      return v >= INT32_MIN && v <= INT32_MAX;
    case PlyType::kUint32:
      return v >= 0 && v <= UINT32_MAX;
    default:
      return true;
  }
}

// Parses one value of `type` at the start of [first, last), after an optional '+' (from_chars does not take
// one; some writers emit it). Returns the first character after the number, or nullptr when there is no
// number of that type there (not a number, out of the integer type's range, or beyond float's range). Floats
// accept "nan" and "inf"; float values are rounded to float, so an ascii file reads the same as the binary
// file of the same data. Whether the number ends where it should is the caller's to check.
inline const char* ParseNumber(const char* first, const char* last, PlyType type, double* out) {
  if (first != last && *first == '+') ++first;
  if (PlyTypeIsInteger(type)) {
    int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || !InRange(v, type)) return nullptr;
    *out = static_cast<double>(v);
    return ptr;
  }
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc()) return nullptr;
  if (type == PlyType::kFloat32) {
    // Beyond float's range the cast is undefined, so such a value is an error rather than infinity. The
    // range ends half a float step above the largest float: the 9-digit spelling of FLT_MAX, 3.40282347e+38,
    // is a little above it and still rounds to it.
    constexpr double kRoundsToInfinity = 0x1.ffffffp+127;
    if (std::isfinite(v) && std::fabs(v) >= kRoundsToInfinity) return nullptr;
    v = static_cast<float>(v);
  }
  *out = v;
  return ptr;
}

// ---------------------------------------------------------------------------------------------------------------
// Values in binary.

// One value of type T at p; kSwap: the file's byte order is not the host's.
template <class T, bool kSwap>
T Load(const uint8_t* p) {
  if constexpr (sizeof(T) == 1) {
    return static_cast<T>(p[0]);
  } else {
    using U =
        std::conditional_t<sizeof(T) == 2, uint16_t, std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>>;
    U u;
    std::memcpy(&u, p, sizeof(U));
    if constexpr (kSwap) {
      if constexpr (sizeof(U) == 2) u = __builtin_bswap16(u);
      if constexpr (sizeof(U) == 4) u = __builtin_bswap32(u);
      if constexpr (sizeof(U) == 8) u = __builtin_bswap64(u);
    }
    return std::bit_cast<T>(u);
  }
}

template <bool kSwap>
double LoadAsDouble(const uint8_t* p, PlyType type) {
  switch (type) {
    case PlyType::kInt8:
      return Load<int8_t, kSwap>(p);
    case PlyType::kUint8:
      return p[0];
    case PlyType::kInt16:
      return Load<int16_t, kSwap>(p);
    case PlyType::kUint16:
      return Load<uint16_t, kSwap>(p);
    case PlyType::kInt32:
      return Load<int32_t, kSwap>(p);
    case PlyType::kUint32:
      return Load<uint32_t, kSwap>(p);
    case PlyType::kFloat32:
      return Load<float, kSwap>(p);
    case PlyType::kFloat64:
      return Load<double, kSwap>(p);
  }
  return 0.0;
}

// A little-endian file needs a swap on a big-endian host only.
inline constexpr bool kBigEndianHost = std::endian::native == std::endian::big;

// ---------------------------------------------------------------------------------------------------------------
// Errors: the messages inside a reader name only the place ("line 12: ..."); its entry points say which
// format and file it is.

// "(x, y, z)", for a message about a point's coordinates.
inline std::string DescribeXyz(const double* xyz) {
  return StrCat("(", xyz[0], ", ", xyz[1], ", ", xyz[2], ")");
}

template <class T>
StatusOr<T> InContext(StatusOr<T> result, const std::string& context) {
  if (!result.ok()) return result.status().WithContext(context);
  return result;
}

// read(the whole file's bytes), worded as the tools word every file: "cannot open 'PATH': the system's
// reason" when it cannot be read, else the reader's errors after "'PATH': <format>: ".
template <class Read>
auto ReadWholeFile(const std::string& path, std::string_view format, Read read) {
  using Result = decltype(read(std::span<const uint8_t>()));
  StatusOr<std::vector<uint8_t>> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return Result(bytes.status());
  return InContext(read(std::span<const uint8_t>(*bytes)), StrCat("'", path, "': ", format, ": "));
}

}  // namespace oic
