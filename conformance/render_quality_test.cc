// The reference renderer's quality, measured (DESIGN.md §5): objects encoded (JPEG q90) and decoded, then
// rendered from cameras that were NOT among their reference views (leave one out) and compared with the
// encoder's rasterizer — or an analytic image — from the same camera: PSNR over the object's mask. Each test
// pins a floor a little under the figure measured when it was written (the figure is in the comment).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "codec/encoders/image_encoder.h"
#include "codec/encoders/octree_image_encoder.h"
#include "codec/ingest/ingest.h"
#include "codec/ingest/procedural.h"
#include "codec/ingest/voxelizer.h"
#include "codec/views/camera_rig.h"
#include "codec/views/octree_image_builder.h"
#include "codec/views/rasterizer.h"
#include "decoder/octree_image_decoder.h"
#include "renderer/frame_renderer.h"
#include "renderer/preprocess.h"

namespace oic {
namespace {

constexpr uint32_t kResolution = 128;
constexpr uint32_t kImageSize = 160;                       // reference views: a little over a pixel per voxel
const CubeMapping kCube{{-1, -1, -1}, 2.0 / kResolution};  // the grid spans [-1, 1]^3

// Voxelizes the mesh on kCube, renders the reference views from `cameras` with `shading`, and sends the whole
// OctreeImage through the bitstream (JPEG q90, alpha lossless) and back into a render model.
template <typename T>
T ValueOrDie(StatusOr<T> s) {
  if (!s.ok()) {
    ADD_FAILURE() << s.status().ToString();
    return T{};
  }
  return std::move(s).value();
}

RenderModel EncodeDecodePreprocess(const Mesh& mesh, const std::vector<Camera>& cameras,
                                   const Shading& shading) {
  Scene scene;
  scene.voxels = ValueOrDie(VoxelizeMesh(mesh, kResolution, kCube));
  scene.mesh = mesh;
  ViewOptions views;
  views.rig.kind = RigSpec::Kind::kFile;
  views.cameras = cameras;
  views.shading = shading;
  const OctreeImage built = ValueOrDie(BuildOctreeImage(scene, views));
  const std::vector<uint8_t> stream = ValueOrDie(EncodeOctreeImage(built, EncodeOptions{}));
  const OctreeImage decoded = ValueOrDie(DecodeOctreeImage(stream));
  return ValueOrDie(PreprocessOctreeImage(decoded));
}

// OIC_RENDER_DEBUG_DIR=dir writes the images compared, for a look.
void MaybeWrite(const std::string& name, const RgbaImage& image) {
  const char* dir = std::getenv("OIC_RENDER_DEBUG_DIR");
  if (!dir) return;
  const std::vector<uint8_t> png = EncodePng(image.width, image.height, 4, image.rgba).value();
  std::FILE* f = std::fopen((std::string(dir) + "/" + name + ".png").c_str(), "wb");
  if (!f) return;
  std::fwrite(png.data(), 1, png.size(), f);
  std::fclose(f);
}

// sphere:25 around the cube: camera `left_out` is the test view, the others the reference views.
std::vector<Camera> RigWithout(int count, int left_out, uint32_t size = kImageSize) {
  std::vector<Camera> rig = SphereRig(count, kCube.origin, 2.0, size);
  rig.erase(rig.begin() + left_out);
  return rig;
}
Camera RigCamera(int count, int index, uint32_t size) {
  return SphereRig(count, kCube.origin, 2.0, size)[index];
}

// PSNR of the colour over the pixels `truth` covers (alpha > 0); pixels the render leaves empty count with
// the render's background (black).
double MaskedPsnr(const RgbaImage& truth, const RgbaImage& render) {
  double squared = 0;
  uint64_t count = 0;
  for (size_t p = 0; p < truth.pixel_count(); ++p) {
    if (truth.rgba[p * 4 + 3] == 0) continue;
    for (int c = 0; c < 3; ++c) {
      squared += std::pow(
          static_cast<double>(truth.rgba[p * 4 + c]) - static_cast<double>(render.rgba[p * 4 + c]), 2);
      ++count;
    }
  }
  if (count == 0) return 0;
  const double mse = squared / static_cast<double>(count);
  return mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
}

RgbaImage Render(const RenderModel& model, const Camera& camera, RenderMode mode,
                 RenderOptions options = {}) {
  options.camera = camera;
  options.mode = mode;
  return FrameToRgba8(RenderFrame(model, options).value());
}

// A cube with a 4 x 4 checkerboard of two colours on each face (24 vertices, its own uvs per face).
Mesh CheckeredBox(float half) {
  Mesh mesh;
  Texture texture;
  texture.width = texture.height = 64;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const bool dark = ((x / 16) + (y / 16)) % 2 == 0;
      texture.pixels.push_back(dark ? Rgba8{40, 70, 160, 255} : Rgba8{230, 200, 90, 255});
    }
  }
  mesh.textures.push_back(texture);
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {-1, 1}) {
      const int u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
      const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
      for (int corner = 0; corner < 4; ++corner) {
        const float cu = (corner & 1) ? half : -half, cv = (corner & 2) ? half : -half;
        std::array<float, 3> p{};
        p[axis] = static_cast<float>(side) * half;
        p[u_axis] = cu;
        p[v_axis] = cv;
        mesh.positions.push_back(p);
        mesh.uvs.push_back({(corner & 1) ? 1.0f : 0.0f, (corner & 2) ? 1.0f : 0.0f});
      }
      mesh.triangles.push_back({base, base + 1, base + 3});
      mesh.triangles.push_back({base, base + 3, base + 2});
    }
  }
  return mesh;
}

