// The preprocessed normals (renderer/preprocess.h, step 3) against the truth, with box6, sphere:24 and no
// reference images (issue 14): meshes voxelized, their OctreeImage built and preprocessed in process (the
// normals depend on the octree and the images' alpha only, which the bitstream keeps exactly), and every
// voxel's normal compared with the surface it came from.
//
// The error of a voxel is the unsigned angle (a normal and its opposite count alike) between its normal and
// the normals of the mesh's triangles within half a voxel diagonal of its centre, the smallest over them (a
// voxel touches the surface, so the nearest triangle is always among them). Sharp edges: a voxel that
// straddles one touches the triangles of both sides, and any normal between theirs is as right as the
// ones of the sides (the edge rounded off inside the voxel), so where two of those triangles' normals are
// 60 degrees or more apart the arc between them counts too. Smaller differences (the bunny's scan noise) get
// no such allowance. Orientation is checked apart: the fraction of voxels whose normal points into the
// surface. Procedural shapes have analytic normals.
//
// Each test bounds figures a margin above the ones measured when it was written (in the comments, with the
// figures of the rule before the geometric normals, which fails every test here).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "codec/ingest/mesh_import.h"
#include "codec/ingest/procedural.h"
#include "codec/ingest/voxelizer.h"
#include "codec/views/octree_image_builder.h"
#include "codec/views/rasterizer.h"
#include "renderer/frame_renderer.h"
#include "renderer/preprocess.h"
#include "renderer/view_camera.h"

