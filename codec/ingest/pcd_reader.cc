#include "codec/ingest/pcd_reader.h"

#include <lzf.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <functional>
#include <optional>
#include <utility>

#include "codec/ingest/reader_support.h"
#include "decoder/enum_names.h"

namespace oic {

const char* PcdDataName(PcdData data) {
  static constexpr std::array<const char*, 3> kNames = {"ascii", "binary", "binary_compressed"};
  static_assert(kNames.size() == static_cast<size_t>(PcdData::kBinaryCompressed) + 1);
  return EnumName(data, kNames, "?");
}

int PcdHeader::FindField(std::string_view name) const {
  const auto it =
      std::find_if(fields.begin(), fields.end(), [&](const PcdField& f) { return f.name == name; });
  return it == fields.end() ? -1 : static_cast<int>(it - fields.begin());
}

size_t PcdHeader::RecordSize() const {
  size_t size = 0;
  for (const PcdField& f : fields) size += f.Bytes();
  return size;
}

size_t PcdHeader::PackedSize() const {
  size_t size = 0;
  for (const PcdField& f : fields) size += f.IsPadding() ? 0 : f.Bytes();
  return size;
}

size_t PcdHeader::ValuesPerPoint() const {
  size_t values = 0;
  for (const PcdField& f : fields) values += f.count;
  return values;
}

namespace {

// PCL's combinations (pcl::getFieldType): integers of 1, 2, 4 or 8 bytes, floats of 4 or 8.
bool IsPcdType(char type, uint32_t size) {
  if (type == 'F') return size == 4 || size == 8;
  return (type == 'I' || type == 'U') && (size == 1 || size == 2 || size == 4 || size == 8);
}

// The scalar type the value parsers share with PLY; none for the 64-bit integers, which are only skipped.
std::optional<PlyType> ScalarType(const PcdField& f) {
  switch (f.size) {
    case 1:
      return f.type == 'I' ? PlyType::kInt8 : PlyType::kUint8;
    case 2:
      return f.type == 'I' ? PlyType::kInt16 : PlyType::kUint16;
    case 4:
      return f.type == 'F' ? PlyType::kFloat32 : f.type == 'I' ? PlyType::kInt32 : PlyType::kUint32;
    case 8:
      if (f.type == 'F') return PlyType::kFloat64;
      return std::nullopt;
    default:
      return std::nullopt;
  }
}

std::string TypeName(const PcdField& f) { return StrCat("TYPE ", f.type, " SIZE ", f.size); }

// The first few field names, for messages about what the header lacks.
std::string FieldList(const PcdHeader& header) {
  std::string list;
  for (size_t i = 0; i < header.fields.size() && i < 8; ++i) list += (i ? " " : "") + header.fields[i].name;
  if (header.fields.size() > 8) list += " ...";
  return list;
}

// ---------------------------------------------------------------------------------------------------------------
// Header

class HeaderParser {
 public:
  explicit HeaderParser(std::span<const uint8_t> bytes) : lines_(bytes) {}

  StatusOr<PcdHeader> Parse() {
    std::string_view line;
    while (lines_.Next(&line)) {
      if (lines_.line_start() >= kMaxPcdHeaderBytes) {
        return LimitExceeded("header line ", lines_.line_number(), ": no DATA line in the first ",
                             kMaxPcdHeaderBytes, " bytes");
      }
      const std::vector<std::string_view> words = SplitWords(line);
      if (words.empty() || words[0].front() == '#') continue;
      const std::string_view keyword = words[0] == "COLUMNS" ? "FIELDS" : words[0];
      if (Seen(keyword)) return Corrupt(Where(), "a second ", keyword, " line");
      seen_.push_back(keyword);
      if (keyword == "DATA") {
        OIC_RETURN_IF_ERROR(ParseData(words));
        OIC_RETURN_IF_ERROR(Finish());
        return std::move(header_);
      }
      OIC_RETURN_IF_ERROR(ParseLine(keyword, words));
    }
    return Corrupt("header: no DATA line (the file ends at line ", lines_.line_number(), ")");
  }

