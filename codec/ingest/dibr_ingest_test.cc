#include "codec/ingest/dibr_ingest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "codec/ingest/camera_json.h"
#include "codec/ingest/oiio.h"
#include "decoder/morton.h"

namespace oic {
namespace {

namespace fs = std::filesystem;

constexpr float kInf = std::numeric_limits<float>::infinity();

// A fresh folder under the test temp dir, removed with everything in it at the end of the test.
class TempFolder {
 public:
  TempFolder() {
    std::string pattern = (fs::path(testing::TempDir()) / "oic_dibr_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) ADD_FAILURE() << "mkdtemp " << pattern;
    path_ = pattern;
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string Quote(const std::string& s) { return "\"" + s + "\""; }

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Writes pixels through OIIO (independent of WriteDibrRig's PNG path); `type` is the type of `data` and of
// the file's samples.
void WriteImage(const std::string& path, int width, int height, std::vector<std::string> channels,
                OIIO::TypeDesc type, const void* data) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(width, height, static_cast<int>(channels.size()), type);
  spec.channelnames = std::move(channels);
  ASSERT_TRUE(out->open(path, spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(type, data)) << out->geterror();
  ASSERT_TRUE(out->close()) << out->geterror();
}

struct Sphere {
  Vec3 centre = {0.25, -0.5, 0.125};
  double radius = 1.0;

  double Distance(const Vec3& p) const {
    return std::sqrt((p[0] - centre[0]) * (p[0] - centre[0]) + (p[1] - centre[1]) * (p[1] - centre[1]) +
                     (p[2] - centre[2]) * (p[2] - centre[2]));
  }
  // The colour of a surface point: its offset from the centre, mapped to [0, 255].
  Rgba8 Colour(const Vec3& p) const {
    Rgba8 c = {0, 0, 0, 255};
    for (int a = 0; a < 3; ++a) {
      c[a] = static_cast<uint8_t>(
          std::lround(std::clamp(127.5 * (1 + (p[a] - centre[a]) / radius), 0.0, 255.0)));
    }
    return c;
  }
};

Vec3 Add(const Vec3& a, const Vec3& b, double t) {
  return {a[0] + t * b[0], a[1] + t * b[1], a[2] + t * b[2]};
}
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The ray of pixel centre (x, y) hits the sphere at depth (along the viewing axis) ...; nullopt for a miss.
std::optional<double> SphereDepth(const CameraModel& m, const Sphere& s, double x, double y) {
  Vec3 origin, dir;
  if (m.orthographic()) {
    origin = m.Unproject({x, y, 0});
    dir = m.forward();
  } else {
    origin = m.position();
    const Vec3 p = m.Unproject({x, y, 1});
    dir = {p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]};
    const double n = std::sqrt(Dot(dir, dir));
    for (double& v : dir) v /= n;
  }
  const Vec3 oc = {origin[0] - s.centre[0], origin[1] - s.centre[1], origin[2] - s.centre[2]};
  const double b = Dot(oc, dir), c = Dot(oc, oc) - s.radius * s.radius;
  const double disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t <= 0) return std::nullopt;
  const Vec3 hit = Add(origin, dir, t);
  const Vec3 rel = {hit[0] - origin[0], hit[1] - origin[1], hit[2] - origin[2]};
  return m.orthographic() ? t : Dot(rel, m.forward());
}

// Each pixel: the exact ray-sphere depth (as float) and the colour of the hit point; misses are
// transparent black at +inf.
DibrRig SphereRig(const std::vector<Camera>& cameras, const Sphere& sphere) {
  DibrRig rig;
  for (const Camera& camera : cameras) {
    const CameraModel m(camera);
    RgbaImage colour(camera.width, camera.height);
    std::vector<float> depth(colour.pixel_count(), kInf);
    for (uint32_t y = 0; y < camera.height; ++y) {
      for (uint32_t x = 0; x < camera.width; ++x) {
        const auto d = SphereDepth(m, sphere, x + 0.5, y + 0.5);
        if (!d || !IsSurfaceDepth(camera, static_cast<float>(*d))) continue;
        depth[size_t{y} * camera.width + x] = static_cast<float>(*d);
        const Rgba8 c = sphere.Colour(m.Unproject({x + 0.5, y + 0.5, *d}));
        std::copy(c.begin(), c.end(), colour.at(x, y));
      }
    }
    rig.cameras.push_back(camera);
    rig.colours.push_back(std::move(colour));
    rig.depths.push_back(std::move(depth));
  }
  return rig;
}

Camera OrthoLookingAt(const Sphere& s, const Vec3& direction, uint32_t size, float view) {
  Camera c;
  c.orthographic = true;
  const double back = 5;
  c.position = {static_cast<float>(s.centre[0] - back * direction[0]),
                static_cast<float>(s.centre[1] - back * direction[1]),
                static_cast<float>(s.centre[2] - back * direction[2])};
  c.orientation =
      OrientationLookingAlong(direction, std::abs(direction[1]) > 0.9 ? Vec3{0, 0, -1} : Vec3{0, 1, 0});
  c.field_of_view = {view, view};
  c.near_plane = 2.5f;
  c.far_plane = 7.5f;
  c.width = c.height = size;
  return c;
}

// An orthographic camera looking down -Y onto the sphere, and a perspective one from +X, tilted a little.
std::vector<Camera> TwoCameras(const Sphere& s) {
  Camera ortho = OrthoLookingAt(s, {0, -1, 0}, 64, 2.5f);
  Camera persp;
  persp.orthographic = false;
  persp.position = {static_cast<float>(s.centre[0] + 3.0), static_cast<float>(s.centre[1] + 0.5),
                    static_cast<float>(s.centre[2])};
  persp.orientation = OrientationLookingAlong({-3.0, -0.5, 0.0}, {0, 1, 0});
  persp.field_of_view = {0.8f, 0.6f};
  persp.near_plane = 1.0f;
  persp.far_plane = 5.0f;
  persp.width = 80;
  persp.height = 60;
  return {ortho, persp};
}

size_t SurfaceCount(const DibrRig& rig, size_t k) {
  size_t n = 0;
  for (float d : rig.depths[k]) n += IsSurfaceDepth(rig.cameras[k], d) ? 1 : 0;
  return n;
}

TEST(DibrTest, AnalyticSphereBackProjectsOntoTheSphere) {
  const Sphere sphere;
  const DibrRig rig = SphereRig(TwoCameras(sphere), sphere);
  ASSERT_TRUE(CheckDibrRig(rig).ok()) << CheckDibrRig(rig).ToString();
  // The orthographic view sees the sphere's disc: pi r^2 of the 2.5 x 2.5 view area, in pixels.
  const double disc_pixels = std::numbers::pi / (2.5 * 2.5) * 64 * 64;
  EXPECT_NEAR(static_cast<double>(SurfaceCount(rig, 0)), disc_pixels, 0.02 * disc_pixels);
  EXPECT_GT(SurfaceCount(rig, 1), 1000u);
  const PointCloud cloud = BackProjectDibr(rig);
  ASSERT_EQ(cloud.positions.size(), SurfaceCount(rig, 0) + SurfaceCount(rig, 1));
  ASSERT_EQ(cloud.colours.size(), cloud.positions.size());
  EXPECT_FALSE(cloud.has_alpha);
  for (size_t i = 0; i < cloud.positions.size(); ++i) {
    ASSERT_NEAR(sphere.Distance(cloud.positions[i]), sphere.radius, 1e-5) << i;
    // The colour came from the same point: recomputing it can differ by one step at most (float depth).
    const Rgba8 expected = sphere.Colour(cloud.positions[i]);
    for (int a = 0; a < 4; ++a) ASSERT_NEAR(cloud.colours[i][a], expected[a], 1) << i;
  }
}

TEST(DibrTest, WriteLoadRoundTripKeepsColoursAndDepthsWithinOneQuantum) {
  const Sphere sphere;
  const DibrRig rig = SphereRig(TwoCameras(sphere), sphere);
  TempFolder folder;
  ASSERT_TRUE(WriteDibrRig(folder.str(), rig).ok());
  EXPECT_TRUE(fs::exists(folder / "rig.json"));
  EXPECT_TRUE(fs::exists(folder / "colour_000.png"));
  EXPECT_TRUE(fs::exists(folder / "depth_001.png"));
  const auto loaded = LoadDibrRig(folder / "rig.json");
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  ASSERT_EQ(loaded->cameras, rig.cameras);
  ASSERT_EQ(loaded->colours.size(), 2u);
  size_t points = 0;
  for (size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(loaded->colours[k], rig.colours[k]);  // exact, transparent background included
    const Camera& c = rig.cameras[k];
    const double quantum = (static_cast<double>(c.far_plane) - c.near_plane) / 65535;
    ASSERT_EQ(loaded->depths[k].size(), rig.depths[k].size());
    double worst = 0;
    for (size_t i = 0; i < rig.depths[k].size(); ++i) {
      const float want = rig.depths[k][i], got = loaded->depths[k][i];
      ASSERT_EQ(IsSurfaceDepth(c, got), IsSurfaceDepth(c, want)) << i;
      if (!IsSurfaceDepth(c, want)) {
        ASSERT_EQ(got, kInf);
        continue;
      }
      worst = std::max(worst, std::abs(static_cast<double>(got) - want));
      ++points;
    }
    EXPECT_LE(worst, 0.5 * quantum + 1e-6);
    EXPECT_GT(worst, 0.05 * quantum);  // the depths really went through 16 bits
  }
  // Back-projected from the loaded rig, the points stay on the sphere within one quantum.
  const PointCloud cloud = BackProjectDibr(*loaded);
  ASSERT_EQ(cloud.positions.size(), points);
  const double quantum = 5.0 / 65535;  // the larger of the two cameras' quanta (far - near = 5 and 4)
  for (const auto& p : cloud.positions) {
    ASSERT_NEAR(sphere.Distance(p), sphere.radius, quantum + 1e-6);
  }
  // Writing the loaded rig again gives the same files' content back (a fixed point after one quantization).
  TempFolder again;
  ASSERT_TRUE(WriteDibrRig(again.str(), *loaded).ok());
  const auto reloaded = LoadDibrRig(again / "rig.json");
  ASSERT_TRUE(reloaded.ok());
  EXPECT_EQ(reloaded->depths, loaded->depths);
}

TEST(DibrTest, SixteenBitDepthMappingByHand) {
  // One row: v = 0 (no surface), 1, 32768, 65535 on near 2, far 4.
  TempFolder folder;
  const uint16_t v[4] = {0, 1, 32768, 65535};
  WriteImage(folder / "d.png", 4, 1, {"Y"}, OIIO::TypeUInt16, v);
  const uint8_t rgb[12] = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120};
  WriteImage(folder / "c.png", 4, 1, {"R", "G", "B"}, OIIO::TypeUInt8, rgb);
  WriteText(folder / "rig.json",
            R"({"cameras": [{"nearPlane": 2, "farPlane": 4, "fieldOfView": [4, 1], "colour": "c.png",
                             "depth": "d.png"}]})");
  const auto rig = LoadDibrRig(folder / "rig.json");
  ASSERT_TRUE(rig.ok()) << rig.status().ToString();
  EXPECT_EQ(rig->cameras[0].width, 4u);  // taken from the image
  EXPECT_EQ(rig->cameras[0].height, 1u);
  EXPECT_EQ(rig->depths[0][0], kInf);
  EXPECT_EQ(rig->depths[0][1], static_cast<float>(2 + 2.0 * (1 / 65535.0)));
  EXPECT_EQ(rig->depths[0][2], static_cast<float>(2 + 2.0 * (32768 / 65535.0)));
  EXPECT_EQ(rig->depths[0][3], 4.0f);
  EXPECT_EQ(rig->colours[0].rgba,
            (std::vector<uint8_t>{10, 20, 30, 255, 40, 50, 60, 255, 70, 80, 90, 255, 100, 110, 120, 255}));
  // Orthographic default frame: pixel 1's centre is x = -2 + 1.5, at depth 2 + 2/65535 in front of z = 10.
  const PointCloud cloud = BackProjectDibr(*rig);
  ASSERT_EQ(cloud.positions.size(), 3u);
  EXPECT_NEAR(cloud.positions[0][0], -0.5, 1e-12);
  EXPECT_NEAR(cloud.positions[0][1], 0.0, 1e-12);
  EXPECT_NEAR(cloud.positions[0][2], 10 - rig->depths[0][1], 1e-12);
  EXPECT_EQ(cloud.colours[0], (Rgba8{40, 50, 60, 255}));
}

