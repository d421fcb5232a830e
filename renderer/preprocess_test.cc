#include "renderer/preprocess.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "decoder/voxel_views.h"
#include "testing/test_shapes.h"

namespace oic {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// The view directions of six cameras around the cube's centre, in the order +X -X +Y -Y +Z -Z (the side the
// camera stands on; it looks the opposite way).
constexpr Vec3 kLookAlong[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};

Camera AxisCamera(uint32_t r, int i, bool orthographic, uint32_t image_size) {
  const Vec3& d = kLookAlong[i];
  const double c = r / 2.0;
  const double distance = orthographic ? c + 1 : 3.0 * r;
  Camera cam;
  cam.position = {static_cast<float>(c - d[0] * distance), static_cast<float>(c - d[1] * distance),
                  static_cast<float>(c - d[2] * distance)};
  cam.orientation = OrientationLookingAlong(d, std::abs(d[1]) > 0.5 ? Vec3{0, 0, 1} : Vec3{0, 1, 0});
  cam.orthographic = orthographic;
  if (orthographic) {
    cam.field_of_view = {static_cast<float>(r), static_cast<float>(r)};
    cam.near_plane = 0;
    cam.far_plane = static_cast<float>(r + 2);
  } else {
    const float fov = static_cast<float>(2.0 * std::asin(0.75 * r / distance));  // the cube's bounding sphere
    cam.field_of_view = {fov, fov};
    cam.near_plane = static_cast<float>(distance - r);
    cam.far_plane = static_cast<float>(distance + r);
  }
  cam.width = cam.height = image_size;
  return cam;
}

std::array<uint8_t, 4> CameraColour(size_t i) {
  return {static_cast<uint8_t>(20 + 40 * i), static_cast<uint8_t>(220 - 30 * i),
          static_cast<uint8_t>(97 * i % 256), 255};
}

ReferenceImage FilledImage(const Camera& camera, std::array<uint8_t, 4> colour) {
  ReferenceImage image;
  image.pixels = RgbaImage(camera.width, camera.height);
  for (size_t p = 0; p < image.pixels.pixel_count(); ++p) {
    std::copy(colour.begin(), colour.end(), &image.pixels.rgba[4 * p]);
  }
  return image;
}

OctreeImage SphereObject(uint32_t r, double radius, double half_thickness, bool orthographic,
                         uint32_t image_size) {
  OctreeImage object;
  object.bvo = SphereShell(r, radius, half_thickness);
  for (int i = 0; i < 6; ++i) {
    object.cameras.push_back(AxisCamera(r, i, orthographic, image_size));
    object.images.push_back(FilledImage(object.cameras.back(), CameraColour(static_cast<size_t>(i))));
  }
  return object;
}

Vec3 Unit(const std::array<int16_t, 3>& v) { return Normalized({double(v[0]), double(v[1]), double(v[2])}); }

// Parent id of every node (the root's is itself).
std::vector<uint64_t> Parents(const RenderModel& m) {
  std::vector<uint64_t> parent(m.node_count(), 0);
  for (uint64_t id = 0; id < m.first_child.size(); ++id) {
    const int count = std::popcount(m.child_mask[id]);
    for (int c = 0; c < count; ++c) parent[m.first_child[id] + static_cast<uint64_t>(c)] = id;
  }
  return parent;
}

std::span<const ViewSample> SamplesOf(const RenderModel& m, uint64_t id) {
  return std::span<const ViewSample>(m.samples).subspan(m.sample_begin[id],
                                                        m.sample_begin[id + 1] - m.sample_begin[id]);
}

TEST(SplatVoxelDepthTest, SphereDepthMatchesTheAnalyticSurface) {
  const uint32_t r = 64;
  const double radius = 28, c = r / 2.0;
  const Bvo bvo = SphereShell(r, radius, 0.87);
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  for (bool orthographic : {true, false}) {
    SCOPED_TRACE(orthographic ? "orthographic" : "perspective");
    const Camera camera = AxisCamera(r, 4, orthographic, orthographic ? r : 2 * r);  // on +Z, looking down -Z
    const CameraModel model(camera);
    const DepthMap map = SplatVoxelDepth(voxels, bvo.mapping(), camera);
    ASSERT_EQ(map.width, camera.width);
    ASSERT_EQ(map.depth.size(), size_t{camera.width} * camera.height);
    double max_error = 0, sum_error = 0;
    size_t inside = 0, finite = 0;
    for (uint32_t y = 0; y < map.height; ++y) {
      for (uint32_t x = 0; x < map.width; ++x) {
        const float d = map.depth[size_t{y} * map.width + x];
        if (std::isfinite(d)) ++finite;
        // The viewing ray of the pixel centre against the sphere: origin o, unit direction u.
        const Vec3 o = orthographic ? model.Unproject({x + 0.5, y + 0.5, 0.0}) : model.position();
        const Vec3 u =
            orthographic ? model.forward() : Normalized(Sub(model.Unproject({x + 0.5, y + 0.5, 1.0}), o));
        // The nearest voxel centres of the thin shell lie about half a voxel outside the sphere.
        const Vec3 oc = Sub(o, Vec3{c, c, c});
        const double outer = radius + 0.5;
        const double b = Dot(oc, u), disc = b * b - (Dot(oc, oc) - outer * outer);
        if (disc < 0) continue;
        const double hit = -b - std::sqrt(disc);
        const Vec3 point = {o[0] + hit * u[0], o[1] + hit * u[1], o[2] + hit * u[2]};
        // Well inside the silhouette, where the surface is less than 45 degrees from facing the camera.
        if (std::hypot(point[0] - c, point[1] - c) > outer * 0.7) continue;
        const double expected = Dot(Sub(point, model.position()), model.forward());
        ASSERT_TRUE(std::isfinite(d)) << x << "," << y;
        max_error = std::max(max_error, std::abs(d - expected));
        sum_error += std::abs(d - expected);
        ++inside;
      }
    }
    ASSERT_GT(inside, 1000u);
    EXPECT_LT(max_error, 1.0);                                // measured 0.60 (ortho), 0.91 (perspective)
    EXPECT_LT(sum_error / static_cast<double>(inside), 0.4);  // measured 0.25, 0.29
    // The silhouette covers the disc of the shell's outermost centres (radius + 0.87) and no more.
    const double distance = 3.0 * r, silhouette = radius + 0.87;
    const double disc_radius = orthographic
                                   ? silhouette
                                   : 0.5 * camera.width * std::tan(std::asin(silhouette / distance)) /
                                         std::tan(0.5 * camera.field_of_view[0]);
    const double disc_pixels = std::numbers::pi * disc_radius * disc_radius;
    EXPECT_NEAR(static_cast<double>(finite) / disc_pixels, 1.0, 0.05);  // measured 1.002, 1.024
  }
}

TEST(SmoothDepthMapTest, RemovesTheStaircaseOfATiltedPlane) {
  const uint32_t n = 96;
  const double a = 0.31, b = 0.17, z0 = 20.2;
  DepthMap map{n, n, std::vector<float>(size_t{n} * n)};
  auto plane = [&](uint32_t x, uint32_t y) { return a * (x + 0.5) + b * (y + 0.5) + z0; };
  for (uint32_t y = 0; y < n; ++y) {
    for (uint32_t x = 0; x < n; ++x)
      map.depth[size_t{y} * n + x] = static_cast<float>(std::floor(plane(x, y)) + 0.5);
  }
  auto rms = [&](const DepthMap& m) {
    double sum = 0;
    size_t count = 0;
    for (uint32_t y = 10; y < n - 10; ++y) {
      for (uint32_t x = 10; x < n - 10; ++x) {
        sum += std::pow(m.depth[size_t{y} * n + x] - plane(x, y), 2);
        ++count;
      }
    }
    return std::sqrt(sum / static_cast<double>(count));
  };
  const double before = rms(map);
  SmoothDepthMapAdaptively(map, 1.0, 8);
  const double after = rms(map);
  EXPECT_NEAR(before, 1 / std::sqrt(12.0), 0.02);                // uniform rounding error
  EXPECT_LT(after, before / 10.0) << before << " -> " << after;  // measured 0.289 -> 0.011
  // More passes take out more of it.
  SmoothDepthMapAdaptively(map, 1.0, 24);
  EXPECT_LT(rms(map), after * 0.75);
}

TEST(SmoothDepthMapTest, KeepsDiscontinuitiesAndEmptyPixels) {
  const uint32_t n = 64;
  DepthMap map{n, n, std::vector<float>(size_t{n} * n)};
  // Left half: a staircase plane near depth 20; right half: the same plane 8 spacings behind; a hole of empty
  // pixels. The plane rises across the step, so a pull from either side would show.
  auto truth = [&](uint32_t x, uint32_t y) {
    return 20.0 + 0.2 * (y + 0.5) + 0.25 * (x + 0.5) + (x >= n / 2 ? 8.0 : 0.0);
  };
  auto empty = [&](uint32_t x, uint32_t y) { return x >= 10 && x < 20 && y >= 40 && y < 50; };
  for (uint32_t y = 0; y < n; ++y) {
    for (uint32_t x = 0; x < n; ++x) {
      map.depth[size_t{y} * n + x] = empty(x, y) ? std::numeric_limits<float>::infinity()
                                                 : static_cast<float>(std::floor(truth(x, y)) + 0.5);
    }
  }
  const DepthMap original = map;
  SmoothDepthMapAdaptively(map, 1.0, 8);
  double worst_edge = 0;
  for (uint32_t y = 8; y < n - 8; ++y) {
    for (uint32_t x = 0; x < n; ++x) {
      const float d = map.depth[size_t{y} * n + x];
      if (empty(x, y)) {
        ASSERT_EQ(d, std::numeric_limits<float>::infinity());
        continue;
      }
      ASSERT_TRUE(std::isfinite(d));
      // Beside the step, a depth stays on its own side: within the staircase's rounding of its own plane.
      if (x == n / 2 - 1 || x == n / 2) worst_edge = std::max(worst_edge, std::abs(d - truth(x, y)));
      EXPECT_LE(std::abs(d - original.depth[size_t{y} * n + x]), 0.5f) << x << "," << y;
    }
  }
  // Measured 0.087 (the staircase left along the step, smoothed along one line only); a step blurred
  // across would be off by 1 or more.
  EXPECT_LT(worst_edge, 0.15);

  // A flat map with a step: nothing moves at all, not even beside the step.
  DepthMap flat{n, n, std::vector<float>(size_t{n} * n)};
  for (uint32_t y = 0; y < n; ++y) {
    for (uint32_t x = 0; x < n; ++x) flat.depth[size_t{y} * n + x] = x < n / 2 ? 10.0f : 20.0f;
  }
  const DepthMap flat_before = flat;
  SmoothDepthMapAdaptively(flat, 1.0, 8);
  for (size_t i = 0; i < flat.depth.size(); ++i) ASSERT_NEAR(flat.depth[i], flat_before.depth[i], 1e-5f);
}

// Mean and worst angle between the normal of every seen voxel and the sphere's radial direction.
void SphereNormalErrors(const RenderModel& m, std::span<const Voxel> centres, uint32_t r, double* mean,
                        double* worst, double* seen_fraction) {
  const double c = r / 2.0;
  double sum = 0;
  *worst = 0;
  size_t count = 0, voxels = 0;
  const uint64_t first = m.voxel_begin();
  for (uint64_t i = 0; i < centres.size(); ++i) {
    ++voxels;
    const NodeShade& s = m.shade[first + i];
    if (!(s.flags & kShadeSeen)) continue;
    const Vec3 radial = Normalized({centres[i].x + 0.5 - c, centres[i].y + 0.5 - c, centres[i].z + 0.5 - c});
    const double angle = std::acos(std::clamp(Dot(Unit(s.normal), radial), -1.0, 1.0));
    sum += angle;
    *worst = std::max(*worst, angle);
    ++count;
  }
  *mean = count > 0 ? sum / static_cast<double>(count) : 0;
  *seen_fraction = static_cast<double>(count) / static_cast<double>(voxels);
}

TEST(PreprocessTest, NormalsOfAVoxelizedSphereAreRadial) {
  const uint32_t r = 64;
  for (bool orthographic : {true, false}) {
    SCOPED_TRACE(orthographic ? "orthographic" : "perspective");
    const OctreeImage object = SphereObject(r, 28, 0.87, orthographic, orthographic ? r : 2 * r);
    const RenderModel m = PreprocessOctreeImage(object).value();
    double mean = 0, worst = 0, seen = 0;
    SphereNormalErrors(m, object.bvo.ToVoxels(), r, &mean, &worst, &seen);
    EXPECT_GT(seen, 0.9);  // measured 0.953, 0.947
    // Measured: orthographic mean 1.09 deg, worst 3.3; perspective (pixels 0.7 voxel) mean 2.20, worst 9.8.
    EXPECT_LT(mean, (orthographic ? 1.5 : 3.0) * kDegree) << mean / kDegree;
    EXPECT_LT(worst, (orthographic ? 5.0 : 13.0) * kDegree) << worst / kDegree;
    // Without smoothing the staircase shows.
    PreprocessOptions raw;
    raw.smoothing_iterations = 0;
    const RenderModel rough = PreprocessOctreeImage(object, raw).value();
    double rough_mean = 0, rough_worst = 0;
    SphereNormalErrors(rough, object.bvo.ToVoxels(), r, &rough_mean, &rough_worst, &seen);
    // Measured 7.2 and 7.2 deg: the plane fit stands in for the roughest view normals, but not for all.
    EXPECT_GT(rough_mean, mean * 2.5) << rough_mean / kDegree;
  }
}

TEST(PreprocessTest, GeometryOnlyObjectGetsNormalsFromFaceCameras) {
  const uint32_t r = 64;
  OctreeImage object = SphereObject(r, 28, 0.87, true, r);
  object.cameras.clear();
  object.images.clear();
  const RenderModel m = PreprocessOctreeImage(object).value();
  EXPECT_EQ(m.cameras.size(), 6u);
  double mean = 0, worst = 0, seen = 0;
  SphereNormalErrors(m, object.bvo.ToVoxels(), r, &mean, &worst, &seen);
  EXPECT_GT(seen, 0.9);
  EXPECT_LT(mean, 2.0 * kDegree) << mean / kDegree;
  for (uint64_t id = m.voxel_begin(); id < m.node_count(); ++id) {
    if (m.shade[id].flags & kShadeSeen) {
      ASSERT_EQ(m.shade[id].rgba, (std::array<uint8_t, 4>{200, 200, 200, 255}));
    }
  }
}

TEST(PreprocessTest, SamplesComeFromTheCamerasThatSeeTheVoxel) {
  const uint32_t r = 64;
  const double radius = 28, c = r / 2.0;
  const OctreeImage object = SphereObject(r, radius, 0.87, true, r);
  const RenderModel m = PreprocessOctreeImage(object).value();
  const std::vector<Voxel> voxels = object.bvo.ToVoxels();
  ASSERT_EQ(m.node_count() - m.voxel_begin(), voxels.size());
  size_t near_side = 0, near_seen = 0, two_cameras = 0;
  double facing_weight = 0, grazing_weight = 0;
  size_t facing = 0, grazing = 0;
  for (size_t i = 0; i < voxels.size(); ++i) {
    const uint64_t id = m.voxel_begin() + i;
    const double z = voxels[i].z + 0.5 - c;
    bool from_plus_z = false;
    for (const ViewSample& s : SamplesOf(m, id)) {
      ASSERT_LT(s.camera, 6);
      EXPECT_EQ(s.rgba, CameraColour(s.camera));
      EXPECT_GT(s.weight, 0.0f);
      EXPECT_LE(s.weight, 1.0f);
      // Orthographic: the direction is the camera's backward axis.
      const Vec3& d = kLookAlong[s.camera];
      EXPECT_EQ(s.direction, (std::array<int16_t, 3>{static_cast<int16_t>(-32767 * d[0]),
                                                     static_cast<int16_t>(-32767 * d[1]),
                                                     static_cast<int16_t>(-32767 * d[2])}));
      if (s.camera != 4) continue;  // the camera on the +Z side
      from_plus_z = true;
      // Significance: the surface faces it near the pole (cos θ > 0.9), is grazing near the equator.
      if (z > 0.9 * radius) {
        facing_weight += s.weight;
        ++facing;
      } else if (z < 0.4 * radius) {
        grazing_weight += s.weight;
        ++grazing;
      }
    }
    if (z < -0.5 * radius) {
      EXPECT_FALSE(from_plus_z) << "far-side voxel " << i << " seen from the near camera";
    }
    if (z > 0.7 * radius) {
      ++near_side;
      if (from_plus_z) ++near_seen;
    }
    const auto samples = SamplesOf(m, id);
    if (samples.size() == 2) {
      ++two_cameras;
      const NodeShade& shade = m.shade[id];
      EXPECT_EQ(shade.flags, kShadeSeen);
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(shade.rgba[a], std::min(samples[0].rgba[a], samples[1].rgba[a]));
        EXPECT_LE(shade.rgba[a], std::max(samples[0].rgba[a], samples[1].rgba[a]));
      }
      EXPECT_EQ(shade.rgba[3], 255);
    }
  }
  EXPECT_GT(static_cast<double>(near_seen) / static_cast<double>(near_side), 0.9);
  EXPECT_GT(two_cameras, 100u);
  ASSERT_GT(facing, 50u);
  ASSERT_GT(grazing, 50u);
  // Measured 0.72 (cos^2 θ > 0.81 times δ(ρ), which halves at ρ = 1 for the shell's inner layer) and 0.069
  // (cos^2 θ < 0.16).
  const double facing_mean = facing_weight / static_cast<double>(facing);
  const double grazing_mean = grazing_weight / static_cast<double>(grazing);
  EXPECT_GT(facing_mean, 0.6);
  EXPECT_LT(grazing_mean, 0.12);
  EXPECT_GT(facing_mean, 6 * grazing_mean);
}

