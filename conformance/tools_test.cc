// oicenc and oicdec end to end, as a user runs them: exit codes, one-line errors, no partial outputs,
// '-' for standard streams, and the voxel sets they recover.
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "codec/encoders/av1_encoder.h"
#include "codec/encoders/image_encoder.h"
#include "codec/encoders/octree_image_encoder.h"
#include "codec/ingest/camera_json.h"
#include "codec/ingest/dibr_ingest.h"
#include "codec/ingest/ingest.h"
#include "codec/ingest/oiio.h"
#include "codec/ingest/pcd_test_writer.h"
#include "codec/ingest/ply_reader.h"
#include "decoder/container.h"
#include "decoder/image_decoder.h"
#include "decoder/morton.h"
#include "decoder/octree_image_decoder.h"
#include "testing/test_folder.h"
#include "testing/test_shapes.h"
#include "tools/ply_writer.h"

#ifdef OIC_OICENC  // the tools are built (OIC_BUILD_TOOLS)
namespace oic {
namespace {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

class ToolsTest : public TestFolderTest {
 protected:
  RunResult Run(const std::string& command) const {
    const std::string out = Path("stdout.txt"), err = Path("stderr.txt");
    const int status = std::system((command + " > '" + out + "' 2> '" + err + "'").c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = ReadText(out);
    r.err = ReadText(err);
    return r;
  }

  // Nothing but the named files may remain in the folder (no temp files, no partial outputs).
  void ExpectOnlyFiles(std::set<std::string> names) const {
    names.insert("stdout.txt");
    names.insert("stderr.txt");
    std::set<std::string> present;
    for (const auto& entry : fs::directory_iterator(dir())) present.insert(entry.path().filename().string());
    EXPECT_EQ(present, names);
  }
  void ExpectOneLineError(const RunResult& r, const std::string& fragment) const {
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }

  const std::string enc_ = OIC_OICENC, dec_ = OIC_OICDEC;
};

std::vector<std::array<double, 3>> RandomPoints(size_t count, double lo, double hi, bool integers,
                                                uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<std::array<double, 3>> points(count);
  for (auto& p : points) {
    for (double& c : p) c = integers ? std::floor(u(rng)) : u(rng);
  }
  return points;
}

TEST_F(ToolsTest, HelpAndVersion) {
  for (const std::string& tool : {enc_, dec_}) {
    RunResult help = Run(tool + " --help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.out.find("Usage"), std::string::npos) << help.out;
    RunResult version = Run(tool + " --version");
    EXPECT_EQ(version.exit_code, 0);
    EXPECT_NE(version.out.find("0."), std::string::npos) << version.out;
  }
}

TEST_F(ToolsTest, IntegerGridRecoversTheVoxelSetExactly) {
  const uint32_t r = 300;  // not a power of two
  auto points = RandomPoints(5000, 0, r, true, 1);
  points.push_back({0, 0, 0});
  points.push_back({r - 1.0, r - 1.0, r - 1.0});
  points.push_back(points[7]);  // a duplicate
  Write("in.ply", WritePly(points, {}, PlyWriteOptions{}));
  for (const std::string profile : {"raw", "afx", "cm"}) {
    SCOPED_TRACE(profile);
    RunResult enc = Run(enc_ + " " + Path("in.ply") + " -o " + Path("x.oic") +
                        " --integer-grid -r 300 --profile " + profile);
    ASSERT_EQ(enc.exit_code, 0) << enc.err;
    RunResult info = Run(dec_ + " --info " + Path("x.oic"));
    ASSERT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("profile: " + profile + "\n"), std::string::npos) << info.out;
    RunResult dec = Run(dec_ + " " + Path("x.oic") + " -o " + Path("out.ply"));
    ASSERT_EQ(dec.exit_code, 0) << dec.err;
    auto decoded = ReadPlyPointCloud(ReadBytes(Path("out.ply")));
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    std::set<std::array<double, 3>> expected(points.begin(), points.end());
    std::set<std::array<double, 3>> got(decoded->positions.begin(), decoded->positions.end());
    EXPECT_EQ(got.size(), decoded->positions.size()) << "duplicate voxels in the output";
    EXPECT_EQ(got, expected);
  }
}

TEST_F(ToolsTest, FittingKeepsEveryPointWithinHalfAVoxel) {
  const auto points = RandomPoints(20000, -3.7, 12.9, false, 2);
  PlyWriteOptions exact;
  exact.coords = PlyCoordType::kDouble;
  Write("in.ply", WritePly(points, {}, exact));
  RunResult enc = Run(enc_ + " " + Path("in.ply") + " -o " + Path("x.oic") + " -r 64 -q");
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  EXPECT_TRUE(enc.err.empty()) << "-q must be quiet: " << enc.err;
  RunResult dec = Run(dec_ + " " + Path("x.oic") + " --double -o " + Path("out.ply"));
  ASSERT_EQ(dec.exit_code, 0) << dec.err;
  auto decoded = ReadPlyPointCloud(ReadBytes(Path("out.ply")));
  ASSERT_TRUE(decoded.ok());
  const Bvo bvo = DecodeOctreeImage(ReadBytes(Path("x.oic"))).value().bvo;
  const double s = bvo.mapping().scale;
  // The longest side spans R voxels.
  double longest = 0;
  for (int a = 0; a < 3; ++a) {
    double lo = 1e9, hi = -1e9;
    for (const auto& p : points) {
      lo = std::min(lo, p[a]);
      hi = std::max(hi, p[a]);
    }
    longest = std::max(longest, hi - lo);
  }
  EXPECT_NEAR(s * 64, longest, 1e-9 * longest);
  std::map<std::array<int64_t, 3>, std::array<double, 3>> centres;
  for (const auto& c : decoded->positions) {
    std::array<int64_t, 3> key;
    for (int a = 0; a < 3; ++a)
      key[a] = static_cast<int64_t>(std::floor((c[a] - bvo.mapping().origin[a]) / s));
    centres[key] = c;
  }
  EXPECT_EQ(centres.size(), decoded->positions.size());
  std::set<std::array<int64_t, 3>> used;
  for (const auto& p : points) {
    // The decoded centre nearest p on every axis must be within half a voxel.
    std::array<int64_t, 3> key;
    for (int a = 0; a < 3; ++a) {
      key[a] =
          std::clamp<int64_t>(static_cast<int64_t>(std::floor((p[a] - bvo.mapping().origin[a]) / s)), 0, 63);
    }
    auto it = centres.find(key);
    ASSERT_NE(it, centres.end());
    for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(it->second[a] - p[a]), 0.5 * s * (1 + 1e-9));
    used.insert(key);
  }
  EXPECT_EQ(used.size(), centres.size()) << "decoded voxels that no input point explains";
}

TEST_F(ToolsTest, StandardInputAndOutput) {
  const auto points = RandomPoints(3000, 0, 100, true, 3);
  Write("in.ply", WritePly(points, {}, PlyWriteOptions{}));
  RunResult piped = Run("cat " + Path("in.ply") + " | " + enc_ + " - -o - --integer-grid -r 100 -q | " +
                        dec_ + " - -o - -q");
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_TRUE(piped.err.empty()) << piped.err;
  auto decoded = ReadPlyPointCloud(std::vector<uint8_t>(piped.out.begin(), piped.out.end()));
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  std::set<std::array<double, 3>> expected(points.begin(), points.end());
  std::set<std::array<double, 3>> got(decoded->positions.begin(), decoded->positions.end());
  EXPECT_EQ(got, expected);
}

TEST_F(ToolsTest, InfoReportsHeaderChunksAndLevels) {
  RunResult enc = Run(enc_ + " --example box -r 32 -o " + Path("box.oic"));
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  const Bvo bvo = DecodeOctreeImage(ReadBytes(Path("box.oic"))).value().bvo;
  RunResult info = Run(dec_ + " --info " + Path("box.oic"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("octreeResolution: 32 (depth 5)"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("profile: afx"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("OHDR"), std::string::npos);
  EXPECT_NE(info.out.find("BVO "), std::string::npos);
  EXPECT_NE(info.out.find("OEND"), std::string::npos);
  EXPECT_NE(info.out.find("voxels: " + std::to_string(bvo.voxel_count())), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("   4: " + std::to_string(bvo.LevelNodeCount(4))), std::string::npos) << info.out;
  // The BVO stream's own rate: 8 * (payload - 16 fixed bytes) / voxels, printed with 4 decimals.
  const Container container = ParseContainer(ReadBytes(Path("box.oic")), {}).value();
  const uint64_t data_bytes = container.Find(kChunkBvo)->payload.size() - 16;
  char expected[128];
  std::snprintf(expected, sizeof expected, "(node data %llu bytes, %.4f bits per occupied voxel)",
                static_cast<unsigned long long>(data_bytes),
                8.0 * static_cast<double>(data_bytes) / static_cast<double>(bvo.voxel_count()));
  EXPECT_NE(info.out.find(expected), std::string::npos) << expected << "\n" << info.out;
}

TEST_F(ToolsTest, ToolMatchesTheLibraryOnAMesh) {
  // An OBJ box, voxelized by the tool and by the library with the same options.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf "
      "4 5 8\n";
  Write("box.obj", obj);
  RunResult enc = Run(enc_ + " " + Path("box.obj") + " -r 40 -o " + Path("box.oic"));
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  const Bvo bvo = DecodeOctreeImage(ReadBytes(Path("box.oic"))).value().bvo;
  IngestOptions options;
  options.resolution = 40;
  auto direct = LoadSceneFile(Path("box.obj"), options);
  ASSERT_TRUE(direct.ok()) << direct.status().ToString();
  EXPECT_EQ(bvo.ToMortonCodes(), direct->voxels.codes);
  EXPECT_GT(bvo.voxel_count(), 6u * 38 * 38);  // a closed surface: at least the six faces' interiors
}

TEST_F(ToolsTest, FormatFromContentOrFlagWhenTheNameDoesNotTell) {
  const std::string obj = "v 0 0 0\nv 4 0 0\nv 0 4 1\nf 1 2 3\n";
  Write("tri.dat", obj);
  Write("tri.obj", obj);
  ASSERT_EQ(Run(enc_ + " " + Path("tri.obj") + " -r 16 -q -o " + Path("a.oic")).exit_code, 0);
  RunResult sniffed = Run(enc_ + " " + Path("tri.dat") + " -r 16 -q -o " + Path("b.oic"));
  ASSERT_EQ(sniffed.exit_code, 0) << sniffed.err;
  RunResult flagged = Run(enc_ + " --input-format obj " + Path("tri.dat") + " -r 16 -q -o " + Path("c.oic"));
  ASSERT_EQ(flagged.exit_code, 0) << flagged.err;
  EXPECT_EQ(ReadBytes(Path("b.oic")), ReadBytes(Path("a.oic")));
  EXPECT_EQ(ReadBytes(Path("c.oic")), ReadBytes(Path("a.oic")));
  // The flag wins over the content: this OBJ text is no PLY.
  ExpectOneLineError(Run(enc_ + " --input-format ply " + Path("tri.dat") + " -r 16 -o " + Path("d.oic")),
                     "PLY");
}

TEST_F(ToolsTest, ErrorsAreOneLineAndLeaveNoOutput) {
  ExpectOneLineError(Run(enc_ + " " + Path("missing.ply") + " -o " + Path("x.oic")), "missing.ply");
  ExpectOnlyFiles({});

  const std::string garbage = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n2\n";
  Write("bad.ply", garbage);
  ExpectOneLineError(Run(enc_ + " " + Path("bad.ply") + " -o " + Path("x.oic")), "bad.ply");
  ExpectOnlyFiles({"bad.ply"});

  ExpectOneLineError(Run(enc_ + " --example torus -r 0 -o " + Path("x.oic")), "resolution");
  ExpectOneLineError(Run(enc_ + " --example torus -r 70000 -o " + Path("x.oic")), "resolution");
  ExpectOneLineError(Run(enc_ + " --example torus"), "output");
  ExpectOneLineError(Run(enc_ + " -o " + Path("x.oic")), "INPUT");
  ExpectOnlyFiles({"bad.ply"});

  const auto points = RandomPoints(100, 0, 200, true, 4);
  Write("big.ply", WritePly(points, {}, PlyWriteOptions{}));
  ExpectOneLineError(Run(enc_ + " " + Path("big.ply") + " --integer-grid -r 100 -o " + Path("x.oic")),
                     "outside the voxel grid");
  ExpectOnlyFiles({"bad.ply", "big.ply"});

  // The decoder: garbage, a truncated stream, a missing file; an existing output is left untouched.
  Write("junk.oic", std::vector<uint8_t>(100, 0x42));
  ExpectOneLineError(Run(dec_ + " " + Path("junk.oic") + " -o " + Path("out.ply")), "bad magic");
  ASSERT_EQ(Run(enc_ + " --example sphere -r 16 -q -o " + Path("s.oic")).exit_code, 0);
  std::vector<uint8_t> stream = ReadBytes(Path("s.oic"));
  stream.resize(stream.size() - 5);
  Write("cut.oic", stream);
  Write("out.ply", {'k', 'e', 'e', 'p'});
  ExpectOneLineError(Run(dec_ + " " + Path("cut.oic") + " -o " + Path("out.ply")), "truncated");
  EXPECT_EQ(ReadText(Path("out.ply")), "keep");
  ExpectOneLineError(Run(dec_ + " " + Path("nothere.oic") + " --info"), "nothere.oic");
  ExpectOneLineError(Run(dec_ + " " + Path("s.oic")), "--info");
  ExpectOneLineError(Run(dec_ + " " + Path("s.oic") + " -o - --render -"), "both write standard output");
  ExpectOnlyFiles({"bad.ply", "big.ply", "junk.oic", "s.oic", "cut.oic", "out.ply"});
}

// Issue 14 item 4: an OBJ whose material library cannot be found is encoded (white), with a warning. And a
// texture in a format only OpenImageIO reads needs its module, found beside oicenc or named by
// OIC_OIIO_MODULE; PNG never does.
TEST_F(ToolsTest, MissingMaterialLibraryWarnsAndTexturesFindTheModule) {
  const std::string obj =
      "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
      "usemtl textured\nf 1/1 2/2 3/3 4/4\n";
  Write("quad.obj", obj);
  const std::string undefined =
      "oicenc: warning: material 'textured' is defined in no material library that was read: white (the "
      "default "
      "colour) instead\n";
  const RunResult piped = Run(enc_ + " - -r 16 --no-images -o " + Path("a.oic") + " < " + Path("quad.obj"));
  EXPECT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_TRUE(
      piped.err.starts_with("oicenc: warning: material library 'quad.mtl' (mtllib) cannot be opened: an OBJ "
                            "read from standard input or memory has no folder to find it in\n" +
                            undefined))
      << piped.err;
  const RunResult file = Run(enc_ + " " + Path("quad.obj") + " -r 16 --no-images -o " + Path("b.oic"));
  EXPECT_EQ(file.exit_code, 0) << file.err;
  EXPECT_TRUE(file.err.starts_with("oicenc: warning: material library '" + Path("quad.mtl") +
                                   "' (mtllib) cannot be found\n" + undefined))
      << file.err;
  const RunResult quiet = Run(enc_ + " " + Path("quad.obj") + " -r 16 --no-images -q -o " + Path("c.oic"));
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.err, "");

  // A 2x1 uncompressed TGA (image type 2, 24-bit, top-left origin), then the same texels as PNG.
  const std::vector<uint8_t> tga = {0, 0, 2, 0, 0,  0,    0, 0, 0,   0,   0, 0,
                                    2, 0, 1, 0, 24, 0x20, 0, 0, 255, 255, 0, 0};
  Write("tex.tga", tga);
  const std::string mtl = "newmtl textured\nKd 1 1 1\nmap_Kd tex.tga\n";
  Write("quad.mtl", mtl);
  // Built with += : GCC 12 warns falsely (-Wrestrict) on a chain of + that starts with a literal.
  std::string encode = " ";
  encode += Path("quad.obj");
  encode += " -r 16 --image-size 8 -q -o ";
  encode += Path("t.oic");
  const RunResult beside = Run("env -u OIC_OIIO_MODULE " + enc_ + encode);
  EXPECT_EQ(beside.exit_code, 0) << beside.err;
  EXPECT_EQ(beside.err, "");
  const std::string nowhere = std::string("env OIC_OIIO_MODULE=") + Path("nowhere/oic_oiio.so") + " ";
  const RunResult missing = Run(nowhere + enc_ + encode);
  ExpectOneLineError(missing, "texture " + Path("tex.tga") +
                                  ": reading 'tex.tga' needs OpenImageIO: cannot load "
                                  "oic_oiio.so (" +
                                  Path("nowhere/oic_oiio.so") + ": cannot open shared object file");
  const std::vector<uint8_t> red_blue = {255, 0, 0, 0, 0, 255};
  Write("tex.png", EncodePng(2, 1, 3, red_blue).value());
  const std::string png_mtl = "newmtl textured\nKd 1 1 1\nmap_Kd tex.png\n";
  Write("quad.mtl", png_mtl);
  const RunResult png = Run(nowhere + enc_ + encode);
  EXPECT_EQ(png.exit_code, 0) << png.err;
}

TEST_F(ToolsTest, RendersAPng) {
  ASSERT_EQ(Run(enc_ + " --example torus -r 64 -q -o " + Path("t.oic")).exit_code, 0);
  RunResult r = Run(dec_ + " " + Path("t.oic") + " --render " + Path("t.png") + " --size 96");  // N: N x N
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<uint8_t> png = ReadBytes(Path("t.png"));
  const std::vector<uint8_t> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  ASSERT_GT(png.size(), 33u);
  EXPECT_TRUE(std::equal(signature.begin(), signature.end(), png.begin()));
  EXPECT_EQ(png[16 + 3], 96);  // IHDR width, big endian
  EXPECT_EQ(png[20 + 3], 96);
  EXPECT_NE(r.err.find("pixels covered"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("96x96 diffuse"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("preprocessing"), std::string::npos) << r.err;
  ExpectOnlyFiles({"t.oic", "t.png"});
}

// A rendered PNG, decoded to RGBA.
RgbaImage DecodeRgbaPng(const std::vector<uint8_t>& bytes) {
  const DecodedImage d = DefaultImageDecoder().Decode(ImageCodec::kPng, bytes, uint64_t{1} << 26).value();
  EXPECT_EQ(d.channels, 4);
  RgbaImage image(d.width, d.height);
  if (d.channels == 4) image.rgba = d.pixels;
  return image;
}

// The pixels within `radius` of the image centre.
std::vector<const uint8_t*> CentrePixels(const RgbaImage& image, uint32_t radius) {
  std::vector<const uint8_t*> pixels;
  for (uint32_t y = image.height / 2 - radius; y <= image.height / 2 + radius; ++y) {
    for (uint32_t x = image.width / 2 - radius; x <= image.width / 2 + radius; ++x)
      pixels.push_back(image.at(x, y));
  }
  return pixels;
}

TEST_F(ToolsTest, RendersEveryMode) {
  // A sphere seen from 12 cameras with highlights, so that view-dependent colour has something to show.
  RunResult enc = Run(enc_ + " --example sphere -r 64 --image-size 64 --cameras sphere:12 --specular -q -o " +
                      Path("s.oic"));
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  std::map<std::string, RgbaImage> frames;
  for (const std::string mode : {"diffuse", "view", "lit", "view,lit", "transparent"}) {
    SCOPED_TRACE(mode);
    const std::string out = Path(mode + ".png");
    RunResult r = Run(dec_ + " " + Path("s.oic") + " --render " + out + " --mode " + mode +
                      " --size 120x90 " + "--background 10,20,30 --threads 2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::string name = mode;
    std::replace(name.begin(), name.end(), ',', '+');
    EXPECT_NE(r.err.find("120x90 " + name + " from 12 reference views"), std::string::npos) << r.err;
    const RgbaImage image = DecodeRgbaPng(ReadBytes(out));
    ASSERT_EQ(image.width, 120u);
    ASSERT_EQ(image.height, 90u);
    // The object fills the middle; the corners show the (opaque) background.
    for (const uint8_t* px : CentrePixels(image, 10)) {
      EXPECT_EQ(px[3], 255);
      EXPECT_FALSE(px[0] == 10 && px[1] == 20 && px[2] == 30);
      EXPECT_GT(px[0] + px[1] + px[2], 60);
    }
    const uint8_t* corner = image.at(0, 0);
    EXPECT_EQ((std::array<uint8_t, 4>{corner[0], corner[1], corner[2], corner[3]}),
              (std::array<uint8_t, 4>{10, 20, 30, 255}));
    frames[mode] = image;
  }
  // The highlights the reference views caught change the colour; lighting changes it again.
  auto differing = [](const RgbaImage& a, const RgbaImage& b) {
    size_t n = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) n += std::abs(a.rgba[i] - b.rgba[i]) > 8;
    return n;
  };
  EXPECT_GT(differing(frames["view"], frames["diffuse"]), 100u);
  EXPECT_GT(differing(frames["lit"], frames["diffuse"]), 100u);
  EXPECT_GT(differing(frames["view,lit"], frames["lit"]), 100u);
}

TEST_F(ToolsTest, RendersAGeometryOnlyStream) {
  // Without reference images the default is lit; lights and material are taken.
  ASSERT_EQ(Run(enc_ + " --example sphere -r 64 --no-images -q -o " + Path("g.oic")).exit_code, 0);
  RunResult lit = Run(dec_ + " " + Path("g.oic") + " --render " + Path("g.png") + " --size 64 --light " +
                      "dir:0,0,1,1,0.5,0.25 --light point:3,3,3 --material 0.1,0.8,0.5,16 --view orbit:0,0");
  ASSERT_EQ(lit.exit_code, 0) << lit.err;
  EXPECT_NE(lit.err.find("64x64 lit from 0 reference views"), std::string::npos) << lit.err;
  const RgbaImage lit_image =
      DecodeRgbaPng(ReadBytes(Path("g.png")));  // kept alive: CentrePixels points into it
  for (const uint8_t* px : CentrePixels(lit_image, 4)) EXPECT_EQ(px[3], 255);
}

TEST_F(ToolsTest, OpacityMakesASemiTransparentObject) {
  RunResult enc =
      Run(enc_ + " --example sphere -r 64 --image-size 64 --image-format png --opacity 0.5 -q -o " +
          Path("half.oic"));
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  const OctreeImage image = DecodeOctreeImage(ReadBytes(Path("half.oic"))).value();
  ASSERT_FALSE(image.images.empty());
  for (const ReferenceImage& view : image.images) {
    ASSERT_TRUE(view.has_alpha);
    const RgbaImage& pixels = view.pixels;
    EXPECT_EQ(pixels.at(pixels.width / 2, pixels.height / 2)[3], 128);  // round(255 * 0.5)
    uint8_t most = 0;
    for (size_t i = 3; i < pixels.rgba.size(); i += 4) most = std::max(most, pixels.rgba[i]);
    EXPECT_EQ(most, 128);
  }
  // Composited front and back: more than one layer's alpha, less than opaque.
  RunResult r =
      Run(dec_ + " " + Path("half.oic") + " --render " + Path("half.png") + " --mode transparent --size 80");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const RgbaImage half_image = DecodeRgbaPng(ReadBytes(Path("half.png")));
  for (const uint8_t* px : CentrePixels(half_image, 5)) {
    EXPECT_GT(px[3], 128);
    EXPECT_LT(px[3], 255);
  }
  // An opaque stream in transparent mode stays opaque.
  ASSERT_EQ(Run(enc_ + " --example sphere -r 64 --image-size 64 -q -o " + Path("full.oic")).exit_code, 0);
  ASSERT_EQ(Run(dec_ + " " + Path("full.oic") + " --render " + Path("full.png") +
                " --mode transparent --size 80 -q")
                .exit_code,
            0);
  const RgbaImage full_image = DecodeRgbaPng(ReadBytes(Path("full.png")));
  for (const uint8_t* px : CentrePixels(full_image, 5)) EXPECT_EQ(px[3], 255);

  for (const std::string bad : {"0", "1.5", "-0.2", "nan"}) {
    ExpectOneLineError(Run(enc_ + " --example sphere -r 16 --opacity " + bad + " -o " + Path("x.oic")),
                       "opacity");
  }
  ExpectOneLineError(Run(enc_ + " --example sphere -r 16 --opacity 0.5 --no-images -o " + Path("x.oic")),
                     "--no-images");
  EXPECT_FALSE(fs::exists(Path("x.oic")));
}

TEST_F(ToolsTest, TurntableWritesNumberedFrames) {
  ASSERT_EQ(Run(enc_ + " --example torus -r 32 --image-size 32 -q -o " + Path("t.oic")).exit_code, 0);
  RunResult r =
      Run(dec_ + " " + Path("t.oic") + " --render " + Path("spin.png") + " --turntable 3 --size 40x30");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("3 frames 40x30"), std::string::npos) << r.err;
  ASSERT_EQ(Run(dec_ + " " + Path("t.oic") + " --render " + Path("f%02d.exr") + " --turntable 2 --size 20 -q")
                .exit_code,
            0);
  ExpectOnlyFiles({"t.oic", "spin_0000.png", "spin_0001.png", "spin_0002.png", "f00.exr", "f01.exr"});
  // The frames turn: each differs from the next.
  const std::vector<uint8_t> a = ReadBytes(Path("spin_0000.png")), b = ReadBytes(Path("spin_0001.png"));
  EXPECT_NE(a, b);
  // A single orbit frame at the turntable's first azimuth is its frame 0.
  ASSERT_EQ(Run(dec_ + " " + Path("t.oic") + " --render " + Path("one.png") + " --size 40x30 -q").exit_code,
            0);
  EXPECT_EQ(ReadBytes(Path("one.png")), a);
}

TEST_F(ToolsTest, ExrMatchesThePng) {
  ASSERT_EQ(
      Run(enc_ + " --example sphere -r 32 --image-size 48 --opacity 0.6 -q -o " + Path("s.oic")).exit_code,
      0);
  for (const std::string mode : {"diffuse", "transparent,lit"}) {
    SCOPED_TRACE(mode);
    const std::string common = " --mode " + mode + " --size 50x40 --view orbit:10,30,3 -q";
    ASSERT_EQ(Run(dec_ + " " + Path("s.oic") + " --render " + Path("f.png") + common).exit_code, 0);
    for (bool depth : {false, true}) {
      RunResult r =
          Run(dec_ + " " + Path("s.oic") + " --render " + Path("f.EXR") + common + (depth ? " --depth" : ""));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      auto in = OIIO::ImageInput::open(Path("f.EXR"));
      ASSERT_TRUE(in) << OIIO::geterror();
      const OIIO::ImageSpec spec = in->spec();
      ASSERT_EQ(spec.width, 50);
      ASSERT_EQ(spec.height, 40);
      ASSERT_EQ(spec.nchannels, depth ? 5 : 4);
      EXPECT_EQ(spec.format, OIIO::TypeFloat);
      EXPECT_EQ(spec.channelnames[3], "A");
      if (depth) {
        EXPECT_EQ(spec.channelnames[4], "Z");
      }
      std::vector<float> exr(size_t{50} * 40 * static_cast<size_t>(spec.nchannels));
      ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeFloat, exr.data()));
      in->close();
      const RgbaImage png = DecodeRgbaPng(ReadBytes(Path("f.png")));
      size_t covered = 0;
      for (size_t p = 0; p < png.pixel_count(); ++p) {
        const float* e = &exr[p * static_cast<size_t>(spec.nchannels)];
        const uint8_t* q = &png.rgba[4 * p];
        // EXR colour is premultiplied; the PNG's is straight.
        EXPECT_NEAR(e[3], q[3] / 255.0, 0.5 / 255 + 1e-6);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(e[k], q[k] / 255.0 * e[3], 1.0 / 255) << p;
        if (depth) {
          // Depth where something was drawn, +inf where nothing was (an opaque frame draws with alpha 1).
          if (q[3] > 0) {
            EXPECT_GT(e[4], 0) << p;
            EXPECT_TRUE(std::isfinite(e[4])) << p;
          }
          if (mode == "diffuse") {
            EXPECT_EQ(std::isfinite(e[4]), e[3] > 0) << p;
          }
        }
        covered += q[3] > 0;
      }
      EXPECT_GT(covered, 200u);
    }
  }
  ExpectOnlyFiles({"s.oic", "f.png", "f.EXR"});
}

TEST_F(ToolsTest, RenderViews) {
  ASSERT_EQ(Run(enc_ + " --example torus -r 32 --image-size 32 --cameras sphere:4 -q -o " + Path("t.oic"))
                .exit_code,
            0);
  ASSERT_EQ(Run(dec_ + " " + Path("t.oic") + " --cameras-json " + Path("c.json") + " -q").exit_code, 0);
  // A reference camera, resized: the frame matches what that camera saw.
  RunResult r = Run(dec_ + " " + Path("t.oic") + " --render " + Path("c2.png") + " --view " + Path("c.json") +
                    "#2 --size 32x32");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const OctreeImage image = DecodeOctreeImage(ReadBytes(Path("t.oic"))).value();
  const RgbaImage frame = DecodeRgbaPng(ReadBytes(Path("c2.png"))), &view = image.images[2].pixels;
  ASSERT_EQ(frame.width, view.width);
  size_t agree = 0, seen = 0;
  for (size_t p = 0; p < frame.pixel_count(); ++p) {
    seen += view.rgba[4 * p + 3] > 0;
    agree += view.rgba[4 * p + 3] > 0 && frame.rgba[4 * p + 3] > 0;
  }
  EXPECT_GT(agree, 0.9 * static_cast<double>(seen));
  // A camera placed by hand, perspective and orthographic.
  for (const std::string projection : {"perspective", "orthographic"}) {
    r = Run(dec_ + " " + Path("t.oic") + " --render " + Path("p.png") +
            " --view camera:0,0,4,0,0,1,0 --fov 40" + " --size 48 --projection " + projection);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(DecodeRgbaPng(ReadBytes(Path("p.png"))).width, 48u);
  }
  // Orthographic orbit, on stdout.
  r = Run(dec_ + " " + Path("t.oic") +
          " --render - --projection orthographic --view orbit:90,10 --size 24 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(DecodeRgbaPng(std::vector<uint8_t>(r.out.begin(), r.out.end())).width, 24u);
}

TEST_F(ToolsTest, RenderErrorsAreOneLineAndWriteNothing) {
  ASSERT_EQ(Run(enc_ + " --example sphere -r 16 --image-size 16 -q -o " + Path("s.oic")).exit_code, 0);
  ASSERT_EQ(Run(dec_ + " " + Path("s.oic") + " --cameras-json " + Path("c.json") + " -q").exit_code, 0);
  const std::string base =
      dec_ + " " + Path("s.oic") + " -o " + Path("v.ply") + " --render " + Path("out.png");
  const std::pair<std::string, std::string> cases[] = {
      {base + " --mode shiny", "unknown mode 'shiny'"},
      {base + " --mode diffuse,view", "alternatives"},
      {base + " --size 0x10", "--size"},
      {base + " --size 10x", "--size"},
      {base + " --view orbit:1", "--view"},
      {base + " --view orbit:0,0,0.5", "above 1"},
      {base + " --size 16384", "unusable camera"},  // over 2^26 pixels
      {base + " --view orbit:0,0,1e39", "unusable camera"},
      {base + " --view sideways", "--view"},
      {base + " --view " + Path("c.json") + "#6", "has 6 cameras"},
      {base + " --view " + Path("none.json"), "none.json"},
      {base + " --view camera:0,0,4,0,1,0,3.14159", "behind the camera"},
      {base + " --turntable 3 --view camera:0,0,4,0,0,1,0", "orbit view"},
      {base + " --turntable 3 --view " + Path("c.json"), "orbit view"},
      {base + " --turntable 0", "--turntable"},
      {dec_ + " " + Path("s.oic") + " --render " + Path("f%s.png") + " --turntable 2", "%d"},
      {base + " --light dir:0,0,0", "non-zero direction"},
      {base + " --light lamp", "--light"},
      {base + " --material 1,2", "--material"},
      {base + " --kernel 2,0,1", "--kernel"},
      {base + " --background '#12345'", "--background"},
      {base + " --fov 180", "--fov"},
      {base + " --depth", ".exr"},
      {base + " --projection fisheye", "--projection"},
      {base + " --view " + Path("c.json") + " --fov 30", "do not apply"},
      {dec_ + " " + Path("s.oic") + " --mode lit -o " + Path("v.ply"), "--render"},
      {dec_ + " " + Path("s.oic") + " --render - --turntable 2", "--render -"},
  };
  for (const auto& [command, fragment] : cases) {
    SCOPED_TRACE(command);
    ExpectOneLineError(Run(command), fragment);
  }
  ExpectOnlyFiles({"s.oic", "c.json"});
}
TEST_F(ToolsTest, LevelOfDetailOutput) {
  ASSERT_EQ(Run(enc_ + " --example sphere -r 64 -q -o " + Path("s.oic")).exit_code, 0);
  const Bvo bvo = DecodeOctreeImage(ReadBytes(Path("s.oic"))).value().bvo;
  ASSERT_EQ(Run(dec_ + " " + Path("s.oic") + " --level 3 -q --ascii -o " + Path("lod.ply")).exit_code, 0);
  auto lod = ReadPlyPointCloud(ReadBytes(Path("lod.ply")));
  ASSERT_TRUE(lod.ok());
  EXPECT_EQ(lod->positions.size(), bvo.LevelNodeCount(3));
  // The coarse voxels' centres, in model coordinates: scale * 2^(L - 3) from the same origin.
  const Bvo cut = bvo.CutToLevel(3);
  std::set<std::array<double, 3>> expected;
  for (const Voxel& v : cut.ToVoxels()) {
    const auto c = cut.mapping().VoxelCentre(v);
    expected.insert({static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])});
  }
  std::set<std::array<double, 3>> got;
  for (const auto& p : lod->positions)
    got.insert({static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])});
  EXPECT_EQ(got, expected);
  ExpectOneLineError(Run(dec_ + " " + Path("s.oic") + " --level 9 -o " + Path("lod2.ply")), "deeper");
  // Nothing is written when any output fails: here the level, after --images and --cameras-json were asked
  // for.
  ExpectOneLineError(Run(dec_ + " " + Path("s.oic") + " --images " + Path("views") + " --cameras-json " +
                         Path("c.json") + " --level 9 -o " + Path("lod3.ply")),
                     "deeper");
  EXPECT_FALSE(fs::exists(Path("views")));
  EXPECT_FALSE(fs::exists(Path("c.json")));
}

