#include "codec/ingest/mesh_import.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "codec/encoders/image_encoder.h"
#include "codec/ingest/mesh.h"
#include "codec/ingest/oiio.h"
#include "testing/test_folder.h"

namespace oic {
namespace {

namespace fs = std::filesystem;

// ---- helpers: files, PNG, base64, glTF --------------------------------------------------------------------

class MeshImportTest : public TestFolderTest {};

void Put32(std::vector<uint8_t>& out, uint32_t v, bool big_endian) {
  for (int i = 0; i < 4; ++i) {
    const int shift = big_endian ? 24 - 8 * i : 8 * i;
    out.push_back(static_cast<uint8_t>(v >> shift));
  }
}

// A minimal RGBA8 PNG encoder (zlib + CRC), so the tests need no image library.
std::vector<uint8_t> EncodePng(int width, int height, const std::vector<Rgba8>& pixels) {
  std::vector<uint8_t> raw;
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);  // filter: none
    for (int x = 0; x < width; ++x) {
      const Rgba8& p = pixels[size_t(y) * size_t(width) + size_t(x)];
      raw.insert(raw.end(), p.begin(), p.end());
    }
  }
  uLongf zlen = compressBound(raw.size());
  std::vector<uint8_t> z(zlen);
  EXPECT_EQ(compress2(z.data(), &zlen, raw.data(), raw.size(), 9), Z_OK);
  z.resize(zlen);
  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  auto chunk = [&](const char* type, const std::vector<uint8_t>& data) {
    Put32(out, static_cast<uint32_t>(data.size()), true);
    std::vector<uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.insert(out.end(), body.begin(), body.end());
    Put32(out, static_cast<uint32_t>(crc32(0, body.data(), static_cast<uInt>(body.size()))), true);
  };
  std::vector<uint8_t> ihdr;
  Put32(ihdr, static_cast<uint32_t>(width), true);
  Put32(ihdr, static_cast<uint32_t>(height), true);
  ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});  // 8 bits, RGBA, deflate, no filter variants, no interlace
  chunk("IHDR", ihdr);
  chunk("IDAT", z);
  chunk("IEND", {});
  return out;
}

const Rgba8 kRed = {255, 0, 0, 255}, kBlue = {0, 0, 255, 255};

// 2 x 8 pixels: the top four rows red, the bottom four blue.
std::vector<uint8_t> RedOverBluePng() {
  std::vector<Rgba8> pixels(8, kRed);
  pixels.resize(16, kBlue);
  return EncodePng(2, 8, pixels);
}

