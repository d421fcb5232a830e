#include "codec/ingest/ply_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "tools/ply_writer.h"

namespace oic {
namespace {

using Xyz = std::array<double, 3>;

std::vector<uint8_t> Bytes(std::string_view text) { return std::vector<uint8_t>(text.begin(), text.end()); }

// Builds a PLY byte by byte, independent of WritePly: header text, then values in the file's byte order.
class PlyBuilder {
 public:
  explicit PlyBuilder(bool big_endian = false) : big_endian_(big_endian) {}

  PlyBuilder& Text(std::string_view text) {
    bytes.insert(bytes.end(), text.begin(), text.end());
    return *this;
  }
  template <class T>
  PlyBuilder& Put(T value) {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (big_endian_ != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof(T));
    bytes.insert(bytes.end(), raw, raw + sizeof(T));
    return *this;
  }
  // One value of the named PLY type, converted from v.
  PlyBuilder& PutAs(std::string_view type, double v) {
    if (type == "char") return Put(static_cast<int8_t>(v));
    if (type == "uchar") return Put(static_cast<uint8_t>(v));
    if (type == "short") return Put(static_cast<int16_t>(v));
    if (type == "ushort") return Put(static_cast<uint16_t>(v));
    if (type == "int") return Put(static_cast<int32_t>(v));
    if (type == "uint") return Put(static_cast<uint32_t>(v));
    if (type == "float") return Put(static_cast<float>(v));
    if (type == "double") return Put(v);
    ADD_FAILURE() << "no type " << type;
    return *this;
  }

  std::vector<uint8_t> bytes;