TEST_F(ToolsTest, ReferenceImagesCamerasAndTbvoEndToEnd) {
  // Default: the 6 box faces, JPEG colour with alpha planes.
  RunResult enc = Run(enc_ + " --example torus -r 64 --image-size 48 --specular -o " + Path("box.oic"));
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  EXPECT_NE(enc.err.find("6 JPEG images"), std::string::npos) << enc.err;
  OctreeImage box = DecodeOctreeImage(ReadBytes(Path("box.oic"))).value();
  ASSERT_EQ(box.cameras.size(), 6u);
  EXPECT_TRUE(box.cameras[0].orthographic);
  EXPECT_EQ(box.cameras[0].width, 48u);
  EXPECT_TRUE(box.voxel_image_index.empty());

  // sphere:5, PNG, TBVO; then every output of the decoder.
  enc = Run(enc_ + " --example torus -r 64 --image-size 40 --cameras sphere:5 --image-format png --tbvo -o " +
            Path("s.oic"));
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  const OctreeImage image = DecodeOctreeImage(ReadBytes(Path("s.oic"))).value();
  ASSERT_EQ(image.cameras.size(), 5u);
  EXPECT_FALSE(image.cameras[0].orthographic);
  ASSERT_EQ(image.voxel_image_index.size(), image.bvo.voxel_count());
  RunResult dec = Run(dec_ + " " + Path("s.oic") + " --images " + Path("imgs") + " --cameras-json " +
                      Path("cams.json") + " -o " + Path("v.ply") + " --index-property --ascii");
  ASSERT_EQ(dec.exit_code, 0) << dec.err;
  for (int i = 0; i < 5; ++i)
    EXPECT_TRUE(fs::exists(Path("imgs/image_00" + std::to_string(i) + ".png"))) << i;
  EXPECT_FALSE(fs::exists(Path("imgs/image_005.png")));
  const std::string json = ReadText(Path("cams.json"));
  EXPECT_EQ(ParseCamerasJson(json, "cams.json").value(), image.cameras);
  // The PLY: coloured voxels with the TBVO's index, in Morton order.
  const std::string ply = ReadText(Path("v.ply"));
  EXPECT_NE(ply.find("property int image_index"), std::string::npos);
  auto cloud = ReadPlyPointCloud(ReadBytes(Path("v.ply")));
  ASSERT_TRUE(cloud.ok()) << cloud.status().ToString();
  ASSERT_EQ(cloud->positions.size(), image.bvo.voxel_count());
  ASSERT_EQ(cloud->colours.size(), image.bvo.voxel_count());
  {
    std::istringstream lines(ply.substr(ply.find("end_header\n") + 11));
    std::string line;
    size_t i = 0, mismatches = 0;
    while (std::getline(lines, line) && i < image.voxel_image_index.size()) {
      const int index = std::stoi(line.substr(line.rfind(' ') + 1));
      mismatches += index != image.voxel_image_index[i++];
    }
    EXPECT_EQ(i, image.voxel_image_index.size());
    EXPECT_EQ(mismatches, 0u);
  }
  // The torus's vertex colours run red with x: the decoded voxel colours must follow.
  double sum_xr = 0, sum_x = 0, sum_r = 0, sum_xx = 0, sum_rr = 0;
  const double n = static_cast<double>(cloud->positions.size());
  for (size_t i = 0; i < cloud->positions.size(); ++i) {
    const double x = cloud->positions[i][0], r = cloud->colours[i][0];
    sum_xr += x * r, sum_x += x, sum_r += r, sum_xx += x * x, sum_rr += r * r;
  }
  const double correlation =
      (n * sum_xr - sum_x * sum_r) / std::sqrt((n * sum_xx - sum_x * sum_x) * (n * sum_rr - sum_r * sum_r));
  EXPECT_GT(correlation, 0.9);

  // The cameras back in through --cameras FILE.json give the same cameras.
  enc = Run(enc_ + " --example torus -r 64 --cameras " + Path("cams.json") + " -q -o " + Path("again.oic"));
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  EXPECT_EQ(DecodeOctreeImage(ReadBytes(Path("again.oic"))).value().cameras, image.cameras);

  // Geometry only.
  ASSERT_EQ(Run(enc_ + " --example torus -r 64 --no-images -q -o " + Path("g.oic")).exit_code, 0);
  EXPECT_TRUE(DecodeOctreeImage(ReadBytes(Path("g.oic"))).value().cameras.empty());
}