 private:
  std::string Where() const { return StrCat("header line ", lines_.line_number(), ": "); }
  bool Seen(std::string_view keyword) const {
    return std::find(seen_.begin(), seen_.end(), keyword) != seen_.end();
  }

  Status ParseLine(std::string_view keyword, const std::vector<std::string_view>& words) {
    if (keyword == "VERSION") return ParseVersion(words);
    if (keyword == "FIELDS") return ParseFields(words);
    if (keyword == "SIZE" || keyword == "TYPE" || keyword == "COUNT") return ParsePerField(keyword, words);
    if (keyword == "WIDTH") return ParseWholeNumber(words, &header_.width);
    if (keyword == "HEIGHT") return ParseWholeNumber(words, &header_.height);
    if (keyword == "POINTS") return ParseWholeNumber(words, &header_.points);
    if (keyword == "VIEWPOINT") return ParseViewpoint(words);
    return Corrupt(Where(), "unknown keyword '", TokenAt(keyword.data(), keyword.data() + keyword.size()),
                   "'");
  }

  Status ParseVersion(const std::vector<std::string_view>& words) {
    static constexpr std::string_view kVersions[] = {"0.7", ".7", "0.6", ".6", "0.5", ".5"};
    if (words.size() != 2) return Corrupt(Where(), "expected 'VERSION 0.7'");
    if (std::find(std::begin(kVersions), std::end(kVersions), words[1]) == std::end(kVersions)) {
      return Unsupported(Where(), "VERSION '", TokenAt(words[1].data(), words[1].data() + words[1].size()),
                         "' (expected 0.7, or .5 to .7)");
    }
    header_.version = std::string(words[1]);
    return Status::Ok();
  }

  Status ParseFields(const std::vector<std::string_view>& words) {
    if (words.size() < 2) return Corrupt(Where(), "FIELDS names no field");
    if (words.size() - 1 > kMaxPcdFields) {
      return LimitExceeded(Where(), words.size() - 1, " fields, more than the limit of ", kMaxPcdFields);
    }
    for (size_t i = 1; i < words.size(); ++i) {
      PcdField field;
      field.name = std::string(words[i]);
      if (!field.IsPadding() && header_.FindField(field.name) >= 0) {
        return Corrupt(Where(), "FIELDS names ", field.name, " twice");
      }
      header_.fields.push_back(std::move(field));
    }
    return Status::Ok();
  }

  // SIZE, TYPE and COUNT: one entry per field.
  Status ParsePerField(std::string_view keyword, const std::vector<std::string_view>& words) {
    if (header_.fields.empty()) return Corrupt(Where(), keyword, " before FIELDS");
    if (words.size() - 1 != header_.fields.size()) {
      return Corrupt(Where(), keyword, " has ", words.size() - 1, " entries for ", header_.fields.size(),
                     " fields");
    }
    for (size_t i = 0; i < header_.fields.size(); ++i) {
      PcdField& field = header_.fields[i];
      const std::string_view entry = words[i + 1];
      if (keyword == "TYPE") {
        if (entry != "I" && entry != "U" && entry != "F") {
          return Unsupported(Where(), "TYPE '", TokenAt(entry.data(), entry.data() + entry.size()),
                             "' of field ", field.name, " (expected I, U or F)");
        }
        field.type = entry[0];
      } else if (!ParseWhole(entry, keyword == "SIZE" ? &field.size : &field.count)) {
        return Corrupt(Where(), keyword, " '", TokenAt(entry.data(), entry.data() + entry.size()),
                       "' of field ", field.name, " is not a whole number");
      }
    }
    if (keyword != "COUNT") type_line_ = lines_.line_number();  // where a TYPE/SIZE pair is complete
    return Status::Ok();
  }