 private:
  bool big_endian_;
};

// Out of line on purpose: GCC 12.2 at -O2 SLP-vectorizes "a[0] = float(a[0]); a[1] = float(a[1]);" over two
// adjacent doubles and drops the rounding, which made the expected values wrong.
[[gnu::noinline]] double RoundToFloat(double v) { return static_cast<float>(v); }

PointCloud ReadOk(const std::vector<uint8_t>& bytes) {
  StatusOr<PointCloud> cloud = ReadPlyPointCloud(bytes);
  EXPECT_TRUE(cloud.ok()) << cloud.status().ToString();
  return cloud.ok() ? std::move(cloud).value() : PointCloud{};
}

// The error's code and that its message contains every one of the fragments.
void ExpectError(const std::vector<uint8_t>& bytes, StatusCode code, std::vector<std::string> fragments) {
  const StatusOr<PointCloud> cloud = ReadPlyPointCloud(bytes);
  ASSERT_FALSE(cloud.ok()) << "read " << cloud->positions.size() << " points";
  EXPECT_EQ(cloud.status().code(), code) << cloud.status().ToString();
  for (const std::string& f : fragments) {
    EXPECT_NE(cloud.status().message().find(f), std::string::npos)
        << "'" << f << "' not in: " << cloud.status().ToString();
  }
}

void ExpectError(std::string_view text, StatusCode code, std::vector<std::string> fragments) {
  ExpectError(Bytes(text), code, std::move(fragments));
}

// ---------------------------------------------------------------------------------------------------------------
// Header

TEST(PlyHeader, ParsesFormatElementsAndProperties) {
  const std::string text =
      "ply\n"
      "format binary_big_endian 1.0\n"
      "comment made by hand\n"
      "obj_info scanner 7\n"
      "element vertex 12\n"
      "property float32 x\n"
      "property double y\n"
      "property int16 z\n"
      "property uchar red\n"
      "property list uint8 int32 neighbours\n"
      "element face 3\n"
      "property list uchar uint vertex_indices\n"
      "end_header\n";
  const std::vector<uint8_t> bytes = Bytes(text + "BODY");
  const StatusOr<PlyHeader> header = ParsePlyHeader(bytes);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_EQ(header->format, PlyFormat::kBinaryBigEndian);
  EXPECT_EQ(header->data_offset, text.size());
  EXPECT_EQ(header->data_line, 14u);
  ASSERT_EQ(header->elements.size(), 2u);
  const PlyElement& v = header->elements[0];
  EXPECT_EQ(v.name, "vertex");
  EXPECT_EQ(v.count, 12u);
  ASSERT_EQ(v.properties.size(), 5u);
  EXPECT_EQ(v.properties[0].name, "x");
  EXPECT_EQ(v.properties[0].type, PlyType::kFloat32);
  EXPECT_EQ(v.properties[1].type, PlyType::kFloat64);
  EXPECT_EQ(v.properties[2].type, PlyType::kInt16);
  EXPECT_EQ(v.properties[3].type, PlyType::kUint8);
  EXPECT_FALSE(v.properties[3].is_list);
  EXPECT_TRUE(v.properties[4].is_list);
  EXPECT_EQ(v.properties[4].count_type, PlyType::kUint8);
  EXPECT_EQ(v.properties[4].type, PlyType::kInt32);
  EXPECT_TRUE(v.HasLists());
  EXPECT_EQ(v.MinBinaryRecordSize(), 4u + 8u + 2u + 1u + 1u);
  EXPECT_EQ(v.FindProperty("red"), 3);
  EXPECT_EQ(v.FindProperty("green"), -1);
  const PlyElement& f = header->elements[1];
  EXPECT_EQ(f.name, "face");
  EXPECT_EQ(f.count, 3u);
  EXPECT_EQ(f.properties[0].count_type, PlyType::kUint8);
  EXPECT_EQ(f.properties[0].type, PlyType::kUint32);
  EXPECT_TRUE(header->HasFaces());
  EXPECT_EQ(header->FindElement("vertex"), &header->elements[0]);
  EXPECT_EQ(header->FindElement("edge"), nullptr);
}

TEST(PlyHeader, AllTypeNamesAndAliases) {
  const std::pair<const char*, PlyType> kCases[] = {
      {"char", PlyType::kInt8},       {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},     {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},   {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},     {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},   {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64},
  };
  std::string text = "ply\nformat ascii 1.0\nelement thing 0\n";
  for (size_t i = 0; i < std::size(kCases); ++i)
    text += "property " + std::string(kCases[i].first) + " p" + std::to_string(i) + "\n";
  text += "end_header\n";
  const StatusOr<PlyHeader> header = ParsePlyHeader(Bytes(text));
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  ASSERT_EQ(header->elements[0].properties.size(), std::size(kCases));
  for (size_t i = 0; i < std::size(kCases); ++i) {
    EXPECT_EQ(header->elements[0].properties[i].type, kCases[i].second) << kCases[i].first;
  }
  EXPECT_EQ(PlyTypeSize(PlyType::kInt8), 1u);
  EXPECT_EQ(PlyTypeSize(PlyType::kUint16), 2u);
  EXPECT_EQ(PlyTypeSize(PlyType::kFloat32), 4u);
  EXPECT_EQ(PlyTypeSize(PlyType::kFloat64), 8u);
  EXPECT_STREQ(PlyTypeName(PlyType::kUint32), "uint");
}

TEST(PlyHeader, HasFacesOnlyWithAtLeastOneFace) {
  const auto has_faces = [](const std::string& elements) {
    const StatusOr<PlyHeader> h =
        ParsePlyHeader(Bytes("ply\nformat ascii 1.0\n" + elements + "end_header\n"));
    EXPECT_TRUE(h.ok()) << h.status().ToString();
    return h.ok() && h->HasFaces();
  };
  EXPECT_TRUE(has_faces(
      "element vertex 3\nproperty float x\nelement face 1\nproperty list uchar int vertex_indices\n"));
  EXPECT_FALSE(has_faces(
      "element vertex 3\nproperty float x\nelement face 0\nproperty list uchar int vertex_indices\n"));
  EXPECT_FALSE(has_faces("element vertex 3\nproperty float x\n"));
  EXPECT_FALSE(has_faces("element edge 4\nproperty int vertex1\n"));
}

TEST(PlyHeader, AcceptsCrLfLineEnds) {
  const std::vector<uint8_t> bytes = Bytes(
      "ply\r\nformat ascii 1.0\r\nelement vertex 2\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nend_header\r\n1 2 3\r\n4 5 6\r\n");
  const StatusOr<PlyHeader> header = ParsePlyHeader(bytes);
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_EQ(header->elements[0].properties[2].name, "z");
  const PointCloud cloud = ReadOk(bytes);
  ASSERT_EQ(cloud.positions.size(), 2u);
  EXPECT_EQ(cloud.positions[1], (Xyz{4, 5, 6}));
}

// ---------------------------------------------------------------------------------------------------------------
// Reading: hand-written files

TEST(PlyReader, AsciiXyzOnly) {
  const PointCloud cloud = ReadOk(
      Bytes("ply\nformat ascii 1.0\ncomment hi\nelement vertex 3\nproperty double x\nproperty double y\n"
            "property double z\nend_header\n0.5 -1.25 3\n1e3 +2 -0\n\n  7\t8 9  \n"));
  ASSERT_EQ(cloud.positions.size(), 3u);
  EXPECT_TRUE(cloud.colours.empty());
  EXPECT_FALSE(cloud.has_alpha);
  EXPECT_EQ(cloud.positions[0], (Xyz{0.5, -1.25, 3}));
  EXPECT_EQ(cloud.positions[1], (Xyz{1000, 2, 0}));
  EXPECT_EQ(cloud.positions[2], (Xyz{7, 8, 9}));
}

TEST(PlyReader, AsciiFloatValuesAreRoundedToFloat) {
  const PointCloud cloud =
      ReadOk(Bytes("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty double y\n"
                   "property float z\nend_header\n0.1 0.1 1e-3\n"));
  ASSERT_EQ(cloud.positions.size(), 1u);
  EXPECT_EQ(cloud.positions[0][0], static_cast<double>(0.1f));
  EXPECT_EQ(cloud.positions[0][1], 0.1);
  EXPECT_EQ(cloud.positions[0][2], static_cast<double>(1e-3f));
}

TEST(PlyReader, AsciiRgbAndAlpha) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n";
  const PointCloud rgb = ReadOk(Bytes(head + "end_header\n1 2 3 10 20 30\n4 5 6 255 0 128\n"));
  ASSERT_EQ(rgb.colours.size(), 2u);
  EXPECT_FALSE(rgb.has_alpha);
  EXPECT_EQ(rgb.colours[0], (Rgba8{10, 20, 30, 255}));
  EXPECT_EQ(rgb.colours[1], (Rgba8{255, 0, 128, 255}));