TEST(RenderQuality, DiffuseTexturedBoxFromAnUnseenView) {
  const Mesh box = CheckeredBox(0.55f);
  const int left_out = 7;
  const RenderModel model = EncodeDecodePreprocess(box, RigWithout(25, left_out), Shading{});
  const Camera view = RigCamera(25, left_out, kImageSize);
  const RgbaImage truth = RenderMesh(box, view).colour;
  const RgbaImage render = Render(model, view, {});
  MaybeWrite("box_truth", truth);
  MaybeWrite("box_render", render);
  const double psnr = MaskedPsnr(truth, render);
  RecordProperty("psnr_diffuse", std::to_string(psnr));
  std::printf("checkered box, diffuse: %.2f dB\n", psnr);
  EXPECT_GT(psnr,
            19.0);  // measured 20.01 dB: the error is at the checks' hard edges, a pixel off here and there
}

// A red sphere with a broad white Phong highlight (shininess 8) that moves with the viewer, seen by 99
// reference cameras (sphere:100 less the test view, about 20 degrees apart): the view-dependent colour (the
// Implicit Light Field over the reference views) must beat the view-independent blend, which smears the
// highlights of all the views over the sphere.
Mesh SpecularSphere() {
  Mesh sphere = MakeSphereMesh(96, 0.8f);
  sphere.vertex_colours.assign(sphere.positions.size(), Rgba8{150, 60, 50, 255});
  return sphere;
}
Shading Highlight() {
  Shading shading;
  shading.specular = true;
  shading.shininess = 8;
  return shading;
}

TEST(RenderQuality, SpecularSphereViewDependentBeatsDiffuse) {
  const Mesh sphere = SpecularSphere();
  const Shading shading = Highlight();
  double diffuse_sum = 0, view_sum = 0;
  for (int left_out : {3, 11, 18}) {
    const RenderModel model = EncodeDecodePreprocess(sphere, RigWithout(100, left_out), shading);
    const Camera view = RigCamera(100, left_out, kImageSize);
    const RgbaImage truth = RenderMesh(sphere, view, shading).colour;
    const RgbaImage diffuse_image = Render(model, view, {}),
                    view_image = Render(model, view, {true, false, false});
    MaybeWrite("specular_truth_" + std::to_string(left_out), truth);
    MaybeWrite("specular_diffuse_" + std::to_string(left_out), diffuse_image);
    MaybeWrite("specular_view_" + std::to_string(left_out), view_image);
    const double diffuse = MaskedPsnr(truth, diffuse_image);
    const double view_dependent = MaskedPsnr(truth, view_image);
    std::printf("specular sphere, view %d left out: diffuse %.2f dB, view %.2f dB\n", left_out, diffuse,
                view_dependent);
    // Measured: diffuse 18.72 / 18.67 / 20.51 dB, view 25.16 / 24.60 / 24.28 dB.
    EXPECT_GT(view_dependent, diffuse + 3.0) << "left out " << left_out;
    diffuse_sum += diffuse;
    view_sum += view_dependent;
  }
  EXPECT_GT(view_sum / 3, 23.5);
  EXPECT_GT(view_sum / 3 - diffuse_sum / 3, 4.0);  // measured 5.05 dB
}

// From one of its own reference cameras the view-dependent colour gives back that camera's image, highlight
// included (the nearest camera wins); the diffuse blend cannot.
TEST(RenderQuality, ViewDependentColourReproducesAReferenceView) {
  const Mesh sphere = SpecularSphere();
  const Shading shading = Highlight();
  const std::vector<Camera> rig = RigWithout(25, 3);
  const RenderModel model = EncodeDecodePreprocess(sphere, rig, shading);
  const RgbaImage truth = RenderMesh(sphere, rig[0], shading).colour;
  const double diffuse = MaskedPsnr(truth, Render(model, rig[0], {}));
  const double view_dependent = MaskedPsnr(truth, Render(model, rig[0], {true, false, false}));
  std::printf("reference view 0: diffuse %.2f dB, view %.2f dB\n", diffuse, view_dependent);
  EXPECT_GT(view_dependent, 38.0);  // measured 42.37 dB (diffuse 19.37 dB)
  EXPECT_GT(view_dependent, diffuse + 15.0);
}