namespace oic {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

Vec3 ToVec3(const std::array<float, 3>& p) { return {p[0], p[1], p[2]}; }
Vec3 Add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 Scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3 Unit(const std::array<int16_t, 3>& v) { return Normalized({double(v[0]), double(v[1]), double(v[2])}); }

// The point of triangle abc nearest p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = Sub(b, a), ac = Sub(c, a), ap = Sub(p, a);
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = Sub(p, b);
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return Add(a, Scale(ab, d1 / (d1 - d3)));
  const Vec3 cp = Sub(p, c);
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return Add(a, Scale(ac, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return Add(b, Scale(Sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double denom = 1 / (va + vb + vc);
  return Add(a, Add(Scale(ab, vb * denom), Scale(ac, vc * denom)));
}

// The mesh's triangles in a uniform grid of cells two voxels wide, each in every cell its bounding box
// widened by `radius` meets: the cell of a point lists every triangle within `radius` of it.
class TriangleGrid {
 public:
  TriangleGrid(const Mesh& mesh, const CubeMapping& mapping, uint32_t resolution, double radius)
      : mesh_(mesh),
        origin_(mapping.origin),
        cell_(2 * mapping.scale),
        cells_((resolution + 1) / 2 + 1),
        radius_(radius) {
    lists_.resize(size_t{cells_} * cells_ * cells_);
    for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      std::array<int, 3> lo, hi;
      for (int k = 0; k < 3; ++k) {
        double low = 1e300, high = -1e300;
        for (uint32_t v : mesh.triangles[t]) {
          low = std::min(low, double{mesh.positions[v][k]});
          high = std::max(high, double{mesh.positions[v][k]});
        }
        lo[k] = Cell(low - radius, k);
        hi[k] = Cell(high + radius, k);
      }
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int x = lo[0]; x <= hi[0]; ++x) lists_[Index(x, y, z)].push_back(t);
    }
  }

  // The unit normals of the triangles within the radius of p (counter-clockwise from outside: outward).
  std::vector<Vec3> NormalsNear(const Vec3& p) const {
    std::vector<Vec3> out;
    for (uint32_t t : lists_[Index(Cell(p[0], 0), Cell(p[1], 1), Cell(p[2], 2))]) {
      const auto& tri = mesh_.triangles[t];
      const Vec3 a = ToVec3(mesh_.positions[tri[0]]), b = ToVec3(mesh_.positions[tri[1]]),
                 c = ToVec3(mesh_.positions[tri[2]]);
      const Vec3 d = Sub(p, ClosestPointOnTriangle(p, a, b, c));
      const Vec3 n = Normalized(Cross(Sub(b, a), Sub(c, a)));
      if (Dot(d, d) <= radius_ * radius_ && Dot(n, n) > 0) out.push_back(n);
    }
    return out;
  }

 private:
  int Cell(double v, int axis) const {
    return static_cast<int>(std::clamp(std::floor((v - origin_[axis]) / cell_), 0.0, double(cells_ - 1)));
  }
  size_t Index(int x, int y, int z) const { return (size_t(z) * cells_ + size_t(y)) * cells_ + size_t(x); }

  const Mesh& mesh_;
  Vec3 origin_;
  double cell_;
  uint32_t cells_;
  double radius_;
  std::vector<std::vector<uint32_t>> lists_;
};

// The angle in degrees from unit vector n to the great-circle arc from a to b (unit, not opposite).
double AngleToArc(const Vec3& n, const Vec3& a, const Vec3& b) {
  const double to_ends =
      std::min(std::acos(std::clamp(Dot(n, a), -1.0, 1.0)), std::acos(std::clamp(Dot(n, b), -1.0, 1.0)));
  const Vec3 c = Normalized(Cross(a, b));
  const double off = Dot(n, c);
  const Vec3 p = Sub(n, Scale(c, off));  // n projected onto the arc's plane
  const bool between = Dot(Cross(a, p), c) >= 0 && Dot(Cross(p, b), c) >= 0 && Dot(p, Add(a, b)) > 0;
  return (between ? std::min(to_ends, std::asin(std::min(1.0, std::abs(off)))) : to_ends) / kDegree;
}

// Degrees from n to the nearest of the truth's normals, or of the arcs across a sharp edge between two.
double SignedError(const Vec3& n, const std::vector<Vec3>& truth) {
  double best = 180;
  for (size_t i = 0; i < truth.size(); ++i) {
    best = std::min(best, std::acos(std::clamp(Dot(n, truth[i]), -1.0, 1.0)) / kDegree);
    for (size_t j = i + 1; j < truth.size(); ++j) {
      if (Dot(truth[i], truth[j]) <= std::cos(60 * kDegree))
        best = std::min(best, AngleToArc(n, truth[i], truth[j]));
    }
  }
  return best;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<ptrdiff_t>(i), v.end());
  return v[i];
}

enum class Rig { kBox6, kSphere24, kNoImages };
const char* RigName(Rig rig) {
  return rig == Rig::kBox6 ? "box6" : rig == Rig::kSphere24 ? "sphere:24" : "no images";
}

struct Prepared {
  CubeMapping mapping;
  RenderModel model;
  std::vector<Voxel> voxels;  // Morton order: voxel i is node model.voxel_begin() + i
};

Prepared Prepare(const Mesh& mesh, uint32_t resolution, Rig rig) {
  Prepared p;
  p.mapping = FitCubeMapping(Bounds(mesh), resolution);
  Scene scene;
  StatusOr<VoxelSet> voxels = VoxelizeMesh(mesh, resolution, p.mapping);
  EXPECT_TRUE(voxels.ok()) << voxels.status().ToString();
  if (!voxels.ok()) return p;
  scene.voxels = std::move(voxels).value();
  scene.mesh = mesh;
  ViewOptions views;  // box6 by default, unlit views
  views.images = rig != Rig::kNoImages;
  if (rig == Rig::kSphere24) views.rig = RigSpec{RigSpec::Kind::kSphere, 24, ""};
  StatusOr<OctreeImage> object = BuildOctreeImage(scene, views);
  EXPECT_TRUE(object.ok()) << object.status().ToString();
  if (!object.ok()) return p;
  StatusOr<RenderModel> model = PreprocessOctreeImage(*object);
  EXPECT_TRUE(model.ok()) << model.status().ToString();
  if (!model.ok()) return p;
  p.model = std::move(model).value();
  p.voxels = object->bvo.ToVoxels();
  return p;
}

// The shared meshes, read once for all the tests; nullptr (and the test skipped) when absent.
const Mesh* SharedMesh(const std::string& file) {
  static std::map<std::string, Mesh> meshes;
  if (auto it = meshes.find(file); it != meshes.end()) return &it->second;
  const std::string path = std::string(OIC_SHARED_MODELS_DIR) + "/" + file;
  if (!std::filesystem::exists(path)) return nullptr;
  StatusOr<Mesh> mesh = ImportMeshFile(path);
  EXPECT_TRUE(mesh.ok()) << mesh.status().ToString();
  if (!mesh.ok()) return nullptr;
  return &meshes.emplace(file, std::move(mesh).value()).first->second;
}

// The bunny's models are used by two tests: built once.
constexpr uint32_t kResolution = 128;
const Prepared& PreparedModel(const std::string& file, const Mesh& mesh, Rig rig) {
  static std::map<std::pair<std::string, Rig>, Prepared> cache;
  const auto key = std::make_pair(file, rig);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  return cache.emplace(key, Prepare(mesh, kResolution, rig)).first->second;
}

// The truth at a point: the outward normals to compare with (empty where there is no truth).
using TruthFn = std::function<std::vector<Vec3>(const Vec3& centre)>;

struct Errors {
  double median = 0, p99 = 0;  // degrees, unsigned
  double inwards = 0;          // the fraction of nodes whose normal points into the surface
  size_t count = 0;
};

// The errors of the nodes of level `level` (their coordinates: the voxels' shifted, in Morton order too).
Errors MeasureLevel(const Prepared& p, int level, const TruthFn& truth) {
  const int up = p.model.depth - level;
  const double side = p.mapping.scale * (1 << up);
  std::vector<double> errors;
  size_t inwards = 0;
  uint64_t id = p.model.level_begin[static_cast<size_t>(level)] - 1;
  Voxel last{UINT32_MAX, 0, 0};
  for (const Voxel& v : p.voxels) {
    const Voxel c{v.x >> up, v.y >> up, v.z >> up};
    if (c == last) continue;
    last = c;
    ++id;
    const Vec3 centre = Add(p.mapping.origin, Scale({c.x + 0.5, c.y + 0.5, c.z + 0.5}, side));
    const std::vector<Vec3> normals = truth(centre);
    if (normals.empty()) continue;
    const Vec3 n = Unit(p.model.shade[id].normal);
    const double error = SignedError(n, normals);
    errors.push_back(std::min(error, SignedError(Scale(n, -1), normals)));
    inwards += error > 90;
  }
  Errors e;
  e.count = errors.size();
  e.median = Percentile(errors, 0.5);
  e.p99 = Percentile(errors, 0.99);
  e.inwards = e.count > 0 ? double(inwards) / double(e.count) : 0;
  return e;
}

void Report(const std::string& label, const Errors& e) {
  std::printf("%s: %zu nodes, median %.2f, p99 %.2f deg, %.3f%% facing inwards\n", label.c_str(), e.count,
              e.median, e.p99, 100 * e.inwards);
}

struct Bounds3 {
  double median, p99, inwards;
};

// Voxels and the level above them against the mesh's triangles, for every rig.
void CheckMeshNormals(const std::string& file, const Bounds3& voxels, const Bounds3& parents) {
  const Mesh* mesh = SharedMesh(file);
  if (mesh == nullptr) GTEST_SKIP() << file << " is not in " << OIC_SHARED_MODELS_DIR;
  const CubeMapping mapping = FitCubeMapping(Bounds(*mesh), kResolution);
  const double half_diagonal = mapping.scale * std::sqrt(3.0) / 2 * (1 + 1e-9);
  const TriangleGrid near_voxel(*mesh, mapping, kResolution, half_diagonal);
  const TriangleGrid near_parent(*mesh, mapping, kResolution, 2 * half_diagonal);
  const TruthFn voxel_truth = [&](const Vec3& c) { return near_voxel.NormalsNear(c); };
  const TruthFn parent_truth = [&](const Vec3& c) { return near_parent.NormalsNear(c); };
  for (Rig rig : {Rig::kBox6, Rig::kSphere24, Rig::kNoImages}) {
    const Prepared& p = PreparedModel(file, *mesh, rig);
    const std::string label = file + " R=" + std::to_string(kResolution) + " " + RigName(rig);
    const Errors v = MeasureLevel(p, p.model.depth, voxel_truth),
                 u = MeasureLevel(p, p.model.depth - 1, parent_truth);
    Report(label + " voxels", v);
    Report(label + " level L-1", u);
    EXPECT_EQ(v.count, p.voxels.size()) << label;  // every voxel has triangles within half its diagonal
    EXPECT_LE(v.median, voxels.median) << label;
    EXPECT_LE(v.p99, voxels.p99) << label;
    EXPECT_LE(v.inwards, voxels.inwards) << label;
    EXPECT_LE(u.median, parents.median) << label;
    EXPECT_LE(u.p99, parents.p99) << label;
    EXPECT_LE(u.inwards, parents.inwards) << label;
  }
}

// Measured (box6 / sphere:24 / no images): voxels median 2.64 / 3.49 / 2.65, p99 15.4 / 16.9 / 15.4 deg,
// 0.034 / 0.055 / 0.034 % inwards; level L-1 median 1.74 / 2.07 / 1.74, p99 9.5 / 10.6 / 9.5, 0.021 / 0.036 /
// 0.021 % inwards. Before: voxels p99 25.3 / 30.0 / 25.3, 0.49 / 0.13 / 0.48 % inwards.
TEST(NormalAccuracy, BunnyMatchesTheMesh) {
  CheckMeshNormals("stanford-bunny.obj", {5, 22, 0.001}, {5, 15, 0.001});
}

// Measured: voxels median 1.05 / 2.52 / 1.06, p99 24.1 / 27.8 / 24.2 deg, 0.002 / 0 / 0.002 % inwards; level
// L-1 median 0.89 / 1.99 / 0.90, p99 13.7 / 18.3 / 13.6, none inwards. Before: voxels p99 47.3 / 46.6 / 48.0,
// 0.11 / 0 / 0.11 % inwards.
TEST(NormalAccuracy, FandiskMatchesTheMesh) {
  CheckMeshNormals("fandisk.obj", {5, 35, 0.001}, {5, 25, 0.001});
}

// A sphere and a torus: analytic normals, every one facing out.
TEST(NormalAccuracy, SphereAndTorusMatchTheirAnalyticNormals) {
  const float major = 0.6f, minor = 0.3f;
  const struct {
    const char* name;
    Mesh mesh;
    std::function<Vec3(const Vec3&)> normal;
  } shapes[] = {
      {"sphere", MakeSphereMesh(128, 0.8f), [](const Vec3& p) { return Normalized(p); }},
      {"torus", MakeTorusMesh(128, 64, major, minor),
       [&](const Vec3& p) {
         const Vec3 ring = Scale(Normalized({p[0], p[1], 0}), major);  // the nearest point of the core circle
         return Normalized(Sub(p, ring));
       }},
  };
  for (const auto& shape : shapes) {
    for (Rig rig : {Rig::kBox6, Rig::kSphere24, Rig::kNoImages}) {
      const Prepared p = Prepare(shape.mesh, 96, rig);
      const TruthFn truth = [&](const Vec3& c) { return std::vector<Vec3>{shape.normal(c)}; };
      const Errors e = MeasureLevel(p, p.model.depth, truth);
      const std::string label = std::string(shape.name) + " R=96 " + RigName(rig);
      Report(label, e);
      // Measured: sphere median 0.79-0.84, p99 3.0-5.5; torus median 1.28-1.63, p99 5.4-5.9 deg; none
      // inwards. Before: the torus with box6 p99 24.9, without images 19.7 (its hole, which no box view sees
      // well).
      EXPECT_LE(e.median, 4.0) << label;
      EXPECT_LE(e.p99, 15.0) << label;
      EXPECT_EQ(e.inwards, 0.0) << label;
    }
  }
}

// Lit renders against the mesh rasterized with the same Lambert shading, from above, where the box views see
// the bunny's back and neck badly or only through the holes in its base: pixels much darker than the truth
// (by a quarter of the range), and the largest patch of them (counting pixels whose 3 x 3 neighbourhood is
// all dark, so that lines along depth edges and lone pixels do not make one). Pixels next to a depth edge of
// the truth are left out.
constexpr int kDarkMargin = 64;
struct DarkPixels {
  size_t compared = 0, dark = 0, largest_patch = 0;
};

DarkPixels FindDarkPixels(const RenderedView& truth, const RgbaImage& render, double depth_step) {
  const uint32_t w = render.width, h = render.height;
  enum : uint8_t { kOut, kCompared, kDark };
  std::vector<uint8_t> state(size_t{w} * h, kOut);
  DarkPixels out;
  for (uint32_t y = 1; y + 1 < h; ++y) {
    for (uint32_t x = 1; x + 1 < w; ++x) {
      const size_t i = size_t{y} * w + x;
      if (truth.colour.rgba[4 * i + 3] == 0 || render.rgba[4 * i + 3] == 0) continue;
      bool smooth = true;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          smooth &= std::abs(truth.depth[(size_t{y} + dy) * w + x + dx] - truth.depth[i]) <= 3 * depth_step;
        }
      }
      if (!smooth) continue;
      ++out.compared;
      const bool dark = render.rgba[4 * i + 1] + kDarkMargin < truth.colour.rgba[4 * i + 1];
      state[i] = dark ? kDark : kCompared;
      out.dark += dark;
    }
  }
  std::vector<uint8_t> core(state.size(), 0);
  for (uint32_t y = 1; y + 1 < h; ++y) {
    for (uint32_t x = 1; x + 1 < w; ++x) {
      bool all = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) all &= state[(size_t{y} + dy) * w + x + dx] == kDark;
      core[size_t{y} * w + x] = all;
    }
  }
  std::vector<size_t> stack;  // 4-connected patches of core pixels (none on the border)
  for (size_t start = 0; start < core.size(); ++start) {
    if (!core[start]) continue;
    size_t size = 0;
    core[start] = 0;
    stack = {start};
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      ++size;
      for (const size_t j : {i - 1, i + 1, i - w, i + w}) {
        if (core[j]) {
          core[j] = 0;
          stack.push_back(j);
        }
      }
    }
    out.largest_patch = std::max(out.largest_patch, size);
  }
  return out;
}

