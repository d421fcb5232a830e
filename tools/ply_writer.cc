#include "tools/ply_writer.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

namespace oic {
namespace {

// A double beyond float's range becomes infinity rather than undefined behaviour.
float ToFloat(double v) {
  constexpr double kMax = std::numeric_limits<float>::max();
  if (v > kMax) return std::numeric_limits<float>::infinity();
  if (v < -kMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(v);
}

template <class T>
uint8_t* StoreLittleEndian(uint8_t* out, T value) {
  std::memcpy(out, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(out[i], out[sizeof(T) - 1 - i]);
  }
  return out + sizeof(T);
}

// Writes v and a separator at out (room for kMaxNumber + 1 chars); returns the end.
constexpr size_t kMaxNumber = 32;  // to_chars' shortest double is at most 24 characters
template <class T>
char* PutNumber(char* out, T value, char separator) {
  char* end = std::to_chars(out, out + kMaxNumber, value).ptr;
  *end = separator;
  return end + 1;
}

}  // namespace

PlyVertexWriter::PlyVertexWriter(uint64_t count, bool colours, bool image_index,
                                 const PlyWriteOptions& options)
    : ascii_(options.ascii),
      as_double_(options.coords == PlyCoordType::kDouble),
      index_(image_index),
      channels_(colours ? (options.write_alpha ? 4 : 3) : 0) {
  header_ = "ply\n";
  header_ += options.ascii ? "format ascii 1.0\n" : "format binary_little_endian 1.0\n";
  // A newline in the comment would end the header line early, so each line of it is its own comment.
  size_t start = 0;
  const std::string_view comment = options.comment;
  while (start < comment.size()) {
    size_t end = comment.find('\n', start);
    if (end == std::string_view::npos) end = comment.size();
    std::string_view line = comment.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    header_ += "comment ";
    header_ += line;
    header_ += "\n";
    start = end + 1;
  }
  header_ += "element vertex " + std::to_string(count) + "\n";
  const std::string coord_type = as_double_ ? "double" : "float";
  for (const char* axis : {"x", "y", "z"}) header_ += "property " + coord_type + " " + axis + "\n";
  if (channels_ > 0) header_ += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (channels_ == 4) header_ += "property uchar alpha\n";
  if (index_) header_ += "property int image_index\n";
  header_ += "end_header\n";
}

void PlyVertexWriter::Append(std::span<const std::array<double, 3>> positions, std::span<const Rgba8> colours,
                             std::span<const int32_t> index, std::vector<uint8_t>& out) const {
  // The body is written through a pointer: GCC 12 reports false -Wstringop-overflow for small
  // vector<uint8_t>::insert calls.
  size_t used = out.size();
  if (ascii_) {
    constexpr size_t kMaxLine = 4 * (kMaxNumber + 1) + 4 * 4;
    // A guess at the size, grown when a line might not fit, trimmed at the end.
    out.resize(used + positions.size() * (as_double_ ? 48 : 32) + kMaxLine);
    for (size_t i = 0; i < positions.size(); ++i) {
      if (out.size() - used < kMaxLine) out.resize(2 * out.size());
      char* w = reinterpret_cast<char*>(out.data()) + used;
      const std::array<double, 3>& p = positions[i];
      for (int a = 0; a < 3; ++a) {
        const char separator = a < 2 || channels_ > 0 || index_ ? ' ' : '\n';
        w = as_double_ ? PutNumber(w, p[a], separator) : PutNumber(w, ToFloat(p[a]), separator);
      }
      for (size_t c = 0; c < channels_; ++c) {
        w = PutNumber(w, int{colours[i][c]}, c + 1 < channels_ || index_ ? ' ' : '\n');
      }
      if (index_) w = PutNumber(w, index[i], '\n');
      used = static_cast<size_t>(reinterpret_cast<uint8_t*>(w) - out.data());
    }
    out.resize(used);
    return;
  }
  const size_t record = 3 * (as_double_ ? 8 : 4) + channels_ + (index_ ? 4 : 0);
  out.resize(used + positions.size() * record);
  uint8_t* w = out.data() + used;
  for (size_t i = 0; i < positions.size(); ++i) {
    const std::array<double, 3>& p = positions[i];
    if (as_double_) {
      for (int a = 0; a < 3; ++a) w = StoreLittleEndian(w, p[a]);
    } else {
      for (int a = 0; a < 3; ++a) w = StoreLittleEndian(w, ToFloat(p[a]));
    }
    for (size_t c = 0; c < channels_; ++c) *w++ = colours[i][c];
    if (index_) w = StoreLittleEndian(w, index[i]);
  }
}

std::vector<uint8_t> WritePly(std::span<const std::array<double, 3>> positions,
                              std::span<const Rgba8> colours, const PlyWriteOptions& options) {
  const bool with_colour = !colours.empty() && colours.size() == positions.size();
  const bool with_index = !options.image_index.empty() && options.image_index.size() == positions.size();
  const PlyVertexWriter writer(positions.size(), with_colour, with_index, options);
  std::vector<uint8_t> out(writer.header().begin(), writer.header().end());
  writer.Append(positions, with_colour ? colours : std::span<const Rgba8>(),
                with_index ? options.image_index : std::span<const int32_t>(), out);
  return out;
}

}  // namespace oic
