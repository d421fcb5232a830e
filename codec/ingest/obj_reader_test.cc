#include "codec/ingest/obj_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "codec/encoders/image_encoder.h"
#include "codec/ingest/mesh_import.h"
#include "codec/ingest/voxelizer.h"
#include "testing/test_folder.h"

namespace oic {
namespace {

namespace fs = std::filesystem;

using Point3 = std::array<float, 3>;
using Corners = std::array<Point3, 3>;

// Where a triangle starts when it is turned so that its smallest corner comes first (the order round it
// kept): assimp may start a triangle at another corner, which is the same triangle.
size_t CanonicalStart(const Mesh& mesh, size_t t) {
  size_t start = 0;
  for (size_t k = 1; k < 3; ++k) {
    if (mesh.positions[mesh.triangles[t][k]] < mesh.positions[mesh.triangles[t][start]]) start = k;
  }
  return start;
}

// Every triangle as its corners' positions, in the mesh's order.
std::vector<Corners> Triangles(const Mesh& mesh) {
  std::vector<Corners> out;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const size_t s = CanonicalStart(mesh, t);
    out.push_back({mesh.positions[mesh.triangles[t][s]], mesh.positions[mesh.triangles[t][(s + 1) % 3]],
                   mesh.positions[mesh.triangles[t][(s + 2) % 3]]});
  }
  return out;
}

// The surface colour of every triangle at its three corners and its centre.
std::vector<std::array<Rgba8, 4>> Colours(const Mesh& mesh) {
  std::vector<std::array<Rgba8, 4>> out;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const size_t s = CanonicalStart(mesh, t);
    std::array<Rgba8, 4> c;
    for (size_t k = 0; k < 3; ++k) {
      std::array<float, 3> w = {0, 0, 0};
      w[(s + k) % 3] = 1;
      c[k] = SurfaceColour(mesh, t, w);
    }
    c[3] = SurfaceColour(mesh, t, {1.0f / 3, 1.0f / 3, 1.0f / 3});
    out.push_back(c);
  }
  return out;
}

// Each triangle with its colours, sorted.
std::vector<std::pair<Corners, std::array<Rgba8, 4>>> ColouredTriangles(const Mesh& mesh) {
  const std::vector<Corners> triangles = Triangles(mesh);
  const std::vector<std::array<Rgba8, 4>> colours = Colours(mesh);
  std::vector<std::pair<Corners, std::array<Rgba8, 4>>> out;
  for (size_t t = 0; t < triangles.size(); ++t) out.emplace_back(triangles[t], colours[t]);
  std::sort(out.begin(), out.end());
  return out;
}

const Rgba8 kWhite = {255, 255, 255, 255};

std::vector<uint8_t> Png(uint32_t width, uint32_t height, int channels, const std::vector<uint8_t>& samples) {
  return EncodePng(width, height, channels, samples).value();
}

// 2 x 2 texels: red, green over blue, white (row 0 is the top of the image).
std::vector<uint8_t> FourTexelPng() {
  return Png(2, 2, 4, {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 128});
}

class ObjReaderTest : public TestFolderTest {
 protected:
  // The OBJ text written as name, read by the reader.
  Mesh Read(const std::string& name, const std::string& text, std::vector<std::string>* warnings = nullptr,
            const ObjLimits& limits = {}) {
    StatusOr<Mesh> mesh = ReadObjFile(Write(name, text), warnings, limits);
    EXPECT_TRUE(mesh.ok()) << mesh.status().ToString();
    return mesh.ok() ? *std::move(mesh) : Mesh();
  }
  // The error the reader gives for the OBJ text written as name.
  Status Error(const std::string& name, const std::string& text, const ObjLimits& limits = {}) {
    StatusOr<Mesh> mesh = ReadObjFile(Write(name, text), nullptr, limits);
    EXPECT_FALSE(mesh.ok()) << name;
    return mesh.ok() ? Status::Ok() : mesh.status();
  }
  std::string Prefix(const std::string& name) const {
    std::string prefix = "'";  // built with += : GCC 12 warns falsely (-Wrestrict) on + chains from a literal
    prefix += Path(name);
    prefix += "': OBJ: ";
    return prefix;
  }