TEST(PreprocessTest, TransparentPixelsGiveNoSamples) {
  const uint32_t r = 32;
  OctreeImage object = SphereObject(r, 13, 0.87, true, r);
  RgbaImage& image = object.images[4].pixels;  // the +Z camera; image x runs along world +X
  for (uint32_t y = 0; y < r; ++y) {
    for (uint32_t x = 0; x < r / 2; ++x) image.at(x, y)[3] = 0;
  }
  const RenderModel m = PreprocessOctreeImage(object).value();
  const std::vector<Voxel> voxels = object.bvo.ToVoxels();
  size_t right_seen = 0;
  for (size_t i = 0; i < voxels.size(); ++i) {
    for (const ViewSample& s : SamplesOf(m, m.voxel_begin() + i)) {
      if (s.camera != 4) continue;
      EXPECT_GE(voxels[i].x, r / 2);
      ++right_seen;
    }
  }
  EXPECT_GT(right_seen, 100u);
}

TEST(PreprocessTest, ModelLayoutFollowsTheOctree) {
  const uint32_t r = 32;
  const OctreeImage object = SphereObject(r, 13, 0.87, false, 48);
  const RenderModel m = PreprocessOctreeImage(object).value();
  const Bvo& bvo = object.bvo;
  EXPECT_EQ(m.resolution, r);
  EXPECT_EQ(m.depth, 5);
  EXPECT_EQ(m.mapping, bvo.mapping());
  EXPECT_EQ(m.cameras, object.cameras);
  ASSERT_EQ(m.level_begin.size(), 7u);
  for (int k = 0; k <= 5; ++k) EXPECT_EQ(m.level_begin[k + 1] - m.level_begin[k], bvo.LevelNodeCount(k));
  EXPECT_EQ(m.node_count(), m.level_begin.back());
  EXPECT_TRUE(std::equal(m.child_mask.begin(), m.child_mask.end(), bvo.nodes().begin(), bvo.nodes().end()));
  ASSERT_EQ(m.first_child.size(), m.voxel_begin());
  for (uint64_t id = 0; id + 1 < m.first_child.size(); ++id) {
    EXPECT_EQ(m.first_child[id + 1],
              m.first_child[id] + static_cast<uint64_t>(std::popcount(m.child_mask[id])));
  }
  EXPECT_EQ(m.first_child[0], 1u);
  EXPECT_EQ(m.first_child.back() + static_cast<uint64_t>(std::popcount(m.child_mask.back())), m.node_count());
  ASSERT_EQ(m.sample_begin.size(), m.node_count() + 1);
  EXPECT_EQ(m.sample_begin.front(), 0u);
  EXPECT_EQ(m.sample_begin.back(), m.samples.size());
  // Perspective cameras: a voxel's directions point at the camera positions.
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  for (size_t i = 0; i < voxels.size(); ++i) {
    const Vec3 centre = bvo.mapping().VoxelCentre(voxels[i]);
    for (const ViewSample& s : SamplesOf(m, m.voxel_begin() + i)) {
      const std::array<float, 3>& eye = object.cameras[s.camera].position;
      const Vec3 expected = Normalized(Sub(Vec3{eye[0], eye[1], eye[2]}, centre));
      EXPECT_GT(Dot(Unit(s.direction), expected), 1 - 1e-8) << 1 - Dot(Unit(s.direction), expected);
    }
  }
  for (uint64_t id = 0; id < m.node_count(); ++id) {
    ASSERT_LE(m.sample_begin[id], m.sample_begin[id + 1]);
    const auto samples = SamplesOf(m, id);
    for (size_t j = 1; j < samples.size(); ++j) EXPECT_LT(samples[j - 1].camera, samples[j].camera);
    EXPECT_EQ((m.shade[id].flags & kShadeSeen) != 0, !samples.empty());
  }
}