  const PointCloud rgba =
      ReadOk(Bytes(head + "property uchar alpha\nend_header\n1 2 3 10 20 30 40\n4 5 6 1 2 3 0\n"));
  ASSERT_EQ(rgba.colours.size(), 2u);
  EXPECT_TRUE(rgba.has_alpha);
  EXPECT_EQ(rgba.colours[0], (Rgba8{10, 20, 30, 40}));
  EXPECT_EQ(rgba.colours[1], (Rgba8{1, 2, 3, 0}));
  EXPECT_EQ(rgba.positions[1], (Xyz{4, 5, 6}));
}

TEST(PlyReader, BinaryLittleEndianByHand) {
  PlyBuilder b(/*big_endian=*/false);
  b.Text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n");
  b.Put(1.5f).Put(-2.0f).Put(1e10f).Put(uint8_t{1}).Put(uint8_t{2}).Put(uint8_t{3});
  b.Put(0.0f).Put(0.25f).Put(-7.0f).Put(uint8_t{255}).Put(uint8_t{128}).Put(uint8_t{0});
  const PointCloud cloud = ReadOk(b.bytes);
  ASSERT_EQ(cloud.positions.size(), 2u);
  EXPECT_EQ(cloud.positions[0], (Xyz{1.5, -2.0, static_cast<double>(1e10f)}));
  EXPECT_EQ(cloud.positions[1], (Xyz{0.0, 0.25, -7.0}));
  ASSERT_EQ(cloud.colours.size(), 2u);
  EXPECT_FALSE(cloud.has_alpha);
  EXPECT_EQ(cloud.colours[0], (Rgba8{1, 2, 3, 255}));
  EXPECT_EQ(cloud.colours[1], (Rgba8{255, 128, 0, 255}));
}

// Big endian, double coordinates in an unusual order, rgba, normals, a list inside the vertex record, and
// face elements with lists both before and after the vertices.
TEST(PlyReader, BinaryBigEndianByHandWithExtrasAndFacesAround) {
  PlyBuilder b(/*big_endian=*/true);
  b.Text(
      "ply\nformat binary_big_endian 1.0\n"
      "element face 2\nproperty list uchar int vertex_indices\nproperty short flags\n"
      "element vertex 2\nproperty float nx\nproperty double z\nproperty uchar alpha\nproperty double x\n"
      "property list ushort float weights\nproperty uchar blue\nproperty double y\nproperty uchar green\n"
      "property uchar red\nproperty float ny\n"
      "element material 1\nproperty int id\n"
      "element face_after 2\nproperty list int uint indices\n"
      "end_header\n");
  b.Put(uint8_t{3}).Put(int32_t{0}).Put(int32_t{1}).Put(int32_t{2}).Put(int16_t{-1});
  b.Put(uint8_t{0}).Put(int16_t{7});
  // vertex 0
  b.Put(0.5f).Put(3.25).Put(uint8_t{40}).Put(1.0 / 3.0).Put(uint16_t{2}).Put(9.0f).Put(8.0f);
  b.Put(uint8_t{30}).Put(-2.5).Put(uint8_t{20}).Put(uint8_t{10}).Put(0.75f);
  // vertex 1
  b.Put(0.0f).Put(-1e300).Put(uint8_t{0}).Put(6.0).Put(uint16_t{0});
  b.Put(uint8_t{3}).Put(5.0).Put(uint8_t{2}).Put(uint8_t{1}).Put(0.0f);
  b.Put(int32_t{42});
  b.Put(int32_t{2}).Put(uint32_t{0}).Put(uint32_t{1});
  b.Put(int32_t{0});
  const PointCloud cloud = ReadOk(b.bytes);
  ASSERT_EQ(cloud.positions.size(), 2u);
  EXPECT_EQ(cloud.positions[0], (Xyz{1.0 / 3.0, -2.5, 3.25}));
  EXPECT_EQ(cloud.positions[1], (Xyz{6.0, 5.0, -1e300}));
  EXPECT_TRUE(cloud.has_alpha);
  ASSERT_EQ(cloud.colours.size(), 2u);
  EXPECT_EQ(cloud.colours[0], (Rgba8{10, 20, 30, 40}));
  EXPECT_EQ(cloud.colours[1], (Rgba8{1, 2, 3, 0}));

  // One byte short anywhere, or one byte of a list length wrong, and the walk notices.
  std::vector<uint8_t> short_file(b.bytes.begin(), b.bytes.end() - 1);
  ExpectError(short_file, StatusCode::kTruncated, {"face_after 1 of 2"});
}

TEST(PlyReader, AsciiSkipsNormalsListsAndFacesAround) {
  const PointCloud cloud = ReadOk(Bytes(
      "ply\nformat ascii 1.0\n"
      "element face 2\nproperty list uchar int vertex_indices\n"
      "element vertex 3\nproperty float x\nproperty float nx\nproperty list uchar float w\n"
      "property float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property float intensity\n"
      "element face_after 1\nproperty list uint int vertex_indices\nproperty uchar tag\n"
      "end_header\n"
      "3 0 1 2\n"
      "0\n"
      "1 0.5 2 9 9 2 3 4 5 6 0.1\n"
      "4 0 0 5 6 7 8 9 1e5\n"
      "7 1 3 1 2 3 8 9 255 255 255 0\n"
      "4 0 1 2 3 7\n"));
  ASSERT_EQ(cloud.positions.size(), 3u);
  EXPECT_EQ(cloud.positions[0], (Xyz{1, 2, 3}));
  EXPECT_EQ(cloud.positions[1], (Xyz{4, 5, 6}));
  EXPECT_EQ(cloud.positions[2], (Xyz{7, 8, 9}));
  EXPECT_EQ(cloud.colours[0], (Rgba8{4, 5, 6, 255}));
  EXPECT_EQ(cloud.colours[1], (Rgba8{7, 8, 9, 255}));
  EXPECT_EQ(cloud.colours[2], (Rgba8{255, 255, 255, 255}));
}

TEST(PlyReader, BinaryLittleEndianFacesBeforeAndAfterVertex) {
  PlyBuilder b(/*big_endian=*/false);
  b.Text(
      "ply\nformat binary_little_endian 1.0\n"
      "element face 2\nproperty list uint8 int32 vertex_indices\n"
      "element vertex 2\nproperty int16 x\nproperty int16 y\nproperty int16 z\nproperty float nx\n"
      "element face_after 1\nproperty list int8 uint16 vertex_indices\n"
      "end_header\n");
  b.Put(uint8_t{3}).Put(int32_t{0}).Put(int32_t{1}).Put(int32_t{2});
  b.Put(uint8_t{4}).Put(int32_t{0}).Put(int32_t{1}).Put(int32_t{2}).Put(int32_t{3});
  b.Put(int16_t{-300}).Put(int16_t{0}).Put(int16_t{32767}).Put(1.0f);
  b.Put(int16_t{1}).Put(int16_t{-32768}).Put(int16_t{2}).Put(0.0f);
  b.Put(int8_t{2}).Put(uint16_t{0}).Put(uint16_t{1});
  const PointCloud cloud = ReadOk(b.bytes);
  ASSERT_EQ(cloud.positions.size(), 2u);
  EXPECT_EQ(cloud.positions[0], (Xyz{-300, 0, 32767}));
  EXPECT_EQ(cloud.positions[1], (Xyz{1, -32768, 2}));
  EXPECT_TRUE(cloud.colours.empty());
}

// Every coordinate type in every encoding, the file built by hand.
TEST(PlyReader, EveryCoordinateTypeInEveryFormat) {
  struct TypeCase {
    const char* name;
    std::vector<Xyz> points;
  };
  const std::vector<TypeCase> cases = {
      {"char", {{-128, 0, 127}, {5, -6, 7}}},
      {"uchar", {{0, 255, 17}, {1, 2, 3}}},
      {"short", {{-32768, 32767, 0}, {-1, 2, -3}}},
      {"ushort", {{0, 65535, 1000}, {4, 5, 6}}},
      {"int", {{-2147483648.0, 2147483647.0, 0}, {-70000, 1, 2}}},
      {"uint", {{0, 4294967295.0, 123456}, {7, 8, 9}}},
      {"float", {{0.5, -1.75, 1e-3f}, {3.0e38f, -0.0, 42}}},
      {"double", {{0.1, -1e-300, 1e300}, {1.0 / 3.0, 2.5, -7}}},
  };
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    for (const TypeCase& c : cases) {
      SCOPED_TRACE(std::string(format) + " " + c.name);
      const bool ascii = std::string_view(format) == "ascii";
      PlyBuilder b(std::string_view(format) == "binary_big_endian");
      b.Text("ply\nformat " + std::string(format) + " 1.0\nelement vertex " +
             std::to_string(c.points.size()) + "\n");
      for (const char* axis : {"x", "y", "z"}) b.Text("property " + std::string(c.name) + " " + axis + "\n");
      b.Text("end_header\n");
      for (const Xyz& p : c.points) {
        for (int a = 0; a < 3; ++a) {
          if (ascii) {
            char text[64];
            std::snprintf(text, sizeof(text), "%.17g%c", p[a], a < 2 ? ' ' : '\n');
            b.Text(text);
          } else {
            b.PutAs(c.name, p[a]);
          }
        }
      }
      const PointCloud cloud = ReadOk(b.bytes);
      ASSERT_EQ(cloud.positions.size(), c.points.size());
      for (size_t i = 0; i < c.points.size(); ++i) {
        Xyz expected = c.points[i];
        if (std::string_view(c.name) == "float") {
          for (double& v : expected) v = RoundToFloat(v);
        }
        EXPECT_EQ(cloud.positions[i], expected) << "point " << i;
      }
    }
  }
}