  Status ParseWholeNumber(const std::vector<std::string_view>& words, uint64_t* value) {
    if (words.size() != 2 || !ParseWhole(words[1], value)) {
      return Corrupt(Where(), "expected '", words[0], " <whole number>'");
    }
    return Status::Ok();
  }

  // The sensor's pose: checked, not used (PCL does not apply it to the points either).
  Status ParseViewpoint(const std::vector<std::string_view>& words) {
    double v = 0.0;
    if (words.size() != 8 ||
        !std::all_of(words.begin() + 1, words.end(), [&](std::string_view w) { return ParseWhole(w, &v); })) {
      return Corrupt(Where(), "expected 'VIEWPOINT tx ty tz qw qx qy qz'");
    }
    return Status::Ok();
  }

  Status ParseData(const std::vector<std::string_view>& words) {
    static constexpr PcdData kData[] = {PcdData::kAscii, PcdData::kBinary, PcdData::kBinaryCompressed};
    for (PcdData data : kData) {
      if (words.size() == 2 && words[1] == PcdDataName(data)) {
        header_.data = data;
        header_.data_offset = lines_.next_offset();
        header_.data_line = lines_.line_number() + 1;
        return Status::Ok();
      }
    }
    if (words.size() != 2) {
      return Corrupt(Where(), "expected 'DATA ascii', 'DATA binary' or 'DATA binary_compressed'");
    }
    return Unsupported(Where(), "DATA '", TokenAt(words[1].data(), words[1].data() + words[1].size()),
                       "' is not supported (expected ascii, binary or binary_compressed)");
  }

  // At the DATA line: the fields' types and offsets, and how many points there are.
  Status Finish() {
    if (header_.fields.empty()) return Corrupt(Where(), "DATA before FIELDS");
    uint64_t offset = 0;
    for (PcdField& field : header_.fields) {
      if (!IsPcdType(field.type, field.size)) {
        return Unsupported("header line ", type_line_, ": field ", field.name, " has ", TypeName(field),
                           " (PCD has I and U of 1, 2, 4 or 8 bytes and F of 4 or 8)");
      }
      field.offset = offset;
      offset += uint64_t{field.size} * field.count;
      if (offset > kMaxPcdRecordBytes) {
        return LimitExceeded(Where(), "a point's fields take more than the limit of ", kMaxPcdRecordBytes,
                             " bytes");
      }
    }
    return CountPoints();
  }

  // PCL's rules: without WIDTH and HEIGHT the cloud is one row of POINTS; without HEIGHT, one row of WIDTH.
  Status CountPoints() {
    const bool have_width = Seen("WIDTH");
    const bool have_points = Seen("POINTS");
    if (!have_width && !have_points) return Corrupt(Where(), "neither WIDTH nor POINTS says how many points");
    if (!have_width) {
      if (header_.height != 1) return Corrupt(Where(), "HEIGHT ", header_.height, " without WIDTH");
      header_.width = header_.points;
      return Status::Ok();
    }
    const uint64_t w = header_.width, h = header_.height;
    if (h != 0 && w > UINT64_MAX / h) return Corrupt(Where(), "WIDTH ", w, " x HEIGHT ", h, " overflows");
    if (have_points && w * h != header_.points) {
      return Corrupt(Where(), "WIDTH ", w, " x HEIGHT ", h, " is ", w * h, " points, but POINTS says ",
                     header_.points);
    }
    header_.points = w * h;
    return Status::Ok();
  }