// Before the geometric normals: box6 and no images 0.9-3.1 % of the pixels dark, in patches of 35-55 pixels
// in three of the four views; sphere:24 up to 1.2 % and a patch of 15. Measured now: 0.18-0.63 % dark (single
// pixels and lines along the bunny's bumps, the mesh's facets against the voxels' smoother normals), no
// patch.
TEST(NormalAccuracy, LitBunnyFromAboveHasNoDarkPatches) {
  const Mesh* mesh = SharedMesh("stanford-bunny.obj");
  if (mesh == nullptr) GTEST_SKIP() << "stanford-bunny.obj is not in " << OIC_SHARED_MODELS_DIR;
  const Vec3 light = {0.3, 1.0, 0.2};
  Shading lambert;
  lambert.specular = true;  // the rasterizer's shaded mode: ambient + diffuse (n . l), no highlight here
  lambert.specular_strength = 0;
  lambert.light_direction = light;
  for (Rig rig : {Rig::kBox6, Rig::kSphere24, Rig::kNoImages}) {
    const Prepared& p = PreparedModel("stanford-bunny.obj", *mesh, rig);
    Mesh truth_mesh = *mesh;  // without images the renderer colours the shape grey 200 (preprocess.h)
    if (rig == Rig::kNoImages) truth_mesh.base_colour = {200, 200, 200, 255};
    const std::pair<double, double> views[] = {{60, 60}, {200, 45}, {0, 80}, {300, 50}};
    for (const auto& [azimuth, elevation] : views) {
      OrbitView orbit;
      orbit.azimuth_deg = azimuth;
      orbit.elevation_deg = elevation;
      orbit.width = orbit.height = 256;
      RenderOptions options;
      options.camera = OrbitCamera(BoundsOf(p.model), orbit);
      options.mode = {false, false, true};
      options.lights = {Light{false, light, {1, 1, 1}}};
      options.material = {lambert.ambient, lambert.diffuse, 0, 1};
      const RgbaImage render = FrameToRgba8(RenderFrame(p.model, options).value());
      const DarkPixels d =
          FindDarkPixels(RenderMesh(truth_mesh, options.camera, lambert), render, p.mapping.scale);
      const double fraction = double(d.dark) / double(std::max<size_t>(d.compared, 1));
      const std::string label = std::string(RigName(rig)) + " orbit:" + std::to_string(int(azimuth)) + "," +
                                std::to_string(int(elevation));
      std::printf("lit bunny %s: %zu pixels compared, %.2f%% dark, largest patch %zu\n", label.c_str(),
                  d.compared, 100 * fraction, d.largest_patch);
      EXPECT_GT(d.compared, 5000u) << label;
      EXPECT_LE(fraction, 0.01) << label;
      EXPECT_LE(d.largest_patch, 8u) << label;
    }
  }
}

}  // namespace
}  // namespace oic