std::string Base64(const std::vector<uint8_t>& data) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < data.size(); i += 3) {
    uint32_t v = uint32_t{data[i]} << 16;
    if (i + 1 < data.size()) v |= uint32_t{data[i + 1]} << 8;
    if (i + 2 < data.size()) v |= data[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < data.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < data.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

template <class T>
void Append(std::vector<uint8_t>& out, std::initializer_list<T> values) {
  for (const T v : values) {
    uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    out.insert(out.end(), bytes, bytes + sizeof(T));
  }
}

// A unit quad in z = 0 with glTF uvs (v = 0 at the top of the image) that show the image upright: the point
// (x, y) gets uv (x, 1 - y). Buffer: 4 positions, 4 uvs, 6 uint16 indices (92 bytes).
std::vector<uint8_t> QuadBuffer() {
  std::vector<uint8_t> b;
  Append<float>(b, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  Append<float>(b, {0, 1, 1, 1, 1, 0, 0, 0});
  Append<uint16_t>(b, {0, 1, 2, 0, 2, 3});
  return b;
}

// The glTF JSON of the textured quad; buffer_uri empty for a GLB's own BIN chunk; the image either as a uri
// or as buffer view 3 (which then follows the quad's 92 bytes).
std::string QuadGltf(const std::string& buffer_uri, size_t buffer_length, const std::string& image_uri,
                     size_t image_length) {
  const std::string uri = buffer_uri.empty() ? "" : ", \"uri\": \"" + buffer_uri + "\"";
  const std::string image = image_uri.empty() ? "{\"bufferView\": 3, \"mimeType\": \"image/png\"}"
                                              : "{\"uri\": \"" + image_uri + "\"}";
  const std::string image_view =
      image_uri.empty()
          ? ", {\"buffer\": 0, \"byteOffset\": 92, \"byteLength\": " + std::to_string(image_length) + "}"
          : "";
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
  "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
  "textures": [{"source": 0}],
  "images": [)" +
         image + R"(],
  "buffers": [{"byteLength": )" +
         std::to_string(buffer_length) + uri + R"(}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                  {"buffer": 0, "byteOffset": 80, "byteLength": 12})" +
         image_view + R"(],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
    {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
}

std::vector<uint8_t> Glb(const std::string& json, std::vector<uint8_t> bin) {
  std::string j = json;
  while (j.size() % 4) j += ' ';
  while (bin.size() % 4) bin.push_back(0);
  std::vector<uint8_t> out = {'g', 'l', 'T', 'F'};
  Put32(out, 2, false);
  Put32(out, static_cast<uint32_t>(12 + 8 + j.size() + 8 + bin.size()), false);
  Put32(out, static_cast<uint32_t>(j.size()), false);
  Put32(out, 0x4E4F534Au, false);  // "JSON"
  out.insert(out.end(), j.begin(), j.end());
  Put32(out, static_cast<uint32_t>(bin.size()), false);
  Put32(out, 0x004E4942u, false);  // "BIN\0"
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

// The surface colour at the point (x, y) of a mesh lying in z = 0, found through the triangle containing it.
Rgba8 ColourAt(const Mesh& mesh, float x, float y) {
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& a = mesh.positions[mesh.triangles[t][0]];
    const auto& b = mesh.positions[mesh.triangles[t][1]];
    const auto& c = mesh.positions[mesh.triangles[t][2]];
    const float det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    if (det == 0) continue;
    const float w1 = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
    const float w2 = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
    if (w1 >= 0 && w2 >= 0 && w1 + w2 <= 1) return SurfaceColour(mesh, t, {1 - w1 - w2, w1, w2});
  }
  ADD_FAILURE() << "no triangle contains (" << x << ", " << y << ")";
  return {};
}

void ExpectRedOverBlueQuad(const Mesh& mesh) {
  EXPECT_EQ(mesh.positions.size(), 4u);
  EXPECT_EQ(mesh.triangles.size(), 2u);
  ASSERT_EQ(mesh.textures.size(), 1u);
  EXPECT_TRUE(mesh.triangle_textures.empty());
  ASSERT_EQ(mesh.uvs.size(), 4u);
  const Texture& t = mesh.textures[0];
  ASSERT_EQ(t.width, 2);
  ASSERT_EQ(t.height, 8);
  EXPECT_EQ(t.pixels.front(), kRed);  // row 0 is the top
  EXPECT_EQ(t.pixels.back(), kBlue);
  // Upright: the upper half of the quad shows the red top of the image.
  EXPECT_EQ(ColourAt(mesh, 0.3f, 0.75f), kRed);
  EXPECT_EQ(ColourAt(mesh, 0.7f, 0.25f), kBlue);
}

// ---- OBJ ------------------------------------------------------------------------------------------------

const char* kQuadObj = R"(mtllib quad.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
usemtl textured
f 1/1 2/2 3/3 4/4
)";

// Two triangles of two materials from two.mtl: "red" (x < 5) and `second` (x >= 10).
std::string TwoTriangleObj(const std::string& second) {
  return "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 10 0 0\nv 11 0 0\nv 10 1 0\nusemtl red\nf 1 2 "
         "3\nusemtl " +
         second + "\nf 4 5 6\n";
}

TEST_F(MeshImportTest, ObjWithMtlAndPngTexture) {
  Write("quad.mtl", "newmtl textured\nKd 1 1 1\nmap_Kd tex.png\n");
  Write("tex.png", RedOverBluePng());
  std::vector<std::string> warnings;
  StatusOr<Mesh> mesh = ImportMeshFile(Write("quad.obj", kQuadObj), &warnings);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  ExpectRedOverBlueQuad(*mesh);
  EXPECT_EQ(mesh->base_colour, (Rgba8{255, 255, 255, 255}));
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

// The same quad with a JPEG texture (read natively), and with a TGA one (through OpenImageIO's module).
TEST_F(MeshImportTest, ObjWithJpegAndTgaTextures) {
  std::vector<uint8_t> rgb;
  for (int i = 0; i < 16; ++i) rgb.insert(rgb.end(), {uint8_t(i < 8 ? 250 : 5), 5, uint8_t(i < 8 ? 5 : 250)});
  Write("quad.mtl", "newmtl textured\nKd 1 1 1\nmap_Kd tex.jpg\n");
  Write("tex.jpg", oic::EncodeJpeg(2, 8, 3, rgb, 100).value());
  StatusOr<Mesh> jpeg = ImportMeshFile(Write("quad.obj", kQuadObj));
  ASSERT_TRUE(jpeg.ok()) << jpeg.status().ToString();
  ASSERT_EQ(jpeg->textures.size(), 1u);
  EXPECT_NEAR(jpeg->textures[0].pixels.front()[0], 250, 6);
  EXPECT_NEAR(jpeg->textures[0].pixels.back()[2], 250, 6);

  Write("quad.mtl", "newmtl textured\nKd 1 1 1\nmap_Kd tex.tga\n");
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(Path("tex.tga"));
  ASSERT_TRUE(out);
  const OIIO::ImageSpec spec(2, 8, 3, OIIO::TypeUInt8);
  ASSERT_TRUE(out->open(Path("tex.tga"), spec) && out->write_image(OIIO::TypeUInt8, rgb.data()) &&
              out->close());
  StatusOr<Mesh> tga = ImportMeshFile(Path("quad.obj"));
  ASSERT_TRUE(tga.ok()) << tga.status().ToString();
  ASSERT_EQ(tga->textures.size(), 1u);
  EXPECT_EQ(tga->textures[0].pixels.front(), (Rgba8{250, 5, 5, 255}));
  EXPECT_EQ(tga->textures[0].pixels.back(), (Rgba8{5, 5, 250, 255}));
}

// Item 4 of issue 14: a material library that cannot be found used to leave assimp's 0.6 grey (153) without a
// word, while a file without materials is white. Now both are white, with a warning.
TEST_F(MeshImportTest, ObjWithMissingMtlWarnsAndIsWhite) {
  std::vector<std::string> warnings;
  StatusOr<Mesh> mesh = ImportMeshFile(Write("quad.obj", kQuadObj), &warnings);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_EQ(mesh->base_colour, (Rgba8{255, 255, 255, 255}));
  EXPECT_TRUE(mesh->textures.empty());
  EXPECT_EQ(SurfaceColour(*mesh, 0, {1.0f / 3, 1.0f / 3, 1.0f / 3}), (Rgba8{255, 255, 255, 255}));
  EXPECT_EQ(warnings, (std::vector<std::string>{
                          "material library '" + Path("quad.mtl") + "' (mtllib) cannot be found",
                          "material 'textured' is defined in no material library that was read: white (the "
                          "default colour) instead"}));
}

TEST_F(MeshImportTest, ObjFromMemoryOpensNoSideFileWarnsAndIsWhite) {
  // A library of that name in the working folder must not be picked up either.
  Write("quad.mtl", "newmtl textured\nKd 1 0 0\n");
  const fs::path previous = fs::current_path();
  fs::current_path(dir());
  std::vector<std::string> warnings;
  StatusOr<Mesh> mesh = ImportMeshFromMemory(Bytes(kQuadObj), "obj", &warnings);
  fs::current_path(previous);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_EQ(mesh->base_colour, (Rgba8{255, 255, 255, 255}));
  EXPECT_TRUE(mesh->vertex_colours.empty());
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(
      warnings[0],
      "material library 'quad.mtl' (mtllib) cannot be opened: an OBJ read from standard input or memory has "
      "no folder to find it in");
  EXPECT_EQ(warnings[1],
            "material 'textured' is defined in no material library that was read: white (the "
            "default colour) instead");
}

TEST_F(MeshImportTest, ObjMaterialNoLibraryDefinesIsWhiteBesideDefinedOnes) {
  Write("two.mtl", "newmtl red\nKd 1 0 0\n");
  std::vector<std::string> warnings;
  StatusOr<Mesh> mesh = ImportMeshFile(Write("two.obj", TwoTriangleObj("nowhere")), &warnings);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  ASSERT_EQ(mesh->vertex_colours.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    const Rgba8 expected = mesh->positions[i][0] < 5 ? Rgba8{255, 0, 0, 255} : Rgba8{255, 255, 255, 255};
    EXPECT_EQ(mesh->vertex_colours[i], expected) << "vertex " << i;
  }
  EXPECT_EQ(warnings,
            (std::vector<std::string>{"material 'nowhere' is defined in no material library that was "
                                      "read: white (the default colour) instead"}));
}

// A half-transparent texel keeps its colour: OIIO would premultiply it by alpha unless told not to.
TEST_F(MeshImportTest, TextureAlphaIsNotPremultiplied) {
  Write("quad.mtl", "newmtl textured\nKd 1 1 1\nmap_Kd tex.png\n");
  Write("tex.png", EncodePng(1, 1, {Rgba8{200, 100, 50, 128}}));
  StatusOr<Mesh> mesh = ImportMeshFile(Write("quad.obj", kQuadObj));
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  ASSERT_EQ(mesh->textures.size(), 1u);
  EXPECT_EQ(mesh->textures[0].pixels[0], (Rgba8{200, 100, 50, 128}));
}

TEST_F(MeshImportTest, ObjMissingTextureIsAnError) {
  Write("quad.mtl", "newmtl textured\nKd 1 1 1\nmap_Kd missing.png\n");
  StatusOr<Mesh> mesh = ImportMeshFile(Write("quad.obj", kQuadObj));
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), StatusCode::kIoError);
  EXPECT_NE(mesh.status().message().find("missing.png"), std::string::npos) << mesh.status().ToString();
}

TEST_F(MeshImportTest, ObjMaterialsBakeIntoVertexColours) {
  Write("two.mtl", "newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\n");
  StatusOr<Mesh> mesh = ImportMeshFile(Write("two.obj", TwoTriangleObj("green")));
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  ASSERT_EQ(mesh->positions.size(), 6u);
  ASSERT_EQ(mesh->triangles.size(), 2u);
  ASSERT_EQ(mesh->vertex_colours.size(), 6u);
  EXPECT_EQ(mesh->base_colour, (Rgba8{255, 255, 255, 255}));
  EXPECT_TRUE(mesh->textures.empty());
  for (size_t i = 0; i < 6; ++i) {
    const Rgba8 expected = mesh->positions[i][0] < 5 ? Rgba8{255, 0, 0, 255} : Rgba8{0, 255, 0, 255};
    EXPECT_EQ(mesh->vertex_colours[i], expected) << "vertex " << i;
  }
}

TEST_F(MeshImportTest, ObjSingleMaterialBecomesBaseColour) {
  Write("grey.mtl", "newmtl grey\nKd 0.5 0.25 1\nd 0.5\n");
  StatusOr<Mesh> mesh =
      ImportMeshFile(Write("grey.obj", "mtllib grey.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl grey\nf 1 2 3\n"));
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_TRUE(mesh->vertex_colours.empty());
  EXPECT_EQ(mesh->base_colour, (Rgba8{128, 64, 255, 128}));
  EXPECT_EQ(SurfaceColour(*mesh, 0, {1.0f / 3, 1.0f / 3, 1.0f / 3}), (Rgba8{128, 64, 255, 128}));
}

TEST_F(MeshImportTest, ObjWithoutMaterialIsWhite) {
  StatusOr<Mesh> mesh =
      ImportMeshFile(Write("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nf 1 2 3\nf 2 4 3\n"));
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_EQ(mesh->positions.size(), 4u);
  EXPECT_EQ(mesh->triangles.size(), 2u);
  EXPECT_TRUE(mesh->vertex_colours.empty());
  EXPECT_TRUE(mesh->textures.empty());
  EXPECT_EQ(mesh->base_colour, (Rgba8{255, 255, 255, 255}));
  EXPECT_TRUE(HasUniformColour(*mesh));
}

// ---- PLY ------------------------------------------------------------------------------------------------

TEST_F(MeshImportTest, AsciiPlyWithFacesAndVertexColours) {
  StatusOr<Mesh> mesh = ImportMeshFile(Write("coloured.ply", R"(ply
format ascii 1.0
element vertex 5
property float x
property float y
property float z
property uchar red
property uchar green
property uchar blue
element face 2
property list uchar int vertex_indices
end_header
0 0 0 255 0 0
1 0 0 0 255 0
1 1 0 0 0 255
0 1 0 255 255 0
0 0 1 10 20 30
4 0 1 2 3
3 0 1 4
)"));
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_EQ(mesh->positions.size(), 5u);
  EXPECT_EQ(mesh->triangles.size(), 3u);  // the quad is triangulated
  ASSERT_EQ(mesh->vertex_colours.size(), mesh->positions.size());
  EXPECT_EQ(mesh->base_colour, (Rgba8{255, 255, 255, 255}));
  const std::vector<std::pair<std::array<float, 3>, Rgba8>> expected = {{{0, 0, 0}, {255, 0, 0, 255}},
                                                                        {{1, 0, 0}, {0, 255, 0, 255}},
                                                                        {{1, 1, 0}, {0, 0, 255, 255}},
                                                                        {{0, 1, 0}, {255, 255, 0, 255}},
                                                                        {{0, 0, 1}, {10, 20, 30, 255}}};
  for (const auto& [position, colour] : expected) {
    bool found = false;
    for (size_t i = 0; i < mesh->positions.size(); ++i) {
      if (mesh->positions[i] == position) {
        found = true;
        EXPECT_EQ(mesh->vertex_colours[i], colour) << position[0] << " " << position[1] << " " << position[2];
      }
    }
    EXPECT_TRUE(found);
  }
}

// ---- glTF -----------------------------------------------------------------------------------------------

TEST_F(MeshImportTest, GltfEmbeddedBufferNodeTransformAndColours) {
  std::vector<uint8_t> buffer;
  Append<float>(buffer, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  Append<float>(buffer, {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1});
  const std::string json = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0, "translation": [10, 0, 0]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "material": 0}]}],
  "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0.5, 0.25, 1]}}],
  "buffers": [{"byteLength": 84, "uri": "data:application/octet-stream;base64,)" +
                           Base64(buffer) + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 48}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC4"}]})";
  for (const bool from_memory : {false, true}) {
    StatusOr<Mesh> mesh = from_memory ? ImportMeshFromMemory(Bytes(json), "gltf")
                                      : ImportMeshFile(Write("triangle.gltf", json));
    ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
    ASSERT_EQ(mesh->positions.size(), 3u);
    ASSERT_EQ(mesh->triangles.size(), 1u);
    const auto b = Bounds(*mesh);
    EXPECT_EQ(b[0][0], 10.0);  // the node's translation is applied
    EXPECT_EQ(b[1][0], 11.0);
    EXPECT_EQ(mesh->base_colour, (Rgba8{255, 128, 64, 255}));
    ASSERT_EQ(mesh->vertex_colours.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      const auto& p = mesh->positions[i];
      const Rgba8 expected = p[0] == 11  ? Rgba8{0, 255, 0, 255}
                             : p[1] == 1 ? Rgba8{0, 0, 255, 255}
                                         : Rgba8{255, 0, 0, 255};
      EXPECT_EQ(mesh->vertex_colours[i], expected);
    }
    // Vertex colour times base colour.
    std::array<float, 3> w = {0, 0, 0};  // all weight on the green vertex (11, 0, 0)
    for (int k = 0; k < 3; ++k) {
      if (mesh->positions[mesh->triangles[0][size_t(k)]][0] == 11) w[size_t(k)] = 1;
    }
    EXPECT_EQ(SurfaceColour(*mesh, 0, w), (Rgba8{0, 128, 0, 255}));
  }
}

TEST_F(MeshImportTest, GltfWithBase64PngTexture) {
  const std::vector<uint8_t> buffer = QuadBuffer();
  const std::string json = QuadGltf("data:application/octet-stream;base64," + Base64(buffer), buffer.size(),
                                    "data:image/png;base64," + Base64(RedOverBluePng()), 0);
  StatusOr<Mesh> mesh = ImportMeshFile(Write("quad.gltf", json));
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  ExpectRedOverBlueQuad(*mesh);
  StatusOr<Mesh> from_memory = ImportMeshFromMemory(Bytes(json), "gltf");
  ASSERT_TRUE(from_memory.ok()) << from_memory.status().ToString();
  ExpectRedOverBlueQuad(*from_memory);
}

TEST_F(MeshImportTest, GltfWithExternalBufferAndTexture) {
  Write("quad.bin", QuadBuffer());
  Write("tex.png", RedOverBluePng());
  StatusOr<Mesh> mesh = ImportMeshFile(Write("quad.gltf", QuadGltf("quad.bin", 92, "tex.png", 0)));
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  ExpectRedOverBlueQuad(*mesh);
}

TEST_F(MeshImportTest, GlbWithEmbeddedPng) {
  std::vector<uint8_t> bin = QuadBuffer();
  const std::vector<uint8_t> png = RedOverBluePng();
  bin.insert(bin.end(), png.begin(), png.end());
  const std::vector<uint8_t> glb = Glb(QuadGltf("", bin.size(), "", png.size()), bin);
  StatusOr<Mesh> mesh = ImportMeshFile(Write("quad.glb", glb));
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  ExpectRedOverBlueQuad(*mesh);
  StatusOr<Mesh> from_memory = ImportMeshFromMemory(glb, "glb");
  ASSERT_TRUE(from_memory.ok()) << from_memory.status().ToString();
  ExpectRedOverBlueQuad(*from_memory);
}

// ---- errors ---------------------------------------------------------------------------------------------

TEST_F(MeshImportTest, MissingFile) {
  const std::string path = Path("nope/absent.obj");
  StatusOr<Mesh> mesh = ImportMeshFile(path);
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.status().code(), StatusCode::kIoError);
  EXPECT_NE(mesh.status().message().find(path), std::string::npos) << mesh.status().ToString();
  EXPECT_EQ(ImportMeshFile(dir().string()).status().code(), StatusCode::kIoError);  // a folder
}

TEST_F(MeshImportTest, UnknownExtension) {
  StatusOr<Mesh> mesh = ImportMeshFile(Write("model.qqqz", "v 0 0 0\n"));
  EXPECT_EQ(mesh.status().code(), StatusCode::kUnsupported) << mesh.status().ToString();
  EXPECT_EQ(ImportMeshFromMemory(Bytes("v 0 0 0\n"), "qqqz").status().code(), StatusCode::kUnsupported);
}

TEST_F(MeshImportTest, GarbageIsAnErrorNotACrash) {
  std::mt19937 rng(1234);
  for (const char* extension : {"obj", "ply", "gltf", "glb", "stl", "off"}) {
    for (const size_t size : {size_t{1}, size_t{17}, size_t{4096}}) {
      std::vector<uint8_t> bytes(size);
      for (uint8_t& b : bytes) b = static_cast<uint8_t>(rng());
      StatusOr<Mesh> file = ImportMeshFile(Write(std::string("garbage.") + extension, bytes));
      EXPECT_FALSE(file.ok()) << extension << " " << size;
      EXPECT_FALSE(file.status().message().empty());
      EXPECT_FALSE(ImportMeshFromMemory(bytes, extension).ok()) << extension << " " << size;
    }
  }
  EXPECT_FALSE(ImportMeshFromMemory({}, "obj").ok());
  // Truncated valid files.
  std::vector<uint8_t> bin = QuadBuffer();
  const std::vector<uint8_t> glb = Glb(QuadGltf("", bin.size(), "data:image/png;base64,AAAA", 0), bin);
  for (size_t n = 0; n < glb.size(); n += 7) {
    EXPECT_FALSE(ImportMeshFromMemory(std::span<const uint8_t>(glb.data(), n), "glb").ok()) << n;
  }
}

TEST_F(MeshImportTest, PointsAndLinesOnlyHaveNoTriangles) {
  StatusOr<Mesh> mesh = ImportMeshFile(Write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1\np 2\nl 1 3\n"));
  ASSERT_FALSE(mesh.ok());
  if (mesh.status().code() == StatusCode::kInvalidArgument) {
    EXPECT_NE(mesh.status().message().find("no triangles"), std::string::npos) << mesh.status().ToString();
  }
  // Mixed: the triangle survives, the points and lines are dropped.
  StatusOr<Mesh> mixed =
      ImportMeshFile(Write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\np 4\nl 1 4\nf 1 2 3\n"));
  ASSERT_TRUE(mixed.ok()) << mixed.status().ToString();
  EXPECT_EQ(mixed->triangles.size(), 1u);
  EXPECT_LE(Bounds(*mixed)[1][0], 1.0);
}

TEST_F(MeshImportTest, NonFiniteVertex) {
  for (const char* value : {"nan", "inf", "1e999"}) {
    StatusOr<Mesh> mesh =
        ImportMeshFile(Write("bad.obj", std::string("v 0 0 0\nv ") + value + " 0 0\nv 0 1 0\nf 1 2 3\n"));
    ASSERT_FALSE(mesh.ok()) << value;
    EXPECT_EQ(mesh.status().code(), StatusCode::kCorrupt) << mesh.status().ToString();
  }
}

// ---- real models ----------------------------------------------------------------------------------------

TEST(MeshImportModelsTest, StanfordBunny) {
  const std::string path = std::string(OIC_SHARED_MODELS_DIR) + "/stanford-bunny.obj";
  if (!fs::exists(path)) GTEST_SKIP() << "shared model not found: " << path;
  StatusOr<Mesh> mesh = ImportMeshFile(path);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  // The file has 35,947 `v` lines, but 1,113 of them are used by no face; assimp keeps only the 34,834 that
  // the faces reference (all distinct, so joining identical vertices merges none).
  EXPECT_EQ(mesh->positions.size(), 34834u);
  EXPECT_EQ(mesh->triangles.size(), 69451u);
  EXPECT_TRUE(HasUniformColour(*mesh));
  EXPECT_EQ(mesh->base_colour, (Rgba8{255, 255, 255, 255}));
}

TEST(MeshImportModelsTest, Fandisk) {
  const std::string path = std::string(OIC_SHARED_MODELS_DIR) + "/fandisk.obj";
  if (!fs::exists(path)) GTEST_SKIP() << "shared model not found: " << path;
  StatusOr<Mesh> mesh = ImportMeshFile(path);
  ASSERT_TRUE(mesh.ok()) << mesh.status().ToString();
  EXPECT_EQ(mesh->positions.size(), 6475u);
  EXPECT_EQ(mesh->triangles.size(), 12946u);
}

}  // namespace
}  // namespace oic