  HeaderLines lines_;
  PcdHeader header_;
  std::vector<std::string_view> seen_;  // keywords so far (string literals or the header's own bytes)
  size_t type_line_ = 0;                // the last SIZE or TYPE line
};

// ---------------------------------------------------------------------------------------------------------------
// What the reader takes from the fields.

enum Slot : int { kX, kY, kZ, kColour, kSlotCount };

struct Layout {
  std::array<int, kSlotCount> field;  // field index per slot; -1 for an absent colour
  std::array<PlyType, kSlotCount> type;
  bool has_colour = false;
  bool has_alpha = false;
};

StatusOr<Layout> ResolveLayout(const PcdHeader& header) {
  Layout layout;
  layout.field.fill(-1);
  layout.type.fill(PlyType::kUint32);
  static constexpr std::string_view kXyz[3] = {"x", "y", "z"};
  for (int s = kX; s <= kZ; ++s) {
    const int f = header.FindField(kXyz[s]);
    if (f < 0) {
      return Unsupported("no field ", kXyz[s], " (FIELDS ", FieldList(header),
                         "): a point cloud needs x, y and z");
    }
    const PcdField& field = header.fields[f];
    if (field.count != 1) {
      return Unsupported("field ", field.name, " has COUNT ", field.count,
                         "; x, y and z take one value each");
    }
    const std::optional<PlyType> type = ScalarType(field);
    if (!type) {
      return Unsupported("field ", field.name, " has ", TypeName(field), ": 64-bit integer coordinates");
    }
    layout.field[s] = f;
    layout.type[s] = *type;
  }
  // PCL's packed colours: PointXYZRGBA's "rgba", PointXYZRGB's "rgb".
  for (const std::string_view name : {"rgba", "rgb"}) {
    const int f = header.FindField(name);
    if (f < 0) continue;
    const PcdField& field = header.fields[f];
    if (field.size != 4 || field.count != 1) {
      return Unsupported("field ", field.name, " has SIZE ", field.size, " and COUNT ", field.count,
                         "; a packed colour is one 4-byte value");
    }
    layout.field[kColour] = f;
    layout.type[kColour] = *ScalarType(field);
    layout.has_colour = true;
    layout.has_alpha = name == "rgba";
    break;
  }
  return layout;
}

enum class Added { kYes, kNan, kInfinite };

// Appends a point from its coordinates and packed colour bits, unless a coordinate is NaN (counted) or
// infinite (the caller's error).
Added AddPoint(const std::array<double, 3>& xyz, uint32_t bits, const Layout& layout, PointCloud* cloud) {
  if (std::isnan(xyz[0]) || std::isnan(xyz[1]) || std::isnan(xyz[2])) {
    ++cloud->nan_points_skipped;
    return Added::kNan;
  }
  if (std::isinf(xyz[0]) || std::isinf(xyz[1]) || std::isinf(xyz[2])) return Added::kInfinite;
  cloud->positions.push_back(xyz);
  if (layout.has_colour) {
    cloud->colours.push_back({static_cast<uint8_t>(bits >> 16), static_cast<uint8_t>(bits >> 8),
                              static_cast<uint8_t>(bits),
                              layout.has_alpha ? static_cast<uint8_t>(bits >> 24) : uint8_t{255}});
  }
  return Added::kYes;
}

void StartCloud(uint64_t points, const Layout& layout, PointCloud* cloud) {
  cloud->positions.reserve(points);
  if (layout.has_colour) cloud->colours.reserve(points);
  cloud->has_alpha = layout.has_alpha;
}

// ---------------------------------------------------------------------------------------------------------------
// Binary bodies: each slot's values at a base and a stride, interleaved records (binary) or one field after
// another (binary_compressed, once decompressed).

struct Column {
  const uint8_t* base = nullptr;
  size_t stride = 0;
};

Status ReadColumns(const std::array<Column, kSlotCount>& column, const Layout& layout, uint64_t points,
                   const std::function<std::string(uint64_t)>& where, PointCloud* cloud) {
  StartCloud(points, layout, cloud);
  std::array<double, 3> xyz;
  for (uint64_t i = 0; i < points; ++i) {
    for (int s = kX; s <= kZ; ++s) {
      xyz[s] = LoadAsDouble<kBigEndianHost>(column[s].base + i * column[s].stride, layout.type[s]);
    }
    const uint32_t bits =
        layout.has_colour ? Load<uint32_t, kBigEndianHost>(column[kColour].base + i * column[kColour].stride)
                          : 0;
    if (AddPoint(xyz, bits, layout, cloud) == Added::kInfinite) {
      return Corrupt(where(i), " has an infinite coordinate ", DescribeXyz(xyz.data()));
    }
  }
  return Status::Ok();
}

Status ReadBinary(std::span<const uint8_t> bytes, const PcdHeader& header, const Layout& layout,
                  PointCloud* cloud) {
  const size_t record = header.RecordSize();  // >= 3: x, y and z are there
  const size_t left = bytes.size() - header.data_offset;
  if (header.points > left / record) {
    const uint64_t first_short = left / record;
    return Truncated("point ", first_short, " of ", header.points, " ends at byte offset ",
                     header.data_offset + (first_short + 1) * record, ", file has ", bytes.size(), " bytes");
  }
  std::array<Column, kSlotCount> column;
  for (int s = 0; s < kSlotCount; ++s) {
    if (layout.field[s] >= 0) {
      column[s] = {bytes.data() + header.data_offset + header.fields[layout.field[s]].offset, record};
    }
  }
  return ReadColumns(
      column, layout, header.points,
      [&](uint64_t i) { return StrCat("point ", i, " at byte offset ", header.data_offset + i * record); },
      cloud);
}

// LZF's densest code: a 3-byte back reference copies 264 bytes.
constexpr uint64_t kLzfMaxExpansion = 88;

Status ReadCompressed(std::span<const uint8_t> bytes, const PcdHeader& header, const Layout& layout,
                      const PcdLimits& limits, PointCloud* cloud) {
  const size_t at = header.data_offset;
  const size_t left = bytes.size() - at;
  if (left < 8) {
    return Truncated("binary_compressed data at byte offset ", at, " needs 8 bytes of sizes, the file has ",
                     left);
  }
  const uint64_t compressed = Load<uint32_t, kBigEndianHost>(bytes.data() + at);
  const uint64_t uncompressed = Load<uint32_t, kBigEndianHost>(bytes.data() + at + 4);
  const uint64_t packed = header.PackedSize();  // >= 3: x, y and z are there
  // Divided rather than multiplied: a caller's max_points may be large enough for points x packed to
  // overflow.
  if (uncompressed % packed != 0 || uncompressed / packed != header.points) {
    const bool fits = header.points <= UINT64_MAX / packed;
    return Corrupt("binary_compressed sizes at byte offset ", at, ": ", uncompressed,
                   " bytes uncompressed, but ", header.points, " points of ", packed,
                   " bytes (the fields but _) are ", fits ? StrCat(header.points * packed) : "over 2^64");
  }
  const uint64_t expected = uncompressed;
  if (expected > limits.max_decompressed_bytes) {
    return LimitExceeded("binary_compressed data of ", expected, " bytes, more than the limit of ",
                         limits.max_decompressed_bytes);
  }
  if (compressed > left - 8) {
    return Truncated("binary_compressed data of ", compressed, " bytes at byte offset ", at + 8,
                     " ends at byte offset ", at + 8 + compressed, ", file has ", bytes.size(), " bytes");
  }
  if (expected == 0) {  // no points: the cloud still says what it would hold (alpha)
    StartCloud(0, layout, cloud);
    return Status::Ok();
  }
  // Before allocating: LZF cannot expand the compressed bytes that far (and needs at least one).
  if (expected > kLzfMaxExpansion * compressed) {
    return Corrupt("binary_compressed data of ", compressed, " bytes cannot decompress to ", expected,
                   " (LZF expands at most ", kLzfMaxExpansion, " times)");
  }
  std::vector<uint8_t> fields(expected);
  const unsigned int got = lzf_decompress(bytes.data() + at + 8, static_cast<unsigned int>(compressed),
                                          fields.data(), static_cast<unsigned int>(expected));
  if (got != expected) {
    return Corrupt("binary_compressed data at byte offset ", at + 8, " is not LZF data of ", expected,
                   " bytes", got == 0 ? " (corrupt, or longer)" : StrCat(" (it gives ", got, ")"));
  }
  // Field after field, padding left out.
  std::array<Column, kSlotCount> column;
  std::vector<size_t> plane(header.fields.size());
  size_t start = 0;
  for (size_t f = 0; f < header.fields.size(); ++f) {
    plane[f] = start;
    if (!header.fields[f].IsPadding()) start += header.points * header.fields[f].Bytes();
  }
  for (int s = 0; s < kSlotCount; ++s) {
    if (layout.field[s] >= 0) {
      column[s] = {fields.data() + plane[layout.field[s]], header.fields[layout.field[s]].Bytes()};
    }
  }
  return ReadColumns(
      column, layout, header.points, [](uint64_t i) { return StrCat("point ", i); }, cloud);
}

// ---------------------------------------------------------------------------------------------------------------
// Ascii body: one point a line, each field's COUNT values in turn; blank lines are skipped.

class AsciiBody {
 public:
  AsciiBody(std::span<const uint8_t> bytes, const PcdHeader& header)
      : p_(reinterpret_cast<const char*>(bytes.data()) + header.data_offset),
        end_(reinterpret_cast<const char*>(bytes.data()) + bytes.size()),
        line_(header.data_line),
        header_(header) {}