TEST(PreprocessTest, InnerNodesMergeTheirChildren) {
  const uint32_t r = 64;
  // A thick shell: its inner voxels are hidden from every camera.
  const OctreeImage object = SphereObject(r, 26, 2.5, true, r);
  const RenderModel m = PreprocessOctreeImage(object).value();
  // The root: one merged sample per camera, weights summing the voxels', colour the weighted mean.
  const auto root = SamplesOf(m, 0);
  ASSERT_EQ(root.size(), 6u);
  double weight[6] = {}, colour[3] = {}, total = 0;
  for (uint64_t id = m.voxel_begin(); id < m.node_count(); ++id) {
    for (const ViewSample& s : SamplesOf(m, id)) {
      weight[s.camera] += s.weight;
      total += s.weight;
      for (int a = 0; a < 3; ++a) colour[a] += s.weight * s.rgba[a];
    }
  }
  for (uint16_t c = 0; c < 6; ++c) {
    EXPECT_EQ(root[c].camera, c);
    EXPECT_NEAR(root[c].weight, weight[c], weight[c] * 1e-4);
    EXPECT_EQ(root[c].rgba, CameraColour(c));  // every sample of camera c has its colour
    // Orthographic: all the children's directions agree, so does their mean.
    const Vec3 d = Unit(root[c].direction);
    EXPECT_NEAR(Dot(d, kLookAlong[c]), -1.0, 1e-6);
  }
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(m.shade[0].rgba[a], colour[a] / total, 0.51);  // rounding, and float weights
  EXPECT_EQ(m.shade[0].flags, kShadeSeen);

  // Unseen voxels: flags 0, the colour of the nearest seen ancestor, and a normal of their own where their
  // neighbourhood is flat (the shell's inner wall: turned the way of their parents, outwards), else the
  // nearest seen ancestor's.
  const std::vector<uint64_t> parent = Parents(m);
  const std::vector<Voxel> voxels = object.bvo.ToVoxels();
  size_t unseen = 0, own = 0;
  double worst_cos = 1;
  for (uint64_t id = m.voxel_begin(); id < m.node_count(); ++id) {
    const NodeShade& s = m.shade[id];
    if (s.flags & kShadeSeen) continue;
    ++unseen;
    EXPECT_EQ(s.flags, 0);
    uint64_t a = parent[id];
    while (a != 0 && !(m.shade[a].flags & kShadeSeen)) a = parent[a];
    ASSERT_TRUE(m.shade[a].flags & kShadeSeen);
    EXPECT_EQ(s.rgba, m.shade[a].rgba);
    own += s.normal != m.shade[a].normal;
    const Voxel& v = voxels[id - m.voxel_begin()];
    worst_cos = std::min(worst_cos,
                         Dot(Unit(s.normal), Normalized({v.x + 0.5 - 32, v.y + 0.5 - 32, v.z + 0.5 - 32})));
  }
  EXPECT_GT(unseen, 1000u);
  EXPECT_GT(own, 1000u);                         // measured 5,736 of 26,320
  EXPECT_GT(worst_cos, std::cos(25 * kDegree));  // measured 15.6 degrees off the radial direction
  // The seen nodes of level 3 (blocks of 8^3 voxels) have normals pointing away from the sphere's centre too.
  const std::vector<Voxel> level3 = object.bvo.CutToLevel(3).ToVoxels();
  ASSERT_EQ(level3.size(), m.level_begin[4] - m.level_begin[3]);
  size_t level3_seen = 0;
  for (size_t i = 0; i < level3.size(); ++i) {
    const NodeShade& s = m.shade[m.level_begin[3] + i];
    if (!(s.flags & kShadeSeen)) continue;
    ++level3_seen;
    const Vec3 radial = Normalized(
        {(level3[i].x + 0.5) * 8 - 32, (level3[i].y + 0.5) * 8 - 32, (level3[i].z + 0.5) * 8 - 32});
    EXPECT_GT(Dot(Unit(s.normal), radial), std::cos(30 * kDegree));
  }
  EXPECT_GT(level3_seen, 100u);
}

