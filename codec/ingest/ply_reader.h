// PLY (Stanford polygon file format) header parsing and point-cloud reading, for ingest.
//
// All three encodings are read: ascii, binary_little_endian and binary_big_endian. Only the "vertex" element
// is decoded; every other element (faces, edges, materials) and every other vertex property (normals, lists)
// is skipped, but still checked, so a file whose counts lie is rejected rather than half read. After the
// last element an ascii file may hold only whitespace; a binary file may hold anything (some writers pad).
//
// Errors name where they happened: the line for the header and the ascii body, the byte offset for the binary
// body. Codes: kCorrupt for malformed text or values, kTruncated when the data ends before the header's
// counts are met, kLimitExceeded for more than kMaxPlyVertices vertices, kUnsupported for a format version
// other than 1.0 or a colour type we cannot map to 8 bits.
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

// More vertices than this is refused before anything is allocated.
inline constexpr uint64_t kMaxPlyVertices = uint64_t{1} << 31;

enum class PlyFormat : uint8_t { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

enum class PlyType : uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

// Bytes of one binary value: 1, 2, 4 or 8.
size_t PlyTypeSize(PlyType type);
// The classic spelling: "char", "uchar", "short", "ushort", "int", "uint", "float", "double".
const char* PlyTypeName(PlyType type);
bool PlyTypeIsInteger(PlyType type);

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // the scalar's type, or a list's item type
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // a list's length type (always an integer type); unused for scalars
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;

  // Index into properties, or -1.
  int FindProperty(std::string_view property_name) const;
  bool HasLists() const;
  // Bytes of one binary record with every list empty; the exact record size when there are no lists.
  size_t MinBinaryRecordSize() const;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;  // in file order, which is the body's order
  size_t data_offset = 0;            // first byte after the end_header line
  size_t data_line = 0;              // 1-based number of the first line after end_header (for ascii errors)

  const PlyElement* FindElement(std::string_view element_name) const;
  // A "face" element with at least one face: the file is a mesh, which ingest hands to assimp.
  bool HasFaces() const;
};

// Parses "ply" ... "end_header". comment and obj_info lines are skipped; "\r\n" line ends are accepted.
StatusOr<PlyHeader> ParsePlyHeader(std::span<const uint8_t> bytes);

// Reads the "vertex" element: x, y, z of any numeric type (required, finite); colour from
// red/green/blue[/alpha] or diffuse_red/diffuse_green/diffuse_blue[/diffuse_alpha], each uchar (as is),
// ushort (scaled to 8 bits) or float/double in [0, 1] (scaled to 0..255, clamped). Without an alpha property
// every alpha is 255.
StatusOr<PointCloud> ReadPlyPointCloud(std::span<const uint8_t> bytes);

// Reads the whole file, then ReadPlyPointCloud; errors start with "'<path>': PLY: " (a file that cannot be
// read: "cannot open '<path>': ...").
StatusOr<PointCloud> ReadPlyPointCloudFile(const std::string& path);

}  // namespace oic