TEST_F(ToolsTest, EncodesADibrRig) {
  // A rig written from the reference views of a stream, encoded again from its depth and colour images.
  ASSERT_EQ(Run(enc_ + " --example sphere -r 64 --image-size 128 --image-format png -q -o " + Path("s.oic"))
                .exit_code,
            0);
  const OctreeImage source = DecodeOctreeImage(ReadBytes(Path("s.oic"))).value();
  // Depth from an analytic unit sphere at the origin (the procedural sphere), per pixel of every camera.
  DibrRig rig;
  for (size_t c = 0; c < source.cameras.size(); ++c) {
    const Camera& camera = source.cameras[c];
    const CameraModel model(camera);
    std::vector<float> depth(size_t{camera.width} * camera.height, std::numeric_limits<float>::infinity());
    for (uint32_t y = 0; y < camera.height; ++y) {
      for (uint32_t x = 0; x < camera.width; ++x) {
        const Vec3 near = model.Unproject({x + 0.5, y + 0.5, 1.0}),
                   far = model.Unproject({x + 0.5, y + 0.5, 2.0});
        const Vec3 d = {far[0] - near[0], far[1] - near[1], far[2] - near[2]};
        // |near + t d| = 1: depth = 1 + t
        const double a = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const double b = 2 * (near[0] * d[0] + near[1] * d[1] + near[2] * d[2]);
        const double cc = near[0] * near[0] + near[1] * near[1] + near[2] * near[2] - 1;
        const double disc = b * b - 4 * a * cc;
        if (disc >= 0)
          depth[size_t{y} * camera.width + x] = static_cast<float>(1 + (-b - std::sqrt(disc)) / (2 * a));
      }
    }
    rig.cameras.push_back(camera);
    rig.colours.push_back(source.images[c].pixels);
    rig.depths.push_back(std::move(depth));
  }
  ASSERT_TRUE(WriteDibrRig(Path("rig"), rig).ok());
  RunResult enc = Run(enc_ + " --dibr " + Path("rig/rig.json") + " -r 64 --tbvo -o " + Path("d.oic"));
  ASSERT_EQ(enc.exit_code, 0) << enc.err;
  EXPECT_NE(enc.err.find("6 cameras"), std::string::npos) << enc.err;
  const OctreeImage decoded = DecodeOctreeImage(ReadBytes(Path("d.oic"))).value();
  EXPECT_EQ(decoded.cameras, source.cameras);
  // Back-projected samples of the sphere's visible surface: about as many voxels as direct voxelization.
  const double ratio =
      static_cast<double>(decoded.bvo.voxel_count()) / static_cast<double>(source.bvo.voxel_count());
  EXPECT_GT(ratio, 0.75);
  EXPECT_LT(ratio, 1.1);

  // A rig is also a camera file for rendering a model's views.
  ASSERT_EQ(
      Run(enc_ + " --example sphere -r 32 -q --cameras " + Path("rig/rig.json") + " -o " + Path("c.oic"))
          .exit_code,
      0);
  EXPECT_EQ(DecodeOctreeImage(ReadBytes(Path("c.oic"))).value().cameras, source.cameras);

  ExpectOneLineError(Run(enc_ + " --dibr " + Path("rig/none.json") + " -o " + Path("x.oic")), "none.json");
  ExpectOneLineError(Run(enc_ + " --dibr " + Path("rig/rig.json") + " --no-images -o " + Path("x.oic")),
                     "--no-images does not apply");
  ExpectOneLineError(Run(enc_ + " --example torus --cameras ring:3 -o " + Path("x.oic")), "ring:3");
  ExpectOneLineError(Run(enc_ + " --example torus --tbvo --no-images -o " + Path("x.oic")), "--no-images");
  ExpectOneLineError(Run(enc_ + " --example torus --dibr " + Path("rig/rig.json") + " -o " + Path("x.oic")),
                     "exactly one");
  EXPECT_FALSE(fs::exists(Path("x.oic")));
}

