#include "codec/ingest/pcd_reader.h"

#include <gtest/gtest.h>
#include <lzf.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "codec/ingest/ingest.h"
#include "codec/ingest/pcd_test_writer.h"

namespace oic {
namespace {

using Xyz = std::array<double, 3>;
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

std::vector<uint8_t> Bytes(std::string_view text) { return std::vector<uint8_t>(text.begin(), text.end()); }

PointCloud ReadOk(const std::vector<uint8_t>& bytes, const PcdLimits& limits = {}) {
  StatusOr<PointCloud> cloud = ReadPcdPointCloud(bytes, limits);
  EXPECT_TRUE(cloud.ok()) << cloud.status().ToString();
  return cloud.ok() ? std::move(cloud).value() : PointCloud{};
}

// The error's code and that its message contains every one of the fragments.
void ExpectError(const std::vector<uint8_t>& bytes, StatusCode code,
                 const std::vector<std::string>& fragments, const PcdLimits& limits = {}) {
  const StatusOr<PointCloud> cloud = ReadPcdPointCloud(bytes, limits);
  ASSERT_FALSE(cloud.ok()) << "read " << cloud->positions.size() << " points";
  EXPECT_EQ(cloud.status().code(), code) << cloud.status().ToString();
  EXPECT_EQ(cloud.status().message().rfind("PCD: ", 0), 0u) << cloud.status().ToString();
  for (const std::string& f : fragments) {
    EXPECT_NE(cloud.status().message().find(f), std::string::npos)
        << "'" << f << "' not in: " << cloud.status().ToString();
  }
}

void ExpectError(std::string_view text, StatusCode code, const std::vector<std::string>& fragments) {
  ExpectError(Bytes(text), code, fragments);
}

// A file, or the part of one a test adds, with the error it must get.
struct ErrorCase {
  std::string text;
  StatusCode code;
  std::vector<std::string> fragments;
};

// ---------------------------------------------------------------------------------------------------------------
// Clouds laid out in memory as PCL's point types are (or as a test says), values set by field name.

class Cloud {
 public:
  explicit Cloud(PcdRecords r) : records(std::move(r)) {}

  // Value c of the field at point i, converted to the field's TYPE and SIZE.
  Cloud& Set(uint64_t i, std::string_view name, double v, uint32_t c = 0) {
    const PcdWriteField& f = Find(name);
    StorePcdValue(f, records.data.data() + i * records.point_step + f.offset + c * f.size, v);
    return *this;
  }
  // A packed colour's 32 bits, whatever the field's TYPE.
  Cloud& SetBits(uint64_t i, std::string_view name, uint32_t bits) {
    std::memcpy(records.data.data() + i * records.point_step + Find(name).offset, &bits, sizeof bits);
    return *this;
  }
  Cloud& SetXyz(uint64_t i, float x, float y, float z) {
    return Set(i, "x", x).Set(i, "y", y).Set(i, "z", z);
  }

  std::vector<uint8_t> Write(PcdData data, const PcdWriteOptions& options = {}) const {
    return WritePcd(records, data, options);
  }

  PcdRecords records;