TEST(DibrTest, EightBitDepthAndGreyColour) {
  TempFolder folder;
  const uint8_t v[3] = {0, 51, 255};
  WriteImage(folder / "d.png", 3, 1, {"Y"}, OIIO::TypeUInt8, v);
  const uint8_t grey[3] = {7, 128, 250};
  WriteImage(folder / "c.png", 3, 1, {"Y"}, OIIO::TypeUInt8, grey);
  WriteText(
      folder / "rig.json",
      R"({"cameras": [{"nearPlane": 1, "farPlane": 6, "width": 3, "color": "c.png", "depth": "d.png"}]})");
  const auto rig = LoadDibrRig(folder / "rig.json");
  ASSERT_TRUE(rig.ok()) << rig.status().ToString();
  EXPECT_EQ(rig->depths[0], (std::vector<float>{kInf, 2.0f, 6.0f}));  // 1 + 5 * 51 / 255 = 2
  EXPECT_EQ(rig->colours[0].rgba,
            (std::vector<uint8_t>{7, 7, 7, 255, 128, 128, 128, 255, 250, 250, 250, 255}));
}

TEST(DibrTest, FloatExrDepthLoadsExactly) {
  TempFolder folder;
  // Channel "G" is a decoy; the depth is the channel named Z. near 2, far 8.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> z = {2.0f,  3.14159f, 8.0f,   7.999f, kInf, nan,
                                -3.0f, 0.0f,     1.999f, 8.001f, 5.5f, 2.5f};
  std::vector<float> gz;
  for (float d : z) {
    gz.push_back(123.0f);
    gz.push_back(d);
  }
  WriteImage(folder / "depth.exr", 4, 3, {"G", "Z"}, OIIO::TypeFloat, gz.data());
  // Colour as float RGB, clamped to [0, 1] and rounded: -0.5 -> 0, 0.5 -> 128, 2 -> 255, 0.2 -> 51.
  std::vector<float> rgb;
  for (int i = 0; i < 12; ++i) {
    rgb.insert(rgb.end(), {-0.5f, 0.5f, 2.0f});
  }
  rgb[30] = 0.2f;  // pixel 10, red
  WriteImage(folder / "colour.exr", 4, 3, {"R", "G", "B"}, OIIO::TypeFloat, rgb.data());
  WriteText(folder / "rig.json", R"({"cameras": [{"nearPlane": 2, "farPlane": 8, "width": 4, "height": 3,
                                     "colour": "colour.exr", "depth": "depth.exr"}]})");
  const auto rig = LoadDibrRig(folder / "rig.json");
  ASSERT_TRUE(rig.ok()) << rig.status().ToString();
  const std::vector<float> expected = {2.0f, 3.14159f, 8.0f, 7.999f, kInf, kInf,
                                       kInf, kInf,     kInf, kInf,   5.5f, 2.5f};
  EXPECT_EQ(rig->depths[0], expected);
  EXPECT_EQ(rig->colours[0].at(0, 0)[0], 0);
  EXPECT_EQ(rig->colours[0].at(0, 0)[1], 128);
  EXPECT_EQ(rig->colours[0].at(0, 0)[2], 255);
  EXPECT_EQ(rig->colours[0].at(0, 0)[3], 255);
  EXPECT_EQ(rig->colours[0].at(2, 2)[0], 51);
  EXPECT_EQ(BackProjectDibr(*rig).positions.size(), 6u);
}