// Issue 14, items 2 and 3: --info goes with the other outputs, and --index-property with --no-colour.
TEST_F(ToolsTest, InfoAndIndexPropertyGoWithTheOtherOutputs) {
  ASSERT_EQ(Run(enc_ + " --example sphere -r 16 --image-size 16 --tbvo -q -o " + Path("s.oic")).exit_code, 0);
  RunResult info = Run(dec_ + " " + Path("s.oic") + " --info -o " + Path("x.ply") + " --render " +
                       Path("r.png") + " --size 32 -q");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("\nvoxels: "), std::string::npos) << info.out;
  ASSERT_TRUE(fs::exists(Path("x.ply")));
  ASSERT_TRUE(fs::exists(Path("r.png")));
  EXPECT_EQ(ReadPlyPointCloud(ReadBytes(Path("x.ply"))).value().positions.size(),
            DecodeOctreeImage(ReadBytes(Path("s.oic"))).value().bvo.voxel_count());
  ExpectOneLineError(Run(dec_ + " " + Path("s.oic") + " --info -o -"), "--info and -o - would both write");

  // The index without colours: property image_index and no colour properties.
  ASSERT_EQ(
      Run(dec_ + " " + Path("s.oic") + " -o " + Path("i.ply") + " --ascii --index-property --no-colour -q")
          .exit_code,
      0);
  const std::string text = ReadText(Path("i.ply"));
  EXPECT_NE(text.find("property int image_index"), std::string::npos) << text.substr(0, 300);
  EXPECT_EQ(text.find("property uchar red"), std::string::npos) << text.substr(0, 300);
  // A stream without images has no index to write.
  ASSERT_EQ(Run(enc_ + " --example sphere -r 16 --no-images -q -o " + Path("g.oic")).exit_code, 0);
  ExpectOneLineError(Run(dec_ + " " + Path("g.oic") + " -o " + Path("g.ply") + " --index-property"),
                     "--index-property: '" + Path("g.oic") + "' has no reference images");
  ExpectOnlyFiles({"s.oic", "x.ply", "r.png", "i.ply", "g.oic"});
}