TEST(PlyReader, FloatUshortAndDiffuseColours) {
  const PointCloud f = ReadOk(Bytes(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float red\nproperty double green\nproperty float blue\nproperty float alpha\nend_header\n"
      "0 0 0 0 0.5 1 0.2\n"
      "0 0 0 -0.5 2 1e-9 1\n"
      "0 0 0 0.999 0.001 0.002 0\n"));
  ASSERT_EQ(f.colours.size(), 3u);
  EXPECT_TRUE(f.has_alpha);
  EXPECT_EQ(f.colours[0], (Rgba8{0, 128, 255, 51}));
  EXPECT_EQ(f.colours[1], (Rgba8{0, 255, 0, 255}));
  EXPECT_EQ(f.colours[2], (Rgba8{255, 0, 1, 0}));

  PlyBuilder u(/*big_endian=*/true);
  u.Text(
      "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nproperty ushort red\nproperty ushort green\nproperty ushort blue\nend_header\n");
  u.Put(1.0f).Put(2.0f).Put(3.0f).Put(uint16_t{65535}).Put(uint16_t{0}).Put(uint16_t{32896});
  const PointCloud us = ReadOk(u.bytes);
  ASSERT_EQ(us.colours.size(), 1u);
  EXPECT_EQ(us.colours[0], (Rgba8{255, 0, 128, 255}));

  const PointCloud d = ReadOk(Bytes(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar diffuse_red\nproperty uchar diffuse_green\nproperty uchar diffuse_blue\nend_header\n"
      "1 2 3 7 8 9\n"));
  ASSERT_EQ(d.colours.size(), 1u);
  EXPECT_FALSE(d.has_alpha);
  EXPECT_EQ(d.colours[0], (Rgba8{7, 8, 9, 255}));
}