TEST(PreprocessTest, ResultDoesNotDependOnTheThreadCount) {
  const uint32_t r = 64;
  const OctreeImage object = SphereObject(r, 28, 1.5, false, 80);
  PreprocessOptions options;
  options.threads = 1;
  const RenderModel one = PreprocessOctreeImage(object, options).value();
  for (unsigned threads : {2u, 3u}) {
    options.threads = threads;
    const RenderModel more = PreprocessOctreeImage(object, options).value();
    EXPECT_EQ(one.level_begin, more.level_begin);
    EXPECT_EQ(one.first_child, more.first_child);
    EXPECT_EQ(one.sample_begin, more.sample_begin);
    ASSERT_EQ(one.shade.size(), more.shade.size());
    ASSERT_EQ(one.samples.size(), more.samples.size());
    for (size_t i = 0; i < one.shade.size(); ++i) {
      ASSERT_EQ(one.shade[i].rgba, more.shade[i].rgba);
      ASSERT_EQ(one.shade[i].normal, more.shade[i].normal);
      ASSERT_EQ(one.shade[i].flags, more.shade[i].flags);
    }
    for (size_t i = 0; i < one.samples.size(); ++i) {
      ASSERT_EQ(one.samples[i].rgba, more.samples[i].rgba);
      ASSERT_EQ(one.samples[i].direction, more.samples[i].direction);
      ASSERT_EQ(one.samples[i].camera, more.samples[i].camera);
      ASSERT_EQ(one.samples[i].weight, more.samples[i].weight);
    }
  }
}