  // The reader and assimp (what ingest used before) give the same triangles with the same colours. The order
  // is the file's for the reader; assimp's groups the triangles by material (its PreTransformVertices joins
  // the submeshes of a material), so both are sorted.
  void ExpectAsAssimp(const std::string& name, const std::string& text) {
    SCOPED_TRACE(name);
    std::vector<std::string> warnings;
    const Mesh ours = Read(name, text, &warnings);
    StatusOr<Mesh> theirs = ImportMeshFileWithAssimp(Path(name));
    ASSERT_TRUE(theirs.ok()) << theirs.status().ToString();
    EXPECT_FALSE(ours.triangles.empty());
    EXPECT_EQ(ColouredTriangles(ours), ColouredTriangles(*theirs));
    EXPECT_EQ(ours.base_colour, theirs->base_colour);
    EXPECT_EQ(ours.textures.size(), theirs->textures.size());
    EXPECT_EQ(warnings, std::vector<std::string>());
  }
};

// ---- geometry ---------------------------------------------------------------------------------------------

TEST_F(ObjReaderTest, PolygonsAreTriangulatedAsAssimpDoes) {
  ExpectAsAssimp("quads.obj",
                 "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\n"      // a square
                 "v 10 0 0\nv 14 2 0\nv 10 4 0\nv 11 2 0\n"  // a dart, concave at its last corner
                 "v 20 0 0\nv 22 0 0\nv 22 2 1\nv 20 2 0\n"  // not planar
                 "v 30 0 0\nv 31 3 0\nv 30 4 0\nv 33 2 0\n"  // a bow tie (crossed)
                 "f 1 2 3 4\nf 5 6 7 8\nf 9 10 11 12\nf 13 14 15 16\n");
  ExpectAsAssimp(
      "polygons.obj",
      "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 3 0\nv -1 1 0\n"                // a convex pentagon
      "v 10 0 0\nv 14 0 0\nv 14 1 0\nv 11 1 0\nv 11 4 0\nv 10 4 0\n"  // an L
      "v 0 10 0\nv 0 10 2\nv 0 12 3\nv 0 14 2\nv 0 14 0\nv 0 12 1\n"  // concave, in the y-z plane
      "v 20 5 0\nv 20 5 4\nv 24 5 4\nv 22 5 2\nv 24 5 0\n"            // concave, in the x-z plane
      "f 1 2 3 4 5\nf 6 7 8 9 10 11\nf 12 13 14 15 16 17\nf 18 19 20 21 22\n"
      "f 5 4 3 2 1\nf 11 10 9 8 7 6\nf 17 16 15 14 13 12\nf 22 21 20 19 18\n");  // the other way round
  // A star of ten corners, and a nearly planar ring of twelve.
  std::string star = "", ring = "";
  for (int k = 0; k < 10; ++k) {
    const double r = k % 2 ? 1.0 : 2.5, a = k * 0.6283185307179586;
    star += "v " + std::to_string(r * std::cos(a)) + " " + std::to_string(r * std::sin(a)) + " 0\n";
  }
  for (int k = 0; k < 12; ++k) {
    const double a = k * 0.5235987755982988;
    ring += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " " +
            std::to_string(0.01 * (k % 3)) + "\n";
  }
  ExpectAsAssimp("star.obj", star + "f 1 2 3 4 5 6 7 8 9 10\n");
  ExpectAsAssimp("ring.obj", ring + "f -12 -11 -10 -9 -8 -7 -6 -5 -4 -3 -2 -1\n");
}

TEST_F(ObjReaderTest, QuadsAreFannedFromTheirConcaveCorner) {
  const Mesh dart = Read("dart.obj", "v 10 0 0\nv 14 2 0\nv 10 4 0\nv 11 2 0\nf 1 2 3 4\n");
  // A fan from the first corner would cover the notch (10 0, 10 4, 11 2), outside the dart.
  EXPECT_EQ(Triangles(dart), (std::vector<Corners>{{{{10, 0, 0}, {14, 2, 0}, {11, 2, 0}}},
                                                   {{{10, 4, 0}, {11, 2, 0}, {14, 2, 0}}}}));
  const Mesh pentagon = Read("pentagon.obj", "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 3 0\nv -1 1 0\nf 1 2 3 4 5\n");
  // Ear clipping a convex polygon: the fan from its last corner.
  EXPECT_EQ(Triangles(pentagon), (std::vector<Corners>{{{{-1, 1, 0}, {0, 0, 0}, {2, 0, 0}}},
                                                       {{{-1, 1, 0}, {2, 0, 0}, {3, 1, 0}}},
                                                       {{{-1, 1, 0}, {3, 1, 0}, {1, 3, 0}}}}));
}