TEST(DibrTest, AlphaZeroPixelsDropOutAndPartialAlphaSurvivesExactly) {
  const Sphere sphere;
  DibrRig rig = SphereRig({OrthoLookingAt(sphere, {0, 0, -1}, 32, 2.5f)}, sphere);
  const size_t surface = SurfaceCount(rig, 0);
  ASSERT_GT(surface, 300u);
  // Clear alpha on every third surface pixel (depth stays valid); give others alpha 128 and 1.
  size_t cleared = 0, seen = 0;
  for (size_t i = 0; i < rig.depths[0].size(); ++i) {
    if (!IsSurfaceDepth(rig.cameras[0], rig.depths[0][i])) continue;
    uint8_t& alpha = rig.colours[0].rgba[i * 4 + 3];
    if (seen % 3 == 0) {
      alpha = 0;
      ++cleared;
    } else if (seen % 3 == 1) {
      alpha = seen % 2 ? 128 : 1;
    }
    ++seen;
  }
  const PointCloud cloud = BackProjectDibr(rig);
  EXPECT_EQ(cloud.positions.size(), surface - cleared);
  EXPECT_TRUE(cloud.has_alpha);
  for (const Rgba8& c : cloud.colours) ASSERT_NE(c[3], 0);

  TempFolder folder;
  ASSERT_TRUE(WriteDibrRig(folder.str(), rig).ok());
  const auto loaded = LoadDibrRig(folder / "rig.json");
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  // Not premultiplied on either side: colour under alpha 1 and 128 comes back as written.
  EXPECT_EQ(loaded->colours[0], rig.colours[0]);
  EXPECT_EQ(BackProjectDibr(*loaded).positions.size(), surface - cleared);
}