TEST(PreprocessTest, EmptyOctreeAndSingleVoxel) {
  OctreeImage empty;
  empty.bvo = Bvo::FromVoxels(64, {}).value();
  empty.cameras.push_back(AxisCamera(64, 4, true, 64));
  empty.images.push_back(FilledImage(empty.cameras[0], {1, 2, 3, 255}));
  const RenderModel e = PreprocessOctreeImage(empty).value();
  EXPECT_TRUE(e.empty());
  EXPECT_EQ(e.level_begin, std::vector<uint64_t>(static_cast<size_t>(e.depth) + 2, 0));
  EXPECT_TRUE(e.child_mask.empty());
  EXPECT_TRUE(e.first_child.empty());
  EXPECT_TRUE(e.samples.empty());
  EXPECT_EQ(e.sample_begin, std::vector<uint64_t>{0});
  EXPECT_EQ(e.cameras.size(), 1u);

  // R = 1: one voxel, depth 0, no inner nodes; seen by a camera on +Z, not by one it lies behind.
  OctreeImage one;
  const std::vector<Voxel> voxel = {{0, 0, 0}};
  one.bvo = Bvo::FromVoxels(1, voxel).value();
  one.bvo.set_mapping(CubeMapping{{0, 0, 0}, 1.0});
  one.cameras.push_back(AxisCamera(1, 4, true, 4));
  one.images.push_back(FilledImage(one.cameras[0], {10, 20, 30, 40}));
  Camera behind = AxisCamera(1, 4, true, 4);
  behind.position[2] = -5;  // looks down -Z from below the cube: the voxel is behind it
  one.cameras.push_back(behind);
  one.images.push_back(FilledImage(behind, {200, 200, 200, 255}));
  const RenderModel m = PreprocessOctreeImage(one).value();
  EXPECT_EQ(m.depth, 0);
  EXPECT_EQ(m.level_begin, (std::vector<uint64_t>{0, 1}));
  EXPECT_TRUE(m.child_mask.empty());
  EXPECT_TRUE(m.first_child.empty());
  ASSERT_EQ(m.samples.size(), 1u);
  EXPECT_EQ(m.sample_begin, (std::vector<uint64_t>{0, 1}));
  EXPECT_EQ(m.samples[0].camera, 0);
  EXPECT_EQ(m.samples[0].rgba, (std::array<uint8_t, 4>{10, 20, 30, 40}));
  EXPECT_EQ(m.shade[0].rgba, (std::array<uint8_t, 4>{10, 20, 30, 40}));
  EXPECT_EQ(m.shade[0].flags, kShadeSeen);
  // The voxel fills the 4x4 image of a camera facing it: a flat depth map, k = 1, ρ = 0.
  EXPECT_FLOAT_EQ(m.samples[0].weight, 1.0f);
  EXPECT_EQ(m.shade[0].normal, (std::array<int16_t, 3>{0, 0, 32767}));
}