TEST_F(ObjReaderTest, LargePolygonsBeyondTheEarClippingLimit) {
  ObjLimits limits;
  limits.max_ear_clipped_corners = 5;
  const std::string hexagon = "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 2 2 0\nv 0 2 0\nv -1 1 0\nf 1 2 3 4 5 6\n";
  // Convex: fanned from the last corner, as ear clipping (and assimp) would.
  const Mesh fanned = Read("hexagon.obj", hexagon, nullptr, limits);
  StatusOr<Mesh> clipped = ImportMeshFileWithAssimp(Path("hexagon.obj"));
  ASSERT_TRUE(clipped.ok());
  EXPECT_EQ(Triangles(fanned), Triangles(*clipped));
  EXPECT_EQ(fanned.triangles.size(), 4u);
  const Status concave =
      Error("l.obj", "v 10 0 0\nv 14 0 0\nv 14 1 0\nv 11 1 0\nv 11 4 0\nv 10 4 0\nf 1 2 3 4 5 6\n", limits);
  EXPECT_EQ(concave.code(), StatusCode::kLimitExceeded);
  EXPECT_EQ(concave.message(),
            Prefix("l.obj") + "line 7: a concave face of 6 corners; oic ear-clips up to 5");
}

TEST_F(ObjReaderTest, CornerFormsRelativeAndForwardIndices) {
  const std::string text =
      "vn 0 0 1\n"
      "f 4/1/1 5/2/1 6/3/1\n"  // forward: the vertices come below
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 6 5 5\nv 5 6 5\n"
      "vt 0 0\nvt 1 0\nvt 0 1\n"
      "f -6//-1 -5//1 -4//1\n"  // relative: the first three v lines
      "f 1/-3 2/-2 3/-1\n"      // v/vt
      "f\t1  \t 2 3   # a comment\n";
  const Mesh mesh = Read("corners.obj", text);
  EXPECT_EQ(Triangles(mesh), (std::vector<Corners>{{{{5, 5, 5}, {6, 5, 5}, {5, 6, 5}}},
                                                   {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                                   {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                                   {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}}));
  EXPECT_EQ(mesh.positions.size(), 6u);  // no texture: a vertex per v line
  // Assimp reads neither forward vt indices nor comments after a face's corners.
  ExpectAsAssimp("assimp.obj",
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 6 5 5\nv 5 6 5\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                 "f 4/1/1 5/2/1 6/3/1\nf -6//-1 -5//1 -4//1\nf 1/-3 2/-2 3/-1\nf 1/1/1 3/3/1 2/2/1\n");
}

TEST_F(ObjReaderTest, ContinuationsCommentsCrlfAndIgnoredStatements) {
  const Mesh mesh = Read("odd.obj",
                         "\xEF\xBB\xBF# a byte order mark, then a comment\r\n"
                         "o thing\r\ng group one\r\ns 1\r\nmg 1 0.5\r\nvp 0.5\r\ncstype bezier\r\n"
                         "v 0 0 0\r\nv 1 0 0 \\\r\n\r\nv 0 1 0\r\nv 2 2 2\r\n"  // the second v line continues
                         "v 3 \\\n 3 3\n"
                         "p 1 2\nl 1 2 3\n"
                         "f 1 \\\n 2 \\   \n 3\n"
                         "f 2 3 4\r\n\r\n   \r\n");
  EXPECT_EQ(Triangles(mesh),
            (std::vector<Corners>{{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {{{0, 1, 0}, {2, 2, 2}, {1, 0, 0}}}}));
  EXPECT_EQ(Bounds(mesh)[1][0], 2.0);  // v 3 3 3, used by no face, is not part of the mesh
}

TEST_F(ObjReaderTest, PointsAndLinesAloneAreNoTriangles) {
  const Status status = Error("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\nl 1 2 3 1\n");
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(status.message(), Prefix("lines.obj") + "contains no triangles");
}

TEST_F(ObjReaderTest, HomogeneousAndTinyCoordinates) {
  const Mesh mesh = Read("w.obj", "v 2 4 6 2\nv 1e-50 -1e-50 0\nv 0.5 1e-40 +1\nf 1 2 3\n");
  ASSERT_EQ(mesh.positions.size(), 3u);
  EXPECT_EQ(mesh.positions[0], (Point3{1, 2, 3}));
  EXPECT_EQ(mesh.positions[1], (Point3{0, 0, 0}));
  EXPECT_TRUE(std::signbit(mesh.positions[1][1]));          // -1e-50 is -0
  EXPECT_EQ(mesh.positions[2], (Point3{0.5f, 1e-40f, 1}));  // a subnormal float stays
}

// ---- colour -----------------------------------------------------------------------------------------------

TEST_F(ObjReaderTest, VertexAndMaterialColoursAsAssimp) {
  const std::string coloured = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 1 1 0 0.5 0.5 2\n";
  ExpectAsAssimp("vertex.obj", coloured + "f 1 2 3\nf 2 4 3\n");
  Write("m.mtl",
        "# materials\nnewmtl blue\nKd 0.2 0.4 1\nd 0.5\nnewmtl  red one \nKd 1 0 0\nTr 0.25\n"
        "newmtl grey\nillum 2\nKs 1 1 1\n");  // grey: no Kd, assimp's 0.6
  ExpectAsAssimp("one.obj", "mtllib m.mtl\nusemtl blue\n" + coloured + "f 1 2 3\nf 2 4 3\n");
  ExpectAsAssimp("two.obj", "mtllib m.mtl\nusemtl red one\n" + coloured + "f 1 2 3\nusemtl grey\nf 2 4 3\n");
  ExpectAsAssimp(
      "plain.obj",
      "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl red one\nf 1 2 3\nusemtl blue\nf 2 4 3\n"
      "usemtl grey\nf 1 3 4\n");

  const Mesh one = Read("one.obj", "mtllib m.mtl\nusemtl blue\n" + coloured + "f 1 2 3\nf 2 4 3\n");
  EXPECT_EQ(one.base_colour, (Rgba8{51, 102, 255, 128}));
  ASSERT_EQ(one.vertex_colours.size(), 4u);
  EXPECT_EQ(one.vertex_colours[3], (Rgba8{128, 128, 255, 255}));  // 2 is clamped to 1
  const Mesh two =
      Read("two.obj", "mtllib m.mtl\nusemtl red one\n" + coloured + "f 1 2 3\nusemtl grey\nf 2 4 3\n");
  EXPECT_EQ(two.base_colour, kWhite);
  // Vertex 2 and 3 are in both triangles: once red (alpha 1 - Tr), once 0.6 grey.
  ASSERT_EQ(two.positions.size(), 6u);
  EXPECT_EQ(SurfaceColour(two, 0, {0, 1, 0}), (Rgba8{0, 0, 0, 191}));
  EXPECT_EQ(SurfaceColour(two, 1, {1, 0, 0}), (Rgba8{0, 153, 0, 255}));
}

TEST_F(ObjReaderTest, ColoursWhereAssimpDiffers) {
  Write("c.mtl", "newmtl red\nKd 1 0 0\nnewmtl half\nKd 0.5\n");
  // Faces before the first usemtl are white (assimp gave them the next material when no o or g came between).
  const Mesh before =
      Read("before.obj", "mtllib c.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl red\nf 1 3 2\n");
  ASSERT_EQ(before.triangles.size(), 2u);
  EXPECT_EQ(SurfaceColour(before, 0, {1, 0, 0}), kWhite);
  EXPECT_EQ(SurfaceColour(before, 1, {1, 0, 0}), (Rgba8{255, 0, 0, 255}));
  // Kd with one value is a grey (assimp: r 0 0).
  const Mesh half = Read("half.obj", "mtllib c.mtl\nusemtl half\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(half.base_colour, (Rgba8{128, 128, 128, 255}));
  // Vertices without a colour in a file where others have one are white (assimp: black, transparent).
  const Mesh mixed = Read("mixed.obj", "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(mixed.vertex_colours, (std::vector<Rgba8>{{255, 0, 0, 255}, kWhite, kWhite}));
}

TEST_F(ObjReaderTest, TexturesWithOptionsAndSpacesAsAssimp) {
  Write("my tex.png", FourTexelPng());
  Write("b.png", Png(1, 1, 3, {10, 20, 30}));
  Write("t.mtl",
        "newmtl tex\nKd 1 1 1\nmap_Kd -s 1 1 1 -o 0 0 0 -bm 0.5 -clamp on -blendu off -mm 0 1 my tex.png\n"
        "newmtl other\nKd 0.5 1 1\nmap_kd b.png\nnewmtl flat\nKd 0 1 0\n");
  // Every vertex with a colour (assimp makes the others transparent black).
  const std::string quads =
      "mtllib t.mtl\nv 0 0 0 1 1 0.5\nv 1 0 0 0.5 1 1\nv 1 1 0 1 1 1\nv 0 1 0 1 0.5 1\nv 2 0 0 1 1 1\n"
      "v 3 0 0 0 0 1\nv 3 1 0 1 1 0.75\nv 2 1 0 0.25 1 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.25 0.75\n";
  ExpectAsAssimp("one.obj", quads + "usemtl tex\nf 1/1 2/2 3/3 4/4\nf 5/1 6/2 7/5 8/4\n");
  ExpectAsAssimp("three.obj", quads +
                                  "usemtl tex\nf 1/1 2/2 3/3 4/4\nusemtl other\nf 5/1 6/2 7/5\n"
                                  "usemtl flat\nf 5/1 7/5 8/4\n");

  const Mesh one = Read("one.obj", quads + "usemtl tex\nf 1/1 2/2 3/3 4/4\nf 5/1 6/2 7/5 8/4\n");
  ASSERT_EQ(one.textures.size(), 1u);
  EXPECT_TRUE(one.triangle_textures.empty());  // one texture for every triangle
  EXPECT_EQ(one.textures[0].width, 2);
  EXPECT_EQ(one.textures[0].pixels[3], (Rgba8{255, 255, 255, 128}));
  const Mesh three = Read("three.obj", quads +
                                           "usemtl tex\nf 1/1 2/2 3/3 4/4\nusemtl other\nf 5/1 6/2 7/5\n"
                                           "usemtl flat\nf 5/1 7/5 8/4\n");
  EXPECT_EQ(three.textures.size(), 2u);
  EXPECT_EQ(three.triangle_textures, (std::vector<int32_t>{0, 0, 1, -1}));
  EXPECT_EQ(SurfaceColour(three, 3, {1, 0, 0}), (Rgba8{0, 255, 0, 255}));
  EXPECT_EQ(SurfaceColour(three, 2, {1, 0, 0}), (Rgba8{5, 20, 30, 255}));  // 0.5 x 10, rounded
}

TEST_F(ObjReaderTest, TexturePathsAndOptionValues) {
  // Relative to the MTL's folder (assimp: the OBJ's); an -o with one value.
  Write("sub/near.png", FourTexelPng());
  Write("sub/m.mtl", "newmtl a\nmap_Kd -o 0.5 near.png\nnewmtl b\nmap_Kd -s 2 2 beside obj.png\n");
  Write("beside obj.png", Png(1, 1, 3, {1, 2, 3}));
  const std::string quad = "mtllib sub/m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n";
  const Mesh near = Read("near.obj", quad + "usemtl a\nf 1/1 2/2 3/3\n");
  ASSERT_EQ(near.textures.size(), 1u);
  EXPECT_EQ(near.textures[0].width, 2);
  // A file not beside the MTL is looked for beside the OBJ.
  const Mesh far = Read("far.obj", quad + "usemtl b\nf 1/1 2/2 3/3\n");
  ASSERT_EQ(far.textures.size(), 1u);
  EXPECT_EQ(far.textures[0].pixels[0], (Rgba8{1, 2, 3, 255}));
  // A face without vt indices does not sample the texture.
  const Mesh bare = Read("bare.obj", quad + "usemtl b\nf 1 2 3\n");
  EXPECT_TRUE(bare.textures.empty());
  EXPECT_EQ(bare.base_colour, (Rgba8{153, 153, 153, 255}));

  const Status unknown = [&] {
    Write("u.mtl", "newmtl a\nmap_Kd -foo 1 t.png\n");
    return Error("u.obj", "mtllib u.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
  }();
  EXPECT_EQ(unknown.code(), StatusCode::kUnsupported);
  EXPECT_EQ(unknown.message(), Prefix("u.obj") + "material library " + Path("u.mtl") +
                                   ": line 2: map_Kd option '-foo' is none of -blendu -blendv -bm -boost -cc "
                                   "-clamp -imfchan -mm -o -s -t -texres -type");
  Write("m.mtl", "newmtl a\nmap_Kd missing.png\n");
  const Status missing =
      Error("m.obj", "mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/1\n");
  EXPECT_EQ(missing.code(), StatusCode::kIoError);
  EXPECT_TRUE(missing.message().starts_with(Prefix("m.obj") + "texture " + Path("missing.png") + ": "))
      << missing.message();
}

// ---- material libraries -----------------------------------------------------------------------------------

TEST_F(ObjReaderTest, LibrariesByNameWordsAndAssimpsFallback) {
  Write("a.mtl", "newmtl red\nKd 1 0 0\n");
  Write("b b.mtl", "newmtl green\nKd 0 1 0\n");
  Write("c.mtl", "newmtl blue\nKd 0 0 1\n");
  const std::string faces =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\nusemtl green\nf 1 3 2\nusemtl blue\nf 2 1 3\n";
  std::vector<std::string> warnings;
  // A name with a blank, then two names on one line.
  const Mesh mesh = Read("x.obj", "mtllib b b.mtl\nmtllib a.mtl c.mtl\n" + faces, &warnings);
  EXPECT_EQ(warnings, std::vector<std::string>());
  ASSERT_EQ(mesh.triangles.size(), 3u);
  EXPECT_EQ(SurfaceColour(mesh, 0, {1, 0, 0}), (Rgba8{255, 0, 0, 255}));
  EXPECT_EQ(SurfaceColour(mesh, 1, {1, 0, 0}), (Rgba8{0, 255, 0, 255}));
  EXPECT_EQ(SurfaceColour(mesh, 2, {1, 0, 0}), (Rgba8{0, 0, 255, 255}));
  // A library that cannot be found: <the OBJ's name>.mtl instead, as assimp does, with the warning.
  Write("y.mtl", "newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\n");
  const Mesh fallback = Read("y.obj", "mtllib nowhere.mtl\n" + faces, &warnings);
  EXPECT_EQ(warnings,
            (std::vector<std::string>{
                "material library '" + Path("nowhere.mtl") + "' (mtllib) cannot be found",
                "material 'blue' is defined in no material library that was read: white (the default "
                "colour) instead"}));
  ASSERT_EQ(fallback.triangles.size(), 3u);
  EXPECT_EQ(SurfaceColour(fallback, 1, {1, 0, 0}), (Rgba8{0, 255, 0, 255}));
  EXPECT_EQ(SurfaceColour(fallback, 2, {1, 0, 0}), kWhite);
}

TEST_F(ObjReaderTest, MissingLibrariesWarnOncePerNameInOrder) {
  std::vector<std::string> warnings;
  const std::string text =
      "mtllib z.mtl\nmtllib a.mtl z.mtl\nusemtl q\nusemtl p\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  Read("w.obj", text, &warnings);
  EXPECT_EQ(warnings,
            (std::vector<std::string>{
                "material library '" + Path("a.mtl") + "' (mtllib) cannot be found",
                "material library '" + Path("z.mtl") + "' (mtllib) cannot be found",
                "materials 'p', 'q' are defined in no material library that was read: white (the default "
                "colour) instead"}));
  warnings.clear();
  const StatusOr<Mesh> memory = ReadObjFromMemory(Bytes(text), &warnings);
  ASSERT_TRUE(memory.ok()) << memory.status().ToString();
  EXPECT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0],
            "material library 'a.mtl z.mtl' (mtllib) cannot be opened: an OBJ read from standard "
            "input or memory has no folder to find it in");
}

// ---- errors -----------------------------------------------------------------------------------------------

struct BadObj {
  const char* text;
  StatusCode code;
  const char* message;  // after "'<path>': OBJ: "
};

TEST_F(ObjReaderTest, MalformedFilesNameTheLine) {
  const BadObj cases[] = {
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 5\n", StatusCode::kCorrupt,
       "line 4: v index 5, but the file has 3 v lines"},
      {"v 0 0 0\nv 1 0 0\nf 1 2 -3\nv 0 1 0\n", StatusCode::kCorrupt,
       "line 3: corner '-3': index -3 counts back past the 2 v lines before it"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/2\n", StatusCode::kCorrupt,
       "line 5: vt index 2, but the file has 1 vt lines"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", StatusCode::kCorrupt,
       "line 4: vn index 1, but the file has 0 vn lines"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", StatusCode::kCorrupt,
       "line 4: corner '0': index 0 (OBJ counts v lines from 1)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", StatusCode::kCorrupt,
       "line 4: a face of 2 corners; a face needs 3 or more"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2/1 3\n", StatusCode::kCorrupt,
       "line 5: corner '2/1' is not of the form of the face's first, '1' (v, v/vt, v/vt/vn or v//vn: one "
       "form a "
       "face)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/\n", StatusCode::kCorrupt,
       "line 4: corner '3/' is not v, v/vt, v/vt/vn or v//vn"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", StatusCode::kCorrupt,
       "line 4: corner 'x': 'x' is not an index of a v line"},
      {"v 0 0 0\nv 1 0 nan\n", StatusCode::kCorrupt,
       "line 2: 'nan' is not finite (v takes x y z, x y z w or x y z r g b)"},
      {"v 0 0 0\n\nv 1 0 -inf\n", StatusCode::kCorrupt,
       "line 3: '-inf' is not finite (v takes x y z, x y z w or x y z r g b)"},
      {"v 1e999 0 0\n", StatusCode::kCorrupt,
       "line 1: '1e999' is beyond float's range (v takes x y z, x y z w or x y z r g b)"},
      {"v 0 0,5 0\n", StatusCode::kCorrupt,
       "line 1: '0,5' is not a number (v takes x y z, x y z w or x y z r g b)"},
      {"v 0 0 0 1 1\n", StatusCode::kCorrupt, "line 1: 5 numbers (v takes x y z, x y z w or x y z r g b)"},
      {"v 0 0 0 1 1 1 1\n", StatusCode::kCorrupt,
       "line 1: more than 6 numbers (v takes x y z, x y z w or x y z r g b)"},
      {"v 1 2 3 0\n", StatusCode::kCorrupt, "line 1: w is 0 (x y z w is the point (x/w, y/w, z/w))"},
      {"v 1e38 0 0 1e-38\n", StatusCode::kCorrupt, "line 1: (x/w, y/w, z/w) is not finite (w = 1e-38)"},
      {"vt 0 0 0 0\n", StatusCode::kCorrupt, "line 1: more than 3 numbers (vt takes u [v [w]])"},
      {"vt\n", StatusCode::kCorrupt, "line 1: no numbers (vt takes u [v [w]])"},
      {"# nothing\n", StatusCode::kInvalidArgument, "contains no triangles"},
  };
  for (const BadObj& c : cases) {
    const Status status = Error("bad.obj", c.text);
    EXPECT_EQ(status.code(), c.code) << c.text;
    EXPECT_EQ(status.message(), Prefix("bad.obj") + c.message) << c.text;
  }
  // From memory the prefix is the format's alone.
  const StatusOr<Mesh> memory = ReadObjFromMemory(Bytes("v 0 0 0\nf 1 1 2\n"));
  EXPECT_EQ(memory.status().message(), "OBJ: line 2: v index 2, but the file has 1 v lines");
  const StatusOr<Mesh> absent = ReadObjFile(Path("absent.obj"));
  EXPECT_EQ(absent.status().code(), StatusCode::kIoError);
  EXPECT_EQ(absent.status().message(), "cannot open '" + Path("absent.obj") + "': No such file or directory");
  // A folder opens (fopen), but is no file: once a vector::reserve of ext4's 2^63 - 1 for its end.
  fs::create_directories(Path("folder.obj"));
  const StatusOr<Mesh> folder = ReadObjFile(Path("folder.obj"));
  EXPECT_EQ(folder.status().code(), StatusCode::kIoError);
  EXPECT_EQ(folder.status().message(), "cannot read '" + Path("folder.obj") + "': Is a directory");
}

TEST_F(ObjReaderTest, MalformedLibrariesNameTheirFileAndLine) {
  const BadObj cases[] = {
      {"newmtl a\nKd 1 red 0\n", StatusCode::kCorrupt,
       "line 2: 'red' is not a number (Kd takes r g b, or r for a grey)"},
      {"newmtl a\nKd 1 0\n", StatusCode::kCorrupt, "line 2: 2 numbers (Kd takes r g b, or r for a grey)"},
      {"newmtl a\nKd spectral x.rfl\n", StatusCode::kUnsupported,
       "line 2: Kd spectral is not read; oic takes Kd r g b"},
      {"newmtl a\nd\n", StatusCode::kCorrupt, "line 2: no number (d takes an alpha, or -halo and one)"},
      {"newmtl a\nTr 0.5 1\n", StatusCode::kCorrupt,
       "line 2: more than one number (Tr takes a transparency)"},
      {"newmtl a\nmap_Kd -s 1\n", StatusCode::kCorrupt, "line 2: map_Kd names no file"},
      {"newmtl a\nmap_Kd -bm\n", StatusCode::kCorrupt, "line 2: map_Kd option -bm without its value"},
      {"newmtl a\nmap_Kd -bm x t.png\n", StatusCode::kCorrupt, "line 2: 'x' is not a number (after -bm)"},
      {"\nnewmtl \n", StatusCode::kCorrupt, "line 2: newmtl names no material"},
  };
  for (const BadObj& c : cases) {
    Write("bad.mtl", c.text);
    const Status status = Error("bad.obj", "mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(status.code(), c.code) << c.text;
    EXPECT_EQ(status.message(), Prefix("bad.obj") + "material library " + Path("bad.mtl") + ": " + c.message)
        << c.text;
  }
}

TEST_F(ObjReaderTest, Limits) {
  ObjLimits limits;
  limits.max_vertices = 3;
  const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
  Status status = Error("limits.obj", quad, limits);
  EXPECT_EQ(status.code(), StatusCode::kLimitExceeded);
  EXPECT_EQ(status.message(), Prefix("limits.obj") + "line 6: more than 3 vertices");
  limits = {};
  limits.max_triangles = 1;
  status = Error("limits.obj", quad, limits);
  EXPECT_EQ(status.code(), StatusCode::kLimitExceeded);
  EXPECT_EQ(status.message(), Prefix("limits.obj") + "line 6: more than 1 triangles");
}

// ---- the shared models ------------------------------------------------------------------------------------

// The reader against assimp on a real model: the same triangles in the same order; positions bit for bit but
// for `ulp_apart` coordinates one float step apart (assimp's fast_atof rounds some decimals the other way,
// the reader rounds them correctly); the same voxels at R = 256.
void ExpectModelAsAssimp(const std::string& name, size_t ulp_apart) {
  const std::string path = std::string(OIC_SHARED_MODELS_DIR) + "/" + name;
  if (!fs::exists(path)) GTEST_SKIP() << "shared model not found: " << path;
  StatusOr<Mesh> ours = ReadObjFile(path);
  StatusOr<Mesh> theirs = ImportMeshFileWithAssimp(path);
  ASSERT_TRUE(ours.ok()) << ours.status().ToString();
  ASSERT_TRUE(theirs.ok()) << theirs.status().ToString();
  // Both keep the referenced v lines in the order the faces first use them.
  ASSERT_EQ(ours->positions.size(), theirs->positions.size());
  ASSERT_EQ(ours->triangles, theirs->triangles);
  size_t apart = 0;
  for (size_t i = 0; i < ours->positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const float a = ours->positions[i][k], b = theirs->positions[i][k];
      if (a == b) continue;
      ++apart;
      EXPECT_TRUE(std::nextafter(a, b) == b) << "vertex " << i << ": " << a << " against " << b;
    }
  }
  EXPECT_EQ(apart, ulp_apart);
  EXPECT_EQ(ours->base_colour, kWhite);
  EXPECT_TRUE(HasUniformColour(*ours));
  const auto voxels = [](const Mesh& mesh) {
    return VoxelizeMesh(mesh, 256, FitCubeMapping(Bounds(mesh), 256)).value();
  };
  const VoxelSet a = voxels(*ours), b = voxels(*theirs);
  EXPECT_EQ(a.codes, b.codes);
  EXPECT_EQ(a.colours, b.colours);
}

TEST(ObjReaderModelsTest, StanfordBunnyAsAssimp) { ExpectModelAsAssimp("stanford-bunny.obj", 0); }

TEST(ObjReaderModelsTest, FandiskAsAssimp) { ExpectModelAsAssimp("fandisk.obj", 894); }

}  // namespace
}  // namespace oic