TEST(PlyReader, EmptyVertexElement) {
  const PointCloud cloud = ReadOk(
      Bytes("ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
            "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n"));
  EXPECT_TRUE(cloud.positions.empty());
  EXPECT_TRUE(cloud.colours.empty());
}

TEST(PlyReader, RealModelIfPresent) {
  const std::string path = std::string(OIC_SHARED_MODELS_DIR) + "/sarah9_frame0000_cwi9.ply";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  const StatusOr<PointCloud> cloud = ReadPlyPointCloudFile(path);
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  EXPECT_EQ(cloud->positions.size(), 271078u);
  EXPECT_EQ(cloud->colours.size(), 271078u);
  EXPECT_FALSE(cloud->has_alpha);
}

TEST(PlyReader, FileErrorsNameThePath) {
  const std::string missing = testing::TempDir() + "/oic_no_such_file.ply";
  const StatusOr<PointCloud> absent = ReadPlyPointCloudFile(missing);
  ASSERT_FALSE(absent.ok());
  EXPECT_EQ(absent.status().code(), StatusCode::kIoError);
  EXPECT_NE(absent.status().message().find(missing), std::string::npos) << absent.status().ToString();
  EXPECT_NE(absent.status().message().find("No such file"), std::string::npos) << absent.status().ToString();

  const std::string bad = testing::TempDir() + "/oic_bad_ply_test.ply";
  {
    std::ofstream out(bad, std::ios::binary);
    out << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
           "end_header\n1 2\n";
  }
  const StatusOr<PointCloud> broken = ReadPlyPointCloudFile(bad);
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(broken.status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(broken.status().message().rfind(
                std::string("'").append(bad).append("': PLY: line 8: too few values"), 0),
            0u)
      << broken.status().ToString();
  std::filesystem::remove(bad);
}

// ---------------------------------------------------------------------------------------------------------------
// Writer and round trips

TEST(PlyWriter, BinaryHeaderAndSizeAreExact) {
  const std::vector<Xyz> points = {{1, 2, 3}, {4, 5, 6}};
  const std::vector<Rgba8> colours = {{1, 2, 3, 4}, {5, 6, 7, 8}};
  PlyWriteOptions options;
  options.comment = "made by oic\nsecond line";
  const std::vector<uint8_t> bytes = WritePly(points, colours, options);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment made by oic\ncomment second line\nelement vertex 2\n"
      "property float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\nend_header\n";
  ASSERT_EQ(bytes.size(), header.size() + 2 * 15);
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(header.size())), header);
  float x = 0;
  std::memcpy(&x, bytes.data() + header.size() + 15, 4);
  EXPECT_EQ(x, 4.0f);
  EXPECT_EQ(bytes[header.size() + 15 + 12], 5);
}

TEST(PlyWriter, AsciiTextIsExact) {
  const std::vector<Xyz> points = {{0.5, -2, 1e-7}, {0.1, 3, 100}};
  const std::vector<Rgba8> colours = {{1, 2, 3, 4}, {255, 0, 9, 200}};
  PlyWriteOptions options;
  options.ascii = true;
  options.write_alpha = true;
  options.coords = PlyCoordType::kDouble;
  const std::vector<uint8_t> bytes = WritePly(points, colours, options);
  EXPECT_EQ(
      std::string(bytes.begin(), bytes.end()),
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\nend_header\n"
      "0.5 -2 1e-07 1 2 3 4\n0.1 3 100 255 0 9 200\n");
}

TEST(PlyWriter, ImageIndexPropertyAsciiAndBinary) {
  const std::vector<Xyz> points = {{1, 2, 3}, {4, 5, 6}};
  const std::vector<Rgba8> colours = {{1, 2, 3, 255}, {7, 8, 9, 255}};
  const std::vector<int32_t> index = {5, -1};
  PlyWriteOptions options;
  options.ascii = true;
  options.image_index = index;
  const std::vector<uint8_t> ascii = WritePly(points, colours, options);
  EXPECT_EQ(
      std::string(ascii.begin(), ascii.end()),
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int image_index\nend_header\n"
      "1 2 3 1 2 3 5\n4 5 6 7 8 9 -1\n");
  options.ascii = false;
  const std::vector<uint8_t> binary = WritePly(points, {}, options);
  ASSERT_GE(binary.size(), 32u);
  int32_t last = 0;
  std::memcpy(&last, binary.data() + binary.size() - 4, 4);
  EXPECT_EQ(last, -1);
  // The reader skips the extra property and keeps the rest.
  const PointCloud cloud = ReadOk(ascii);
  EXPECT_EQ(cloud.positions[1][2], 6.0);
  EXPECT_EQ(cloud.colours[1][0], 7);
}

TEST(PlyWriter, MismatchedColoursAreLeftOut) {
  const std::vector<Xyz> points = {{1, 2, 3}, {4, 5, 6}};
  const std::vector<Rgba8> colours = {{1, 2, 3, 4}};
  const PointCloud cloud = ReadOk(WritePly(points, colours));
  EXPECT_EQ(cloud.positions.size(), 2u);
  EXPECT_TRUE(cloud.colours.empty());
}