TEST(PreprocessTest, RejectsInconsistentInput) {
  OctreeImage object = SphereObject(16, 6, 0.87, true, 16);
  object.images.pop_back();
  Status s = PreprocessOctreeImage(object).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("6 cameras but 5 reference images"), std::string::npos) << s.message();

  object = SphereObject(16, 6, 0.87, true, 16);
  object.images[2].pixels = RgbaImage(16, 15);
  s = PreprocessOctreeImage(object).status();
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("reference image 2 is 16x15"), std::string::npos) << s.message();

  object = SphereObject(16, 6, 0.87, true, 16);
  object.cameras[1].field_of_view[0] = 0;
  EXPECT_EQ(PreprocessOctreeImage(object).status().code(), StatusCode::kInvalidArgument);

  object = SphereObject(16, 6, 0.87, true, 16);
  PreprocessOptions options;
  options.position_kernel.a = 0;
  EXPECT_EQ(PreprocessOctreeImage(object, options).status().code(), StatusCode::kInvalidArgument);
  options = {};
  options.position_kernel.c = std::numeric_limits<double>::infinity();
  EXPECT_EQ(PreprocessOctreeImage(object, options).status().code(), StatusCode::kInvalidArgument);
  options = {};
  options.max_position_distance = std::nan("");
  EXPECT_EQ(PreprocessOctreeImage(object, options).status().code(), StatusCode::kInvalidArgument);
  options = {};
  options.smoothing_iterations = -1;
  EXPECT_EQ(PreprocessOctreeImage(object, options).status().code(), StatusCode::kInvalidArgument);
}

