#include "renderer/frame_renderer.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "testing/test_shapes.h"

namespace oic {
namespace {

using VoxelColour = std::function<std::array<uint8_t, 4>(const Voxel&)>;
using VoxelNormal = std::function<Vec3(const Voxel&)>;

std::array<int16_t, 3> ToInt16(const Vec3& v) {
  const Vec3 n = Normalized(v);
  return {static_cast<int16_t>(std::lround(n[0] * 32767)), static_cast<int16_t>(std::lround(n[1] * 32767)),
          static_cast<int16_t>(std::lround(n[2] * 32767))};
}

// A render model straight from per-voxel attributes (what preprocessing would produce), inner nodes the plain
// average of their children: lets the frame renderer be tested on its own. Samples per voxel come from
// `samples` when given.
RenderModel ModelFromVoxels(const Bvo& bvo, const VoxelColour& colour, const VoxelNormal& normal,
                            const std::function<std::vector<ViewSample>(const Voxel&)>& samples = {}) {
  RenderModel model;
  model.resolution = bvo.resolution();
  model.depth = bvo.depth();
  model.mapping = bvo.mapping();
  const int depth = bvo.depth();
  model.level_begin.assign(static_cast<size_t>(depth) + 2, 0);
  for (int k = 0; k <= depth; ++k) model.level_begin[k + 1] = model.level_begin[k] + bvo.LevelNodeCount(k);
  const uint64_t inner = model.level_begin[depth];
  model.child_mask.assign(bvo.nodes().begin(), bvo.nodes().end());
  model.first_child.resize(inner);
  for (int k = 0; k < depth; ++k) {
    uint64_t child = model.level_begin[k + 1];
    for (uint64_t id = model.level_begin[k]; id < model.level_begin[k + 1]; ++id) {
      model.first_child[id] = child;
      child += std::popcount(model.child_mask[id]);
    }
  }
  const uint64_t total = model.level_begin[depth + 1];
  model.shade.resize(total);
  std::vector<std::vector<ViewSample>> node_samples(total);
  const std::vector<Voxel> voxels = bvo.ToVoxels();
  for (size_t i = 0; i < voxels.size(); ++i) {
    NodeShade& s = model.shade[inner + i];
    s.rgba = colour(voxels[i]);
    s.normal = ToInt16(normal(voxels[i]));
    s.flags = kShadeSeen;
    if (samples) node_samples[inner + i] = samples(voxels[i]);
  }
  for (int64_t id = static_cast<int64_t>(inner) - 1; id >= 0; --id) {
    const int n = std::popcount(model.child_mask[id]);
    double sum[4] = {0, 0, 0, 0};
    Vec3 nsum{0, 0, 0};
    for (int c = 0; c < n; ++c) {
      const NodeShade& child = model.shade[model.first_child[id] + c];
      for (int k = 0; k < 4; ++k) sum[k] += child.rgba[k];
      for (int k = 0; k < 3; ++k) nsum[k] += child.normal[k];
      const auto& cs = node_samples[model.first_child[id] + c];
      node_samples[id].insert(node_samples[id].end(), cs.begin(), cs.end());
    }
    NodeShade& s = model.shade[id];
    for (int k = 0; k < 4; ++k) s.rgba[k] = static_cast<uint8_t>(std::lround(sum[k] / n));
    s.normal = ToInt16(nsum);
    s.flags = kShadeSeen;
  }
  model.sample_begin.assign(total + 1, 0);
  for (uint64_t id = 0; id < total; ++id) {
    model.sample_begin[id + 1] = model.sample_begin[id] + node_samples[id].size();
    model.samples.insert(model.samples.end(), node_samples[id].begin(), node_samples[id].end());
  }
  return model;
}

// Thin shells (within 0.87 of the radius) about the centre, in the cube [-1, 1]^3; a second one inside when
// inner_radius > 0.
Bvo Shell(uint32_t resolution, double radius, double inner_radius = -1) {
  std::vector<Voxel> voxels = SphereShellVoxels(resolution, radius, 0.87);
  if (inner_radius > 0) {
    const std::vector<Voxel> inner = SphereShellVoxels(resolution, inner_radius, 0.87);
    voxels.insert(voxels.end(), inner.begin(), inner.end());
  }
  Bvo bvo = Bvo::FromVoxels(resolution, voxels).value();
  bvo.set_mapping({{-1, -1, -1}, 2.0 / resolution});
  return bvo;
}

std::array<uint8_t, 4> GradientColour(const Voxel& v, uint32_t r) {
  return {static_cast<uint8_t>(v.x * 255 / (r - 1)), static_cast<uint8_t>(v.y * 255 / (r - 1)),
          static_cast<uint8_t>(v.z * 255 / (r - 1)), 255};
}

Vec3 Radial(const Voxel& v, uint32_t r) {
  const double c = r / 2.0;
  return Normalized({v.x + 0.5 - c, v.y + 0.5 - c, v.z + 0.5 - c});
}

Camera ViewCamera(bool orthographic, uint32_t size, const Vec3& from_direction, double distance = 4) {
  Camera camera;
  const Vec3 d = Normalized(from_direction);
  camera.position = {static_cast<float>(d[0] * distance), static_cast<float>(d[1] * distance),
                     static_cast<float>(d[2] * distance)};
  camera.orientation = OrientationLookingAlong({-d[0], -d[1], -d[2]}, {0, 1, 0});
  camera.orthographic = orthographic;
  camera.near_plane = 0.5f;
  camera.far_plane = 20.0f;
  if (orthographic) {
    camera.field_of_view = {2.4f, 2.4f};
  } else {
    const float fov = static_cast<float>(2 * std::atan(1.2 / distance));
    camera.field_of_view = {fov, fov};
  }
  camera.width = camera.height = size;
  return camera;
}

// The slow reference: per pixel, a ray through the pixel centre marched voxel by voxel (Amanatides & Woo)
// through the grid; the first occupied voxel gives the colour, or the background.
struct RayCast {
  std::vector<std::array<uint8_t, 4>> colour;  // per pixel, alpha 0 where the ray hits nothing
  std::vector<Voxel> hit;
};

RayCast ReferenceRayCast(const Bvo& bvo, const Camera& camera, const VoxelColour& colour) {
  const uint32_t r = bvo.resolution();
  std::vector<bool> occupied(size_t{r} * r * r);
  for (const Voxel& v : bvo.ToVoxels()) occupied[(size_t{v.z} * r + v.y) * r + v.x] = true;
  const CameraModel model(camera);
  const CubeMapping& map = bvo.mapping();
  RayCast out;
  out.colour.assign(size_t{camera.width} * camera.height, {0, 0, 0, 0});
  out.hit.resize(out.colour.size());
  for (uint32_t py = 0; py < camera.height; ++py) {
    for (uint32_t px = 0; px < camera.width; ++px) {
      const Vec3 a = model.Unproject({px + 0.5, py + 0.5, camera.near_plane});
      const Vec3 b = model.Unproject({px + 0.5, py + 0.5, camera.far_plane});
      Vec3 o, dir;
      for (int k = 0; k < 3; ++k) {
        o[k] = (a[k] - map.origin[k]) / map.scale;
        dir[k] = (b[k] - a[k]) / map.scale;
      }
      // Clip the segment [0, 1] to the grid box.
      double t0 = 0, t1 = 1;
      for (int k = 0; k < 3; ++k) {
        if (dir[k] == 0) {
          if (o[k] < 0 || o[k] >= r) t1 = -1;
          continue;
        }
        double ta = (0 - o[k]) / dir[k], tb = (r - o[k]) / dir[k];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      if (t0 >= t1) continue;
      const double te = t0 + 1e-9;
      int cell[3], step[3];
      double t_max[3], t_delta[3];
      for (int k = 0; k < 3; ++k) {
        const double p = o[k] + te * dir[k];
        cell[k] = std::clamp(static_cast<int>(std::floor(p)), 0, static_cast<int>(r) - 1);
        step[k] = dir[k] > 0 ? 1 : -1;
        const double boundary = dir[k] > 0 ? cell[k] + 1 : cell[k];
        t_max[k] = dir[k] != 0 ? (boundary - o[k]) / dir[k] : 1e300;
        t_delta[k] = dir[k] != 0 ? std::abs(1 / dir[k]) : 1e300;
      }
      while (true) {
        if (occupied[(size_t(cell[2]) * r + cell[1]) * r + cell[0]]) {
          const Voxel v{uint32_t(cell[0]), uint32_t(cell[1]), uint32_t(cell[2])};
          out.colour[size_t{py} * camera.width + px] = colour(v);
          out.hit[size_t{py} * camera.width + px] = v;
          break;
        }
        const int k = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
        if (t_max[k] > t1) break;
        cell[k] += step[k];
        if (cell[k] < 0 || cell[k] >= static_cast<int>(r)) break;
        t_max[k] += t_delta[k];
      }
    }
  }
  return out;
}

struct Comparison {
  double coverage_mismatch = 0;  // fraction of pixels covered by one image only, of those covered by either
  double mean_abs_error = 0;     // per channel, 0..255, over pixels both cover
};

Comparison Compare(const RgbaImage& fast, const RayCast& slow) {
  uint64_t either = 0, only_one = 0, both = 0;
  double error = 0;
  for (size_t p = 0; p < slow.colour.size(); ++p) {
    const bool a = fast.rgba[p * 4 + 3] > 0, b = slow.colour[p][3] > 0;
    if (a || b) ++either;
    if (a != b) ++only_one;
    if (a && b) {
      ++both;
      for (int k = 0; k < 3; ++k) error += std::abs(fast.rgba[p * 4 + k] - slow.colour[p][k]);
    }
  }
  return {either ? static_cast<double>(only_one) / static_cast<double>(either) : 0.0,
          both ? error / (3.0 * static_cast<double>(both)) : 0.0};
}

// The shells' usual model: gradient colours, radial normals.
RenderModel GradientModel(const Bvo& bvo) {
  const uint32_t r = bvo.resolution();
  return ModelFromVoxels(
      bvo, [&](const Voxel& v) { return GradientColour(v, r); },
      [&](const Voxel& v) { return Radial(v, r); });
}

TEST(FrameRenderer, MatchesTheReferenceRayCasterOrthographicAndPerspective) {
  const uint32_t r = 64;
  const Bvo bvo = Shell(r, 24);
  const VoxelColour colour = [&](const Voxel& v) { return GradientColour(v, r); };
  const RenderModel model = GradientModel(bvo);
  for (bool orthographic : {true, false}) {
    for (uint32_t size : {96u, 256u}) {  // about 1.5 and 4 pixels per voxel
      RenderOptions options;
      options.camera = ViewCamera(orthographic, size, {0.3, 0.5, 1.0});
      const Frame frame = RenderFrame(model, options).value();
      const Comparison c = Compare(FrameToRgba8(frame), ReferenceRayCast(bvo, options.camera, colour));
      SCOPED_TRACE(testing::Message() << (orthographic ? "orthographic " : "perspective ") << size);
      std::printf("ray caster, %s %u: mismatch %.4f, colour error %.3f\n",
                  orthographic ? "orthographic" : "perspective", size, c.coverage_mismatch, c.mean_abs_error);
      // Measured: mismatch 0.44-0.94 % (the silhouette rim), colour error 1.17-1.26 / 255.
      EXPECT_LT(c.coverage_mismatch, 0.02);
      EXPECT_LT(c.mean_abs_error, 2.0);
    }
  }
}

TEST(FrameRenderer, ThreadsAndBandsDoNotChangeTheImage) {
  const uint32_t r = 64;
  const Bvo bvo = Shell(r, 24, 12);
  const RenderModel model = GradientModel(bvo);
  for (RenderMode mode : {RenderMode{}, RenderMode{false, true, false}, RenderMode{false, false, true}}) {
    RenderOptions options;
    options.camera = ViewCamera(false, 200, {0.7, -0.2, 0.4});
    options.mode = mode;
    const Frame one = RenderFrame(model, options).value();
    options.threads = 3;
    const Frame three = RenderFrame(model, options).value();
    EXPECT_EQ(one.rgba, three.rgba);
    EXPECT_EQ(one.depth, three.depth);
  }
}

// Zoomed out (nodes under a pixel, drawn whole) and in odd sizes, where the occlusion early-out is tested on
// boxes that straddle pixels: still the same image for any split into bands.
TEST(FrameRenderer, ThreadsDoNotChangeTheImageZoomedOut) {
  const uint32_t r = 64;
  const Bvo bvo = Shell(r, 24, 12);
  const RenderModel model = GradientModel(bvo);
  for (double distance : {2.5, 4.0, 6.0, 9.0}) {
    for (RenderMode mode : {RenderMode{}, RenderMode{false, false, true}}) {
      RenderOptions options;
      options.camera = ViewCamera(false, 97, {0.7, -0.2, 0.4}, distance);
      options.camera.height = 73;
      options.mode = mode;
      const Frame one = RenderFrame(model, options).value();
      for (unsigned threads : {2u, 5u, 64u}) {
        options.threads = threads;
        const Frame many = RenderFrame(model, options).value();
        EXPECT_EQ(one.rgba, many.rgba) << "distance " << distance << ", threads " << threads;
      }
    }
  }
}

// A perspective close-up (voxels tens of pixels wide, a few voxels from the eye): no cracks between voxels.
TEST(FrameRenderer, PerspectiveCloseUpHasNoCracks) {
  const uint32_t r = 64;
  const Bvo bvo = Shell(r, 24);
  const RenderModel model = GradientModel(bvo);
  RenderOptions options;
  options.camera = ViewCamera(false, 256, {0, 0, 1}, 0.85);  // 0.1 in front of the shell at 0.75
  options.camera.near_plane = 0.01f;
  options.camera.field_of_view = {0.8f, 0.8f};
  const Frame frame = RenderFrame(model, options).value();
  for (size_t p = 0; p < frame.depth.size(); ++p) ASSERT_TRUE(std::isfinite(frame.depth[p])) << p;
}

TEST(FrameRenderer, ExtremeFieldsOfViewDoNotBreakIt) {
  const uint32_t r = 32;
  const Bvo bvo = Shell(r, 12);
  const RenderModel model = GradientModel(bvo);
  for (float fov : {1e-8f, 1e-4f, 3.1f}) {
    RenderOptions options;
    options.camera = ViewCamera(false, 64, {0, 0, 1});
    options.camera.field_of_view = {fov, fov};
    RenderStats stats;
    const Frame frame = RenderFrame(model, options, &stats).value();
    // A tiny field of view looks at the middle of the front face: all covered; the widest sees it all.
    EXPECT_EQ(stats.covered_pixels, fov < 1 ? 64u * 64u : stats.covered_pixels) << fov;
    EXPECT_GT(stats.covered_pixels, 0u) << fov;
  }
}

TEST(FrameRenderer, LevelOfDetailDrawsFewerSplatsAndLeavesNoHoles) {
  const uint32_t r = 128;
  const Bvo bvo = Shell(r, 50);
  const VoxelColour colour = [&](const Voxel& v) { return GradientColour(v, r); };
  const RenderModel model = GradientModel(bvo);
  RenderOptions options;
  options.camera = ViewCamera(true, 48, {0.2, 0.3, 1.0});  // under half a pixel per voxel
  RenderStats stats;
  const Frame frame = RenderFrame(model, options, &stats).value();
  EXPECT_LT(stats.splats, bvo.voxel_count() / 4);
  const Comparison c = Compare(FrameToRgba8(frame), ReferenceRayCast(bvo, options.camera, colour));
  std::printf("zoomed out: splats %llu of %llu voxels, mismatch %.4f, colour error %.3f\n",
              static_cast<unsigned long long>(stats.splats),
              static_cast<unsigned long long>(bvo.voxel_count()), c.coverage_mismatch, c.mean_abs_error);
  // Measured: 8,002 splats for 54,632 voxels; mismatch 5.4 % (the rim), colour error 1.26 / 255 (a blended
  // node against the voxel the ray hits).
  EXPECT_LT(c.coverage_mismatch, 0.08);
  EXPECT_LT(c.mean_abs_error, 2.5);
}

TEST(FrameRenderer, ZoomedInThereAreNoHolesAndNeighboursBlend) {
  const uint32_t r = 32;
  const Bvo bvo = Shell(r, 12);
  const RenderModel model = GradientModel(bvo);
  RenderOptions options;
  options.camera = ViewCamera(true, 32, {0, 0, 1});
  options.camera.field_of_view = {0.3f, 0.3f};  // the middle of the front face, 20 pixels per voxel
  options.camera.width = options.camera.height = 400;
  const RgbaImage image = FrameToRgba8(RenderFrame(model, options).value());
  // Every pixel is covered, and along a row the red channel (x gradient) never jumps by more than a small
  // step: squares of one colour would jump by 255 / 31 = 8 at every voxel edge.
  int max_jump = 0;
  for (uint32_t y = 0; y < 400; y += 7) {
    for (uint32_t x = 0; x < 400; ++x) {
      ASSERT_EQ(image.at(x, y)[3], 255) << x << "," << y;
      if (x > 0) max_jump = std::max(max_jump, std::abs(image.at(x, y)[0] - image.at(x - 1, y)[0]));
    }
  }
  EXPECT_LE(max_jump, 3);
}

TEST(FrameRenderer, NestedTransparentShellsCompositeBackToFront) {
  const uint32_t r = 64;
  const Bvo bvo = Shell(r, 24, 12);
  // Outer shell half alpha, red in front (z > middle), green behind; inner shell blue, half alpha.
  const VoxelColour colour = [&](const Voxel& v) -> std::array<uint8_t, 4> {
    const double d = std::hypot(v.x + 0.5 - 32, v.y + 0.5 - 32, v.z + 0.5 - 32);
    if (d < 18) return {0, 0, 255, 128};
    return v.z >= 32 ? std::array<uint8_t, 4>{255, 0, 0, 128} : std::array<uint8_t, 4>{0, 255, 0, 128};
  };
  const RenderModel model = ModelFromVoxels(bvo, colour, [&](const Voxel& v) { return Radial(v, r); });
  RenderOptions options;
  options.camera = ViewCamera(true, 64, {0, 0, 1});
  options.mode.transparent = true;
  const Frame frame = RenderFrame(model, options).value();
  // Back to front over the black transparent background: green, blue, blue, red, each alpha a = 128 / 255.
  const double a = 128.0 / 255;
  double cr = 0, cg = 0, cb = 0, ca = 0;
  for (const std::array<double, 3>& layer :
       {std::array<double, 3>{0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {1, 0, 0}}) {
    cr = layer[0] * a + cr * (1 - a);
    cg = layer[1] * a + cg * (1 - a);
    cb = layer[2] * a + cb * (1 - a);
    ca = a + ca * (1 - a);
  }
  const float* centre = &frame.rgba[(32 * 64 + 32) * 4];
  EXPECT_NEAR(centre[3], ca, 0.01);  // each shell counts once however many voxels thick it is
  EXPECT_NEAR(centre[0], cr / ca, 0.02);
  EXPECT_NEAR(centre[1], cg / ca, 0.02);
  EXPECT_NEAR(centre[2], cb / ca, 0.02);
  // Front to back would have put green on top: the check above can tell the orders apart.
  EXPECT_GT(std::abs(cr / ca - cg / ca), 0.3);
  // Through the outer shell only (x = 0.78 of its radius): two layers.
  const float* rim = &frame.rgba[(32 * 64 + 32 + 15) * 4];
  EXPECT_NEAR(rim[3], a + a * (1 - a), 0.03);
}

TEST(FrameRenderer, LitSphereMatchesAnalyticPhong) {
  const uint32_t r = 96;
  const double radius_voxels = 40;
  const Bvo bvo = Shell(r, radius_voxels);
  const RenderModel model = ModelFromVoxels(
      bvo,
      [](const Voxel&) {
        return std::array<uint8_t, 4>{200, 160, 120, 255};
      },
      [&](const Voxel& v) { return Radial(v, r); });
  RenderOptions options;
  options.camera = ViewCamera(true, 192, {0, 0, 1});
  options.mode.lit = true;
  options.lights = {Light{false, {0.5, 0.6, 0.8}, {1, 1, 1}}};
  const RgbaImage image = FrameToRgba8(RenderFrame(model, options).value());
  const double radius = radius_voxels * 2.0 / r;  // world units
  const Vec3 l = Normalized({0.5, 0.6, 0.8});
  const Material m;
  double squared = 0;
  int count = 0;
  for (uint32_t y = 0; y < 192; ++y) {
    for (uint32_t x = 0; x < 192; ++x) {
      const double wx = (x + 0.5 - 96) * 2.4 / 192, wy = (96 - y - 0.5) * 2.4 / 192;
      const double h = radius * radius - wx * wx - wy * wy;
      if (h < 0.05 * radius * radius) continue;  // skip the rim
      const Vec3 n = Normalized({wx, wy, std::sqrt(h)});
      const double nl = std::max(0.0, Dot(n, l));
      const double rv = 2 * nl * n[2] - l[2];
      const double spec = nl > 0 && rv > 0 ? m.specular * std::pow(rv, m.shininess) : 0.0;
      const double albedo[3] = {200 / 255.0, 160 / 255.0, 120 / 255.0};
      for (int k = 0; k < 3; ++k) {
        const double expected = std::clamp(albedo[k] * (m.ambient + m.diffuse * nl) + spec, 0.0, 1.0) * 255;
        squared += std::pow(image.at(x, y)[k] - expected, 2);
        ++count;
      }
      ASSERT_EQ(image.at(x, y)[3], 255);
    }
  }
  const double psnr = 10 * std::log10(255.0 * 255.0 / (squared / count));
  std::printf("lit sphere, exact normals: %.2f dB\n", psnr);
  // Measured: 44.86 dB (the voxel normals are exact, the error is where they sit and the splat blend).
  EXPECT_GT(psnr, 41.0);
}

ViewSample Sample(std::array<uint8_t, 4> rgba, const Vec3& direction, uint16_t camera) {
  ViewSample s;
  s.rgba = rgba;
  s.direction = ToInt16(direction);
  s.camera = camera;
  s.weight = 1;
  return s;
}

TEST(FrameRenderer, ViewDependentColourFollowsTheNearestReferenceDirection) {
  const uint32_t r = 32;
  const Bvo bvo = Shell(r, 12);
  // Every voxel has a red sample seen from +x and a green one from +z; diffuse colour is their average.
  const auto samples = [](const Voxel&) {
    return std::vector<ViewSample>{Sample({255, 0, 0, 255}, {1, 0, 0}, 0),
                                   Sample({0, 255, 0, 255}, {0, 0, 1}, 1)};
  };
  const RenderModel model = ModelFromVoxels(
      bvo,
      [](const Voxel&) {
        return std::array<uint8_t, 4>{128, 128, 0, 255};
      },
      [&](const Voxel& v) { return Radial(v, r); }, samples);
  auto centre_colour = [&](const Vec3& from, bool view) {
    RenderOptions options;
    options.camera = ViewCamera(true, 32, from);
    options.mode.view_dependent = view;
    options.direction_kernel = DefaultDirectionKernel(24);
    const RgbaImage image = FrameToRgba8(RenderFrame(model, options).value());
    return std::array<int, 2>{image.at(16, 16)[0], image.at(16, 16)[1]};
  };
  EXPECT_EQ(centre_colour({1, 0, 0}, false), (std::array<int, 2>{128, 128}));
  const auto from_x = centre_colour({1, 0, 0}, true), from_z = centre_colour({0, 0, 1}, true),
             between = centre_colour({1, 0, 1}, true);
  EXPECT_GT(from_x[0], 250);
  EXPECT_LT(from_x[1], 5);
  EXPECT_GT(from_z[1], 250);
  EXPECT_LT(from_z[0], 5);
  EXPECT_NEAR(between[0], 128, 2);
  EXPECT_NEAR(between[1], 128, 2);
}

TEST(FrameRenderer, RejectsBadOptions) {
  const RenderModel model = ModelFromVoxels(
      Shell(16, 6),
      [](const Voxel&) {
        return std::array<uint8_t, 4>{1, 2, 3, 255};
      },
      [](const Voxel&) {
        return Vec3{0, 0, 1};
      });
  RenderOptions options;
  options.camera = ViewCamera(true, 16, {0, 0, 1});
  options.camera.width = 0;
  EXPECT_FALSE(RenderFrame(model, options).ok());
  options.camera = ViewCamera(true, 16, {0, 0, 1});
  options.direction_kernel = {2, -1, 1};
  EXPECT_EQ(RenderFrame(model, options).status().code(), StatusCode::kInvalidArgument);
  options.direction_kernel = {};
  options.direction_kernel.a = 0;
  options.material.shininess = -1;
  EXPECT_EQ(RenderFrame(model, options).status().code(), StatusCode::kInvalidArgument);
  options.material = {};
  options.lights = {Light{false, {0, 0, 0}, {1, 1, 1}}};
  EXPECT_EQ(RenderFrame(model, options).status().code(), StatusCode::kInvalidArgument);
  options.lights = {};
  options.background = {0, 0, 2, 1};
  EXPECT_EQ(RenderFrame(model, options).status().code(), StatusCode::kInvalidArgument);
  // A model whose arrays do not fit together is refused.
  options.background = {0, 0, 0, 0};
  RenderModel broken = model;
  broken.first_child.pop_back();
  EXPECT_EQ(RenderFrame(broken, options).status().code(), StatusCode::kInvalidArgument);
  broken = model;
  broken.level_begin.pop_back();
  EXPECT_EQ(RenderFrame(broken, options).status().code(), StatusCode::kInvalidArgument);
  // An empty model renders the background.
  options.background = {0.5, 0.25, 0, 1};
  const Frame empty = RenderFrame(RenderModel{}, options).value();
  EXPECT_FLOAT_EQ(empty.rgba[0], 0.5f);
  EXPECT_FLOAT_EQ(empty.rgba[3], 1.0f);
}

}  // namespace
}  // namespace oic