// Issue 14, item 11: an output's name says its format; what the tool cannot write is refused.
TEST_F(ToolsTest, OutputNamesSayTheFormat) {
  ASSERT_EQ(Run(enc_ + " --example torus -r 32 --image-size 32 -q -o " + Path("t.oic")).exit_code, 0);
  ASSERT_EQ(
      Run(dec_ + " " + Path("t.oic") + " --render " + Path("t.png") + " --size 64 --background 20,40,60 -q")
          .exit_code,
      0);
  RunResult jpeg =
      Run(dec_ + " " + Path("t.oic") + " --render " + Path("t.JPG") + " --size 64 --background 20,40,60");
  ASSERT_EQ(jpeg.exit_code, 0) << jpeg.err;
  const std::vector<uint8_t> jpg = ReadBytes(Path("t.JPG"));
  ASSERT_GT(jpg.size(), 3u);
  EXPECT_EQ(jpg[0], 0xFF);
  EXPECT_EQ(jpg[1], 0xD8);
  // The JPEG is the PNG's picture (here opaque: an opaque background), within JPEG's loss.
  const DecodedImage from_jpeg =
      DefaultImageDecoder().Decode(ImageCodec::kJpeg, jpg, uint64_t{1} << 26).value();
  const RgbaImage from_png = DecodeRgbaPng(ReadBytes(Path("t.png")));
  ASSERT_EQ(from_jpeg.width, 64u);
  std::vector<uint8_t> png_rgb, jpeg_rgb;
  for (size_t p = 0; p < size_t{64} * 64; ++p) {
    for (int k = 0; k < 3; ++k) {
      png_rgb.push_back(from_png.rgba[4 * p + k]);
      jpeg_rgb.push_back(from_jpeg.pixels[from_jpeg.channels * p + k]);
    }
  }
  EXPECT_GT(Psnr(png_rgb, jpeg_rgb), 30.0);

  // No extension: the tool's own format.
  ASSERT_EQ(Run(dec_ + " " + Path("t.oic") + " -o " + Path("voxels") + " -q").exit_code, 0);
  EXPECT_TRUE(ReadPlyPointCloud(ReadBytes(Path("voxels"))).ok());
  ASSERT_EQ(Run(dec_ + " " + Path("t.oic") + " -o " + Path("v.PLY") + " -q").exit_code, 0);
  ExpectOneLineError(
      Run(dec_ + " " + Path("t.oic") + " -o " + Path("dec.obj")),
      "-o '" + Path("dec.obj") + "': oicdec writes the voxels as PLY; expected a name ending in .ply");
  ExpectOneLineError(Run(dec_ + " " + Path("t.oic") + " --render " + Path("a.gif")),
                     "expected a name ending in .png");
  ExpectOneLineError(Run(dec_ + " " + Path("t.oic") + " --cameras-json " + Path("c.txt")), ".json");
  ExpectOneLineError(Run(dec_ + " " + Path("t.oic") + " --render " + Path("a.jpg") + " --depth"), ".exr");
  ExpectOneLineError(Run(enc_ + " --example torus -r 16 -o " + Path("box.ply")),
                     "-o '" + Path("box.ply") + "': oicenc writes .oic bitstreams");
  ExpectOnlyFiles({"t.oic", "t.png", "t.JPG", "voxels", "v.PLY"});
}

// Issue 14, item 13: usage errors name the option, the value as given, and what was expected.
TEST_F(ToolsTest, UsageErrorsNameTheOptionAndWhatWasExpected) {
  ASSERT_EQ(Run(enc_ + " --example sphere -r 16 --no-images -q -o " + Path("s.oic")).exit_code, 0);
  const std::string torus = enc_ + " --example torus -o " + Path("x.oic");
  const std::pair<std::string, std::string> cases[] = {
      {torus + " -r abc", "invalid argument: --resolution 'abc': expected an integer from 1 to 65536"},
      {torus + " -r 0", "invalid argument: --resolution '0': expected an integer from 1 to 65536"},
      {torus + " --quality 101", "--quality '101': expected an integer from 1 to 100"},
      {torus + " --profile zz", "--profile 'zz': expected afx, cm or raw"},
      {torus + " --opacity 2", "--opacity '2': expected a number in (0, 1]"},
      {torus + " --cameras ring:3", "--cameras 'ring:3': expected auto, layers, box6, sphere:N"},
      {torus + " --image-format png --jpeg-tables flat", "--jpeg-tables sets JPEG's quantization"},
      {torus + " --image-format av1 --jpeg-tables flat", "--jpeg-tables sets JPEG's quantization, not av1's"},
      {torus + " --av1-speed 3", "--av1-speed sets the AV1 encoder's effort; the images are jpeg"},
      {torus + " --image-format av1 --av1-speed 11", "--av1-speed '11': expected an integer from 0 to 9"},
      {torus + " --image-format webp", "--image-format 'webp': expected jpeg, png or av1"},
      {torus + " --bogus", "unexpected argument '--bogus'"},
      {dec_ + " " + Path("s.oic") + " --render x.png --background red",
       "--background 'red': expected R,G,B[,A] (integers 0 to 255) or #rrggbb[aa]"},
      {dec_ + " " + Path("s.oic") + " --render x.png --fov abc",
       "--fov 'abc': expected a number in (0, 180)"},
      {dec_ + " " + Path("s.oic") + " -o x.ply --level 20", "--level '20': expected an integer from 0 to 16"},
      {dec_ + " " + Path("s.oic") + " --render x.png --threads -1",
       "--threads '-1': expected an integer from 0 to 256"},
      // Files: "cannot open 'NAME': the system's reason", from either tool.
      {dec_ + " " + Path("none.oic") + " --info",
       "cannot open '" + Path("none.oic") + "': No such file or directory"},
      {enc_ + " " + Path("none.ply") + " -o " + Path("x.oic"),
       "cannot open '" + Path("none.ply") + "': No such file or directory"},
      {enc_ + " " + Path("none.obj") + " -o " + Path("x.oic"),
       "cannot open '" + Path("none.obj") + "': No such file or directory"},
      {enc_ + " --dibr " + Path("none.json") + " -o " + Path("x.oic"),
       "cannot open '" + Path("none.json") + "': No such file or directory"},
      {enc_ + " --example torus --cameras " + Path("none.json") + " -o " + Path("x.oic"),
       "cannot open '" + Path("none.json") + "': No such file or directory"},
  };
  for (const auto& [command, message] : cases) {
    SCOPED_TRACE(command);
    ExpectOneLineError(Run(command), message);
  }
  ExpectOnlyFiles({"s.oic"});
}

// Issue 14, item 14: options that cannot apply are refused; a frame that shows nothing is a warning.
TEST_F(ToolsTest, InapplicableOptionsAreRefusedAndEmptyFramesWarned) {
  const std::string torus = enc_ + " --example torus -r 16 -o " + Path("x.oic");
  ExpectOneLineError(Run(torus + " --no-images --specular"),
                     "--no-images writes no reference images: --specular");
  ExpectOneLineError(Run(torus + " --no-images --cameras sphere:4 --quality 50"),
                     "--cameras and --quality do not apply");
  ExpectOneLineError(Run(torus + " --image-format png --quality 50"), "--image-format png is lossless");
  ExpectOneLineError(Run(torus + " --input-format obj"), "--input-format");
  ExpectOnlyFiles({});

  RunResult coarse = Run(enc_ + " --example torus -r 1 -o " + Path("one.oic"));
  ASSERT_EQ(coarse.exit_code, 0) << coarse.err;
  EXPECT_NE(coarse.err.find("oicenc: warning: --resolution 1 leaves 1 voxel"), std::string::npos)
      << coarse.err;
  EXPECT_NE(coarse.err.find("-> 1 voxel at R=1"), std::string::npos) << coarse.err;
  EXPECT_NE(coarse.err.find("geometry 256.000 bits/voxel"), std::string::npos) << coarse.err;

  ASSERT_EQ(Run(enc_ + " --example torus -r 16 --image-size 16 -q -o " + Path("t.oic")).exit_code, 0);
  RunResult missed = Run(dec_ + " " + Path("t.oic") + " --render " + Path("m.png") + " --size 32 " +
                         "--view camera:40,0,4,0,0,1,0");  // looks down -Z from far off to the side
  ASSERT_EQ(missed.exit_code, 0) << missed.err;
  EXPECT_NE(missed.err.find("oicdec: warning: frame '" + Path("m.png") + "' shows nothing"),
            std::string::npos)
      << missed.err;
  RunResult seen = Run(dec_ + " " + Path("t.oic") + " --render " + Path("s.png") + " --size 32");
  ASSERT_EQ(seen.exit_code, 0) << seen.err;
  EXPECT_EQ(seen.err.find("warning"), std::string::npos) << seen.err;
}

// An OBJ box from lo to hi, no material: a mesh without colour.
std::string BoxObj(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  std::ostringstream obj;
  for (int i = 0; i < 8; ++i) {
    obj << "v " << (i & 1 ? hi : lo)[0] << " " << (i & 2 ? hi : lo)[1] << " " << (i & 4 ? hi : lo)[2] << "\n";
  }
  // Two triangles per face, vertex numbers from 1.
  for (const char* face : {"1 3 4 2", "5 6 8 7", "1 2 6 5", "3 7 8 4", "1 5 7 3", "2 4 8 6"}) {
    int a, b, c, d;
    std::sscanf(face, "%d %d %d %d", &a, &b, &c, &d);
    obj << "f " << a << " " << b << " " << c << "\nf " << a << " " << c << " " << d << "\n";
  }
  return obj.str();
}

// The covered pixels' box in a decoded RGBA frame: {width, height} in pixels.
std::array<uint32_t, 2> CoveredBox(const RgbaImage& image) {
  uint32_t x0 = image.width, x1 = 0, y0 = image.height, y1 = 0;
  for (uint32_t y = 0; y < image.height; ++y) {
    for (uint32_t x = 0; x < image.width; ++x) {
      if (image.at(x, y)[3] == 0) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x + 1), y0 = std::min(y0, y), y1 = std::max(y1, y + 1);
    }
  }
  return {x1 > x0 ? x1 - x0 : 0, y1 > y0 ? y1 - y0 : 0};
}