// Lit mode against the analytic Phong image of the same sphere: normals from the smoothed depth maps.
TEST(RenderQuality, LitSphereMatchesAnalyticPhong) {
  const float radius = 0.8f;
  Mesh sphere = MakeSphereMesh(96, radius);
  sphere.vertex_colours.assign(sphere.positions.size(), Rgba8{200, 180, 140, 255});
  const RenderModel model = EncodeDecodePreprocess(sphere, RigWithout(25, 5), Shading{});
  const Camera view = RigCamera(25, 5, kImageSize);
  RenderOptions options;
  options.lights = {Light{false, {-0.3, 0.7, 0.6}, {1, 1, 1}},
                    Light{true, {2.5, -1.0, 2.0}, {0.4, 0.3, 0.2}}};
  options.material = {0.2, 0.7, 0.4, 24};
  const RgbaImage render = Render(model, view, {false, false, true}, options);
  // The analytic image: the ray through each pixel centre against the true sphere, Phong at the hit point.
  const CameraModel camera(view);
  RgbaImage truth(view.width, view.height);
  const double albedo[3] = {200 / 255.0, 180 / 255.0, 140 / 255.0};
  for (uint32_t y = 0; y < view.height; ++y) {
    for (uint32_t x = 0; x < view.width; ++x) {
      const Vec3 eye = camera.position();
      const Vec3 dir = Normalized(Sub(camera.Unproject({x + 0.5, y + 0.5, 1.0}), eye));
      const double b = Dot(eye, dir), c = Dot(eye, eye) - double{radius} * radius;
      const double disc = b * b - c;
      if (disc < 0) continue;
      const double t = -b - std::sqrt(disc);
      const Vec3 p{eye[0] + t * dir[0], eye[1] + t * dir[1], eye[2] + t * dir[2]};
      const Vec3 n = Normalized(p), v = {-dir[0], -dir[1], -dir[2]};
      if (Dot(n, v) < 0.2) continue;  // leave the rim (grazing pixels) out of the mask
      double rgb[3] = {options.material.ambient * albedo[0], options.material.ambient * albedo[1],
                       options.material.ambient * albedo[2]};
      for (const Light& light : options.lights) {
        const Vec3 l = light.point ? Normalized(Sub(light.vector, p)) : Normalized(light.vector);
        const double nl = Dot(n, l);
        if (nl <= 0) continue;
        const double rv = 2 * nl * Dot(n, v) - Dot(l, v);
        const double spec =
            rv > 0 ? options.material.specular * std::pow(rv, options.material.shininess) : 0.0;
        for (int k = 0; k < 3; ++k)
          rgb[k] += (options.material.diffuse * nl * albedo[k] + spec) * light.colour[k];
      }
      uint8_t* out = truth.at(x, y);
      for (int k = 0; k < 3; ++k)
        out[k] = static_cast<uint8_t>(std::lround(std::clamp(rgb[k], 0.0, 1.0) * 255));
      out[3] = 255;
    }
  }
  const double psnr = MaskedPsnr(truth, render);
  RecordProperty("psnr_lit", std::to_string(psnr));
  std::printf("lit sphere: %.2f dB\n", psnr);
  EXPECT_GT(psnr, 40.0);  // measured 44.60 dB
}

