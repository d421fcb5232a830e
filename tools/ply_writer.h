// PLY writing: decoded voxel centres from oicdec, and inputs for tests and benchmarks.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/encoders/voxel_set.h"

namespace oic {

enum class PlyCoordType : uint8_t { kFloat, kDouble };

struct PlyWriteOptions {
  bool ascii = false;        // false: binary_little_endian
  bool write_alpha = false;  // adds "property uchar alpha" when there are colours
  PlyCoordType coords = PlyCoordType::kFloat;
  std::string comment;  // one "comment" line per line of text; empty: none
  // When not empty and parallel to positions: "property int image_index" after the colours (the reference
  // image that coloured each voxel, -1 for none).
  std::span<const int32_t> image_index;
};

// The PLY file of WritePly in pieces, for outputs too large to hold at once: the header for `count` vertices
// (with colours and/or an image index when asked), then the records, a chunk of vertices at a time.
// options.image_index is not read: each chunk brings its own.
class PlyVertexWriter {
 public:
  PlyVertexWriter(uint64_t count, bool colours, bool image_index, const PlyWriteOptions& options);
  const std::string& header() const { return header_; }
  // Appends the records of these vertices to `out`; colours and index are parallel to positions (each may be
  // empty only when the writer was made without it).
  void Append(std::span<const std::array<double, 3>> positions, std::span<const Rgba8> colours,
              std::span<const int32_t> index, std::vector<uint8_t>& out) const;

 private:
  std::string header_;
  bool ascii_, as_double_, index_;
  size_t channels_;
};

// A PLY file with one "vertex" element: x y z, then uchar red green blue [alpha] when colours is not empty,
// then int image_index when options.image_index is not empty.
// colours must be empty or parallel to positions; if its size differs the colours are left out rather than
// read out of bounds. Ascii numbers are the shortest text that reads back to the same float or double.
std::vector<uint8_t> WritePly(std::span<const std::array<double, 3>> positions,
                              std::span<const Rgba8> colours, const PlyWriteOptions& options = {});

}  // namespace oic