TEST(DibrTest, VoxelizeSixViewsCoversTheSphereSurface) {
  const Sphere sphere;
  std::vector<Camera> cameras;
  constexpr uint32_t kPixels = 160;  // 0.014 world units a pixel, against voxels of 0.031
  for (int a = 0; a < 3; ++a) {
    for (int s : {-1, 1}) {
      Vec3 d = {0, 0, 0};
      d[a] = s;
      cameras.push_back(OrthoLookingAt(sphere, d, kPixels, 2.2f));
    }
  }
  const DibrRig rig = SphereRig(cameras, sphere);
  constexpr uint32_t kR = 64;
  const auto voxels = VoxelizeDibr(rig, kR);
  ASSERT_TRUE(voxels.ok()) << voxels.status().ToString();
  EXPECT_EQ(voxels->resolution, kR);
  EXPECT_EQ(voxels->colours.size(), voxels->codes.size());
  // Six views reach every side, so the points' bounds are the sphere's box within a pixel or so.
  EXPECT_NEAR(voxels->mapping.scale, 2.0 * sphere.radius / kR, 0.02 * 2.0 / kR);
  // Reference: the voxels whose closed box the sphere surface meets (min distance <= r <= max distance).
  const CubeMapping& m = voxels->mapping;
  auto meets = [&](uint32_t x, uint32_t y, uint32_t z, double slack) {
    const uint32_t idx[3] = {x, y, z};
    double lo = 0, hi = 0;
    for (int a = 0; a < 3; ++a) {
      const double b0 = m.origin[a] + idx[a] * m.scale, b1 = b0 + m.scale, c = sphere.centre[a];
      const double near = c < b0 ? b0 - c : (c > b1 ? c - b1 : 0.0);
      const double far = std::max(std::abs(c - b0), std::abs(c - b1));
      lo += near * near;
      hi += far * far;
    }
    return std::sqrt(lo) <= sphere.radius + slack && std::sqrt(hi) >= sphere.radius - slack;
  };
  uint64_t reference = 0;
  for (uint32_t z = 0; z < kR; ++z) {
    for (uint32_t y = 0; y < kR; ++y) {
      for (uint32_t x = 0; x < kR; ++x) reference += meets(x, y, z, 0) ? 1 : 0;
    }
  }
  // About 1.5 x 4 pi (R/2)^2 for a sphere of diameter R voxels.
  EXPECT_GT(reference, 15000u);
  EXPECT_LT(reference, 22000u);
  for (uint64_t code : voxels->codes) {
    Voxel v;
    MortonDecode(code, v.x, v.y, v.z);
    ASSERT_TRUE(meets(v.x, v.y, v.z, 1e-5)) << v.x << " " << v.y << " " << v.z;
  }
  // Every voxel found is on the surface, and most surface voxels are found: the ones missed are those the
  // sphere clips at a corner, between the pixel rays (83% here; 99.8% with 1280-pixel views).
  EXPECT_GT(voxels->codes.size(), reference * 80 / 100) << reference;
  EXPECT_LE(voxels->codes.size(), reference);
}