  Status Read(const Layout& layout, PointCloud* cloud) {
    const uint64_t values = header_.ValuesPerPoint();  // >= 3: x, y and z are there
    // Each value takes at least a character, so a POINTS the bytes left cannot hold is a lie, caught before
    // anything is allocated. (Loose on purpose, as in the PLY reader: a tighter bound would hide the
    // line-level errors below.)
    const uint64_t left = static_cast<uint64_t>(end_ - p_);
    if (header_.points > left / values) {
      return Truncated("line ", line_, ": ", header_.points, " points of ", values,
                       " values cannot fit in the ", left, " bytes left");
    }
    slot_of_value_.assign(values, -1);
    for (int s = 0; s < kSlotCount; ++s) {
      if (layout.field[s] < 0) continue;
      size_t index = 0;
      for (int f = 0; f < layout.field[s]; ++f) index += header_.fields[f].count;
      slot_of_value_[index] = static_cast<int8_t>(s);
    }
    StartCloud(header_.points, layout, cloud);
    for (uint64_t i = 0; i < header_.points; ++i) OIC_RETURN_IF_ERROR(ReadPoint(i, layout, cloud));
    return CheckEnd();
  }

 private:
  Status ReadPoint(uint64_t i, const Layout& layout, PointCloud* cloud) {
    SkipBlankLines();
    if (p_ == end_) {
      return Truncated("line ", line_, ": the file ends after ", i, " of ", header_.points, " points");
    }
    std::array<double, kSlotCount> slot_value{};
    size_t k = 0;
    while (true) {
      while (p_ != end_ && IsBlank(*p_)) ++p_;
      if (p_ == end_ || *p_ == '\n') break;
      const char* token = p_;
      while (p_ != end_ && !IsBlank(*p_) && *p_ != '\n') ++p_;
      if (k == slot_of_value_.size()) {
        return Corrupt("line ", line_, ": point ", i, " has more than the ", k,
                       " values its fields' COUNTs add up to");
      }
      const int slot = slot_of_value_[k++];
      if (slot >= 0 && ParseNumber(token, p_, layout.type[slot], &slot_value[slot]) != p_) {
        const PcdField& field = header_.fields[layout.field[slot]];
        return Corrupt("line ", line_, ": '", TokenAt(token, end_), "' is not a ", TypeName(field),
                       " value (field ", field.name, " of point ", i, ")");
      }
    }
    if (k < slot_of_value_.size()) {
      return Corrupt("line ", line_, ": point ", i, " has ", k, " values, its fields' COUNTs add up to ",
                     slot_of_value_.size());
    }
    const std::array<double, 3> xyz = {slot_value[kX], slot_value[kY], slot_value[kZ]};
    if (AddPoint(xyz, ColourBits(slot_value[kColour], layout.type[kColour]), layout, cloud) ==
        Added::kInfinite) {
      return Corrupt("line ", line_, ": point ", i, " has an infinite coordinate ", DescribeXyz(xyz.data()));
    }
    if (p_ != end_) {
      ++p_;
      ++line_;
    }
    return Status::Ok();
  }

