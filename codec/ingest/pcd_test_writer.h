// Tests and fuzzing only: PCD files written the way the Point Cloud Library's PCDWriter writes them
// (io/src/pcd_io.cpp, io/include/pcl/io/impl/pcd_io.hpp), so that the reader is tested on what PCL writes
// rather than on what it reads. Header only; its users link liblzf::liblzf.
//
// What PCL does, and this does too: the header "# .PCD v0.7 ..." comment, VERSION 0.7,
// FIELDS/SIZE/TYPE/COUNT, WIDTH, HEIGHT, VIEWPOINT 0 0 0 1 0 0 0, POINTS, DATA. binary: the records as they
// are in memory, their gaps declared as "_" fields of SIZE 1, TYPE U and COUNT the gap's bytes
// (PCLPointCloud2's writer), or the fields packed without gaps (the PointT writer). binary_compressed: no
// "_", each field's values for all points in turn, LZF-compressed behind the two sizes. ascii: no "_", values
// separated by one space, NaN as "nan", floats with 8 significant digits (PCL's default precision). A packed
// colour ("rgb", "rgba") is typed U, and ascii writes the integer of its bits (PCL since 1.8); like older
// PCL, old_pcl_rgb keeps an "rgb" float TYPE F and writes the float itself.
#pragma once

#include <lzf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <locale>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "codec/ingest/pcd_reader.h"

