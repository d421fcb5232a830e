#include "codec/ingest/ply_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <utility>

#include "codec/ingest/reader_support.h"
#include "decoder/enum_names.h"

namespace oic {

// Per PlyType, in its order: the size and the classic spelling.
constexpr std::array<size_t, 8> kPlyTypeSizes = {1, 1, 2, 2, 4, 4, 4, 8};
constexpr std::array<const char*, 8> kPlyTypeNames = {"char", "uchar", "short", "ushort",
                                                      "int",  "uint",  "float", "double"};
static_assert(kPlyTypeNames.size() == static_cast<size_t>(PlyType::kFloat64) + 1);

size_t PlyTypeSize(PlyType type) {
  const auto i = static_cast<size_t>(type);
  return i < kPlyTypeSizes.size() ? kPlyTypeSizes[i] : 1;
}

const char* PlyTypeName(PlyType type) { return EnumName(type, kPlyTypeNames, "?"); }

bool PlyTypeIsInteger(PlyType type) { return type != PlyType::kFloat32 && type != PlyType::kFloat64; }

int PlyElement::FindProperty(std::string_view property_name) const {
  for (size_t i = 0; i < properties.size(); ++i) {
    if (properties[i].name == property_name) return static_cast<int>(i);
  }
  return -1;
}

bool PlyElement::HasLists() const {
  return std::any_of(properties.begin(), properties.end(), [](const PlyProperty& p) { return p.is_list; });
}

size_t PlyElement::MinBinaryRecordSize() const {
  size_t size = 0;
  for (const PlyProperty& p : properties) size += PlyTypeSize(p.is_list ? p.count_type : p.type);
  return size;
}

const PlyElement* PlyHeader::FindElement(std::string_view element_name) const {
  for (const PlyElement& e : elements) {
    if (e.name == element_name) return &e;
  }
  return nullptr;
}

bool PlyHeader::HasFaces() const {
  const PlyElement* faces = FindElement("face");
  return faces != nullptr && faces->count > 0;
}

namespace {

std::optional<PlyType> ParseTypeName(std::string_view name) {
  static constexpr std::pair<std::string_view, PlyType> kNames[] = {
      {"char", PlyType::kInt8},       {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},     {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},   {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},     {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},   {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64},
  };
  for (const auto& [n, t] : kNames) {
    if (n == name) return t;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------------------------
// What the reader takes from the vertex element.

enum Slot : int { kX, kY, kZ, kRed, kGreen, kBlue, kAlpha, kSlotCount };

struct VertexLayout {
  std::array<int, kSlotCount> property;  // property index per slot, -1 when absent
  std::array<PlyType, kSlotCount> type;
  bool has_colour = false;
  bool has_alpha = false;
  // Per property of the element: the slot it fills, or -1 (skipped).
  std::vector<int8_t> slot_of_property;
};

StatusOr<VertexLayout> ResolveVertexLayout(const PlyElement& vertex) {
  VertexLayout layout;
  layout.property.fill(-1);
  layout.type.fill(PlyType::kUint8);
  static constexpr std::string_view kXyz[3] = {"x", "y", "z"};
  for (int s = kX; s <= kZ; ++s) {
    const int p = vertex.FindProperty(kXyz[s]);
    if (p < 0) return Corrupt("element vertex has no property ", kXyz[s]);
    if (vertex.properties[p].is_list) return Corrupt("vertex property ", kXyz[s], " is a list");
    layout.property[s] = p;
  }
  // The first naming scheme with any of its properties present wins; the other scheme is skipped like
  // normals.
  static constexpr std::string_view kColourNames[2][4] = {
      {"red", "green", "blue", "alpha"}, {"diffuse_red", "diffuse_green", "diffuse_blue", "diffuse_alpha"}};
  for (const auto& names : kColourNames) {
    int found = 0;
    for (int c = 0; c < 3; ++c) found += vertex.FindProperty(names[c]) >= 0;
    if (found == 0) continue;
    if (found != 3) {
      return Corrupt("element vertex has only ", found, " of ", names[0], ", ", names[1], ", ", names[2]);
    }
    for (int c = 0; c < 4; ++c) {
      const int p = vertex.FindProperty(names[c]);
      if (p < 0) continue;
      const PlyProperty& prop = vertex.properties[p];
      if (prop.is_list) return Corrupt("vertex property ", prop.name, " is a list");
      if (prop.type != PlyType::kUint8 && prop.type != PlyType::kUint16 && PlyTypeIsInteger(prop.type)) {
        return Unsupported("vertex property ", prop.name, " has type ", PlyTypeName(prop.type),
                           "; colours must be uchar, ushort, float or double");
      }
      layout.property[kRed + c] = p;
    }
    layout.has_colour = true;
    layout.has_alpha = layout.property[kAlpha] >= 0;
    break;
  }
  layout.slot_of_property.assign(vertex.properties.size(), -1);
  for (int s = 0; s < kSlotCount; ++s) {
    if (layout.property[s] < 0) continue;
    layout.slot_of_property[layout.property[s]] = static_cast<int8_t>(s);
    layout.type[s] = vertex.properties[layout.property[s]].type;
  }
  return layout;
}

uint8_t ColourFrom(double v, PlyType type) {
  switch (type) {
    case PlyType::kUint8:
      return static_cast<uint8_t>(v);
    case PlyType::kUint16:
      return static_cast<uint8_t>((static_cast<uint32_t>(v) + 128) / 257);
    default:
      if (!(v > 0.0)) return 0;  // NaN too
      if (v >= 1.0) return 255;
      return static_cast<uint8_t>(v * 255.0 + 0.5);
  }
}

// Stores vertex i from its slot values; the caller names where it came from when the coordinates are not
// finite.
bool StoreVertex(const double* values, const VertexLayout& layout, size_t i, PointCloud* cloud) {
  cloud->positions[i] = {values[kX], values[kY], values[kZ]};
  if (layout.has_colour) {
    cloud->colours[i] = {ColourFrom(values[kRed], layout.type[kRed]),
                         ColourFrom(values[kGreen], layout.type[kGreen]),
                         ColourFrom(values[kBlue], layout.type[kBlue]),
                         layout.has_alpha ? ColourFrom(values[kAlpha], layout.type[kAlpha]) : uint8_t{255}};
  }
  return std::isfinite(values[kX]) && std::isfinite(values[kY]) && std::isfinite(values[kZ]);
}

// ---------------------------------------------------------------------------------------------------------------
// Binary body.

// A list's length: count types are integers (checked in the header), so the double is exact; negative is an
// error the caller reports.
template <bool kSwap>
int64_t LoadCount(const uint8_t* p, PlyType type) {
  return PlyTypeIsInteger(type) ? static_cast<int64_t>(LoadAsDouble<kSwap>(p, type)) : -1;
}

template <bool kSwap>
class BinaryBody {
 public:
  BinaryBody(std::span<const uint8_t> bytes, size_t offset)
      : data_(bytes.data()), size_(bytes.size()), pos_(offset) {}

  // Reads element e; when layout is given (the vertex element) fills cloud.
  Status ReadElement(const PlyElement& e, const VertexLayout* layout, PointCloud* cloud) {
    if (e.count == 0 || e.properties.empty()) return Status::Ok();  // zero-byte records: nothing to walk
    const size_t min_record = e.MinBinaryRecordSize();
    const size_t left = size_ - pos_;
    // Before anything is allocated or walked: a count the remaining bytes cannot possibly hold.
    if (e.count > left / min_record) {
      if (!e.HasLists()) {
        const uint64_t first_short = left / min_record;
        return Truncated(e.name, " ", first_short, " of ", e.count, " ends at byte offset ",
                         pos_ + (first_short + 1) * min_record, ", file has ", size_, " bytes");
      }
      return Truncated("element ", e.name, " claims ", e.count, " records of at least ", min_record,
                       " bytes, but only ", left, " bytes follow byte offset ", pos_);
    }
    if (layout != nullptr) {
      cloud->positions.resize(e.count);
      if (layout->has_colour) cloud->colours.resize(e.count);
      cloud->has_alpha = layout->has_alpha;
    }
    if (!e.HasLists()) {
      if (layout != nullptr) OIC_RETURN_IF_ERROR(ReadFixedVertices(e, *layout, cloud));
      pos_ += e.count * min_record;
      return Status::Ok();
    }
    return WalkRecords(e, layout, cloud);
  }

 private:
  Status TruncatedRecord(const PlyElement& e, uint64_t i, uint64_t end) const {
    return Truncated(e.name, " ", i, " of ", e.count, " ends at byte offset ", end, ", file has ", size_,
                     " bytes");
  }

  // Records without lists: every field at a fixed offset, the bounds checked once for the whole element.
  Status ReadFixedVertices(const PlyElement& e, const VertexLayout& layout, PointCloud* cloud) {
    const size_t stride = e.MinBinaryRecordSize();
    std::array<size_t, kSlotCount> offset{};
    size_t at = 0;
    for (size_t p = 0; p < e.properties.size(); ++p) {
      if (layout.slot_of_property[p] >= 0) offset[layout.slot_of_property[p]] = at;
      at += PlyTypeSize(e.properties[p].type);
    }
    const uint8_t* base = data_ + pos_;
    const size_t count = e.count;
    std::array<double, 3>* positions = cloud->positions.data();

    // The layout of most scanned and voxelized clouds: float x y z then uchar red green blue [alpha].
    const bool float_xyz = layout.type[kX] == PlyType::kFloat32 && layout.type[kY] == PlyType::kFloat32 &&
                           layout.type[kZ] == PlyType::kFloat32 && offset[kY] == offset[kX] + 4 &&
                           offset[kZ] == offset[kX] + 8;
    const bool uchar_rgb = layout.has_colour && layout.type[kRed] == PlyType::kUint8 &&
                           layout.type[kGreen] == PlyType::kUint8 && layout.type[kBlue] == PlyType::kUint8 &&
                           (!layout.has_alpha || layout.type[kAlpha] == PlyType::kUint8);
    if (float_xyz && (!layout.has_colour || uchar_rgb)) {
      Rgba8* colours = cloud->colours.data();
      const size_t ox = offset[kX], ored = offset[kRed], ogreen = offset[kGreen], oblue = offset[kBlue];
      const size_t oalpha = offset[kAlpha];
      bool finite = true;
      for (size_t i = 0; i < count; ++i) {
        const uint8_t* r = base + i * stride;
        const float x = Load<float, kSwap>(r + ox), y = Load<float, kSwap>(r + ox + 4),
                    z = Load<float, kSwap>(r + ox + 8);
        positions[i] = {x, y, z};
        // Bitwise on purpose: no branch per point in the hot loop.
        finite &= (int{std::isfinite(x)} & int{std::isfinite(y)} & int{std::isfinite(z)}) != 0;
        if (layout.has_colour) {
          colours[i] = {r[ored], r[ogreen], r[oblue], layout.has_alpha ? r[oalpha] : uint8_t{255}};
        }
      }
      if (finite) return Status::Ok();
      // Rare: find the offender to name it.
      for (size_t i = 0; i < count; ++i) {
        const double* v = positions[i].data();
        if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
          return Corrupt("vertex ", i, " at byte offset ", pos_ + i * stride, " has a non-finite coordinate ",
                         DescribeXyz(v));
        }
      }
      return Status::Ok();
    }

    double values[kSlotCount] = {};
    for (size_t i = 0; i < count; ++i) {
      const uint8_t* r = base + i * stride;
      for (int s = 0; s < kSlotCount; ++s) {
        if (layout.property[s] >= 0) values[s] = LoadAsDouble<kSwap>(r + offset[s], layout.type[s]);
      }
      if (!StoreVertex(values, layout, i, cloud)) {
        return Corrupt("vertex ", i, " at byte offset ", pos_ + i * stride, " has a non-finite coordinate ",
                       DescribeXyz(values));
      }
    }
    return Status::Ok();
  }

  // Records with lists: walked property by property, each step bounds-checked.
  Status WalkRecords(const PlyElement& e, const VertexLayout* layout, PointCloud* cloud) {
    double values[kSlotCount] = {};
    for (uint64_t i = 0; i < e.count; ++i) {
      const size_t record_start = pos_;
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        if (prop.is_list) {
          const size_t count_size = PlyTypeSize(prop.count_type);
          if (size_ - pos_ < count_size) return TruncatedRecord(e, i, pos_ + count_size);
          const int64_t n = LoadCount<kSwap>(data_ + pos_, prop.count_type);
          if (n < 0) {
            return Corrupt(e.name, " ", i, " has list ", prop.name, " of negative length ", n,
                           " at byte offset ", pos_);
          }
          pos_ += count_size;
          const size_t item_size = PlyTypeSize(prop.type);
          if (static_cast<uint64_t>(n) > (size_ - pos_) / item_size) {
            return TruncatedRecord(e, i, pos_ + static_cast<uint64_t>(n) * item_size);
          }
          pos_ += static_cast<size_t>(n) * item_size;
        } else {
          const size_t item_size = PlyTypeSize(prop.type);
          if (size_ - pos_ < item_size) return TruncatedRecord(e, i, pos_ + item_size);
          if (layout != nullptr && layout->slot_of_property[p] >= 0) {
            values[layout->slot_of_property[p]] = LoadAsDouble<kSwap>(data_ + pos_, prop.type);
          }
          pos_ += item_size;
        }
      }
      if (layout != nullptr && !StoreVertex(values, *layout, i, cloud)) {
        return Corrupt("vertex ", i, " at byte offset ", record_start, " has a non-finite coordinate ",
                       DescribeXyz(values));
      }
    }
    return Status::Ok();
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_;
};

// ---------------------------------------------------------------------------------------------------------------
// Ascii body: one record per line, values separated by blanks; blank lines are skipped.

class AsciiBody {
 public:
  AsciiBody(std::span<const uint8_t> bytes, size_t offset, size_t first_line)
      : p_(reinterpret_cast<const char*>(bytes.data()) + offset),
        end_(reinterpret_cast<const char*>(bytes.data()) + bytes.size()),
        line_(first_line) {}

  Status ReadElement(const PlyElement& e, const VertexLayout* layout, PointCloud* cloud) {
    if (e.count == 0 || e.properties.empty()) return Status::Ok();
    // Each value takes at least a character, so a count the bytes left cannot hold is a lie; caught here,
    // before the vertex arrays are allocated. (Loose on purpose: a tighter bound would hide the line-level
    // errors below.)
    const uint64_t min_record = e.properties.size();
    const uint64_t left = static_cast<uint64_t>(end_ - p_);
    if (e.count > left / min_record) {
      return Truncated("line ", line_, ": element ", e.name, " claims ", e.count, " records of ",
                       e.properties.size(), " values, but only ", left, " bytes are left");
    }
    if (layout != nullptr) {
      cloud->positions.resize(e.count);
      if (layout->has_colour) cloud->colours.resize(e.count);
      cloud->has_alpha = layout->has_alpha;
    }
    double values[kSlotCount] = {};
    for (uint64_t i = 0; i < e.count; ++i) {
      SkipBlankLines();
      if (p_ == end_) {
        return Truncated("line ", line_, ": the file ends after ", i, " of ", e.count, " ", e.name,
                         " records");
      }
      const size_t record_line = line_;
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        if (prop.is_list) {
          double n = 0.0;
          OIC_RETURN_IF_ERROR(ParseValue(e, i, prop, prop.count_type, &n));
          if (n < 0.0) {
            return Corrupt("line ", line_, ": ", e.name, " ", i, " has list ", prop.name,
                           " of negative length ", n);
          }
          double item = 0.0;
          for (double k = 0.0; k < n; k += 1.0) OIC_RETURN_IF_ERROR(ParseValue(e, i, prop, prop.type, &item));
        } else {
          const int8_t slot = layout != nullptr ? layout->slot_of_property[p] : int8_t{-1};
          double discard = 0.0;
          OIC_RETURN_IF_ERROR(ParseValue(e, i, prop, prop.type, slot >= 0 ? &values[slot] : &discard));
        }
      }
      while (p_ != end_ && IsBlank(*p_)) ++p_;
      if (p_ != end_ && *p_ != '\n') {
        return Corrupt("line ", line_, ": too many values for ", e.name, " ", i, " (expected ",
                       e.properties.size(), " properties)");
      }
      if (p_ != end_) {
        ++p_;
        ++line_;
      }
      if (layout != nullptr && !StoreVertex(values, *layout, i, cloud)) {
        return Corrupt("line ", record_line, ": vertex ", i, " has a non-finite coordinate ",
                       DescribeXyz(values));
      }
    }
    return Status::Ok();
  }

  // More than whitespace after the last record means the header's counts are too small.
  Status CheckEnd() {
    SkipBlankLines();
    if (p_ != end_) return Corrupt("line ", line_, ": data after the last element the header declares");
    return Status::Ok();
  }

 private:
  void SkipBlankLines() { p_ = oic::SkipBlankLines(p_, end_, &line_); }

  Status ParseValue(const PlyElement& e, uint64_t i, const PlyProperty& prop, PlyType type, double* out) {
    while (p_ != end_ && IsBlank(*p_)) ++p_;
    if (p_ == end_ || *p_ == '\n') {
      return Corrupt("line ", line_, ": too few values for ", e.name, " ", i, " (property ", prop.name,
                     " missing)");
    }
    const char* stop = ParseNumber(p_, end_, type, out);
    if (stop == nullptr || (stop != end_ && !IsBlank(*stop) && *stop != '\n')) {
      return Corrupt("line ", line_, ": '", TokenAt(p_, end_), "' is not a valid ", PlyTypeName(type),
                     " (property ", prop.name, " of ", e.name, " ", i, ")");
    }
    p_ = stop;
    return Status::Ok();
  }

  const char* p_;
  const char* end_;
  size_t line_;
};

template <class Body>
StatusOr<PointCloud> ReadBody(const PlyHeader& header, const VertexLayout& layout, Body& body) {
  PointCloud cloud;
  for (const PlyElement& e : header.elements) {
    const bool is_vertex = e.name == "vertex";
    OIC_RETURN_IF_ERROR(body.ReadElement(e, is_vertex ? &layout : nullptr, &cloud));
  }
  return cloud;
}

StatusOr<PlyHeader> ParseHeader(std::span<const uint8_t> bytes) {
  const char* data = reinterpret_cast<const char*>(bytes.data());
  const size_t size = bytes.size();
  if (size < 3 || std::memcmp(data, "ply", 3) != 0 || (size > 3 && data[3] != '\n' && data[3] != '\r')) {
    return Corrupt("header line 1: not a PLY file (no \"ply\" magic)");
  }
  PlyHeader header;
  bool have_format = false;
  HeaderLines lines(bytes);
  std::string_view line;
  while (lines.Next(&line)) {
    const size_t line_number = lines.line_number();
    if (line_number == 1) continue;  // the magic, checked above

    const std::vector<std::string_view> words = SplitWords(line);
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    const std::string_view keyword = words[0];
    if (keyword == "end_header") {
      if (!have_format) return Corrupt("header line ", line_number, ": end_header before any format line");
      header.data_offset = lines.next_offset();
      header.data_line = line_number + 1;
      return header;
    }
    if (keyword == "format") {
      if (have_format) return Corrupt("header line ", line_number, ": a second format line");
      if (words.size() != 3) return Corrupt("header line ", line_number, ": expected 'format <type> 1.0'");
      if (words[1] == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (words[1] == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittleEndian;
      } else if (words[1] == "binary_big_endian") {
        header.format = PlyFormat::kBinaryBigEndian;
      } else {
        return Corrupt("header line ", line_number, ": unknown format '", words[1],
                       "' (expected ascii, binary_little_endian or binary_big_endian)");
      }
      double version = 0.0;
      if (!ParseWhole(words[2], &version) || version != 1.0) {
        return Unsupported("header line ", line_number, ": format version '", words[2],
                           "' (only 1.0 exists)");
      }
      have_format = true;
    } else if (keyword == "element") {
      if (!have_format) return Corrupt("header line ", line_number, ": element before the format line");
      if (words.size() != 3) {
        return Corrupt("header line ", line_number, ": expected 'element <name> <count>'");
      }
      PlyElement e;
      e.name = std::string(words[1]);
      if (!ParseWhole(words[2], &e.count)) {
        return Corrupt("header line ", line_number, ": element count '", words[2], "' is not a number");
      }
      if (header.FindElement(e.name) != nullptr) {
        return Corrupt("header line ", line_number, ": a second element named ", e.name);
      }
      header.elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (header.elements.empty()) {
        return Corrupt("header line ", line_number, ": property before any element");
      }
      PlyElement& e = header.elements.back();
      PlyProperty prop;
      if (words.size() >= 2 && words[1] == "list") {
        if (words.size() != 5) {
          return Corrupt("header line ", line_number,
                         ": expected 'property list <count type> <type> <name>'");
        }
        const std::optional<PlyType> count_type = ParseTypeName(words[2]);
        const std::optional<PlyType> item_type = ParseTypeName(words[3]);
        if (!count_type) return Corrupt("header line ", line_number, ": unknown type '", words[2], "'");
        if (!item_type) return Corrupt("header line ", line_number, ": unknown type '", words[3], "'");
        if (!PlyTypeIsInteger(*count_type)) {
          return Corrupt("header line ", line_number, ": list length type ", words[2],
                         " is not an integer type");
        }
        prop.is_list = true;
        prop.count_type = *count_type;
        prop.type = *item_type;
        prop.name = std::string(words[4]);
      } else {
        if (words.size() != 3) {
          return Corrupt("header line ", line_number, ": expected 'property <type> <name>'");
        }
        const std::optional<PlyType> type = ParseTypeName(words[1]);
        if (!type) return Corrupt("header line ", line_number, ": unknown type '", words[1], "'");
        prop.type = *type;
        prop.name = std::string(words[2]);
      }
      if (e.FindProperty(prop.name) >= 0) {
        return Corrupt("header line ", line_number, ": a second property ", prop.name, " in element ",
                       e.name);
      }
      e.properties.push_back(std::move(prop));
    } else {
      return Corrupt("header line ", line_number, ": unknown keyword '", keyword, "'");
    }
  }
  return Corrupt("header: no end_header line (the file ends at line ", lines.line_number(), ")");
}

StatusOr<PointCloud> ReadPointCloud(std::span<const uint8_t> bytes) {
  OIC_ASSIGN_OR_RETURN(const PlyHeader header, ParseHeader(bytes));
  const PlyElement* vertex = header.FindElement("vertex");
  if (vertex == nullptr) return Corrupt("no vertex element");
  if (vertex->count > kMaxPlyVertices) {
    return LimitExceeded("the header declares ", vertex->count, " vertices, more than the limit of ",
                         kMaxPlyVertices);
  }
  OIC_ASSIGN_OR_RETURN(const VertexLayout layout, ResolveVertexLayout(*vertex));

  constexpr bool kLittleHost = std::endian::native == std::endian::little;
  switch (header.format) {
    case PlyFormat::kAscii: {
      AsciiBody body(bytes, header.data_offset, header.data_line);
      OIC_ASSIGN_OR_RETURN(PointCloud cloud, ReadBody(header, layout, body));
      OIC_RETURN_IF_ERROR(body.CheckEnd());
      return cloud;
    }
    case PlyFormat::kBinaryLittleEndian: {
      BinaryBody<!kLittleHost> body(bytes, header.data_offset);
      return ReadBody(header, layout, body);
    }
    case PlyFormat::kBinaryBigEndian: {
      BinaryBody<kLittleHost> body(bytes, header.data_offset);
      return ReadBody(header, layout, body);
    }
  }
  return Corrupt("unknown format");
}

}  // namespace

StatusOr<PlyHeader> ParsePlyHeader(std::span<const uint8_t> bytes) {
  return InContext(ParseHeader(bytes), "PLY: ");
}

StatusOr<PointCloud> ReadPlyPointCloud(std::span<const uint8_t> bytes) {
  return InContext(ReadPointCloud(bytes), "PLY: ");
}

StatusOr<PointCloud> ReadPlyPointCloudFile(const std::string& path) {
  return ReadWholeFile(path, "PLY", [](std::span<const uint8_t> bytes) { return ReadPointCloud(bytes); });
}

}  // namespace oic