TEST(PlyRoundTrip, AsciiAndBinaryFloatAndDouble) {
  std::vector<Xyz> points;
  std::vector<Rgba8> colours;
  for (int i = 0; i < 1000; ++i) {
    const double t = i * 0.0137;
    points.push_back({std::sin(t) * 1e3 / 7.0, std::cos(t * 3.1) - 0.5, t * t * 1e-5 - 1e6 / 3.0});
    colours.push_back({static_cast<uint8_t>(i), static_cast<uint8_t>(i * 7),
                       static_cast<uint8_t>(255 - i % 256), static_cast<uint8_t>(i * 13)});
  }
  for (const bool ascii : {false, true}) {
    for (const PlyCoordType coords : {PlyCoordType::kFloat, PlyCoordType::kDouble}) {
      for (const int channels : {0, 3, 4}) {
        SCOPED_TRACE(StrCat(ascii ? "ascii" : "binary", coords == PlyCoordType::kFloat ? " float" : " double",
                            " ", channels, " channels"));
        PlyWriteOptions options;
        options.ascii = ascii;
        options.coords = coords;
        options.write_alpha = channels == 4;
        const std::vector<uint8_t> bytes = WritePly(
            points, channels > 0 ? std::span<const Rgba8>(colours) : std::span<const Rgba8>(), options);
        const PointCloud cloud = ReadOk(bytes);
        ASSERT_EQ(cloud.positions.size(), points.size());
        ASSERT_EQ(cloud.colours.size(), channels > 0 ? points.size() : 0u);
        EXPECT_EQ(cloud.has_alpha, channels == 4);
        for (size_t i = 0; i < points.size(); ++i) {
          Xyz expected = points[i];
          if (coords == PlyCoordType::kFloat) {
            for (double& v : expected) v = RoundToFloat(v);
          }
          ASSERT_EQ(cloud.positions[i], expected) << "point " << i;
          if (channels > 0) {
            const Rgba8 c = {colours[i][0], colours[i][1], colours[i][2],
                             channels == 4 ? colours[i][3] : uint8_t{255}};
            ASSERT_EQ(cloud.colours[i], c) << "point " << i;
          }
        }
      }
    }
  }
}

TEST(PlyRoundTrip, EmptyCloud) {
  for (const bool ascii : {false, true}) {
    PlyWriteOptions options;
    options.ascii = ascii;
    const PointCloud cloud = ReadOk(WritePly({}, {}, options));
    EXPECT_TRUE(cloud.positions.empty());
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Malformed input

const std::string kXyzAsciiHeader =  // 7 lines: the body starts on line 8
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
    "z\nend_header\n";

TEST(PlyMalformed, HeaderErrorsNameTheLine) {
  ExpectError("PLY\nformat ascii 1.0\n", StatusCode::kCorrupt, {"line 1", "\"ply\""});
  ExpectError("", StatusCode::kCorrupt, {"\"ply\""});
  ExpectError("plywood\n", StatusCode::kCorrupt, {"\"ply\""});
  ExpectError("ply\nformat binary_middle_endian 1.0\nend_header\n", StatusCode::kCorrupt,
              {"header line 2", "binary_middle_endian"});
  ExpectError("ply\nformat ascii 2.0\nend_header\n", StatusCode::kUnsupported, {"header line 2", "2.0"});
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n", StatusCode::kCorrupt,
              {"header line 4", "unknown type 'flaot'"});
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\nend_header\n",
              StatusCode::kCorrupt, {"header line 4", "not an integer type"});
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar x\nend_header\n",
              StatusCode::kCorrupt, {"header line 4"});
  ExpectError("ply\nformat ascii 1.0\ncomment x\nproperty float x\nelement vertex 1\nend_header\n",
              StatusCode::kCorrupt, {"header line 4", "property before any element"});
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", StatusCode::kCorrupt,
              {"no end_header", "line 4"});
  ExpectError("ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", StatusCode::kCorrupt,
              {"header line 3", "'-1'"});
  ExpectError("ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n", StatusCode::kCorrupt,
              {"header line 3", "'elemnt'"});
  ExpectError("ply\nelement vertex 1\nformat ascii 1.0\nend_header\n", StatusCode::kCorrupt,
              {"header line 2"});
  ExpectError("ply\nend_header\n", StatusCode::kCorrupt, {"header line 2", "format"});
  ExpectError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n",
              StatusCode::kCorrupt, {"header line 5", "second property x"});
}

TEST(PlyMalformed, VertexElementProblems) {
  ExpectError("ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n",
              StatusCode::kCorrupt, {"no vertex element"});
  ExpectError(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n",
      StatusCode::kCorrupt, {"no property z"});
  ExpectError(
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property list uchar float z\nend_header\n",
      StatusCode::kCorrupt, {"z is a list"});
  ExpectError(
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nend_header\n",
      StatusCode::kCorrupt, {"only 2 of red"});
  ExpectError(
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty int blue\nend_header\n",
      StatusCode::kUnsupported, {"blue has type int"});
  ExpectError(
      "ply\nformat binary_little_endian 1.0\nelement vertex 3000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n",
      StatusCode::kLimitExceeded, {"3000000000 vertices"});
}