 private:
  const PcdWriteField& Find(std::string_view name) const {
    for (const PcdWriteField& f : records.fields) {
      if (f.name == name) return f;
    }
    ADD_FAILURE() << "no field " << name;
    return records.fields.front();
  }
};

constexpr uint32_t kRgbStep = 32;  // PointXYZRGB and PointXYZRGBA

// Every way PCL writes a cloud.
struct Encoding {
  const char* name;
  PcdData data;
  PcdWriteOptions options;
};

std::vector<Encoding> AllEncodings() {
  PcdWriteOptions packed;
  packed.padding_fields = false;
  PcdWriteOptions old_rgb;
  old_rgb.old_pcl_rgb = true;
  // Older PCL wrote ascii rgb as the float, with 8 digits: not always enough for the last bit, so 9 here.
  PcdWriteOptions old_rgb_ascii = old_rgb;
  old_rgb_ascii.precision = 9;
  return {{"ascii", PcdData::kAscii, {}},
          {"ascii, old PCL rgb float", PcdData::kAscii, old_rgb_ascii},
          {"binary with _ padding", PcdData::kBinary, {}},
          {"binary packed", PcdData::kBinary, packed},
          {"binary, old PCL rgb TYPE F", PcdData::kBinary, old_rgb},
          {"binary_compressed", PcdData::kBinaryCompressed, {}}};
}

uint32_t PclRgb(uint8_t r, uint8_t g, uint8_t b) {
  return 0xFF000000u | uint32_t{r} << 16 | uint32_t{g} << 8 | b;
}

// ---------------------------------------------------------------------------------------------------------------
// Header

TEST(PcdHeader, ParsesWhatPclWrites) {
  Cloud cloud(PcdCloud(PclPoint::kXYZRGB, 3, 2));
  const std::vector<uint8_t> bytes = cloud.Write(PcdData::kBinary);
  const std::string text(bytes.begin(), bytes.end());
  const std::string expected_header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z _ rgb _\nSIZE 4 4 4 1 4 1\n"
      "TYPE F F F U U U\nCOUNT 1 1 1 4 1 12\nWIDTH 3\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA "
      "binary\n";
  ASSERT_EQ(text.substr(0, expected_header.size()), expected_header);
  EXPECT_EQ(bytes.size(), expected_header.size() + 6 * kRgbStep);

  const StatusOr<PcdHeader> header = ParsePcdHeader(bytes);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_EQ(header->version, "0.7");
  EXPECT_EQ(header->data, PcdData::kBinary);
  EXPECT_EQ(header->width, 3u);
  EXPECT_EQ(header->height, 2u);
  EXPECT_EQ(header->points, 6u);
  EXPECT_EQ(header->data_offset, expected_header.size());
  EXPECT_EQ(header->data_line, 12u);
  ASSERT_EQ(header->fields.size(), 6u);
  const size_t offsets[] = {0, 4, 8, 12, 16, 20};
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(header->fields[i].offset, offsets[i]) << i;
  EXPECT_TRUE(header->fields[3].IsPadding());
  EXPECT_EQ(header->fields[3].type, 'U');
  EXPECT_EQ(header->fields[3].size, 1u);
  EXPECT_EQ(header->fields[5].count, 12u);
  EXPECT_EQ(header->fields[4].name, "rgb");
  EXPECT_EQ(header->fields[4].type, 'U');
  EXPECT_EQ(header->RecordSize(), kRgbStep);
  EXPECT_EQ(header->PackedSize(), 16u);
  EXPECT_EQ(header->ValuesPerPoint(), 4u + 4 + 12);
  EXPECT_EQ(header->FindField("rgb"), 4);
  EXPECT_EQ(header->FindField("rgba"), -1);
}

TEST(PcdHeader, OldSpellingsDefaultsCommentsAndCrLf) {
  // .7, COLUMNS, no SIZE/TYPE/COUNT (all F 4 x 1), no WIDTH/HEIGHT (one row of POINTS), comments, blank
  // lines and "\r\n".
  const std::vector<uint8_t> bytes = Bytes(
      "# written by hand\r\nVERSION .7\r\n\r\n# more\r\nCOLUMNS x y z\r\nPOINTS 2\r\nDATA ascii\r\n"
      "1 2 3\r\n4.5 5 -6\r\n");
  const StatusOr<PcdHeader> header = ParsePcdHeader(bytes);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_EQ(header->version, ".7");
  EXPECT_EQ(header->width, 2u);
  EXPECT_EQ(header->height, 1u);
  EXPECT_EQ(header->points, 2u);
  EXPECT_EQ(header->data_line, 8u);
  ASSERT_EQ(header->fields.size(), 3u);
  for (const PcdField& f : header->fields) {
    EXPECT_EQ(f.type, 'F');
    EXPECT_EQ(f.size, 4u);
    EXPECT_EQ(f.count, 1u);
  }
  const PointCloud cloud = ReadOk(bytes);
  ASSERT_EQ(cloud.positions.size(), 2u);
  EXPECT_EQ(cloud.positions[1], (Xyz{4.5, 5, -6}));

  // WIDTH without HEIGHT or POINTS: one row of WIDTH.
  const StatusOr<PcdHeader> width_only = ParsePcdHeader(Bytes("FIELDS x y z\nWIDTH 5\nDATA binary\n"));
  ASSERT_TRUE(width_only.ok()) << width_only.status().ToString();
  EXPECT_EQ(width_only->points, 5u);
  EXPECT_EQ(width_only->height, 1u);
}

TEST(PcdHeader, ErrorsNameTheLineAndWhatWasExpected) {
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const std::string tail = "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\n4 5 6\n";
  const ErrorCase cases[] = {
      {"VERSION 0.8\n" + head.substr(12) + tail,
       StatusCode::kUnsupported,
       {"header line 1", "VERSION '0.8'"}},
      {head + "DATA binary_lzma\n",
       StatusCode::kUnsupported,
       {"header line 6", "DATA 'binary_lzma' is not supported", "ascii, binary or binary_compressed"}},
      {head + "WIDTH 2\nDATA\n", StatusCode::kCorrupt, {"header line 7", "expected 'DATA ascii'"}},
      {"VERSION 0.7\nSIZE 4 4 4\n" + tail, StatusCode::kCorrupt, {"header line 2", "SIZE before FIELDS"}},
      {"FIELDS x y z\nSIZE 4 4\n" + tail,
       StatusCode::kCorrupt,
       {"header line 2", "SIZE has 2 entries for 3 fields"}},
      {"FIELDS x y z\nTYPE F F D\n" + tail,
       StatusCode::kUnsupported,
       {"header line 2", "TYPE 'D' of field z", "expected I, U or F"}},
      {"FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\n" + tail,
       StatusCode::kUnsupported,
       {"header line 3", "field z has TYPE F SIZE 2"}},
      {"FIELDS x y z\nTYPE U U U\nSIZE 4 4 3\n" + tail,
       StatusCode::kUnsupported,
       {"header line 3", "field z has TYPE U SIZE 3"}},
      {"FIELDS x y z\nCOUNT 1 one 1\n" + tail,
       StatusCode::kCorrupt,
       {"header line 2", "COUNT 'one' of field y is not a whole number"}},
      {"FIELDS x y x\n" + tail, StatusCode::kCorrupt, {"header line 1", "FIELDS names x twice"}},
      {"FIELDS x y z\nFIELDS x y z\n" + tail,
       StatusCode::kCorrupt,
       {"header line 2", "a second FIELDS line"}},
      {"FIELDS\n" + tail, StatusCode::kCorrupt, {"header line 1", "FIELDS names no field"}},
      {head + "WIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA ascii\n",
       StatusCode::kCorrupt,
       {"header line 9", "WIDTH 3 x HEIGHT 2 is 6 points, but POINTS says 5"}},
      {head + "HEIGHT 2\nPOINTS 4\nDATA ascii\n",
       StatusCode::kCorrupt,
       {"header line 8", "HEIGHT 2 without WIDTH"}},
      {head + "DATA ascii\n", StatusCode::kCorrupt, {"header line 6", "neither WIDTH nor POINTS"}},
      {head + "WIDTH 4294967296\nHEIGHT 4294967296\nDATA ascii\n", StatusCode::kCorrupt, {"overflows"}},
      {head + "WIDTH -2\n", StatusCode::kCorrupt, {"header line 6", "expected 'WIDTH <whole number>'"}},
      {head + "VIEWPOINT 0 0 0 1 0 0\n" + tail,
       StatusCode::kCorrupt,
       {"header line 6", "expected 'VIEWPOINT tx ty tz qw qx qy qz'"}},
      {head + "COLOR rgb\n" + tail, StatusCode::kCorrupt, {"header line 6", "unknown keyword 'COLOR'"}},
      {head + "WIDTH 2\n", StatusCode::kCorrupt, {"no DATA line (the file ends at line 6)"}},
      {"FIELDS x y z\nDATA ascii\n", StatusCode::kCorrupt, {"neither WIDTH nor POINTS"}},
      {"FIELDS x y z\nCOUNT 1 1 1000000\n" + tail,
       StatusCode::kLimitExceeded,
       {"a point's fields take more than the limit of 1048576 bytes"}},
  };
  for (const ErrorCase& c : cases) {
    SCOPED_TRACE(c.text);
    ExpectError(c.text, c.code, c.fragments);
  }
}

TEST(PcdHeader, HeaderLimits) {
  // The DATA line must come in the first MiB.
  std::string text = "FIELDS x y z\nPOINTS 0\n";
  while (text.size() <= kMaxPcdHeaderBytes) text += "# a comment line that goes on and on and on\n";
  ExpectError(text + "DATA ascii\n", StatusCode::kLimitExceeded, {"no DATA line in the first 1048576 bytes"});
  // At most kMaxPcdFields fields.
  std::string fields = "FIELDS x y z";
  for (size_t i = 3; i <= kMaxPcdFields; ++i) fields += " f" + std::to_string(i);
  ExpectError(fields + "\nPOINTS 0\nDATA ascii\n", StatusCode::kLimitExceeded,
              {"header line 1", "4097 fields, more than the limit of 4096"});
  fields.resize(fields.rfind(' '));
  EXPECT_TRUE(ReadPcdPointCloud(Bytes(fields + "\nPOINTS 0\nDATA ascii\n")).ok());
}

TEST(PcdHeader, LooksLikePcdAndTheIngestSniffer) {
  EXPECT_TRUE(LooksLikePcd(Bytes("# .PCD v0.7 - Point Cloud Data file format\n")));
  EXPECT_TRUE(LooksLikePcd(Bytes("VERSION .7\nFIELDS x y z\n")));
  EXPECT_TRUE(LooksLikePcd(Bytes("# my scanner\n\n#another\nFIELDS x y z\n")));
  EXPECT_TRUE(LooksLikePcd(Bytes("  FIELDS x y z\r\n")));
  EXPECT_FALSE(LooksLikePcd(Bytes("# exported by a modeller\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")));
  EXPECT_FALSE(LooksLikePcd(Bytes("ply\nformat ascii 1.0\n")));
  EXPECT_FALSE(LooksLikePcd(Bytes("# only comments\n")));
  EXPECT_FALSE(LooksLikePcd({}));

  const Cloud cloud(PcdCloud(PclPoint::kXYZ, 1));
  for (const Encoding& e : AllEncodings())
    EXPECT_EQ(SniffFormat(cloud.Write(e.data, e.options)), InputFormat::kPcd);
  EXPECT_EQ(SniffFormat(Bytes("VERSION 0.7\n")), InputFormat::kPcd);
  EXPECT_EQ(SniffFormat(Bytes("# exported\nv 0 0 0\n")), InputFormat::kObj);
  EXPECT_EQ(SniffFormat(Bytes("ply\nformat ascii 1.0\n")), InputFormat::kPly);
  EXPECT_EQ(FormatFromPath("scans/room.PCD"), InputFormat::kPcd);
  EXPECT_EQ(ParseInputFormat("pcd").value(), InputFormat::kPcd);
  EXPECT_STREQ(InputFormatName(InputFormat::kPcd), "pcd");
}

// ---------------------------------------------------------------------------------------------------------------
// Reading what PCL writes

TEST(PcdReader, PointXYZRGBInEveryEncoding) {
  Cloud cloud(PcdCloud(PclPoint::kXYZRGB, 4));
  cloud.SetXyz(0, 0.5f, -1.25f, 3).SetBits(0, "rgb", PclRgb(10, 20, 30));
  cloud.SetXyz(1, 1024.75f, 0, -0.001953125f).SetBits(1, "rgb", PclRgb(127, 0, 1));
  cloud.SetXyz(2, -7, 8, 1e-3f).SetBits(2, "rgb", PclRgb(0, 127, 0));
  cloud.SetXyz(3, 123456, -0.1f, 2.5e10f).SetBits(3, "rgb", PclRgb(1, 2, 3));
  const std::vector<Xyz> expected = {{0.5, -1.25, 3},
                                     {1024.75, 0, -0.001953125},
                                     {-7, 8, static_cast<double>(1e-3f)},
                                     {123456, static_cast<double>(-0.1f), static_cast<double>(2.5e10f)}};
  const std::vector<Rgba8> colours = {{10, 20, 30, 255}, {127, 0, 1, 255}, {0, 127, 0, 255}, {1, 2, 3, 255}};
  for (const Encoding& e : AllEncodings()) {
    SCOPED_TRACE(e.name);
    const PointCloud read = ReadOk(cloud.Write(e.data, e.options));
    EXPECT_EQ(read.positions, expected);
    EXPECT_EQ(read.colours, colours);
    EXPECT_FALSE(read.has_alpha);
    EXPECT_EQ(read.nan_points_skipped, 0u);
  }
}

TEST(PcdReader, RgbOfEveryColourAsUnsignedOrFloat) {
  // Red >= 128 under PCL's alpha of 255 makes the rgb float a NaN: its bits are still the colour.
  Cloud cloud(PcdCloud(PclPoint::kXYZRGB, 3));
  cloud.SetXyz(0, 1, 2, 3).SetBits(0, "rgb", PclRgb(255, 128, 0));
  cloud.SetXyz(1, 4, 5, 6).SetBits(1, "rgb", PclRgb(200, 255, 255));
  cloud.SetXyz(2, 7, 8, 9).SetBits(2, "rgb", 0x00FF8040);  // alpha 0 from other writers: ignored for rgb
  const std::vector<Rgba8> colours = {{255, 128, 0, 255}, {200, 255, 255, 255}, {255, 128, 64, 255}};
  for (const Encoding& e : AllEncodings()) {
    if (e.data == PcdData::kAscii && e.options.old_pcl_rgb) continue;  // PCL < 1.8 wrote those as "nan"
    SCOPED_TRACE(e.name);
    const PointCloud read = ReadOk(cloud.Write(e.data, e.options));
    EXPECT_EQ(read.colours, colours);
  }
  // The same 32 bits typed U, F and I read the same.
  for (const char type : {'U', 'F', 'I'}) {
    SCOPED_TRACE(type);
    Cloud typed(PcdCloud(PclPoint::kXYZRGB, 1));
    typed.records.fields[3].type = type;
    typed.SetXyz(0, 1, 2, 3).SetBits(0, "rgb", PclRgb(250, 5, 130));
    PcdWriteOptions keep_type;
    keep_type.old_pcl_rgb = true;  // the header says the field's own TYPE
    for (const PcdData data : {PcdData::kBinary, PcdData::kBinaryCompressed}) {
      EXPECT_EQ(ReadOk(typed.Write(data, keep_type)).colours, (std::vector<Rgba8>{{250, 5, 130, 255}}));
    }
  }
  // Ascii rgb as PCL >= 1.8 writes it (TYPE U, the integer) and as a signed integer.
  const PointCloud u =
      ReadOk(Bytes("FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nPOINTS 1\nDATA ascii\n"
                   "1 2 3 4294934592\n"));
  EXPECT_EQ(u.colours, (std::vector<Rgba8>{{255, 128, 64, 255}}));
  const PointCloud i =
      ReadOk(Bytes("FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F I\nPOINTS 1\nDATA ascii\n"
                   "1 2 3 -32704\n"));
  EXPECT_EQ(i.colours, (std::vector<Rgba8>{{255, 128, 64, 255}}));
}

TEST(PcdReader, PointXYZRGBAKeepsAlpha) {
  Cloud cloud(PcdCloud(PclPoint::kXYZRGBA, 3));
  cloud.SetXyz(0, 1, 2, 3).SetBits(0, "rgba", 0x80FF0000);
  cloud.SetXyz(1, 4, 5, 6).SetBits(1, "rgba", 0x0000FF00);
  cloud.SetXyz(2, 7, 8, 9).SetBits(2, "rgba", 0xFF0000FF);
  const std::vector<Rgba8> colours = {{255, 0, 0, 128}, {0, 255, 0, 0}, {0, 0, 255, 255}};
  for (const Encoding& e : AllEncodings()) {
    SCOPED_TRACE(e.name);
    const PointCloud read = ReadOk(cloud.Write(e.data, e.options));
    EXPECT_EQ(read.colours, colours);
    EXPECT_TRUE(read.has_alpha);
    EXPECT_EQ(read.positions[2], (Xyz{7, 8, 9}));
  }
  // Both fields: rgba wins.
  const PointCloud both =
      ReadOk(Bytes("FIELDS x y z rgb rgba\nTYPE F F F U U\nPOINTS 1\nDATA ascii\n"
                   "1 2 3 255 16777216\n"));
  EXPECT_EQ(both.colours, (std::vector<Rgba8>{{0, 0, 0, 1}}));
  EXPECT_TRUE(both.has_alpha);
}

TEST(PcdReader, OrganizedCloudSkipsAndCountsNanPoints) {
  // A 4 x 3 depth image: PCL marks the pixels without depth with x = y = z = NaN.
  Cloud cloud(PcdCloud(PclPoint::kXYZRGB, 4, 3));
  std::vector<Xyz> expected;
  std::vector<Rgba8> colours;
  for (uint64_t i = 0; i < 12; ++i) {
    const bool hole = i == 1 || i == 5 || i == 6 || i == 11;
    const float x = hole ? kNan : static_cast<float>(i % 4);
    const float y = hole ? kNan : static_cast<float>(i / 4);
    const float z = i == 8 ? kNan : hole ? kNan : 2.5f;  // one NaN coordinate is enough
    cloud.SetXyz(i, x, y, z).SetBits(i, "rgb", PclRgb(static_cast<uint8_t>(i), 0, 0));
    if (!hole && i != 8) {
      expected.push_back({x, y, z});
      colours.push_back({static_cast<uint8_t>(i), 0, 0, 255});
    }
  }
  for (const Encoding& e : AllEncodings()) {
    SCOPED_TRACE(e.name);
    const std::vector<uint8_t> bytes = cloud.Write(e.data, e.options);
    const PointCloud read = ReadOk(bytes);
    EXPECT_EQ(read.positions, expected);
    EXPECT_EQ(read.colours, colours);
    EXPECT_EQ(read.nan_points_skipped, 5u);
    const StatusOr<PcdHeader> header = ParsePcdHeader(bytes);
    ASSERT_TRUE(header.ok());
    EXPECT_EQ(header->width, 4u);
    EXPECT_EQ(header->height, 3u);
  }
  // PCL's ascii NaN is "nan"; other writers print "NaN" or "-nan".
  const PointCloud text =
      ReadOk(Bytes("FIELDS x y z\nWIDTH 2\nHEIGHT 2\nDATA ascii\nnan nan nan\n1 2 3\n"
                   "NaN 0 0\n-nan -nan -nan\n"));
  EXPECT_EQ(text.positions, (std::vector<Xyz>{{1, 2, 3}}));
  EXPECT_EQ(text.nan_points_skipped, 3u);
}

TEST(PcdReader, ExtraFieldsCountsAndPaddingAreSkipped) {
  // PointXYZRGBNormal, and a cloud with a 33-float fpfh, intensity, label, ring, a signed byte and a 64-bit
  // timestamp between its coordinates.
  Cloud normals(PcdCloud(PclPoint::kXYZRGBNormal, 2));
  normals.SetXyz(0, 1, 2, 3).Set(0, "normal_x", kNan).Set(0, "normal_y", 1).Set(0, "normal_z", 0);
  normals.SetBits(0, "rgb", PclRgb(9, 8, 7)).Set(0, "curvature", 0.25);
  normals.SetXyz(1, -1, -2, -3).Set(1, "normal_x", 0).Set(1, "normal_y", 0).Set(1, "normal_z", -1);
  normals.SetBits(1, "rgb", PclRgb(1, 1, 1)).Set(1, "curvature", kNan);

  const std::vector<PcdWriteField> rich_fields = {{"intensity", 'F', 4, 1, 0}, {"x", 'F', 4, 1, 4},
                                                  {"fpfh", 'F', 4, 33, 8},     {"y", 'F', 8, 1, 144},
                                                  {"label", 'U', 4, 1, 152},   {"ring", 'U', 2, 1, 156},
                                                  {"flag", 'I', 1, 1, 158},    {"timestamp", 'U', 8, 1, 160},
                                                  {"z", 'F', 4, 1, 168},       {"rgb", 'F', 4, 1, 176}};
  Cloud rich(PcdCloud(rich_fields, 184, 3));
  for (uint64_t i = 0; i < 3; ++i) {
    const double d = static_cast<double>(i);
    rich.Set(i, "intensity", 100 + d).Set(i, "x", d + 0.5).Set(i, "y", -d * 0.25).Set(i, "z", 10 - d);
    for (uint32_t c = 0; c < 33; ++c) rich.Set(i, "fpfh", c * 1.5 + d, c);
    rich.Set(i, "label", 7 + d).Set(i, "ring", 60000).Set(i, "flag", -100).Set(i, "timestamp", 1e15 + d);
    rich.SetBits(i, "rgb", PclRgb(static_cast<uint8_t>(40 * i), 1, 2));
  }
  for (const Encoding& e : AllEncodings()) {
    SCOPED_TRACE(e.name);
    const PointCloud n = ReadOk(normals.Write(e.data, e.options));
    EXPECT_EQ(n.positions, (std::vector<Xyz>{{1, 2, 3}, {-1, -2, -3}}));
    EXPECT_EQ(n.colours, (std::vector<Rgba8>{{9, 8, 7, 255}, {1, 1, 1, 255}}));
    EXPECT_EQ(n.nan_points_skipped, 0u) << "a NaN normal or curvature is no NaN point";

    const PointCloud r = ReadOk(rich.Write(e.data, e.options));
    EXPECT_EQ(r.positions, (std::vector<Xyz>{{0.5, 0, 10}, {1.5, -0.25, 9}, {2.5, -0.5, 8}}));
    EXPECT_EQ(r.colours, (std::vector<Rgba8>{{0, 1, 2, 255}, {40, 1, 2, 255}, {80, 1, 2, 255}}));
  }
  const StatusOr<PcdHeader> header = ParsePcdHeader(rich.Write(PcdData::kAscii));
  ASSERT_TRUE(header.ok());
  EXPECT_EQ(header->ValuesPerPoint(), 42u);
  EXPECT_EQ(header->fields[header->FindField("fpfh")].count, 33u);
}

TEST(PcdReader, EveryCoordinateTypeInEveryEncoding) {
  const std::vector<PcdWriteField> fields = {
      {"x", 'F', 8, 1, 0}, {"y", 'I', 2, 1, 8}, {"z", 'U', 1, 1, 10}, {"w", 'I', 4, 1, 12}};
  Cloud cloud(PcdCloud(fields, 16, 2));
  cloud.Set(0, "x", 0.1).Set(0, "y", -32768).Set(0, "z", 255).Set(0, "w", 5);
  cloud.Set(1, "x", -1e300).Set(1, "y", 32767).Set(1, "z", 0).Set(1, "w", 6);
  for (const Encoding& e : AllEncodings()) {
    SCOPED_TRACE(e.name);
    PcdWriteOptions exact = e.options;
    exact.precision = 0;  // a double needs 17 digits
    const PointCloud read = ReadOk(cloud.Write(e.data, exact));
    EXPECT_EQ(read.positions, (std::vector<Xyz>{{0.1, -32768, 255}, {-1e300, 32767, 0}}));
    EXPECT_TRUE(read.colours.empty());
  }
  for (const char* type : {"I 1", "U 2", "I 4", "U 4", "F 4"}) {
    SCOPED_TRACE(type);
    const std::string t(1, type[0]), s(type + 2);
    const PointCloud read = ReadOk(Bytes("FIELDS x y z\nSIZE " + s + " " + s + " " + s + "\nTYPE " + t + " " +
                                         t + " " + t + "\nPOINTS 1\nDATA ascii\n1 +2 100\n"));
    EXPECT_EQ(read.positions, (std::vector<Xyz>{{1, 2, 100}}));
  }
}

TEST(PcdReader, CompressedPaddingFieldsHaveNoPlane) {
  // PCL writes no "_" into a binary_compressed header, but its reader leaves their planes out if there are:
  // x's plane, then y's and z's, compressed by hand here.
  const float planes[6] = {1.5f, -2, 3, 4, 5.25f, -6};
  std::vector<uint8_t> packed(sizeof planes);
  std::memcpy(packed.data(), planes, sizeof planes);
  std::vector<uint8_t> compressed(packed.size() * 2 + 16);
  const uint32_t sizes[2] = {lzf_compress(packed.data(), static_cast<unsigned>(packed.size()),
                                          compressed.data(), static_cast<unsigned>(compressed.size())),
                             static_cast<uint32_t>(packed.size())};
  ASSERT_GT(sizes[0], 0u);
  std::vector<uint8_t> bytes = Bytes(
      "FIELDS x _ y z\nSIZE 4 1 4 4\nTYPE F U F F\nCOUNT 1 4 1 1\nWIDTH 2\nPOINTS 2\nDATA "
      "binary_compressed\n");
  const auto* raw = reinterpret_cast<const uint8_t*>(sizes);
  bytes.insert(bytes.end(), raw, raw + sizeof sizes);
  bytes.insert(bytes.end(), compressed.begin(), compressed.begin() + sizes[0]);
  EXPECT_EQ(ReadOk(bytes).positions, (std::vector<Xyz>{{1.5, 3, 5.25}, {-2, 4, -6}}));
}

TEST(PcdReader, AsciiByHand) {
  const PointCloud cloud = ReadOk(
      Bytes("# .PCD v.7 - Point Cloud Data file format\nVERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 4\n"
            "TYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
            "0.5 -1.25 3 16711680\n\n  1e3\t+2 -0 65280 \r\n0.1 1e-3 7 255"));
  EXPECT_EQ(cloud.positions,
            (std::vector<Xyz>{
                {0.5, -1.25, 3}, {1000, 2, 0}, {static_cast<double>(0.1f), static_cast<double>(1e-3f), 7}}));
  EXPECT_EQ(cloud.colours, (std::vector<Rgba8>{{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}}));

  // The largest float spelt with 9 digits lies a little above it, and still reads as it; half a step above
  // rounds to infinity, and is refused.
  const std::string xyz = "FIELDS x y z\nPOINTS 1\nDATA ascii\n";
  const double largest = std::numeric_limits<float>::max();
  EXPECT_EQ(ReadOk(Bytes(xyz + "3.40282347e+38 -3.40282347e+38 0\n")).positions,
            (std::vector<Xyz>{{largest, -largest, 0}}));
  ExpectError(xyz + "3.40282357e+38 0 0\n", StatusCode::kCorrupt,
              {"'3.40282357e+38' is not a TYPE F SIZE 4 value"});
}

TEST(PcdReader, EmptyCloudsInEveryEncoding) {
  // An empty cloud still says whether it has alpha, whatever the encoding (binary_compressed once did not:
  // found by the fuzzer, fuzz/regressions/pcd_reader_fuzzer/empty_compressed_rgba.pcd).
  for (const PclPoint type : {PclPoint::kXYZRGB, PclPoint::kXYZRGBA}) {
    const Cloud cloud(PcdCloud(type, 0));
    for (const Encoding& e : AllEncodings()) {
      SCOPED_TRACE(e.name);
      const PointCloud read = ReadOk(cloud.Write(e.data, e.options));
      EXPECT_TRUE(read.positions.empty());
      EXPECT_TRUE(read.colours.empty());
      EXPECT_EQ(read.has_alpha, type == PclPoint::kXYZRGBA);
    }
  }
}

TEST(PcdReader, FileEntryPointNamesThePath) {
  const std::string missing = testing::TempDir() + "/oic_no_such_file.pcd";
  const StatusOr<PointCloud> absent = ReadPcdPointCloudFile(missing);
  ASSERT_FALSE(absent.ok());
  EXPECT_EQ(absent.status().code(), StatusCode::kIoError);
  EXPECT_NE(absent.status().message().find(missing), std::string::npos) << absent.status().ToString();

  const std::string bad = testing::TempDir() + "/oic_bad_pcd_test.pcd";
  std::ofstream(bad, std::ios::binary) << "FIELDS x y z\nPOINTS 2\nDATA ascii\n1 2 3\n4 5\n";
  const StatusOr<PointCloud> broken = ReadPcdPointCloudFile(bad);
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(broken.status().message(),
            std::string("'").append(bad).append(
                "': PCD: line 5: point 1 has 2 values, its fields' COUNTs add up to 3"));
  std::filesystem::remove(bad);
}

// ---------------------------------------------------------------------------------------------------------------
// Malformed files

// Three coloured points, as PCL writes them.
Cloud ThreePoints() {
  Cloud cloud(PcdCloud(PclPoint::kXYZRGB, 3));
  for (uint64_t i = 0; i < 3; ++i) {
    cloud.SetXyz(i, static_cast<float>(i), 1, 2).SetBits(i, "rgb", PclRgb(1, 2, static_cast<uint8_t>(i)));
  }
  return cloud;
}

TEST(PcdMalformed, EveryTruncationOfTheBinaryDataFails) {
  for (const PcdData data : {PcdData::kBinary, PcdData::kBinaryCompressed}) {
    SCOPED_TRACE(PcdDataName(data));
    const std::vector<uint8_t> bytes = ThreePoints().Write(data);
    const size_t data_offset = ParsePcdHeader(bytes)->data_offset;
    ASSERT_EQ(ReadOk(bytes).positions.size(), 3u);
    for (size_t size = data_offset; size < bytes.size(); ++size) {
      // A fresh allocation of exactly the prefix, so that the sanitizers see any read past it.
      const std::vector<uint8_t> prefix(bytes.begin(), bytes.begin() + static_cast<long>(size));
      const StatusOr<PointCloud> cloud = ReadPcdPointCloud(prefix);
      ASSERT_FALSE(cloud.ok()) << size << " of " << bytes.size() << " bytes";
      ASSERT_EQ(cloud.status().code(), StatusCode::kTruncated) << cloud.status().ToString();
    }
  }
  std::vector<uint8_t> cut = ThreePoints().Write(PcdData::kBinary);
  cut.resize(cut.size() - 1);
  ExpectError(cut, StatusCode::kTruncated, {"point 2 of 3 ends at byte offset", "file has"});
  std::vector<uint8_t> short_sizes = ThreePoints().Write(PcdData::kBinaryCompressed);
  short_sizes.resize(ParsePcdHeader(short_sizes)->data_offset + 5);
  ExpectError(short_sizes, StatusCode::kTruncated, {"needs 8 bytes of sizes, the file has 5"});
}

TEST(PcdMalformed, CountsLargerThanTheBytesLeftFailBeforeAllocating) {
  const std::string head = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS ";
  // 2^31 points of 12 bytes (24 GiB) in a file of 27 bytes of data: refused without allocating.
  ExpectError(Bytes(head + "2147483648\nDATA binary\n" + std::string(27, '\0')), StatusCode::kTruncated,
              {"point 2 of 2147483648 ends at byte offset"});
  ExpectError(Bytes(head + "2147483648\nDATA ascii\n1 2 3\n"), StatusCode::kTruncated,
              {"2147483648 points of 3 values cannot fit in the 6 bytes left"});
  ExpectError(Bytes(head + "2147483649\nDATA binary\n"), StatusCode::kLimitExceeded,
              {"2147483649 points, more than the limit of 2147483648"});
  PcdLimits small;
  small.max_points = 2;
  ExpectError(ThreePoints().Write(PcdData::kAscii), StatusCode::kLimitExceeded,
              {"3 points, more than the limit of 2"}, small);
  small.max_points = 3;
  EXPECT_EQ(ReadOk(ThreePoints().Write(PcdData::kAscii), small).positions.size(), 3u);
}

// The binary_compressed data with its two sizes replaced.
std::vector<uint8_t> WithSizes(std::vector<uint8_t> bytes, uint32_t compressed, uint32_t uncompressed) {
  const size_t at = ParsePcdHeader(bytes)->data_offset;
  std::memcpy(bytes.data() + at, &compressed, 4);
  std::memcpy(bytes.data() + at + 4, &uncompressed, 4);
  return bytes;
}

TEST(PcdMalformed, LyingCompressedSizes) {
  const std::vector<uint8_t> good = ThreePoints().Write(PcdData::kBinaryCompressed);
  const size_t at = ParsePcdHeader(good)->data_offset;
  uint32_t compressed = 0;
  std::memcpy(&compressed, good.data() + at, 4);
  ASSERT_EQ(compressed, good.size() - at - 8);
  const uint32_t uncompressed = 3 * 16;  // x y z rgb: the padding is left out

  ExpectError(WithSizes(good, compressed, uncompressed + 1), StatusCode::kCorrupt,
              {"binary_compressed sizes at byte offset", "49 bytes uncompressed, but 3 points of 16 bytes",
               "are 48"});
  ExpectError(WithSizes(good, compressed + 1, uncompressed), StatusCode::kTruncated,
              {"binary_compressed data of " + std::to_string(compressed + 1) + " bytes"});
  ExpectError(WithSizes(good, 0xFFFFFFFF, uncompressed), StatusCode::kTruncated, {"file has"});
  ExpectError(WithSizes(good, 0, uncompressed), StatusCode::kCorrupt,
              {"binary_compressed data of 0 bytes cannot decompress to 48"});
  // A smaller compressed size cuts the LZF stream short.
  ExpectError(WithSizes(good, compressed - 1, uncompressed), StatusCode::kCorrupt,
              {"is not LZF data of 48 bytes"});
  // LZF expands at most 88 times: a million points from 12 bytes are refused before the 16 MB are allocated.
  std::string huge = "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nPOINTS 1000000\nDATA binary_compressed\n";
  huge += std::string(8, '\0') + std::string(12, '\x01');
  std::vector<uint8_t> huge_bytes = WithSizes(Bytes(huge), 12, 16000000);
  ExpectError(huge_bytes, StatusCode::kCorrupt, {"12 bytes cannot decompress to 16000000", "88 times"});
  PcdLimits small;
  small.max_decompressed_bytes = 47;
  ExpectError(good, StatusCode::kLimitExceeded,
              {"binary_compressed data of 48 bytes, more than the limit of 47"}, small);
  small.max_decompressed_bytes = 48;
  EXPECT_EQ(ReadOk(good, small).positions.size(), 3u);
}

TEST(PcdMalformed, CorruptLzfData) {
  const std::vector<uint8_t> good = ThreePoints().Write(PcdData::kBinaryCompressed);
  const size_t at = ParsePcdHeader(good)->data_offset + 8;
  // A back reference before the start of the output.
  std::vector<uint8_t> backwards = good;
  backwards[at] = 0xE0;
  backwards[at + 1] = 0xFF;
  ExpectError(backwards, StatusCode::kCorrupt,
              {"binary_compressed data at byte offset " + std::to_string(at), "is not LZF data of 48 bytes"});
  // Data that decompresses to fewer bytes than the header says: two literal runs of 32 and 8 bytes.
  std::vector<uint8_t> shorter(good.begin(), good.begin() + static_cast<long>(at));
  uint8_t literals[42] = {};
  literals[0] = 31;
  literals[33] = 7;
  shorter.insert(shorter.end(), literals, literals + 42);
  ExpectError(WithSizes(shorter, 42, 48), StatusCode::kCorrupt,
              {"is not LZF data of 48 bytes (it gives 40)"});
}

TEST(PcdMalformed, MissingAndUnusableFields) {
  const std::string tail = "\nPOINTS 1\nDATA ascii\n1 2 3 4\n";
  ExpectError("FIELDS x y rgb w\nTYPE F F U F" + tail, StatusCode::kUnsupported,
              {"no field z (FIELDS x y rgb w): a point cloud needs x, y and z"});
  ExpectError("FIELDS fpfh\nCOUNT 33\nPOINTS 0\nDATA binary\n", StatusCode::kUnsupported, {"no field x"});
  ExpectError("FIELDS x y z\nCOUNT 2 1 1" + tail, StatusCode::kUnsupported,
              {"field x has COUNT 2; x, y and z take one value each"});
  ExpectError("FIELDS x y z\nCOUNT 1 0 1\nPOINTS 1\nDATA ascii\n1 2\n", StatusCode::kUnsupported,
              {"field y has COUNT 0"});
  ExpectError("FIELDS x y z\nSIZE 4 4 8\nTYPE F F U" + tail, StatusCode::kUnsupported,
              {"field z has TYPE U SIZE 8: 64-bit integer coordinates"});
  ExpectError("FIELDS x y z rgb\nSIZE 4 4 4 8\nTYPE F F F F" + tail, StatusCode::kUnsupported,
              {"field rgb has SIZE 8 and COUNT 1; a packed colour is one 4-byte value"});
  ExpectError("FIELDS x y z rgba\nCOUNT 1 1 1 2\nPOINTS 1\nDATA ascii\n1 2 3 4 5\n", StatusCode::kUnsupported,
              {"field rgba has SIZE 4 and COUNT 2"});
}

TEST(PcdMalformed, AsciiBodyErrorsNameTheLine) {
  const std::string head = "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nPOINTS 2\nDATA ascii\n";
  const ErrorCase cases[] = {
      {"1 2 3 4\n", StatusCode::kTruncated, {"line 7: the file ends after 1 of 2 points"}},
      {"1 2 3 4\n5 6 7\n",
       StatusCode::kCorrupt,
       {"line 7: point 1 has 3 values, its fields' COUNTs add up to 4"}},
      {"1 2 3 4 5\n5 6 7 8\n", StatusCode::kCorrupt, {"line 6: point 0 has more than the 4 values"}},
      {"1 2 3 4\n5 six 7 8\n",
       StatusCode::kCorrupt,
       {"line 7: 'six' is not a TYPE F SIZE 4 value (field y of point 1)"}},
      {"1 2 3 4\n5 6 7 4294967296\n",
       StatusCode::kCorrupt,
       {"line 7: '4294967296' is not a TYPE U SIZE 4 value"}},
      {"1 2 3 -4\n5 6 7 8\n", StatusCode::kCorrupt, {"line 6: '-4' is not a TYPE U SIZE 4 value (field rgb"}},
      {"1 2 3e39 4\n5 6 7 8\n",
       StatusCode::kCorrupt,
       {"line 6: '3e39' is not a TYPE F SIZE 4 value (field z"}},
      {"1 2 3 4\n5 inf 7 8\n",
       StatusCode::kCorrupt,
       {"line 7: point 1 has an infinite coordinate (5, inf, 7)"}},
      {"1 2 3 4\n5 6 7 8\n9 9 9 9\n", StatusCode::kCorrupt, {"line 8: data after the last of the 2 points"}},
      {"1,2,3,4\n5 6 7 8\n",
       StatusCode::kCorrupt,
       {"line 6: '1,2,3,4' is not a TYPE F SIZE 4 value (field x of point 0)"}},
  };
  for (const ErrorCase& c : cases) {
    SCOPED_TRACE(c.text);
    ExpectError(head + c.text, c.code, c.fragments);
  }
  // Trailing blank lines are fine.
  EXPECT_EQ(ReadOk(Bytes(head + "1 2 3 4\n5 6 7 8\n\n  \n")).positions.size(), 2u);
}

TEST(PcdMalformed, BinaryInfiniteCoordinatesNameThePoint) {
  Cloud cloud = ThreePoints();
  cloud.Set(1, "y", std::numeric_limits<double>::infinity());
  const std::vector<uint8_t> binary = cloud.Write(PcdData::kBinary);
  const size_t at = ParsePcdHeader(binary)->data_offset;
  ExpectError(binary, StatusCode::kCorrupt,
              {"point 1 at byte offset " + std::to_string(at + kRgbStep) +
               " has an infinite coordinate (1, inf, 2)"});
  ExpectError(cloud.Write(PcdData::kBinaryCompressed), StatusCode::kCorrupt,
              {"point 1 has an infinite coordinate (1, inf, 2)"});
}

// ---------------------------------------------------------------------------------------------------------------
// Through ingest: by name, by content, by flag, and from standard input's bytes.

TEST(PcdIngest, FoundByNameContentFlagAndFromBytes) {
  Cloud cloud(PcdCloud(PclPoint::kXYZRGB, 3, 2));
  for (uint64_t i = 0; i < 6; ++i) {
    const float v = static_cast<float>(i);
    cloud.SetXyz(i, i == 4 ? kNan : v, v, v).SetBits(i, "rgb", PclRgb(200, 100, static_cast<uint8_t>(i)));
  }
  const std::vector<uint8_t> bytes = cloud.Write(PcdData::kBinaryCompressed);
  IngestOptions options;
  options.resolution = 8;
  options.placement = Placement::kIntegerGrid;

  auto check = [](const StatusOr<Scene>& scene, const IngestReport& report) {
    ASSERT_TRUE(scene.ok()) << scene.status().ToString();
    EXPECT_EQ(report.kind, "point cloud");
    EXPECT_EQ(report.input_elements, 5u);
    EXPECT_EQ(report.nan_points_skipped, 1u);
    EXPECT_EQ(scene->cloud.positions.size(), 5u);
    EXPECT_EQ(scene->voxels.codes.size(), 5u);
    EXPECT_EQ(scene->cloud.colours[4], (Rgba8{200, 100, 5, 255}));
  };
  IngestReport report;
  check(LoadSceneBytes(bytes, options, &report), report);

  const std::string dir = testing::TempDir();
  for (const std::string name : {"oic_pcd_ingest.pcd", "oic_pcd_ingest.dat"}) {
    SCOPED_TRACE(name);
    std::ofstream(dir + "/" + name, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    report = {};
    check(LoadSceneFile(dir + "/" + name, options, &report), report);
  }
  // The flag wins over a name that says another format.
  const std::string obj_named = dir + "/oic_pcd_ingest.obj";
  std::filesystem::copy_file(dir + "/oic_pcd_ingest.dat", obj_named,
                             std::filesystem::copy_options::overwrite_existing);
  IngestOptions flagged = options;
  flagged.format = InputFormat::kPcd;
  report = {};
  check(LoadSceneFile(obj_named, flagged, &report), report);

  // Errors name the file.
  std::vector<uint8_t> cut = bytes;
  cut.resize(cut.size() - 3);
  std::ofstream(dir + "/oic_pcd_cut.pcd", std::ios::binary)
      .write(reinterpret_cast<const char*>(cut.data()), static_cast<std::streamsize>(cut.size()));
  const StatusOr<Scene> failed = LoadSceneFile(dir + "/oic_pcd_cut.pcd", options);
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.status().code(), StatusCode::kTruncated);
  EXPECT_EQ(
      failed.status().message().rfind("'" + dir + "/oic_pcd_cut.pcd': PCD: binary_compressed data of", 0), 0u)
      << failed.status().ToString();
  for (const char* name :
       {"oic_pcd_ingest.pcd", "oic_pcd_ingest.dat", "oic_pcd_ingest.obj", "oic_pcd_cut.pcd"}) {
    std::filesystem::remove(dir + "/" + name);
  }
}

}  // namespace
}  // namespace oic