// Issue 14, items 8 and 10: a colourless mesh renders shaded by default, and --up stands a Z-up object
// upright.
TEST_F(ToolsTest, DefaultRenderShowsTheShapeAndUpTurnsTheOrbit) {
  const std::string obj = BoxObj({0, 0, 0}, {1, 1, 4});  // a post along z
  Write("post.obj", obj);
  ASSERT_EQ(Run(enc_ + " " + Path("post.obj") + " -r 64 --image-size 64 -q -o " + Path("p.oic")).exit_code,
            0);
  RunResult info = Run(dec_ + " " + Path("p.oic") + " --info");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("longest along z: the up axis if it stands"), std::string::npos) << info.out;

  RunResult plain = Run(dec_ + " " + Path("p.oic") + " --render " + Path("plain.png") + " --size 96");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_NE(plain.err.find("96x96 lit"), std::string::npos) << plain.err;
  EXPECT_NE(plain.err.find("carry no colour"), std::string::npos) << plain.err;
  EXPECT_NE(plain.err.find("--up +z"), std::string::npos) << plain.err;
  // Shaded: the box's faces differ in brightness (a flat silhouette would have one grey).
  const RgbaImage shaded = DecodeRgbaPng(ReadBytes(Path("plain.png")));
  std::set<int> greys;
  for (size_t p = 0; p < shaded.rgba.size(); p += 4) {
    if (shaded.rgba[p + 3] == 255) greys.insert(shaded.rgba[p] / 16);
  }
  EXPECT_GE(greys.size(), 3u);
  EXPECT_EQ(shaded.rgba[3], 0);  // the background stays transparent
  const std::array<uint32_t, 2> lying = CoveredBox(shaded);
  EXPECT_GT(lying[0], lying[1]);  // about +Y, the post lies across the frame

  RunResult upright = Run(dec_ + " " + Path("p.oic") + " --render " + Path("up.png") + " --size 96 --up +z");
  ASSERT_EQ(upright.exit_code, 0) << upright.err;
  EXPECT_EQ(upright.err.find("--up +z"), std::string::npos) << upright.err;
  const std::array<uint32_t, 2> standing = CoveredBox(DecodeRgbaPng(ReadBytes(Path("up.png"))));
  EXPECT_GT(standing[1], 2 * standing[0]);
  ExpectOneLineError(Run(dec_ + " " + Path("p.oic") + " --render x.png --up w"), "--up 'w': expected +x, -x");
  ExpectOneLineError(Run(dec_ + " " + Path("p.oic") + " --render x.png --up +z --view camera:0,0,9,0,0,1,0"),
                     "--up turns orbit views");

  // A coloured model keeps diffuse as its default.
  ASSERT_EQ(Run(enc_ + " --example torus -r 32 --image-size 32 -q -o " + Path("t.oic")).exit_code, 0);
  RunResult coloured = Run(dec_ + " " + Path("t.oic") + " --render " + Path("t.png") + " --size 32");
  EXPECT_NE(coloured.err.find("32x32 diffuse"), std::string::npos) << coloured.err;
}

// Issue 14, item 9: one stray voxel far away does not shrink or shift the fitted view.
TEST_F(ToolsTest, StrayVoxelsDoNotMoveTheFraming) {
  std::vector<std::array<double, 3>> blob;
  for (int z = 150; z < 190; ++z) {
    for (int y = 150; y < 250; ++y) {
      for (int x = 150; x < 190; ++x) {
        if (x == 150 || x == 189 || y == 150 || y == 249 || z == 150 || z == 189)
          blob.push_back({1.0 * x, 1.0 * y, 1.0 * z});
      }
    }
  }
  Write("blob.ply", WritePly(blob, {}, PlyWriteOptions{}));
  blob.push_back({170, 0, 170});
  Write("stray.ply", WritePly(blob, {}, PlyWriteOptions{}));
  std::array<std::array<uint32_t, 2>, 2> boxes;
  for (int k = 0; k < 2; ++k) {
    const std::string name = k == 0 ? "blob" : "stray";
    ASSERT_EQ(Run(enc_ + " " + Path(name + ".ply") + " --integer-grid -r 256 --no-images -q -o " +
                  Path(name + ".oic"))
                  .exit_code,
              0);
    ASSERT_EQ(Run(dec_ + " " + Path(name + ".oic") + " --render " + Path(name + ".png") + " --size 128 -q")
                  .exit_code,
              0);
    boxes[k] = CoveredBox(DecodeRgbaPng(ReadBytes(Path(name + ".png"))));
  }
  EXPECT_GT(boxes[0][1], 64u);  // the blob fills the frame
  EXPECT_EQ(boxes[1], boxes[0]);
}

TEST_F(ToolsTest, EncodesAnOrganizedPcdCloud) {
  // A 4 x 3 organized cloud of voxel indices as PCL writes it (PointXYZRGB), two pixels without depth (NaN).
  PcdRecords records = PcdCloud(PclPoint::kXYZRGB, 4, 3);
  std::set<std::array<double, 3>> expected;
  for (uint32_t i = 0; i < 12; ++i) {
    const bool hole = i == 2 || i == 7;
    const double column = i % 4, row = i / 4;
    const double xyz[3] = {hole ? NAN : column, hole ? NAN : row, 1};
    uint8_t* point = records.data.data() + i * records.point_step;
    for (int a = 0; a < 3; ++a) StorePcdValue(records.fields[a], point + records.fields[a].offset, xyz[a]);
    const uint32_t rgb = 0xFF000000u | i * 20u << 16;
    std::memcpy(point + records.fields[3].offset, &rgb, 4);
    if (!hole) expected.insert({xyz[0], xyz[1], xyz[2]});
  }
  for (const PcdData data : {PcdData::kAscii, PcdData::kBinary, PcdData::kBinaryCompressed}) {
    SCOPED_TRACE(PcdDataName(data));
    Write("in.pcd", WritePcd(records, data));
    RunResult enc = Run(enc_ + " " + Path("in.pcd") + " --integer-grid -r 4 --no-images -o " + Path("x.oic"));
    ASSERT_EQ(enc.exit_code, 0) << enc.err;
    EXPECT_NE(enc.err.find("in.pcd, 10 points (2 NaN skipped) -> 10 voxels at R=4"), std::string::npos)
        << enc.err;
    RunResult piped = Run("cat " + Path("in.pcd") + " | " + enc_ + " - -o - --integer-grid -r 4 -q | " +
                          dec_ + " - -o - -q");
    ASSERT_EQ(piped.exit_code, 0) << piped.err;
    auto decoded = ReadPlyPointCloud(std::vector<uint8_t>(piped.out.begin(), piped.out.end()));
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    const std::set<std::array<double, 3>> got(decoded->positions.begin(), decoded->positions.end());
    EXPECT_EQ(got, expected);
  }
  Write("bad.pcd", std::vector<uint8_t>{'F', 'I', 'E', 'L', 'D', 'S', ' ', 'x', '\n'});
  ExpectOneLineError(Run(enc_ + " " + Path("bad.pcd") + " -o " + Path("x.oic")), "bad.pcd': PCD: header");
}