TEST(DibrTest, InconsistentRigsAreRejected) {
  const Sphere sphere;
  DibrRig rig = SphereRig(TwoCameras(sphere), sphere);
  EXPECT_TRUE(CheckDibrRig(rig).ok());
  EXPECT_EQ(VoxelizeDibr(rig, 0).status().code(), StatusCode::kInvalidArgument);
  DibrRig short_depth = rig;
  short_depth.depths[1].pop_back();
  EXPECT_EQ(CheckDibrRig(short_depth).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(
      CheckDibrRig(short_depth).message(),
      "DIBR rig camera 1: camera is 80x60 but its colour image is 80x60 (19200 bytes) and its depth image "
      "has 4799 values");
  EXPECT_EQ(BackProjectDibr(short_depth).positions.size(), SurfaceCount(rig, 0));  // camera 1 left out
  EXPECT_FALSE(WriteDibrRig(testing::TempDir() + "/oic_never_written", short_depth).ok());
  DibrRig missing = rig;
  missing.colours.pop_back();
  EXPECT_EQ(CheckDibrRig(missing).message(), "DIBR rig has 2 cameras but 1 colour images and 2 depth images");
  DibrRig bad_camera = rig;
  bad_camera.cameras[0].far_plane = 1;
  EXPECT_EQ(CheckDibrRig(bad_camera).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(VoxelizeDibr(bad_camera, 16).status().code(), StatusCode::kInvalidArgument);
}

// A valid one-camera rig in a folder, for breaking one piece at a time.
struct SmallRig {
  TempFolder folder;
  SmallRig() {
    const uint16_t v[6] = {0, 100, 200, 300, 400, 500};
    WriteImage(folder / "d.png", 3, 2, {"Y"}, OIIO::TypeUInt16, v);
    const uint8_t rgb[18] = {};
    WriteImage(folder / "c.png", 3, 2, {"R", "G", "B"}, OIIO::TypeUInt8, rgb);
  }
  std::string Rig(const std::string& members,
                  const std::string& planes = R"("nearPlane": 1, "farPlane": 2)") {
    WriteText(folder / "rig.json", R"({"cameras": [{)" + planes + ", " + members + "}]}");
    return folder / "rig.json";
  }
};

TEST(DibrTest, LoadErrorsNameTheFile) {
  SmallRig rig;
  const std::string ok = rig.Rig(R"("colour": "c.png", "depth": "d.png")");
  ASSERT_TRUE(LoadDibrRig(ok).ok()) << LoadDibrRig(ok).status().ToString();

  auto expect = [](const StatusOr<DibrRig>& r, StatusCode code, const std::string& message) {
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), code) << r.status().ToString();
    EXPECT_EQ(r.status().message(), message);
  };
  const std::string missing_rig = rig.folder / "nope.json";
  expect(LoadDibrRig(missing_rig), StatusCode::kIoError,
         "cannot open '" + missing_rig + "': No such file or directory");

  const std::string path = rig.folder / "rig.json";
  const std::string c_png = rig.folder / "c.png", d_png = rig.folder / "d.png";
  expect(LoadDibrRig(rig.Rig(R"("colour": "x.png", "depth": "d.png")")), StatusCode::kIoError,
         "'" + path + "': camera 0: colour image '" + (rig.folder / "x.png") + "': no such file");
  expect(LoadDibrRig(rig.Rig(R"("colour": "c.png")")), StatusCode::kInvalidArgument,
         "'" + path + "': camera 0: missing depth");
  expect(LoadDibrRig(rig.Rig(R"("colour": "c.png", "depth": "d.png", "width": 4)")),
         StatusCode::kInvalidArgument,
         "'" + path + "': camera 0: colour image '" + c_png + "': is 3x2 but the camera says 4x?");
  expect(LoadDibrRig(rig.Rig(R"("colour": "c.png", "depth": "d.png")", R"("nearPlane": 3, "farPlane": 2)")),
         StatusCode::kInvalidArgument, "'" + path + "': camera 0: nearPlane 3 must be less than farPlane 2");

  WriteText(rig.folder / "junk.png", "this is not a PNG");
  const auto junk = LoadDibrRig(rig.Rig(R"("colour": "c.png", "depth": "junk.png")"));
  ASSERT_FALSE(junk.ok());
  EXPECT_EQ(junk.status().code(), StatusCode::kIoError);
  EXPECT_TRUE(junk.status().message().starts_with("'" + path + "': camera 0: depth image '" +
                                                  (rig.folder / "junk.png") + "': cannot read image: "))
      << junk.status().message();

  const uint16_t wide[8] = {};
  WriteImage(rig.folder / "wide.png", 4, 2, {"Y"}, OIIO::TypeUInt16, wide);
  expect(LoadDibrRig(rig.Rig(R"("colour": "c.png", "depth": "wide.png")")), StatusCode::kInvalidArgument,
         "'" + path + "': camera 0: depth image '" + (rig.folder / "wide.png") +
             "': is 4x2 but the colour image is 3x2");

  const uint32_t u32[6] = {};
  WriteImage(rig.folder / "d32.tif", 3, 2, {"Y"}, OIIO::TypeDesc::UINT32, u32);
  expect(LoadDibrRig(rig.Rig(R"("colour": "c.png", "depth": "d32.tif")")), StatusCode::kInvalidArgument,
         "'" + path + "': camera 0: depth image '" + (rig.folder / "d32.tif") +
             "': has uint samples; depth needs 8- or 16-bit unsigned integers or floats");

  rig.Rig(R"("colour": "c.png", "depth": "d.png")");  // `ok` again
  DecodeLimits limits;
  limits.max_image_pixels = 5;
  expect(
      LoadDibrRig(ok, limits), StatusCode::kLimitExceeded,
      "'" + path + "': camera 0: colour image '" + c_png + "': image of 3x2 pixels exceeds the limit of 5");
  limits = {};
  limits.max_images = 0;
  expect(LoadDibrRig(ok, limits), StatusCode::kLimitExceeded,
         "'" + path + "': 1 cameras exceed the limit of 0");
  limits = {};
  limits.max_memory_bytes = 47;
  expect(LoadDibrRig(ok, limits), StatusCode::kLimitExceeded,
         "'" + path + "': camera 0: the rig's images need more than the memory limit of 47 bytes");
  limits.max_memory_bytes = 48;  // 6 pixels at 8 bytes
  EXPECT_TRUE(LoadDibrRig(ok, limits).ok());

  WriteText(path, "{\"cameras\": [");
  const auto malformed = LoadDibrRig(path);
  ASSERT_FALSE(malformed.ok());
  EXPECT_EQ(malformed.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(malformed.status().message().starts_with("'" + path + "': malformed JSON: "))
      << malformed.status().message();
  WriteText(path, "{\"cameras\": []}");
  expect(LoadDibrRig(path), StatusCode::kInvalidArgument, "'" + path + "': the rig has no cameras");
}

TEST(DibrTest, ImagePathsResolveAgainstTheRigFolder) {
  SmallRig rig;
  fs::create_directories(rig.folder / "sub");
  fs::rename(rig.folder / "c.png", rig.folder / "sub/c.png");
  // Relative to the rig file's folder, not the working directory; absolute paths are kept.
  const std::string path = rig.Rig(R"("colour": "sub/c.png", "depth": )" + Quote(rig.folder / "d.png"));
  const auto loaded = LoadDibrRig(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ(loaded->depths[0][1], static_cast<float>(1 + 1.0 * (100 / 65535.0)));
}

// The example in docs/dibr-rig.md is a valid rig whose cameras look where the text says.
TEST(DibrTest, DocumentedExampleParses) {
  std::ifstream in(std::string(OIC_SOURCE_DIR) + "/docs/dibr-rig.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t begin = doc.find("```json\n"), end = doc.find("```", begin + 8);
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  CameraJsonExtension extension;
  extension.string_keys = {{"colour", "color"}, {"depth"}};
  extension.size_optional = true;
  const auto entries =
      ParseCameraEntriesJson(doc.substr(begin + 8, end - begin - 8), "dibr-rig.md", extension);
  ASSERT_TRUE(entries.ok()) << entries.status().ToString();
  ASSERT_EQ(entries->size(), 2u);
  const Vec3 expected[2] = {{0, -1, 0}, {-1, 0, 0}};
  for (size_t k = 0; k < 2; ++k) {
    Camera c = (*entries)[k].camera;
    if (c.width == 0) c.width = c.height = 8;
    const Vec3 f = CameraModel(c).forward();
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(f[a], expected[k][a], 1e-6) << k;
  }
  EXPECT_EQ((*entries)[1].strings, (std::vector<std::string>{"views/right.jpg", "views/right_depth.exr"}));
}

}  // namespace
}  // namespace oic