// Two nested half-transparent spheres: the outer one red on the half facing the test view and green on the
// other, the inner one blue. Reference views: 12 cameras outside, and 6 orthographic ones in the gap between
// the shells looking inwards (the only way a camera sees the inner sphere). The render from an unseen outside
// view must match the analytic back-to-front composite of the four layers along each ray, and not the
// front-to-back one.
TEST(RenderQuality, NestedTransparentShellsCompositeInBackToFrontOrder) {
  const float outer = 0.85f, inner = 0.4f;
  const Camera view = RigCamera(13, 4, kImageSize);
  const Vec3 towards_view = Normalized({view.position[0], view.position[1], view.position[2]});
  auto front = [&](double x, double y, double z) {
    return x * towards_view[0] + y * towards_view[1] + z * towards_view[2] > 0;
  };
  Mesh mesh = MakeSphereMesh(96, outer);
  mesh.vertex_colours.clear();
  for (const auto& p : mesh.positions) {
    mesh.vertex_colours.push_back(front(p[0], p[1], p[2]) ? Rgba8{230, 40, 40, 128}
                                                          : Rgba8{40, 220, 60, 128});
  }
  const Mesh inner_mesh = MakeSphereMesh(64, inner);
  const uint32_t base = static_cast<uint32_t>(mesh.positions.size());
  for (const auto& p : inner_mesh.positions) {
    mesh.positions.push_back(p);
    mesh.vertex_colours.push_back(Rgba8{40, 60, 230, 128});
  }
  for (const auto& t : inner_mesh.triangles)
    mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});

  std::vector<Camera> cameras = RigWithout(13, 4);
  const double gap = 0.6;  // between the shells
  for (const Vec3& d :
       {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, -1, 0}, Vec3{0, 0, 1}, Vec3{0, 0, -1}}) {
    Camera camera;
    camera.position = {static_cast<float>(d[0] * gap), static_cast<float>(d[1] * gap),
                       static_cast<float>(d[2] * gap)};
    camera.orientation =
        OrientationLookingAlong({-d[0], -d[1], -d[2]}, std::abs(d[1]) > 0.5 ? Vec3{0, 0, 1} : Vec3{0, 1, 0});
    camera.orthographic = true;
    camera.field_of_view = {0.84f, 0.84f};
    camera.near_plane = 0.0f;
    camera.far_plane = 2.0f;
    camera.width = camera.height = 96;
    cameras.push_back(camera);
  }
  const RenderModel model = EncodeDecodePreprocess(mesh, cameras, Shading{});
  const RgbaImage render = Render(model, view, {false, true, false});

  // Analytic composites along each pixel's ray over the black, transparent background.
  const CameraModel camera(view);
  RgbaImage back_to_front(view.width, view.height), front_to_back(view.width, view.height);
  const double a = 128 / 255.0;
  for (uint32_t y = 0; y < view.height; ++y) {
    for (uint32_t x = 0; x < view.width; ++x) {
      const Vec3 eye = camera.position();
      const Vec3 dir = Normalized(Sub(camera.Unproject({x + 0.5, y + 0.5, 1.0}), eye));
      // Layers from front to back: (colour) per intersection.
      std::vector<std::pair<double, std::array<double, 3>>> layers;
      for (double r : {double{outer}, double{inner}}) {
        const double b = Dot(eye, dir), c = Dot(eye, eye) - r * r, disc = b * b - c;
        if (disc <= 0) continue;
        for (double t : {-b - std::sqrt(disc), -b + std::sqrt(disc)}) {
          const bool near_half = front(eye[0] + t * dir[0], eye[1] + t * dir[1], eye[2] + t * dir[2]);
          std::array<double, 3> colour = r == inner  ? std::array<double, 3>{40, 60, 230}
                                         : near_half ? std::array<double, 3>{230, 40, 40}
                                                     : std::array<double, 3>{40, 220, 60};
          layers.push_back({t, colour});
        }
      }
      if (layers.empty()) continue;
      std::sort(layers.begin(), layers.end());
      auto composite = [&](bool reverse, RgbaImage& out) {
        double c[3] = {0, 0, 0}, alpha = 0;
        for (size_t i = 0; i < layers.size(); ++i) {
          const auto& colour =
              layers[reverse ? i : layers.size() - 1 - i].second;  // back first, unless reversed
          for (int k = 0; k < 3; ++k) c[k] = colour[k] * a + c[k] * (1 - a);
          alpha = a + alpha * (1 - a);
        }
        uint8_t* px = out.at(x, y);
        for (int k = 0; k < 3; ++k) px[k] = static_cast<uint8_t>(std::lround(c[k] / alpha));
        px[3] = static_cast<uint8_t>(std::lround(alpha * 255));
      };
      composite(false, back_to_front);
      composite(true, front_to_back);
    }
  }
  MaybeWrite("shells_render", render);
  MaybeWrite("shells_back_to_front", back_to_front);
  MaybeWrite("shells_front_to_back", front_to_back);
  const double right = MaskedPsnr(back_to_front, render), wrong = MaskedPsnr(front_to_back, render);
  RecordProperty("psnr_back_to_front", std::to_string(right));
  RecordProperty("psnr_front_to_back", std::to_string(wrong));
  SCOPED_TRACE(testing::Message() << "back to front " << right << " dB, front to back " << wrong << " dB");
  std::printf("nested shells: against back to front %.2f dB, against front to back %.2f dB\n", right, wrong);
  EXPECT_GT(right, 24.0);          // measured 26.20 dB (the error sits on the silhouette's rim)
  EXPECT_GT(right, wrong + 10.0);  // measured 12.87 dB against the front-to-back composite
  // Alpha: four layers of 128 where the ray crosses both shells (the centre of the frame).
  EXPECT_NEAR(render.at(view.width / 2, view.height / 2)[3],
              back_to_front.at(view.width / 2, view.height / 2)[3], 6);
}

}  // namespace
}  // namespace oic