TEST(PlyMalformed, BinaryTruncatedBodyNamesVertexAndOffset) {
  std::vector<Xyz> points(5000, Xyz{1, 2, 3});
  std::vector<Rgba8> colours(5000, Rgba8{1, 2, 3, 255});
  std::vector<uint8_t> bytes = WritePly(points, colours);
  const size_t header = bytes.size() - 5000 * 15;
  bytes.resize(header + 1234 * 15 + 7);
  ExpectError(bytes, StatusCode::kTruncated,
              {StrCat("vertex 1234 of 5000 ends at byte offset ", header + 1235 * 15, ", file has ",
                      bytes.size(), " bytes")});
}

TEST(PlyMalformed, CountsLargerThanTheBytesLeftFailBeforeAllocating) {
  // 2e9 vertices of 15 bytes would need 30 GB of file and 56 GB of arrays; 30 bytes are there.
  PlyBuilder fixed;
  fixed.Text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "end_header\n");
  const size_t header = fixed.bytes.size();
  fixed.bytes.resize(header + 30);
  ExpectError(fixed.bytes, StatusCode::kTruncated,
              {StrCat("vertex 2 of 2000000000 ends at byte offset ", header + 45)});

  PlyBuilder listed;
  listed.Text(
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
      "property float y\nproperty float z\nproperty list uchar int n\nend_header\n");
  listed.bytes.resize(listed.bytes.size() + 30);
  ExpectError(listed.bytes, StatusCode::kTruncated, {"claims 2000000000 records of at least 13 bytes"});

  PlyBuilder faces;
  faces.Text(
      "ply\nformat binary_little_endian 1.0\nelement face 4000000000000\nproperty list uchar int i\n"
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  faces.bytes.resize(faces.bytes.size() + 100);
  ExpectError(faces.bytes, StatusCode::kTruncated, {"element face claims 4000000000000 records"});

  std::string ascii = kXyzAsciiHeader;
  ascii.replace(ascii.find("vertex 3"), 8, "vertex 1000000000");
  ExpectError(ascii + "1 2 3\n4 5 6\n", StatusCode::kTruncated, {"line 8", "claims 1000000000 records"});
}

TEST(PlyMalformed, AsciiBodyErrorsNameTheLine) {
  ExpectError(kXyzAsciiHeader + "1 2 3\n4 5 6\n", StatusCode::kTruncated, {"line 10", "after 2 of 3 vertex"});
  ExpectError(kXyzAsciiHeader + "1 2 3\n4 abc 6\n7 8 9\n", StatusCode::kCorrupt,
              {"line 9", "'abc' is not a valid float", "property y of vertex 1"});
  ExpectError(kXyzAsciiHeader + "1 2 3\n4 5 6\n7 8 9x\n", StatusCode::kCorrupt, {"line 10", "'9x'"});
  ExpectError(kXyzAsciiHeader + "1 2\n4 5 6\n7 8 9\n", StatusCode::kCorrupt,
              {"line 8", "too few values for vertex 0", "property z"});
  ExpectError(kXyzAsciiHeader + "1 2 3\n4 5 6 7\n7 8 9\n", StatusCode::kCorrupt,
              {"line 9", "too many values for vertex 1"});
  ExpectError(kXyzAsciiHeader + "1 2 3\n4 5 6\n7 8 9\n10 11 12\n", StatusCode::kCorrupt,
              {"line 11", "data after the last element"});
  ExpectError(kXyzAsciiHeader + "1 2 3\nnan 5 6\n7 8 9\n", StatusCode::kCorrupt,
              {"line 9", "vertex 1 has a non-finite coordinate"});
  ExpectError(kXyzAsciiHeader + "1 2 3\n4 5 6\n7 -inf 9\n", StatusCode::kCorrupt,
              {"line 10", "vertex 2 has a non-finite coordinate"});
  ExpectError(kXyzAsciiHeader + "1 2 3\n4 5 1e39\n7 8 9\n", StatusCode::kCorrupt, {"line 9", "'1e39'"});
  const std::string rgb_header =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  ExpectError(rgb_header + "1 2 3 4 300 6\n", StatusCode::kCorrupt,
              {"line 11", "'300' is not a valid uchar"});
  ExpectError(rgb_header + "1 2 3 4 -1 6\n", StatusCode::kCorrupt, {"line 11", "'-1'"});
  ExpectError(rgb_header + "1 2 3 4 5.0 6\n", StatusCode::kCorrupt, {"line 11", "'5.0'"});
  const std::string list_header =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list char int vertex_indices\nend_header\n";
  ExpectError(list_header + "1 2 3\n-2 1 1\n", StatusCode::kCorrupt, {"line 11", "negative length"});
  ExpectError(list_header + "1 2 3\n3 1 1\n", StatusCode::kCorrupt, {"line 11", "too few values for face 0"});
  ExpectError(list_header + "1 2 3\n", StatusCode::kTruncated, {"line 11", "element face claims 1 records"});
}