  // The colour's bits from its number as written: PCL since 1.8 writes the integer (TYPE U), older
  // versions the float whose bits they are (TYPE F).
  static uint32_t ColourBits(double v, PlyType type) {
    if (type == PlyType::kFloat32) return std::bit_cast<uint32_t>(static_cast<float>(v));
    if (type == PlyType::kInt32) return static_cast<uint32_t>(static_cast<int32_t>(v));
    return static_cast<uint32_t>(v);
  }

  // More than whitespace after the last point means POINTS is too small.
  Status CheckEnd() {
    SkipBlankLines();
    if (p_ != end_) {
      return Corrupt("line ", line_, ": data after the last of the ", header_.points, " points");
    }
    return Status::Ok();
  }

  void SkipBlankLines() { p_ = oic::SkipBlankLines(p_, end_, &line_); }

  const char* p_;
  const char* end_;
  size_t line_;
  const PcdHeader& header_;
  std::vector<int8_t> slot_of_value_;  // per value of a line: the slot it fills, or -1 (skipped)
};

StatusOr<PointCloud> ReadPointCloud(std::span<const uint8_t> bytes, const PcdLimits& limits) {
  OIC_ASSIGN_OR_RETURN(const PcdHeader header, HeaderParser(bytes).Parse());
  if (header.points > limits.max_points) {
    return LimitExceeded("the header declares ", header.points, " points, more than the limit of ",
                         limits.max_points);
  }
  OIC_ASSIGN_OR_RETURN(const Layout layout, ResolveLayout(header));
  PointCloud cloud;
  switch (header.data) {
    case PcdData::kAscii:
      OIC_RETURN_IF_ERROR(AsciiBody(bytes, header).Read(layout, &cloud));
      break;
    case PcdData::kBinary:
      OIC_RETURN_IF_ERROR(ReadBinary(bytes, header, layout, &cloud));
      break;
    case PcdData::kBinaryCompressed:
      OIC_RETURN_IF_ERROR(ReadCompressed(bytes, header, layout, limits, &cloud));
      break;
  }
  return cloud;
}

}  // namespace

StatusOr<PcdHeader> ParsePcdHeader(std::span<const uint8_t> bytes) {
  return InContext(HeaderParser(bytes).Parse(), "PCD: ");
}

bool LooksLikePcd(std::span<const uint8_t> bytes) {
  constexpr std::string_view kMagic = "# .PCD";
  if (bytes.size() >= kMagic.size() && std::equal(kMagic.begin(), kMagic.end(), bytes.begin())) return true;
  // Other writers start with their own comment, or with no comment at all.
  HeaderLines lines(bytes.first(std::min(bytes.size(), size_t{1} << 16)));
  std::string_view line;
  while (lines.Next(&line)) {
    const std::vector<std::string_view> words = SplitWords(line);
    if (words.empty() || words[0].front() == '#') continue;
    return words[0] == "VERSION" || words[0] == "FIELDS";
  }
  return false;
}

StatusOr<PointCloud> ReadPcdPointCloud(std::span<const uint8_t> bytes, const PcdLimits& limits) {
  return InContext(ReadPointCloud(bytes, limits), "PCD: ");
}

StatusOr<PointCloud> ReadPcdPointCloudFile(const std::string& path, const PcdLimits& limits) {
  return ReadWholeFile(path, "PCD",
                       [&](std::span<const uint8_t> bytes) { return ReadPointCloud(bytes, limits); });
}

}  // namespace oic