// Issue 15, item 1: what exists and is not a regular file is written, not replaced.
TEST_F(ToolsTest, DevicesAndFifosAreWrittenNotReplaced) {
  ASSERT_EQ(Run(enc_ + " --example sphere -r 16 --no-images -q -o " + Path("s.oic")).exit_code, 0);
  ASSERT_EQ(Run(dec_ + " " + Path("s.oic") + " -q -o " + Path("plain.ply")).exit_code, 0);
  // A FIFO: the reader gets the PLY; the FIFO stays a FIFO.
  ASSERT_EQ(::mkfifo(Path("pipe").c_str(), 0600), 0);
  RunResult piped = Run("cat '" + Path("pipe") + "' > '" + Path("got.ply") + "' & " + dec_ + " " +
                        Path("s.oic") + " -q -o " + Path("pipe") + "; status=$?; wait; exit $status");
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(ReadText(Path("got.ply")), ReadText(Path("plain.ply")));
  struct stat st {};
  ASSERT_EQ(::stat(Path("pipe").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  if (::geteuid() != 0) GTEST_SKIP() << "device nodes need root (mknod)";
  // Nodes like /dev/null (1, 3) and /dev/full (1, 7), made here, never the real ones.
  ASSERT_EQ(::mknod(Path("null").c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
  ASSERT_EQ(::mknod(Path("full").c_str(), S_IFCHR | 0666, makedev(1, 7)), 0);
  ASSERT_EQ(Run(dec_ + " " + Path("s.oic") + " -q -o " + Path("null")).exit_code, 0);
  ASSERT_EQ(Run(enc_ + " --example sphere -r 16 --no-images -q -o " + Path("null")).exit_code, 0);
  ExpectOneLineError(Run(dec_ + " " + Path("s.oic") + " -q -o " + Path("full")),
                     "cannot write '" + Path("full") + "': No space left on device");
  ExpectOneLineError(Run(enc_ + " --example sphere -r 16 --no-images -q -o " + Path("full")),
                     "No space left on device");
  for (const char* node : {"null", "full"}) {
    ASSERT_EQ(::stat(Path(node).c_str(), &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << node;
  }
  ExpectOnlyFiles({"s.oic", "plain.ply", "pipe", "got.ply", "null", "full"});
}

// Issue 15, item 2: a run that fails changes nothing, whichever of its outputs fails.
TEST_F(ToolsTest, AFailingRunLeavesEveryOutputAsItWas) {
  ASSERT_EQ(Run(enc_ + " --example sphere -r 16 --image-size 16 -q -o " + Path("s.oic")).exit_code, 0);
  Write("keep.ply", {'k', 'e', 'e', 'p'});
  // A destination that cannot be written is found before anything is written.
  ExpectOneLineError(
      Run(dec_ + " " + Path("s.oic") + " -o " + Path("keep.ply") + " --render /nonexist/x.png"),
      "--render '/nonexist/x.png': folder '/nonexist' does not exist");
  EXPECT_EQ(ReadText(Path("keep.ply")), "keep");
  ExpectOneLineError(Run(dec_ + " " + Path("s.oic") + " -o " + Path("keep.ply") + " --images " +
                         Path("keep.ply") + "/views"),
                     "is not a folder");
  ExpectOneLineError(Run(enc_ + " --example sphere -r 16 -o /nonexist/x.oic"),
                     "folder '/nonexist' does not exist");
  EXPECT_EQ(ReadText(Path("keep.ply")), "keep");
  ExpectOnlyFiles({"s.oic", "keep.ply"});
  if (::geteuid() != 0) GTEST_SKIP() << "the failing device needs root (mknod)";
  // A device that fails at the end (like /dev/full): the files renamed into place before it are put back.
  ASSERT_EQ(::mknod(Path("full").c_str(), S_IFCHR | 0666, makedev(1, 7)), 0);
  Write("old.json", {'o', 'l', 'd'});
  ExpectOneLineError(Run(dec_ + " " + Path("s.oic") + " -o " + Path("keep.ply") + " --images " +
                         Path("views") + " --cameras-json " + Path("old.json") + " --render " + Path("full")),
                     "No space left on device");
  EXPECT_EQ(ReadText(Path("keep.ply")), "keep");
  EXPECT_EQ(ReadText(Path("old.json")), "old");
  ASSERT_TRUE(fs::is_directory(Path("views")));  // the folder may stay, the images do not
  EXPECT_TRUE(fs::is_empty(Path("views")));
  ExpectOnlyFiles({"s.oic", "keep.ply", "full", "old.json", "views"});
}

// A geometry-only stream of the full 2^depth cube: a few KB that decode to 8^depth voxels.
std::vector<uint8_t> FullCubeStream(int depth) {
  std::vector<uint8_t> nodes;
  for (int level = 0; level < depth; ++level) nodes.insert(nodes.end(), size_t{1} << (3 * level), 0xFF);
  const Bvo bvo = Bvo::FromNodeBytes(uint32_t{1} << depth, nodes, uint64_t{1} << (3 * depth)).value();
  return EncodeOctreeImage(bvo, EncodeOptions{}).value();
}

// Issue 15, item 3: an interrupted run removes its temporary file; a killed run's leftovers go on the next
// run.
TEST_F(ToolsTest, InterruptedRunsLeaveNoTemporaries) {
  Write("full.oic", FullCubeStream(8));  // a 201 MB PLY: long enough to be caught writing it
  const std::string command = dec_ + " " + Path("full.oic") + " -q -o " + Path("big.ply");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  auto temporaries = [&] {
    int n = 0;
    for (const auto& entry : fs::directory_iterator(dir()))
      n += entry.path().filename().string().find(".tmp.") != std::string::npos;
    return n;
  };
  bool seen = false;
  for (int i = 0; i < 20000 && !seen; ++i) {
    seen = temporaries() > 0;
    if (!seen) ::usleep(500);
  }
  ASSERT_TRUE(seen) << "the temporary file never showed";
  ::kill(child, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  if (WIFSIGNALED(status)) {  // caught while writing: it died of the signal, after removing its temporary
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
    EXPECT_FALSE(fs::exists(Path("big.ply")));
  }
  EXPECT_EQ(temporaries(), 0);

  // What a run killed outright (SIGKILL) leaves is removed by the next run beside the same target; a live
  // process's temporary and other names stay.
  const std::string dead = "out.ply.tmp.2147483000.17",
                    alive = "out.ply.tmp." + std::to_string(::getpid()) + ".5";
  for (const std::string& name : {dead, alive, std::string("out.ply.tmp.notes")}) Write(name, {'x'});
  ASSERT_EQ(Run(enc_ + " --example sphere -r 8 --no-images -q -o " + Path("s.oic")).exit_code, 0);
  ASSERT_EQ(Run(dec_ + " " + Path("s.oic") + " -q -o " + Path("out.ply")).exit_code, 0);
  EXPECT_FALSE(fs::exists(Path(dead)));
  EXPECT_TRUE(fs::exists(Path(alive)));
  EXPECT_TRUE(fs::exists(Path("out.ply.tmp.notes")));
}

// A command run through the shell (which execs the tool), with the tool's peak RSS.
struct MeasuredRun {
  int exit_code = -1;
  long max_rss_kib = 0;
};
MeasuredRun RunMeasured(const std::string& command) {
  MeasuredRun result;
  const pid_t child = ::fork();
  if (child < 0) return result;
  if (child == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (::wait4(child, &status, 0, &usage) == child) {
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.max_rss_kib = usage.ru_maxrss;
  }
  return result;
}

// Issue 15 item 4: a 75 KB stream of the full 512^3 octree never takes oicdec past 1 GiB: what streams
// streams, what cannot fit is refused up front with the size it would need.
TEST_F(ToolsTest, MemoryStaysBoundedOnAFullOctree) {
  Write("full.oic", FullCubeStream(9));
  EXPECT_LT(fs::file_size(Path("full.oic")), 100000u);
  const std::string err = Path("err.txt");
  // Rendering the full cube would need a render model of some 14 GiB: refused before any of it is made.
  const MeasuredRun render =
      RunMeasured(dec_ + " " + Path("full.oic") + " --render " + Path("f.png") + " 2> " + err);
  EXPECT_EQ(render.exit_code, 1);
  EXPECT_LT(render.max_rss_kib, 1L << 20);
  const std::string message = ReadText(err);
  EXPECT_NE(message.find("limit exceeded: this run needs about "), std::string::npos) << message;
  EXPECT_NE(message.find("the render model"), std::string::npos) << message;
  EXPECT_NE(message.find("over the memory limit of 4.0 GiB (--memory-limit 4G)"), std::string::npos)
      << message;
  // A PLY of 16.7 M voxels (201 MB, the full 256^3 cube: the same walk as the 512^3 one's, an eighth as long)
  // streams in a few tens of MiB.
  Write("full256.oic", FullCubeStream(8));
  const MeasuredRun ply = RunMeasured(dec_ + " " + Path("full256.oic") + " -q -o " + Path("cut.ply"));
  EXPECT_EQ(ply.exit_code, 0);
  EXPECT_LT(ply.max_rss_kib, 256L << 10);
  EXPECT_EQ(fs::file_size(Path("cut.ply")),
            ReadText(Path("cut.ply")).find("end_header\n") + 11 + (size_t{12} << 24));
  fs::remove(Path("cut.ply"));
  // A smaller limit is the user's to set; a nonsense one is refused as usage.
  Write("full64.oic", FullCubeStream(6));
  ExpectOneLineError(
      Run(dec_ + " " + Path("full64.oic") + " --render " + Path("f.png") + " --memory-limit 8M"),
      "over the memory limit of 8 MiB (--memory-limit 8M)");
  EXPECT_EQ(
      Run(dec_ + " " + Path("full64.oic") + " --render " + Path("f.png") + " --size 64 -q --memory-limit 1G")
          .exit_code,
      0);
  ExpectOneLineError(Run(dec_ + " " + Path("full.oic") + " --info --memory-limit lots"),
                     "--memory-limit 'lots': expected a size such as 4G");
  // oicenc: the voxelizer's estimate is refused the same way, naming it.
  std::string obj;
  for (int i = 0; i < 64; ++i) {
    const double t = i / 64.0;
    obj += "v 0 " + std::to_string(t) + " 0\nv 1 " + std::to_string(t + 1e-4) + " 1\nv 1 " +
           std::to_string(t) + " 0.9999\n";
    obj += "f " + std::to_string(3 * i + 1) + " " + std::to_string(3 * i + 2) + " " +
           std::to_string(3 * i + 3) + "\n";
  }
  Write("slivers.obj", obj);
  ExpectOneLineError(
      Run(enc_ + " " + Path("slivers.obj") + " -r 4096 --no-images --memory-limit 1M -o " + Path("s.oic")),
      "triangles at R = 4096");
  EXPECT_EQ(Run(enc_ + " " + Path("slivers.obj") + " -r 4096 --no-images -q -o " + Path("s.oic")).exit_code,
            0);
}

// oicdec --compare and oicenc --reconstructed (docs/quality-metrics.md) on a coloured sphere shell whose
// coordinates are voxel indices, coloured by position.
class CompareTest : public ToolsTest {
 protected:
  static constexpr uint32_t kResolution = 64;

  // Writes the shell (without the voxels `drop` names) as ref.ply; returns its voxels and colours.
  void WriteReference(const std::string& name, bool colour, std::set<size_t> drop = {}) {
    points_.clear();
    colours_.clear();
    const std::vector<Voxel> shell = SphereShellVoxels(kResolution, 24, 0.87);
    for (size_t i = 0; i < shell.size(); ++i) {
      if (drop.count(i) > 0) continue;
      const Voxel& v = shell[i];
      points_.push_back({double(v.x), double(v.y), double(v.z)});
      colours_.push_back({static_cast<uint8_t>(4 * v.x), static_cast<uint8_t>(4 * v.y),
                          static_cast<uint8_t>(255 - 4 * v.z), 255});
    }
    Write(name, WritePly(points_, colour ? colours_ : std::vector<Rgba8>{}, PlyWriteOptions{}));
  }

  std::vector<std::string> Lines(const std::string& text) const {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }

  std::vector<std::array<double, 3>> points_;
  std::vector<Rgba8> colours_;
};

std::string Fixed2(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", value);
  return text;
}

// With lossless PNG views the report must say what the decoded PLY holds: its share of exact colours and its
// Y'CbCr PSNR, computed here from the PLY that oicdec -o writes.
TEST_F(CompareTest, ReportsWhatTheDecodedPlyHolds) {
  WriteReference("ref.ply", true);
  ASSERT_EQ(
      Run(enc_ + " " + Path("ref.ply") + " -r 64 --integer-grid --image-format png -q -o " + Path("x.oic"))
          .exit_code,
      0);
  const RunResult compare = Run(dec_ + " " + Path("x.oic") + " --compare " + Path("ref.ply"));
  ASSERT_EQ(compare.exit_code, 0) << compare.err;
  EXPECT_EQ(compare.err, "");
  const std::vector<std::string> lines = Lines(compare.out);
  ASSERT_EQ(lines.size(), 4u) << compare.out;
  const std::string n = std::to_string(points_.size());
  EXPECT_EQ(lines[0], "compare: " + Path("ref.ply") + ", " + n + " reference points in " + n +
                          " voxels; decoded " + n + " voxels at level 6");
  EXPECT_EQ(lines[1], "geometry: 0 missing, 0 extra, D1 PSNR inf dB (peak 63)");

  ASSERT_EQ(Run(dec_ + " " + Path("x.oic") + " -q -o " + Path("dec.ply")).exit_code, 0);
  const PointCloud decoded = ReadPlyPointCloud(ReadBytes(Path("dec.ply"))).value();
  std::map<std::array<double, 3>, Rgba8> by_position;
  for (size_t i = 0; i < decoded.positions.size(); ++i)
    by_position[decoded.positions[i]] = decoded.colours[i];
  ASSERT_EQ(by_position.size(), points_.size());
  size_t exact = 0;
  std::array<double, 3> squared{};
  auto yuv = [](const Rgba8& c) {
    const double y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    return std::array<double, 3>{y, (c[2] - y) / 1.8556 + 128, (c[0] - y) / 1.5748 + 128};
  };
  for (size_t i = 0; i < points_.size(); ++i) {
    ASSERT_EQ(by_position.count(points_[i]), 1u);
    const Rgba8& got = by_position[points_[i]];
    exact += got[0] == colours_[i][0] && got[1] == colours_[i][1] && got[2] == colours_[i][2];
    const auto a = yuv(colours_[i]), b = yuv(got);
    for (int c = 0; c < 3; ++c) squared[c] += (a[c] - b[c]) * (a[c] - b[c]);
  }
  EXPECT_GT(exact, 0u);
  EXPECT_LT(exact, points_.size()) << "a shell seen from six sides hides some voxels behind others";
  std::string psnr[3];
  for (int c = 0; c < 3; ++c) {
    const double mse = squared[c] / static_cast<double>(points_.size());
    psnr[c] = mse == 0 ? "inf" : Fixed2(10 * std::log10(255.0 * 255.0 / mse));
  }
  // One point per voxel and the same voxels: both directions are the same, and so is the symmetric value.
  EXPECT_EQ(lines[2], "colour: Y-PSNR " + psnr[0] + " dB, U-PSNR " + psnr[1] + " dB, V-PSNR " + psnr[2] +
                          " dB (BT.709, symmetric)");
  EXPECT_EQ(lines[3],
            "exact: " + Fixed2(100.0 * static_cast<double>(exact) / static_cast<double>(points_.size())) +
                " % of reference points");

  // With the other outputs: --info first, then the comparison; the PLY as before.
  const RunResult both =
      Run(dec_ + " " + Path("x.oic") + " --info --compare " + Path("ref.ply") + " -q -o " + Path("dec2.ply"));
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_NE(both.out.find("\nvoxels: "), std::string::npos);
  EXPECT_EQ(both.out.substr(both.out.find("compare: ")), compare.out);
  EXPECT_EQ(ReadBytes(Path("dec2.ply")), ReadBytes(Path("dec.ply")));

  // bench/cloud_compare on the decoded PLY (its centres are the voxel indices) prints the same report.
#ifdef OIC_CLOUD_COMPARE
  const RunResult bench = Run(std::string(OIC_CLOUD_COMPARE) + " " + Path("ref.ply") + " " + Path("dec.ply"));
  ASSERT_EQ(bench.exit_code, 0) << bench.err;
  EXPECT_EQ(bench.out.substr(bench.out.find('\n') + 1), compare.out.substr(compare.out.find('\n') + 1));
#endif
}

// --image-format av1 (oic's extension): the views are AV1, the colours close to the reference, and fewer
// colour bytes than JPEG's at a quality that gives no better colour.
TEST_F(CompareTest, Av1ViewsCarryTheColourInFewerBytesThanJpeg) {
  if (!Av1EncodingAvailable()) GTEST_SKIP() << "built with OIC_WITH_AV1=OFF";
  WriteReference("ref.ply", true);
  const std::string enc = enc_ + " " + Path("ref.ply") + " -r 64 --integer-grid -q";
  ASSERT_EQ(Run(enc + " --no-images -o " + Path("g.oic")).exit_code, 0);
  ASSERT_EQ(Run(enc + " --image-format av1 --quality 60 -o " + Path("a.oic")).exit_code, 0);
  ASSERT_EQ(Run(enc + " --image-format jpeg --quality 60 -o " + Path("j.oic")).exit_code, 0);
  const RunResult info = Run(dec_ + " " + Path("a.oic") + " --info");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("; AV1, "), std::string::npos) << info.out;
  EXPECT_EQ(info.out.find("; JPEG, "), std::string::npos) << info.out;
  auto y_psnr = [&](const std::string& file) {
    const RunResult r = Run(dec_ + " " + Path(file) + " --compare " + Path("ref.ply"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    double y = 0;
    const size_t at = r.out.find("Y-PSNR ");
    if (at == std::string::npos || std::sscanf(r.out.c_str() + at, "Y-PSNR %lf", &y) != 1)
      ADD_FAILURE() << r.out;
    return y;
  };
  const double av1 = y_psnr("a.oic"), jpeg = y_psnr("j.oic");
  EXPECT_GE(av1, 38.0);
  const size_t geometry = ReadBytes(Path("g.oic")).size();
  const size_t av1_colour = ReadBytes(Path("a.oic")).size() - geometry;
  const size_t jpeg_colour = ReadBytes(Path("j.oic")).size() - geometry;
  if (av1 >= jpeg) {
    EXPECT_LT(av1_colour, jpeg_colour) << av1 << " dB vs " << jpeg << " dB";
  }
  EXPECT_LT(av1_colour, jpeg_colour + jpeg_colour / 4) << av1 << " dB vs " << jpeg << " dB";
}

// A reference voxel the stream lacks: one missing, and D1 from its distance to the nearest decoded voxel.
TEST_F(CompareTest, AMissingVoxelGivesItsD1) {
  WriteReference("part.ply", true, {100});
  const std::vector<std::array<double, 3>> kept = points_;
  ASSERT_EQ(Run(enc_ + " " + Path("part.ply") + " -r 64 --integer-grid -q -o " + Path("x.oic")).exit_code, 0);
  WriteReference("ref.ply", false);
  const std::array<double, 3> lost = points_[100];
  double nearest = 1e9;
  for (const auto& p : kept) {
    nearest = std::min(nearest, (p[0] - lost[0]) * (p[0] - lost[0]) + (p[1] - lost[1]) * (p[1] - lost[1]) +
                                    (p[2] - lost[2]) * (p[2] - lost[2]));
  }
  const double mse = nearest / static_cast<double>(points_.size());
  const RunResult r = Run(dec_ + " " + Path("x.oic") + " --compare " + Path("ref.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  EXPECT_EQ(lines[1], "geometry: 1 missing, 0 extra, D1 PSNR " +
                          Fixed2(10 * std::log10(3 * 63.0 * 63.0 / mse)) + " dB (peak 63)");
  EXPECT_EQ(lines[2], "colour: not compared (the reference has no colour)");
}

// --level: the reference goes into the cut's cells, whose side is the cut's.
TEST_F(CompareTest, HonoursTheLevel) {
  WriteReference("ref.ply", true);
  ASSERT_EQ(Run(enc_ + " " + Path("ref.ply") + " -r 64 --integer-grid -q -o " + Path("x.oic")).exit_code, 0);
  const Bvo cut = DecodeOctreeImage(ReadBytes(Path("x.oic"))).value().bvo.CutToLevel(4);
  const RunResult r = Run(dec_ + " " + Path("x.oic") + " --level 4 --compare " + Path("ref.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  const std::string cells = std::to_string(cut.voxel_count());
  EXPECT_EQ(lines[0], "compare: " + Path("ref.ply") + ", " + std::to_string(points_.size()) +
                          " reference points in " + cells + " voxels; decoded " + cells +
                          " voxels at level 4");
  EXPECT_EQ(lines[1], "geometry: 0 missing, 0 extra, D1 PSNR inf dB (peak 15)");
}

TEST_F(CompareTest, BadInputIsAOneLineError) {
  WriteReference("ref.ply", true);
  ASSERT_EQ(Run(enc_ + " " + Path("ref.ply") + " -r 64 --integer-grid -q -o " + Path("x.oic")).exit_code, 0);
  ExpectOneLineError(Run(dec_ + " " + Path("x.oic") + " --compare " + Path("nothere.ply")),
                     "cannot open '" + Path("nothere.ply") + "'");
  Write("empty.ply",
        "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n");
  ExpectOneLineError(Run(dec_ + " " + Path("x.oic") + " --compare " + Path("empty.ply")),
                     "--compare '" + Path("empty.ply") + "': the file holds no points");
  Write("junk.ply", "not a ply at all\n");
  ExpectOneLineError(Run(dec_ + " " + Path("x.oic") + " --compare " + Path("junk.ply")), "PLY");
  ExpectOneLineError(Run(dec_ + " " + Path("x.oic") + " --compare " + Path("ref.ply") + " -o -"),
                     "--compare and -o - would both write standard output");
  ExpectOneLineError(Run(dec_ + " " + Path("nothere.oic") + " --compare " + Path("ref.ply")), "nothere.oic");
  // The comparison's memory is part of the run's.
  Write("full64.oic", FullCubeStream(6));
  const RunResult memory =
      Run(dec_ + " " + Path("full64.oic") + " --compare " + Path("ref.ply") + " --memory-limit 8M");
  ExpectOneLineError(memory, "the comparison");
  EXPECT_NE(memory.err.find("over the memory limit of 8 MiB"), std::string::npos) << memory.err;
  // A stream without images still compares its geometry.
  ASSERT_EQ(Run(enc_ + " " + Path("ref.ply") + " -r 64 --integer-grid --no-images -q -o " + Path("g.oic"))
                .exit_code,
            0);
  const RunResult geometry = Run(dec_ + " " + Path("g.oic") + " --compare " + Path("ref.ply"));
  ASSERT_EQ(geometry.exit_code, 0) << geometry.err;
  EXPECT_NE(geometry.out.find("\ngeometry: 0 missing, 0 extra, D1 PSNR inf dB (peak 63)\n"
                              "colour: not compared (the stream has no reference images)\n"),
            std::string::npos)
      << geometry.out;
  ExpectOnlyFiles({"ref.ply", "x.oic", "empty.ply", "junk.ply", "full64.oic", "g.oic"});
}

// oicenc --reconstructed writes byte for byte what oicdec -o writes of the stream, with every kind of images.
TEST_F(CompareTest, ReconstructedIsOicdecsPly) {
  WriteReference("ref.ply", true);
  const std::vector<std::string> inputs = {
      Path("ref.ply") + " -r 64 --integer-grid --image-format png", Path("ref.ply") + " -r 64 --integer-grid",
      Path("ref.ply") + " -r 64 --integer-grid --tbvo --cameras sphere:5",
      Path("ref.ply") + " -r 64 --no-images", "--example torus -r 48 --opacity 0.5"};
  for (const std::string& input : inputs) {
    SCOPED_TRACE(input);
    const RunResult enc =
        Run(enc_ + " " + input + " -o " + Path("x.oic") + " --reconstructed " + Path("r.ply"));
    ASSERT_EQ(enc.exit_code, 0) << enc.err;
    EXPECT_NE(enc.err.find("oicenc: reconstructed "), std::string::npos) << enc.err;
    ASSERT_EQ(Run(dec_ + " " + Path("x.oic") + " -q -o " + Path("d.ply")).exit_code, 0);
    const std::vector<uint8_t> reconstructed = ReadBytes(Path("r.ply"));
    EXPECT_GT(reconstructed.size(), 1000u);
    EXPECT_EQ(reconstructed, ReadBytes(Path("d.ply")));
  }
  // To standard output too.
  const RunResult to_stdout = Run(enc_ + " " + inputs[0] + " -q -o " + Path("x.oic") + " --reconstructed -");
  ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
  ASSERT_EQ(Run(dec_ + " " + Path("x.oic") + " -q -o " + Path("d.ply")).exit_code, 0);
  EXPECT_EQ(to_stdout.out, ReadText(Path("d.ply")));

  // Checked before any work; a failing run writes neither output.
  ExpectOneLineError(Run(enc_ + " " + inputs[0] + " -o - --reconstructed -"),
                     "-o - and --reconstructed - would both write standard output");
  ExpectOneLineError(
      Run(enc_ + " " + inputs[0] + " -o " + Path("y.oic") + " --reconstructed " + Path("r.obj")),
      "--reconstructed '" + Path("r.obj") + "': the decoded voxels are written as PLY");
  ExpectOneLineError(
      Run(enc_ + " " + inputs[0] + " -o " + Path("y.oic") + " --reconstructed " + Path("nothere/r.ply")),
      "--reconstructed '" + Path("nothere/r.ply") + "'");
  ExpectOnlyFiles({"ref.ply", "x.oic", "r.ply", "d.ply"});
}

}  // namespace
}  // namespace oic
#endif  // OIC_OICENC