namespace oic {

struct PcdWriteField {
  std::string name;
  char type = 'F';
  uint32_t size = 4;
  uint32_t count = 1;
  uint32_t offset = 0;  // where the field starts in a record
};

// A pcl::PCLPointCloud2 in miniature: width x height records of point_step bytes, each field at its offset;
// the bytes no field covers are padding. Fields named "_" and fields of COUNT 0 are padding too.
struct PcdRecords {
  std::vector<PcdWriteField> fields;
  uint32_t point_step = 0;
  uint64_t width = 0;
  uint64_t height = 1;
  std::vector<uint8_t> data;  // width x height x point_step bytes
};

struct PcdWriteOptions {
  bool padding_fields = true;  // binary: "_" fields for the gaps; false: the fields packed
  bool old_pcl_rgb = false;    // "rgb" keeps its own TYPE (F) and ascii writes the float
  int precision = 8;           // ascii significant digits; 0: enough to read back exactly (9 or 17)
};

// width x height points of the given fields, point_step bytes each, every byte 0xAB until set: padding that a
// reader should skip shows when it does not.
inline PcdRecords PcdCloud(std::vector<PcdWriteField> fields, uint32_t point_step, uint64_t width,
                           uint64_t height = 1) {
  PcdRecords records;
  records.fields = std::move(fields);
  records.point_step = point_step;
  records.width = width;
  records.height = height;
  records.data.assign(width * height * point_step, 0xAB);
  return records;
}

// PCL's point types, laid out as pcl/point_types.h has them in memory: PCL_ADD_POINT4D pads x, y, z to 16
// bytes; PointXYZRGB's rgb is a float whose bits are 0xAARRGGBB (PCL sets alpha to 255), PointXYZRGBA's rgba
// the same bits as an unsigned integer.
enum class PclPoint { kXYZ, kXYZRGB, kXYZRGBA, kXYZRGBNormal };

inline PcdRecords PcdCloud(PclPoint point, uint64_t width, uint64_t height = 1) {
  std::vector<PcdWriteField> fields = {{"x", 'F', 4, 1, 0}, {"y", 'F', 4, 1, 4}, {"z", 'F', 4, 1, 8}};
  switch (point) {
    case PclPoint::kXYZ:
      return PcdCloud(fields, 16, width, height);
    case PclPoint::kXYZRGB:
      fields.push_back({"rgb", 'F', 4, 1, 16});
      return PcdCloud(fields, 32, width, height);
    case PclPoint::kXYZRGBA:
      fields.push_back({"rgba", 'U', 4, 1, 16});
      return PcdCloud(fields, 32, width, height);
    case PclPoint::kXYZRGBNormal:
      fields.insert(fields.end(), {{"normal_x", 'F', 4, 1, 16},
                                   {"normal_y", 'F', 4, 1, 20},
                                   {"normal_z", 'F', 4, 1, 24},
                                   {"rgb", 'F', 4, 1, 32},
                                   {"curvature", 'F', 4, 1, 36}});
      return PcdCloud(fields, 48, width, height);
  }
  return {};
}

// Stores v at p as a value of the field's TYPE and SIZE.
inline void StorePcdValue(const PcdWriteField& f, uint8_t* p, double v) {
  auto put = [p](auto value) { std::memcpy(p, &value, sizeof value); };
  if (f.type == 'F') {
    f.size == 4 ? put(static_cast<float>(v)) : put(v);
  } else if (f.type == 'I') {
    if (f.size == 1) put(static_cast<int8_t>(v));
    if (f.size == 2) put(static_cast<int16_t>(v));
    if (f.size == 4) put(static_cast<int32_t>(v));
    if (f.size == 8) put(static_cast<int64_t>(v));
  } else {
    if (f.size == 1) put(static_cast<uint8_t>(v));
    if (f.size == 2) put(static_cast<uint16_t>(v));
    if (f.size == 4) put(static_cast<uint32_t>(v));
    if (f.size == 8) put(static_cast<uint64_t>(v));
  }
}

namespace pcd_test_writer_internal {

inline std::vector<PcdWriteField> RealFields(const PcdRecords& records) {
  std::vector<PcdWriteField> fields;
  for (const PcdWriteField& f : records.fields) {
    if (f.name != "_" && f.count > 0) fields.push_back(f);
  }
  std::stable_sort(fields.begin(), fields.end(),
                   [](const PcdWriteField& a, const PcdWriteField& b) { return a.offset < b.offset; });
  return fields;
}

// The TYPE the header gives a field: PCL since 1.8 types a packed colour U (its "rgba" always was), and
// writes the integer of its bits in ascii.
inline char HeaderType(const PcdWriteField& f, const PcdWriteOptions& options) {
  const bool packed_colour = (f.name == "rgb" || f.name == "rgba") && f.size == 4;
  return packed_colour && !options.old_pcl_rgb ? 'U' : f.type;
}

inline void AppendText(std::vector<uint8_t>& out, const std::string& text) {
  out.insert(out.end(), text.begin(), text.end());
}

template <class T>
T ValueAt(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline void WriteValue(std::ostringstream& line, const PcdWriteField& f, const uint8_t* p,
                       const PcdWriteOptions& options) {
  const char type = HeaderType(f, options);
  if (type == 'F') {
    const double v = f.size == 4 ? ValueAt<float>(p) : ValueAt<double>(p);
    const int digits = options.precision > 0 ? options.precision : f.size == 4 ? 9 : 17;
    line.precision(digits);
    if (std::isnan(v)) {
      line << "nan";
    } else {
      line << v;
    }
    return;
  }
  // Integers widened first: an int8_t would print as a character.
  if (type == 'I') {
    line << (f.size == 1   ? int64_t{ValueAt<int8_t>(p)}
             : f.size == 2 ? int64_t{ValueAt<int16_t>(p)}
             : f.size == 4 ? int64_t{ValueAt<int32_t>(p)}
                           : ValueAt<int64_t>(p));
  } else {
    line << (f.size == 1   ? uint64_t{p[0]}
             : f.size == 2 ? uint64_t{ValueAt<uint16_t>(p)}
             : f.size == 4 ? uint64_t{ValueAt<uint32_t>(p)}
                           : ValueAt<uint64_t>(p));
  }
}

}  // namespace pcd_test_writer_internal

inline std::vector<uint8_t> WritePcd(const PcdRecords& records, PcdData data,
                                     const PcdWriteOptions& options = {}) {
  using namespace pcd_test_writer_internal;
  const std::vector<PcdWriteField> fields = RealFields(records);
  const uint64_t points = records.width * records.height;
  std::ostringstream names, sizes, types, counts;
  auto declare = [&](const std::string& name, char type, uint32_t size, uint32_t count) {
    names << " " << name;
    sizes << " " << size;
    types << " " << type;
    counts << " " << count;
  };
  uint32_t at = 0;
  for (const PcdWriteField& f : fields) {
    if (data == PcdData::kBinary && options.padding_fields && f.offset > at) {
      declare("_", 'U', 1, f.offset - at);
    }
    declare(f.name, HeaderType(f, options), f.size, f.count);
    at = f.offset + f.size * f.count;
  }
  if (data == PcdData::kBinary && options.padding_fields && records.point_step > at) {
    declare("_", 'U', 1, records.point_step - at);
  }
  std::ostringstream header;
  header.imbue(std::locale::classic());
  header << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS" << names.str() << "\nSIZE"
         << sizes.str() << "\nTYPE" << types.str() << "\nCOUNT" << counts.str() << "\nWIDTH " << records.width
         << "\nHEIGHT " << records.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points << "\nDATA "
         << PcdDataName(data) << "\n";
  std::vector<uint8_t> out;
  AppendText(out, header.str());

  const uint8_t* base = records.data.data();
  if (data == PcdData::kAscii) {
    for (uint64_t i = 0; i < points; ++i) {
      std::ostringstream line;
      line.imbue(std::locale::classic());
      const char* separator = "";
      for (const PcdWriteField& f : fields) {
        for (uint32_t c = 0; c < f.count; ++c) {
          line << separator;
          separator = " ";
          WriteValue(line, f, base + i * records.point_step + f.offset + c * f.size, options);
        }
      }
      AppendText(out, line.str() + "\n");
    }
  } else if (data == PcdData::kBinary && options.padding_fields) {
    out.insert(out.end(), records.data.begin(),
               records.data.begin() + static_cast<long>(points * records.point_step));
  } else {
    // Packed: record by record (binary), or field by field (binary_compressed).
    std::vector<uint8_t> packed;
    const bool by_field = data == PcdData::kBinaryCompressed;
    for (uint64_t outer = 0; outer < (by_field ? fields.size() : points); ++outer) {
      for (uint64_t inner = 0; inner < (by_field ? points : fields.size()); ++inner) {
        const PcdWriteField& f = fields[by_field ? outer : inner];
        const uint8_t* p = base + (by_field ? inner : outer) * records.point_step + f.offset;
        packed.insert(packed.end(), p, p + f.size * f.count);
      }
    }
    if (!by_field) {
      out.insert(out.end(), packed.begin(), packed.end());
    } else {
      std::vector<uint8_t> compressed(packed.size() + packed.size() / 16 + 64);
      const uint32_t size = packed.empty()
                                ? 0
                                : lzf_compress(packed.data(), static_cast<unsigned>(packed.size()),
                                               compressed.data(), static_cast<unsigned>(compressed.size()));
      const uint32_t sizes_field[2] = {size, static_cast<uint32_t>(packed.size())};
      const auto* raw = reinterpret_cast<const uint8_t*>(sizes_field);
      out.insert(out.end(), raw, raw + sizeof sizes_field);
      out.insert(out.end(), compressed.begin(), compressed.begin() + size);
    }
  }
  return out;
}

}  // namespace oic
