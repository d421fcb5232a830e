// PCD (the Point Cloud Library's point cloud data format) header parsing and point-cloud reading, for ingest.
//
// The three encodings PCL writes are read: ascii (one point a line, a field's COUNT values in turn), binary
// (each point's record of every field, padding fields "_" included, little endian) and binary_compressed (a
// 32-bit compressed size and uncompressed size, then LZF data that decompresses to each field's values for
// all points in turn, padding fields left out). x, y and z are required, one value each of any TYPE/SIZE but
// the 64-bit integers; the colour is "rgba" (0xAARRGGBB) or else "rgb" (0x00RRGGBB, every alpha 255), four
// bytes stored as F (the float with those bits, as PCL's PointXYZRGB has it), U or I. Every other field
// (normals, intensity, label, a 33-value fpfh, padding) is skipped by its size. A point with a NaN coordinate
// (the holes of an organized cloud, a depth camera's image of WIDTH x HEIGHT points) is dropped and counted
// in PointCloud::nan_points_skipped; an infinite coordinate is an error.
//
// Errors name where they happened: the header line, the ascii body's line, the binary body's byte offset, or
// the field. Codes: kCorrupt for malformed text, values or sizes that contradict each other, kTruncated when
// the data ends before the header's points do, kLimitExceeded past PcdLimits or the header limits below,
// kUnsupported for what is well formed but not read: a DATA encoding other than the three, a TYPE/SIZE
// combination PCL does not write, a VERSION after 0.7, no x, y or z, a colour field that is not 4 bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "codec/ingest/point_cloud.h"
#include "decoder/status.h"

namespace oic {

// The same ceiling as PLY's vertices.
inline constexpr uint64_t kMaxPcdPoints = uint64_t{1} << 31;
// A header is a few hundred bytes; one without its DATA line in the first MiB is refused.
inline constexpr size_t kMaxPcdHeaderBytes = size_t{1} << 20;
inline constexpr size_t kMaxPcdFields = 4096;
// One point's record (every field's SIZE x COUNT): a SHOT colour descriptor is 1,353 floats.
inline constexpr size_t kMaxPcdRecordBytes = size_t{1} << 20;

// Caller-settable limits; the fuzzer sets small ones.
struct PcdLimits {
  uint64_t max_points = kMaxPcdPoints;
  // The binary_compressed data's size once decompressed; the format's 32-bit size field caps it anyway.
  uint64_t max_decompressed_bytes = uint64_t{1} << 32;
};

enum class PcdData : uint8_t { kAscii, kBinary, kBinaryCompressed };
// "ascii", "binary", "binary_compressed": the DATA line's spelling.
const char* PcdDataName(PcdData data);

struct PcdField {
  std::string name;    // "_" is padding (PCL writes it for the gaps of a point structure)
  char type = 'F';     // 'I' signed integer, 'U' unsigned integer, 'F' floating point
  uint32_t size = 4;   // bytes of one value: 1, 2, 4 or 8 (F: 4 or 8)
  uint32_t count = 1;  // values per point: 33 for an fpfh signature; 0 leaves the field out, as PCL does
  size_t offset = 0;   // where the field starts in a binary record

  bool IsPadding() const { return name == "_"; }
  size_t Bytes() const { return size_t{size} * count; }
};

struct PcdHeader {
  std::string version;  // as written ("0.7", ".7"); empty without a VERSION line
  std::vector<PcdField> fields;
  uint64_t width = 0;
  uint64_t height = 1;  // > 1: an organized cloud (an image of WIDTH x HEIGHT points)
  uint64_t points = 0;  // WIDTH x HEIGHT
  PcdData data = PcdData::kAscii;
  size_t data_offset = 0;  // first byte after the DATA line
  size_t data_line = 0;    // 1-based number of the first line after it (for ascii errors)

  // Index into fields, or -1.
  int FindField(std::string_view name) const;
  // Bytes of one binary record: every field, padding included.
  size_t RecordSize() const;
  // Bytes of one point in binary_compressed data: every field but padding.
  size_t PackedSize() const;
  // Values on one ascii line: every field's COUNT.
  size_t ValuesPerPoint() const;
};

// Parses the header up to and including its DATA line. '#' lines are comments; "\r\n" line ends are
// accepted; FIELDS (or its old name COLUMNS) must come before SIZE, TYPE and COUNT, which default to 4, F and
// 1. Without WIDTH and HEIGHT the cloud is POINTS wide; with both, WIDTH x HEIGHT must equal POINTS.
StatusOr<PcdHeader> ParsePcdHeader(std::span<const uint8_t> bytes);

// Whether the bytes start like a PCD file: "# .PCD", or a VERSION or FIELDS line after any comment lines.
bool LooksLikePcd(std::span<const uint8_t> bytes);

// Reads the points; see the top of this file for what is taken and what is refused.
StatusOr<PointCloud> ReadPcdPointCloud(std::span<const uint8_t> bytes, const PcdLimits& limits = {});

// Reads the whole file, then ReadPcdPointCloud; errors start with "'<path>': PCD: " (a file that cannot be
// read: "cannot open '<path>': ...").
StatusOr<PointCloud> ReadPcdPointCloudFile(const std::string& path, const PcdLimits& limits = {});

}  // namespace oic