TEST(PreprocessTest, RefusesMoreViewPairsThanTheLimit) {
  // 26^3 voxels x 65536 one-pixel cameras > 2^30 pairs: refused before anything is splatted.
  const std::vector<Voxel> voxels = SolidCubeVoxels(26);
  OctreeImage object;
  object.bvo = Bvo::FromVoxels(32, voxels).value();
  Camera camera = AxisCamera(32, 4, true, 1);
  object.cameras.assign(65536, camera);
  object.images.assign(65536, FilledImage(camera, {0, 0, 0, 255}));
  ASSERT_GT(object.bvo.voxel_count() * object.cameras.size(), kMaxViewPairs);
  const Status s = PreprocessOctreeImage(object).status();
  EXPECT_EQ(s.code(), StatusCode::kLimitExceeded);
  EXPECT_NE(s.message().find("(voxel, camera) pairs"), std::string::npos) << s.message();
  // One camera more than a sample's index can name.
  object.bvo = Bvo::FromVoxels(32, std::vector<Voxel>{{1, 1, 1}}).value();
  object.cameras.push_back(camera);
  object.images.push_back(object.images.back());
  EXPECT_EQ(PreprocessOctreeImage(object).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace oic

namespace oic {
namespace {

// Voxel views (docs/bitstream.md §5): every voxel renders in its decoded colour, from the camera that owns
// it, even where another camera shows a neighbour within the position kernel's reach.
TEST(PreprocessTest, VoxelViewsGiveEveryVoxelItsDecodedColour) {
  const uint32_t r = 8;
  // A column of two voxels along z: the +Z camera (index 4 of AxisCamera) sees only the front one; the +X
  // camera (index 0) sees both side by side.
  OctreeImage object;
  const std::vector<Voxel> column = {{3, 3, 3}, {3, 3, 4}};
  object.bvo = Bvo::FromVoxels(r, column).value();
  object.cameras = {AxisCamera(r, 4, true, r), AxisCamera(r, 0, true, r)};
  object.images = {FilledImage(object.cameras[0], {250, 0, 0, 255}),
                   FilledImage(object.cameras[1], {0, 250, 0, 255})};
  const std::vector<Voxel> voxels = object.bvo.ToVoxels();
  object.voxel_views = true;
  auto model = PreprocessOctreeImage(object);
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  const uint64_t first = model->level_begin[static_cast<size_t>(object.bvo.depth())];
  auto owners = FindVoxelOwners(voxels, object.bvo.mapping(), object.cameras);
  ASSERT_TRUE(owners.ok());
  for (size_t i = 0; i < voxels.size(); ++i) {
    SCOPED_TRACE(i);
    const std::array<uint8_t, 4> want = owners->best_camera[i] == 0 ? std::array<uint8_t, 4>{250, 0, 0, 255}
                                                                    : std::array<uint8_t, 4>{0, 250, 0, 255};
    EXPECT_EQ(model->shade[first + i].rgba, want);
    for (uint64_t s = model->sample_begin[first + i]; s < model->sample_begin[first + i + 1]; ++s)
      EXPECT_EQ(model->samples[s].rgba, want);
  }
  // The back voxel (z = 3) is hidden from +Z, so the +X camera owns it; without voxel views the +Z camera's
  // red would be blended into it (it lies within 1.5 voxel sides of the surface +Z sees).
  EXPECT_EQ(owners->best_camera[0], 1);
  object.voxel_views = false;
  auto blended = PreprocessOctreeImage(object);
  ASSERT_TRUE(blended.ok());
  EXPECT_GT(blended->shade[first].rgba[0], 0);
}

}  // namespace
}  // namespace oic