TEST(PlyMalformed, BinaryNonFiniteCoordinatesNameTheVertex) {
  // The float fast path.
  std::vector<Xyz> points(5, Xyz{1, 2, 3});
  points[2][1] = std::numeric_limits<double>::infinity();
  const std::vector<uint8_t> fast = WritePly(points, {});
  ExpectError(
      fast, StatusCode::kCorrupt,
      {StrCat("vertex 2 at byte offset ", fast.size() - 3 * 12), "non-finite coordinate (1, inf, 3)"});
  // The general path (double), and the record walk (a list in the vertex).
  points[2][1] = 2;
  points[3][0] = std::nan("");
  PlyWriteOptions doubles;
  doubles.coords = PlyCoordType::kDouble;
  ExpectError(WritePly(points, {}, doubles), StatusCode::kCorrupt, {"vertex 3 at byte offset", "non-finite"});
  PlyBuilder b(/*big_endian=*/true);
  b.Text(
      "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty list uchar uchar l\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n");
  b.Put(uint8_t{1}).Put(uint8_t{9}).Put(1.0f).Put(2.0f).Put(3.0f);
  b.Put(uint8_t{0}).Put(1.0f).Put(-std::numeric_limits<float>::infinity()).Put(3.0f);
  ExpectError(b.bytes, StatusCode::kCorrupt, {"vertex 1 at byte offset", "non-finite"});
}

TEST(PlyMalformed, BinaryListErrors) {
  PlyBuilder b;
  b.Text(
      "ply\nformat binary_little_endian 1.0\nelement face 2\nproperty list char int vertex_indices\n"
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  const size_t header = b.bytes.size();
  b.Put(int8_t{1}).Put(int32_t{5}).Put(int8_t{-3});
  b.Put(1.0f).Put(2.0f).Put(3.0f);
  ExpectError(b.bytes, StatusCode::kCorrupt,
              {"face 1 has list vertex_indices of negative length -3", StrCat("byte offset ", header + 5)});

  PlyBuilder c;
  c.Text(
      "ply\nformat binary_little_endian 1.0\nelement face 2\nproperty list uint int vertex_indices\n"
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  c.Put(uint32_t{1}).Put(int32_t{5}).Put(uint32_t{4000000000u});
  c.Put(1.0f).Put(2.0f).Put(3.0f);
  ExpectError(c.bytes, StatusCode::kTruncated,
              {"face 1 of 2 ends at byte offset", StrCat("file has ", c.bytes.size())});
}

// Every prefix of a valid binary file fails, each read from a fresh allocation so a sanitizer sees an
// overread.
TEST(PlyMalformed, EveryBinaryPrefixFails) {
  PlyBuilder b(/*big_endian=*/true);
  b.Text(
      "ply\nformat binary_big_endian 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element vertex 2\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nproperty list ushort short l\n"
      "element face_after 1\nproperty list uchar int vertex_indices\nend_header\n");
  b.Put(uint8_t{2}).Put(int32_t{0}).Put(int32_t{1});
  b.Put(1.0)
      .Put(2.0)
      .Put(3.0)
      .Put(uint8_t{4})
      .Put(uint8_t{5})
      .Put(uint8_t{6})
      .Put(uint16_t{1})
      .Put(int16_t{7});
  b.Put(8.0).Put(9.0).Put(10.0).Put(uint8_t{11}).Put(uint8_t{12}).Put(uint8_t{13}).Put(uint16_t{0});
  b.Put(uint8_t{1}).Put(int32_t{1});
  const PointCloud full = ReadOk(b.bytes);
  ASSERT_EQ(full.positions.size(), 2u);
  EXPECT_EQ(full.positions[1], (Xyz{8, 9, 10}));
  EXPECT_EQ(full.colours[1], (Rgba8{11, 12, 13, 255}));
  for (size_t n = 0; n < b.bytes.size(); ++n) {
    const std::vector<uint8_t> prefix(b.bytes.begin(), b.bytes.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_FALSE(ReadPlyPointCloud(prefix).ok()) << "prefix of " << n << " bytes";
  }
}

// The streaming writer's pieces add up to WritePly's file, in every layout.
TEST(PlyWriter, ChunksMakeTheSameFile) {
  std::vector<std::array<double, 3>> points;
  std::vector<Rgba8> colours;
  std::vector<int32_t> index;
  for (int i = 0; i < 1000; ++i) {
    points.push_back({i * 0.37 - 100, 1e-3 * i, -i * 2.5});
    colours.push_back(
        {static_cast<uint8_t>(i), static_cast<uint8_t>(3 * i), 7, static_cast<uint8_t>(255 - i % 256)});
    index.push_back(i % 7 - 1);
  }
  for (bool ascii : {false, true}) {
    for (bool with_colour : {false, true}) {
      for (bool with_index : {false, true}) {
        SCOPED_TRACE(testing::Message() << ascii << with_colour << with_index);
        PlyWriteOptions options;
        options.ascii = ascii;
        options.write_alpha = true;
        options.comment = "two\nlines";
        if (with_index) options.image_index = index;
        const std::vector<uint8_t> whole =
            WritePly(points, with_colour ? colours : std::vector<Rgba8>(), options);
        const PlyVertexWriter writer(points.size(), with_colour, with_index, options);
        std::vector<uint8_t> pieces(writer.header().begin(), writer.header().end());
        for (size_t first = 0; first < points.size(); first += 333) {
          const size_t n = std::min<size_t>(333, points.size() - first);
          writer.Append(
              std::span(points).subspan(first, n),
              with_colour ? std::span<const Rgba8>(colours).subspan(first, n) : std::span<const Rgba8>(),
              with_index ? std::span<const int32_t>(index).subspan(first, n) : std::span<const int32_t>(),
              pieces);
        }
        EXPECT_EQ(pieces, whole);
      }
    }
  }
}

}  // namespace
}  // namespace oic
