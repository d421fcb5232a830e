// oicdec: an OctreeImage bitstream (.oic) -> voxel centres in model coordinates (PLY), rendered frames (PNG,
// EXR), the reference images and cameras, or a report (--info, and --compare against a reference cloud).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <utility>

#include "codec/encoders/image_encoder.h"
#include "codec/ingest/camera_json.h"
#include "codec/ingest/ply_reader.h"
#include "decoder/container.h"
#include "decoder/octree_image_decoder.h"
#include "decoder/parallel_for.h"
#include "decoder/voxel_colours.h"
#include "decoder/voxel_views.h"
#include "renderer/frame_renderer.h"
#include "renderer/preprocess.h"
#include "renderer/view_camera.h"
#include "tools/cloud_metrics.h"
#include "tools/command_line.h"
#include "tools/frame_output.h"
#include "tools/render_options.h"
#include "tools/tool_support.h"
#include "tools/voxel_ply.h"

namespace {

constexpr const char* kTool = "oicdec";
constexpr int kFrameJpegQuality = 95;  // frames for looking at: no visible ringing on silhouettes

struct Options {
  std::string input;
  std::string output;
  bool info = false;
  int level = -1;
  bool ascii = false;
  bool double_precision = false;
  bool quiet = false;
  // --render and its options (docs/rendering.md); the specs are parsed by PlanRender.
  std::string render;
  std::string size = "512x512";
  std::string view = "orbit:30,20,2.6";
  std::string up = "+y";
  bool up_given = false;
  std::string projection = "perspective";
  double fov = 45;
  bool fov_given = false, projection_given = false;
  std::string mode;  // empty: diffuse, or lit when the stream has no reference images
  std::vector<std::string> lights;
  std::string material;
  std::string kernel;
  std::string background = "0,0,0,0";
  int turntable = 0;
  bool depth = false;
  unsigned threads = 0;
  std::string images_dir;
  std::string cameras_json;
  bool index_property = false;
  bool no_colour = false;
  std::string compare;  // --compare REF.ply
  std::string memory_limit = oic::kDefaultMemoryLimit;
  uint64_t memory_limit_bytes = 0;  // parsed from memory_limit
};

// An output whose bytes are all made: written to its staged file now (so that what the run holds stays
// small), committed with the others at the end.
oic::Status Stage(const std::string& path, std::span<const uint8_t> bytes,
                  std::vector<oic::StagedOutput>& staged) {
  OIC_ASSIGN_OR_RETURN(oic::StagedOutput output, oic::StagedOutput::Create(path));
  OIC_RETURN_IF_ERROR(output.Write(bytes));
  OIC_RETURN_IF_ERROR(output.Close());
  staged.push_back(std::move(output));
  return oic::Status::Ok();
}

// Every decoded reference image as DIR/image_NNN.png (RGBA when it has alpha), staged.
oic::Status EncodeImages(const std::string& dir, const oic::OctreeImage& image,
                         std::vector<oic::StagedOutput>& staged) {
  using namespace oic;
  for (size_t i = 0; i < image.images.size(); ++i) {
    const ReferenceImage& r = image.images[i];
    std::vector<uint8_t> rgb;
    if (!r.has_alpha) {
      rgb.reserve(r.pixels.pixel_count() * 3);
      for (size_t p = 0; p < r.pixels.pixel_count(); ++p)
        rgb.insert(rgb.end(), &r.pixels.rgba[4 * p], &r.pixels.rgba[4 * p + 3]);
    }
    OIC_ASSIGN_OR_RETURN(
        std::vector<uint8_t> png,
        EncodePng(r.pixels.width, r.pixels.height, r.has_alpha ? 4 : 3,
                  r.has_alpha ? std::span<const uint8_t>(r.pixels.rgba) : std::span<const uint8_t>(rgb)));
    char name[32];
    std::snprintf(name, sizeof name, "image_%03zu.png", i);
    OIC_RETURN_IF_ERROR(Stage((std::filesystem::path(dir) / name).string(), png, staged));
  }
  return Status::Ok();
}

void PrintInfo(const std::string& name, std::span<const uint8_t> file, const oic::Container& container,
               const oic::OctreeImage& image) {
  using namespace oic;
  const Header& h = container.header;
  const Bvo& bvo = image.bvo;
  std::printf("file: %s (%s bytes)\n", name.c_str(), std::to_string(file.size()).c_str());
  std::printf("format: oic %u.%u\n", h.version_major, h.version_minor);
  std::printf("profile: %s\n", ProfileName(image.profile));
  std::printf("octreeResolution: %u (depth %d)\n", h.octree_resolution, bvo.depth());
  std::printf("cube: origin (%.9g, %.9g, %.9g), scale %.9g model units per voxel\n", h.origin[0], h.origin[1],
              h.origin[2], h.scale);
  std::printf("images: %u%s\n", h.image_count,
              image.voxel_image_index.empty() ? "" : " (with TBVO voxelImageIndex)");
  for (size_t i = 0; i < image.cameras.size(); ++i) {
    const Camera& c = image.cameras[i];
    const ReferenceImage& r = image.images[i];
    std::printf(
        "  %zu: %s %ux%u, position (%.6g, %.6g, %.6g), orientation (%.6g, %.6g, %.6g, %.6g), "
        "fieldOfView (%.6g, %.6g), near %.6g, far %.6g; %s%s, %s bytes\n",
        i, c.orthographic ? "orthographic" : "perspective", c.width, c.height, c.position[0], c.position[1],
        c.position[2], c.orientation[0], c.orientation[1], c.orientation[2], c.orientation[3],
        c.field_of_view[0], c.field_of_view[1], c.near_plane, c.far_plane, ImageCodecName(r.codec),
        r.has_alpha ? " + alpha" : "", std::to_string(r.coded_bytes).c_str());
  }
  std::printf("chunks:\n");
  for (const ChunkView& chunk : container.chunks) {
    std::printf("  %s  at byte %s, %s payload bytes", ChunkTypeName(chunk.type).c_str(),
                std::to_string(chunk.offset).c_str(), std::to_string(chunk.payload.size()).c_str());
    if (chunk.type == kChunkBvo && bvo.voxel_count() > 0) {
      const double stream_bits = 8.0 * static_cast<double>(chunk.payload.size() - 16);
      std::printf(" (node data %s bytes, %.4f bits per occupied voxel)",
                  std::to_string(chunk.payload.size() - 16).c_str(),
                  stream_bits / static_cast<double>(bvo.voxel_count()));
    }
    std::printf("\n");
  }
  std::printf("nodes per level:\n");
  for (int level = 0; level < bvo.depth(); ++level) {
    std::printf("  %2d: %s\n", level, std::to_string(bvo.LevelNodeCount(level)).c_str());
  }
  std::printf("nodes: %s\n", std::to_string(bvo.node_count()).c_str());
  if (!bvo.empty()) {
    const ObjectBounds bounds = BoundsOf(bvo);
    const int longest = LongestAxis(bounds);
    std::printf("extent: %.6g x %.6g x %.6g model units (x, y, z; stray parts left out)", bounds.extent[0],
                bounds.extent[1], bounds.extent[2]);
    if (longest >= 0) {
      const char axis = static_cast<char>('x' + longest);
      std::printf(", longest along %c: the up axis if it stands (render with --up +%c or -%c)", axis, axis,
                  axis);
    }
    std::printf("\n");
  }
  std::printf("voxels: %s\n", std::to_string(bvo.voxel_count()).c_str());
  if (bvo.voxel_count() > 0) {
    std::printf("bpov: %.4f (whole file), %.4f (raw node bytes)\n",
                8.0 * static_cast<double>(file.size()) / static_cast<double>(bvo.voxel_count()),
                8.0 * static_cast<double>(bvo.node_count()) / static_cast<double>(bvo.voxel_count()));
  }
}

// Everything --render asks for, parsed and checked before the stream is read.
struct RenderPlan {
  oic::ViewSpec view;
  std::optional<oic::Camera> file_camera;  // ViewSpec::Kind::kFile, already given the frame size
  std::array<uint32_t, 2> size{};
  bool orthographic = false;
  std::optional<oic::RenderMode> mode;  // unset: the default for the stream
  oic::RenderOptions render;            // all but the camera and the mode
  std::vector<std::string> outputs;     // one per frame
  oic::FrameFormat format = oic::FrameFormat::kPng;
  oic::UpAxis up;
};

oic::StatusOr<oic::Camera> CameraFromFile(const oic::ViewSpec& view) {
  using namespace oic;
  OIC_ASSIGN_OR_RETURN(const std::vector<Camera> cameras, ReadCameraFile(view.path));
  if (view.index >= cameras.size()) {
    return InvalidArgument("--view '", view.path, "#", view.index, "': the file has ", cameras.size(),
                           " camera", cameras.size() == 1 ? "" : "s");
  }
  return cameras[view.index];
}

oic::StatusOr<RenderPlan> PlanRender(const Options& options) {
  using namespace oic;
  RenderPlan plan;
  OIC_ASSIGN_OR_RETURN(plan.view, ParseViewSpec(options.view));
  OIC_ASSIGN_OR_RETURN(plan.size, ParseImageSize(options.size));
  plan.orthographic = options.projection == "orthographic";
  if (!options.mode.empty()) {
    OIC_ASSIGN_OR_RETURN(plan.mode, ParseRenderMode(options.mode));
  }
  if (!options.lights.empty()) {
    plan.render.lights.clear();
    for (const std::string& text : options.lights) {
      OIC_ASSIGN_OR_RETURN(Light light, ParseLight(text));
      plan.render.lights.push_back(light);
    }
  }
  if (!options.material.empty()) {
    OIC_ASSIGN_OR_RETURN(plan.render.material, ParseMaterial(options.material));
  }
  if (!options.kernel.empty()) {
    OIC_ASSIGN_OR_RETURN(plan.render.direction_kernel, ParseKernel(options.kernel));
  }
  OIC_ASSIGN_OR_RETURN(plan.render.background, ParseBackground(options.background));
  plan.render.threads = options.threads;
  OIC_ASSIGN_OR_RETURN(plan.format, FrameFormatFromName(options.render));
  if (options.depth && plan.format != FrameFormat::kExr) {
    return InvalidArgument("--depth needs an .exr output (PNG and JPEG have no depth channel)");
  }
  if (plan.view.kind == ViewSpec::Kind::kFile) {
    if (options.projection_given || options.fov_given) {
      return InvalidArgument("--view '", options.view,
                             "' takes its projection and field of view from the file; "
                             "--projection and --fov do not apply");
    }
    OIC_ASSIGN_OR_RETURN(const Camera camera, CameraFromFile(plan.view));
    plan.file_camera = WithImageSize(camera, plan.size[0], plan.size[1]);
    if (const Status valid = CheckCamera(*plan.file_camera); !valid.ok()) {
      return InvalidArgument("--view '", options.view, "' at --size ", options.size, ": ", valid.message());
    }
  }
  if (options.up_given) {
    OIC_ASSIGN_OR_RETURN(plan.up, ParseUpAxis(options.up));
    if (plan.view.kind != ViewSpec::Kind::kOrbit) {
      return InvalidArgument("--up turns orbit views; --view '", options.view, "' places its camera itself");
    }
  }
  if (options.turntable > 0) {
    if (plan.view.kind != ViewSpec::Kind::kOrbit) {
      return InvalidArgument("--turntable needs an orbit view (--view orbit:AZ,EL[,DIST]), not '",
                             options.view, "'");
    }
    if (options.render == "-")
      return InvalidArgument("--turntable writes files; it cannot go with --render -");
    OIC_ASSIGN_OR_RETURN(plan.outputs,
                         FrameFileNames(options.render, static_cast<size_t>(options.turntable)));
  } else {
    plan.outputs = {options.render};
  }
  return plan;
}

// The viewing camera of frame k of the plan (k > 0 only for a turntable).
oic::StatusOr<oic::Camera> FrameCamera(const RenderPlan& plan, const oic::ObjectBounds& bounds,
                                       const Options& options, size_t k) {
  using namespace oic;
  switch (plan.view.kind) {
    case ViewSpec::Kind::kOrbit: {
      OrbitView orbit;
      orbit.azimuth_deg =
          plan.view.azimuth_deg + 360.0 * static_cast<double>(k) / std::max(options.turntable, 1);
      orbit.elevation_deg = plan.view.elevation_deg;
      orbit.distance = plan.view.distance;
      orbit.up = plan.up;
      orbit.fov_deg = options.fov_given ? options.fov : 0;
      orbit.orthographic = plan.orthographic;
      orbit.width = plan.size[0];
      orbit.height = plan.size[1];
      if (const Status valid = CheckOrbitView(orbit); !valid.ok()) {
        return InvalidArgument("--view '", options.view, "': ", valid.message());
      }
      return OrbitCamera(bounds, orbit);
    }
    case ViewSpec::Kind::kCamera: {
      auto camera = PosedCamera(plan.view.position, plan.view.orientation, bounds, options.fov,
                                plan.orthographic, plan.size[0], plan.size[1]);
      if (!camera.ok()) return camera.status().WithContext(StrCat("--view '", options.view, "': "));
      return camera;
    }
    case ViewSpec::Kind::kFile:
      return *plan.file_camera;
  }
  return InvalidArgument("unknown view");
}

// Every frame's camera, checked before the (expensive) preprocessing: the frame's pixel count, and fields a
// view can push out of float range (a huge orbit distance, a field of view that rounds to 180 degrees).
oic::StatusOr<std::vector<oic::Camera>> FrameCameras(const RenderPlan& plan, const oic::ObjectBounds& bounds,
                                                     const Options& options) {
  using namespace oic;
  std::vector<Camera> cameras;
  for (size_t k = 0; k < plan.outputs.size(); ++k) {
    OIC_ASSIGN_OR_RETURN(Camera camera, FrameCamera(plan, bounds, options, k));
    if (const Status valid = CheckCamera(camera); !valid.ok()) {
      return InvalidArgument("--view '", options.view, "' at --size ", plan.size[0], "x", plan.size[1],
                             " gives an unusable camera: ", valid.message());
    }
    cameras.push_back(camera);
  }
  return cameras;
}

// "0.4,0.8,0.45": defaults for --help.
template <class Values>
std::string Numbers(const Values& values) {
  std::string text;
  for (double v : values) {
    char number[32];
    std::snprintf(number, sizeof number, "%s%g", text.empty() ? "" : ",", v);
    text += number;
  }
  return text;
}
std::string Numbers(std::initializer_list<double> values) {
  return Numbers<std::initializer_list<double>>(values);
}

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

unsigned ThreadCount(const Options& options) { return oic::ResolveThreads(options.threads); }

// A frame being drawn (FrameRenderer's planes) and one waiting for its encoder (the frame and the encoder's
// buffers), bytes per pixel (docs/rendering.md).
constexpr uint64_t kDrawnFrameBytesPerPixel = 65, kEncodedFrameBytesPerPixel = 40;

// How many frames are encoded at once: one per thread, at most 16, within a quarter of the memory limit.
size_t FrameBatch(const RenderPlan& plan, const Options& options, uint64_t memory_limit) {
  const uint64_t frame_bytes = uint64_t{plan.size[0]} * plan.size[1] * kEncodedFrameBytesPerPixel;
  return std::clamp<size_t>(
      std::min<uint64_t>(ThreadCount(options), memory_limit / 4 / std::max<uint64_t>(frame_bytes, 1)), 1, 16);
}

std::string Mebibytes(uint64_t bytes) {
  char text[32];
  if (bytes >= (uint64_t{1} << 30)) {
    std::snprintf(text, sizeof text, "%.1f GiB",
                  static_cast<double>(bytes) / static_cast<double>(uint64_t{1} << 30));
  } else {
    std::snprintf(text, sizeof text, "%.0f MiB",
                  static_cast<double>(bytes) / static_cast<double>(uint64_t{1} << 20));
  }
  return text;
}

oic::VoxelPlyOptions PlyOptions(const Options& options) {
  oic::VoxelPlyOptions ply;
  ply.ascii = options.ascii;
  ply.double_precision = options.double_precision;
  ply.colour = !options.no_colour;
  ply.image_index = options.index_property;
  return ply;
}

// The voxels' colours and chosen images are needed by the PLY (unless it streams without them) and by
// --compare (when the stream has colour to compare).
bool NeedsColouring(const oic::OctreeImage& image, const Options& options) {
  return (!options.output.empty() && oic::VoxelPlyNeedsColouring(image, PlyOptions(options))) ||
         (!options.compare.empty() && !image.cameras.empty());
}

// What the run will hold at its peak, estimated before the work from the decoded object: the object itself,
// the voxels' colours (none when the PLY streams without them), --compare's reference and search structures,
// the render model and the frames being made. Refused, naming the parts, when it is over --memory-limit.
oic::Status CheckRunMemory(const oic::OctreeImage& image, const oic::Bvo& bvo, const Options& options,
                           const std::optional<RenderPlan>& plan, const oic::PointCloud* reference) {
  using namespace oic;
  std::vector<std::pair<std::string, uint64_t>> parts;
  uint64_t object = image.bvo.node_count() + bvo.node_count() + image.voxel_image_index.size();
  for (const ReferenceImage& r : image.images) object += r.pixels.rgba.size();
  parts.emplace_back("the decoded stream", object);
  if (NeedsColouring(image, options)) {
    // The voxels, their image indices, colours both ways, and the best-view search's depth buffers.
    uint64_t pixels = 0;
    for (const Camera& c : image.cameras) pixels += uint64_t{c.width} * c.height;
    parts.emplace_back(options.output.empty() ? "the voxels' colours" : "the PLY's colours",
                       bvo.voxel_count() * 24 + pixels * 8);
  }
  if (reference != nullptr) {
    // The reference as read and in voxels, the decoded voxels as a cloud, and the comparison's own.
    const uint64_t points = reference->positions.size();
    parts.emplace_back("the comparison", points * (24 + 4 + 16) + bvo.voxel_count() * 16 +
                                             EstimateCompareBytes(points, bvo.voxel_count()));
  }
  if (plan) {
    OctreeImage rendered;
    rendered.bvo = bvo;
    rendered.cameras = image.cameras;
    parts.emplace_back("the render model", EstimatePreprocessBytes(rendered, ThreadCount(options)));
    const uint64_t pixels = uint64_t{plan->size[0]} * plan->size[1];
    const size_t batch =
        std::min(FrameBatch(*plan, options, options.memory_limit_bytes), plan->outputs.size());
    parts.emplace_back("the frames",
                       pixels * (kDrawnFrameBytesPerPixel + batch * kEncodedFrameBytesPerPixel));
  }
  uint64_t total = 0;
  for (const auto& part : parts) total += part.second;
  if (total <= options.memory_limit_bytes) return Status::Ok();
  std::string list;
  for (const auto& [name, bytes] : parts)
    list += StrCat(list.empty() ? "" : ", ", name, " ", Mebibytes(bytes));
  return LimitExceeded(
      "this run needs about ", Mebibytes(total), " (", list, "), over the memory limit of ",
      Mebibytes(options.memory_limit_bytes), " (--memory-limit ", options.memory_limit, ")",
      plan ? "; --level renders a coarser cut" : "",
      reference != nullptr ? "; --level compares a coarser cut" : "",
      !options.output.empty() && !options.no_colour ? "; -o with --no-colour streams the PLY" : "");
}

// Preprocesses the object and renders every frame of the plan into staged outputs (encoded, not committed);
// returns the summary line.
oic::StatusOr<std::string> RenderFrames(const oic::OctreeImage& object, const RenderPlan& plan,
                                        const Options& options, oic::ProgressBar& progress,
                                        uint64_t memory_limit, std::vector<oic::StagedOutput>& staged,
                                        std::vector<std::string>& warnings) {
  using namespace oic;
  const ObjectBounds bounds = BoundsOf(object.bvo);
  OIC_ASSIGN_OR_RETURN(const std::vector<Camera> cameras, FrameCameras(plan, bounds, options));
  RenderOptions render = plan.render;
  // By default the shape shows: lit when there is no colour to show (no images, or images of one colour).
  const bool colourless = object.cameras.empty() || !ImagesCarryColour(object);
  render.mode = plan.mode.value_or(colourless ? RenderMode{false, false, true} : RenderMode{});

  progress.Stage("preprocessing");
  const auto preprocess_start = std::chrono::steady_clock::now();
  PreprocessOptions preprocess;
  preprocess.threads = options.threads;
  auto model = PreprocessOctreeImage(object, preprocess);
  if (!model.ok()) return model.status().WithContext("preprocessing: ");
  const double preprocess_ms = MillisecondsSince(preprocess_start);

  progress.Stage("rendering");
  // Frames are rendered one after the other (each on all threads), then encoded in parallel batches: PNG's
  // deflate costs more than the frame itself. Each encoded frame goes to its staged file at once.
  const size_t batch = FrameBatch(plan, options, memory_limit);
  FrameRenderer renderer;
  std::vector<Frame> frames(std::min(batch, cameras.size()));
  RenderStats total;
  double render_ms = 0;
  for (size_t first = 0; first < cameras.size(); first += batch) {
    const size_t count = std::min(batch, cameras.size() - first);
    for (size_t i = 0; i < count; ++i) {
      render.camera = cameras[first + i];
      RenderStats stats;
      const auto start = std::chrono::steady_clock::now();
      OIC_RETURN_IF_ERROR(renderer.Render(*model, render, frames[i], &stats));
      render_ms += MillisecondsSince(start);
      if (stats.covered_pixels == 0) {
        const std::string& name = plan.outputs[first + i];
        warnings.push_back(StrCat(name == "-" ? std::string("the frame") : StrCat("frame '", name, "'"),
                                  " shows nothing: the view (--view ", options.view, ") misses the object"));
      }
      total.splats += stats.splats;
      total.covered_pixels += stats.covered_pixels;
    }
    std::vector<StatusOr<std::vector<uint8_t>>> encoded(count, Status::Ok());
    auto encode = [&](size_t i) {
      switch (plan.format) {
        case FrameFormat::kPng:
          encoded[i] = EncodeFramePng(frames[i]);
          break;
        case FrameFormat::kJpeg:
          encoded[i] =
              EncodeFrameJpeg(frames[i], {render.background[0], render.background[1], render.background[2]},
                              kFrameJpegQuality);
          break;
        case FrameFormat::kExr:
          encoded[i] = EncodeFrameExr(frames[i], options.depth);
          break;
      }
    };
    OIC_RETURN_IF_ERROR(ParallelFor(count, ThreadCount(options), [&](size_t i, size_t) { encode(i); }));
    for (size_t i = 0; i < count; ++i) {
      if (!encoded[i].ok()) return encoded[i].status();
      OIC_RETURN_IF_ERROR(Stage(plan.outputs[first + i], encoded[i].value(), staged));
    }
  }
  const uint64_t n = cameras.size();
  const std::string size = StrCat(plan.size[0], "x", plan.size[1]);
  const std::string where = n == 1 ? (plan.outputs[0] == "-" ? "standard output" : plan.outputs[0])
                                   : StrCat(plan.outputs.front(), " .. ", plan.outputs.back());
  char timing[128];
  if (n == 1) {
    std::snprintf(timing, sizeof timing, "preprocessing %.0f ms, frame %.1f ms", preprocess_ms, render_ms);
  } else {
    std::snprintf(timing, sizeof timing, "preprocessing %.0f ms, %llu frames %.0f ms (%.1f ms each)",
                  preprocess_ms, static_cast<unsigned long long>(n), render_ms,
                  render_ms / static_cast<double>(n));
  }
  std::string notes;
  if (!plan.mode && colourless && !object.cameras.empty()) {
    notes += StrCat("\n", kTool,
                    ": the reference views carry no colour, so the default mode is lit (shaded); "
                    "--mode diffuse draws their flat colour");
  }
  if (const int longest = LongestAxis(bounds);
      !options.up_given && plan.view.kind == ViewSpec::Kind::kOrbit && longest >= 0 && longest != 1) {
    const char axis = static_cast<char>('x' + longest);
    notes += StrCat("\n", kTool, ": the object is longest along ", axis,
                    "; if it stands on that axis, --up +", axis, " (or -", axis, ") shows it upright");
  }
  return StrCat(kTool, ": rendered ", n == 1 ? "" : StrCat(n, " frames "), size, " ",
                RenderModeName(render.mode), " from ", object.cameras.size(), " reference views (",
                WithThousands(total.splats / n), " splats, ", WithThousands(total.covered_pixels / n),
                " pixels covered", n == 1 ? "" : " per frame", "); ", timing, " -> ", where, notes);
}

// --compare: the reference against the decoded voxels of `cut` (their colours from `colouring`, when the
// stream has them), as the report's lines (docs/quality-metrics.md). The reference is let go once it is in
// voxels.
oic::StatusOr<std::string> CompareWithReference(oic::PointCloud reference, const oic::Bvo& cut, int level,
                                                const oic::VoxelColouring* colouring,
                                                const Options& options) {
  using namespace oic;
  auto in_voxels = VoxelizeReference(reference.positions, reference.colours, cut.mapping(), cut.resolution());
  if (!in_voxels.ok()) return in_voxels.status().WithContext(StrCat("--compare '", options.compare, "': "));
  reference = PointCloud{};
  VoxelCloud decoded;
  decoded.points.reserve(cut.voxel_count());
  auto add = [&](std::span<const Voxel> voxels) {
    for (const Voxel& v : voxels) {
      decoded.points.push_back(
          {static_cast<int32_t>(v.x), static_cast<int32_t>(v.y), static_cast<int32_t>(v.z)});
    }
  };
  if (colouring != nullptr) {
    add(colouring->voxels);
    decoded.colours = colouring->colours;
  } else {
    cut.ForEachVoxelChunk(size_t{1} << 13, add);
  }
  CloudCompareOptions compare;
  compare.peak = std::max<double>(cut.resolution() - 1.0, 1.0);
  compare.threads = options.threads;
  OIC_ASSIGN_OR_RETURN(const CloudComparison result, CompareClouds(*in_voxels, decoded, compare));
  return StrCat("compare: ", options.compare, ", ", result.reference_points, " reference points in ",
                result.reference_voxels, " voxels; decoded ", result.decoded_voxels, " voxels at level ",
                level, "\n", FormatComparison(result, "the stream has no reference images"));
}

// Every output's destination can be written, checked before any work (a folder named by --images may be
// created: its nearest existing ancestor is checked).
oic::Status CheckDestinations(const Options& options, const std::optional<RenderPlan>& plan) {
  using namespace oic;
  if (!options.output.empty()) OIC_RETURN_IF_ERROR(CheckOutputDestination("-o", options.output));
  if (!options.cameras_json.empty())
    OIC_RETURN_IF_ERROR(CheckOutputDestination("--cameras-json", options.cameras_json));
  if (plan) {
    for (const std::string& frame : plan->outputs)
      OIC_RETURN_IF_ERROR(CheckOutputDestination("--render", frame));
  }
  if (!options.images_dir.empty()) {
    std::filesystem::path folder = options.images_dir;
    std::error_code error;
    while (!folder.empty() && !std::filesystem::exists(folder, error)) folder = folder.parent_path();
    const std::string existing = folder.empty() ? "." : folder.string();
    if (!std::filesystem::is_directory(existing, error)) {
      return IoError("--images '", options.images_dir, "': '", existing, "' is not a folder");
    }
    OIC_RETURN_IF_ERROR(
        CheckOutputDestination("--images", (std::filesystem::path(existing) / "image_000.png").string()));
  }
  return Status::Ok();
}

// Which outputs would write standard output; more than one of them cannot, except the two reports (--info,
// then --compare's lines).
oic::Status CheckStandardOutput(const Options& options) {
  std::vector<std::string> users;
  if (options.info) users.push_back("--info");
  if (!options.compare.empty()) users.push_back("--compare");
  if (options.output == "-") users.push_back("-o -");
  if (options.render == "-") users.push_back("--render -");
  if (options.cameras_json == "-") users.push_back("--cameras-json -");
  if (users.size() < 2 || (users.size() == 2 && options.info && !options.compare.empty())) {
    return oic::Status::Ok();
  }
  std::string list;
  for (size_t i = 0; i < users.size(); ++i)
    list += (i == 0 ? "" : i + 1 == users.size() ? " and " : ", ") + users[i];
  return oic::InvalidArgument(list, users.size() == 2 ? " would both" : " would all",
                              " write standard output");
}

// What the command line asks for, checked before the stream is read.
oic::Status CheckRequest(const Options& options) {
  using namespace oic;
  if (!options.info && options.output.empty() && options.render.empty() && options.images_dir.empty() &&
      options.cameras_json.empty() && options.compare.empty()) {
    return InvalidArgument(
        "give -o OUTPUT.ply, --render IMAGE.png, --images DIR, --cameras-json FILE, --compare REF.ply or "
        "--info (see --help)");
  }
  OIC_RETURN_IF_ERROR(CheckStandardOutput(options));
  if (!options.output.empty()) {
    OIC_RETURN_IF_ERROR(CheckOutputName("-o", options.output, {".ply"}, "oicdec writes the voxels as PLY"));
  }
  if (!options.cameras_json.empty()) {
    OIC_RETURN_IF_ERROR(
        CheckOutputName("--cameras-json", options.cameras_json, {".json"}, "cameras are JSON"));
  }
  return Status::Ok();
}

int Run(const Options& options) {
  using namespace oic;
  if (const Status request = CheckRequest(options); !request.ok()) return ReportError(kTool, request);
  std::optional<RenderPlan> plan;
  if (!options.render.empty()) {
    auto planned = PlanRender(options);
    if (!planned.ok()) return ReportError(kTool, planned.status());
    plan = std::move(planned).value();
  }
  if (const Status destinations = CheckDestinations(options, plan); !destinations.ok()) {
    return ReportError(kTool, destinations);
  }
  const bool compare = !options.compare.empty();
  const bool writes = !options.output.empty() || plan || !options.images_dir.empty() ||
                      !options.cameras_json.empty() || compare;
  ProgressBar progress((plan ? 5 : 3) + (compare ? 2 : 0), options.quiet || !writes);
  // Errors are reported after the bar is gone, so the one line stands alone.
  auto fail = [&](const Status& status) {
    progress.Done();
    return ReportError(kTool, status);
  };
  // The reference first: a wrong name is found before the stream is decoded.
  std::optional<PointCloud> reference;
  if (compare) {
    progress.Stage("reading the reference");
    auto read = ReadPlyPointCloudFile(options.compare);
    if (!read.ok()) return fail(read.status().WithContext("--compare: "));
    if (read->positions.empty()) {
      return fail(InvalidArgument("--compare '", options.compare, "': the file holds no points"));
    }
    reference = std::move(read).value();
  }
  progress.Stage("reading");
  auto file = ReadInput(options.input);
  if (!file.ok()) return fail(file.status());
  progress.Stage("decoding");
  DecodeLimits limits;
  limits.max_memory_bytes = options.memory_limit_bytes;
  auto image = DecodeOctreeImage(*file, limits);
  if (!image.ok()) return fail(image.status().WithContext(StrCat("'", options.input, "': ")));
  if (options.index_property && image->cameras.empty()) {
    return fail(InvalidArgument("--index-property: '", options.input,
                                "' has no reference images, so no voxel has "
                                "an image index"));
  }
  if (options.info) {
    auto container = ParseContainer(*file, DecodeLimits{});
    PrintInfo(options.input, *file, *container, *image);
    if (!writes) {
      progress.Done();
      return 0;
    }
  }

  // Every output is produced in memory first and written only when all of them are ready, so an error (a
  // work limit, a level too deep) leaves no output behind; each file is then written atomically.
  // Every output goes to its staged file as soon as it is made; all are committed together at the end, so an
  // error (a work limit, a level too deep) leaves every target as it was.
  std::vector<StagedOutput> staged;
  std::vector<std::string> messages, warnings;
  Bvo bvo = image->bvo;
  if (options.level >= 0) {
    if (options.level > bvo.depth()) {
      return fail(
          InvalidArgument("--level ", options.level, " is deeper than the octree (depth ", bvo.depth(), ")"));
    }
    bvo = bvo.CutToLevel(options.level);
  }
  if (plan) {  // the views first: a bad one is a clearer error than the memory it would take
    if (auto cameras = FrameCameras(*plan, BoundsOf(bvo), options); !cameras.ok())
      return fail(cameras.status());
  }
  if (compare && bvo.empty()) {
    return fail(InvalidArgument("--compare: '", options.input, "' decodes to no voxels: nothing to compare"));
  }
  if (const Status memory = CheckRunMemory(*image, bvo, options, plan, reference ? &*reference : nullptr);
      !memory.ok()) {
    return fail(memory);
  }
  if (!options.images_dir.empty()) {
    // The one folder a run may create (and leave, empty, when it fails).
    std::error_code error;
    std::filesystem::create_directories(options.images_dir, error);
    if (error) return fail(IoError("cannot create folder '", options.images_dir, "': ", error.message()));
    const Status encoded = EncodeImages(options.images_dir, *image, staged);
    if (!encoded.ok()) return fail(encoded);
  }
  if (!options.cameras_json.empty()) {
    const std::string json = CamerasToJson(image->cameras);
    const Status written = Stage(
        options.cameras_json, std::span(reinterpret_cast<const uint8_t*>(json.data()), json.size()), staged);
    if (!written.ok()) return fail(written);
  }
  const bool voxels_later = !options.output.empty() || compare;
  if (plan) {
    // The object rendered holds the octree (or its --level cut) and, with a cut, no TBVO; both come back for
    // the PLY and the comparison below.
    Bvo full = std::exchange(image->bvo, voxels_later ? bvo : std::move(bvo));
    std::vector<uint8_t> tbvo;
    if (options.level >= 0) tbvo = std::exchange(image->voxel_image_index, {});
    auto message =
        RenderFrames(*image, *plan, options, progress, options.memory_limit_bytes, staged, warnings);
    if (!message.ok()) return fail(message.status());
    messages.push_back(std::move(message).value());
    if (voxels_later) image->bvo = std::move(full);
    if (options.level >= 0) image->voxel_image_index = std::move(tbvo);
  }
  // The voxels' colours, once for the PLY and the comparison: exactly what a decoder gives them.
  const int level = options.level >= 0 ? options.level : image->bvo.depth();
  std::optional<VoxelColouring> colouring;
  if (NeedsColouring(*image, options)) {
    auto coloured = ColourCut(*image, bvo, level);
    if (!coloured.ok()) {
      const Status& choice = coloured.status();
      if (choice.code() != StatusCode::kLimitExceeded) return fail(choice);
      // --no-colour helps only the PLY: --compare always compares the colours there are.
      return fail(
          Status(choice.code(), StrCat(choice.message(), compare ? "; use --level to colour a coarser cut"
                                                                 : "; use --no-colour, or --level to "
                                                                   "colour a coarser cut")));
    }
    colouring = std::move(coloured).value();
  }
  std::string report;
  if (compare) {
    progress.Stage("comparing");
    auto compared =
        CompareWithReference(std::move(*reference), bvo, level, colouring ? &*colouring : nullptr, options);
    reference.reset();
    if (!compared.ok()) return fail(compared.status());
    report = std::move(compared).value();
  }
  // The PLY is written as it is made (it can be far larger than the stream), last.
  if (!options.output.empty()) {
    auto written =
        WriteVoxelPly(options.output, *image, bvo, colouring ? &*colouring : nullptr, PlyOptions(options));
    if (!written.ok()) return fail(written.status());
    staged.push_back(std::move(written).value());
    messages.push_back(StrCat(kTool, ": ", WithThousands(bvo.voxel_count()), " voxel",
                              bvo.voxel_count() == 1 ? "" : "s", " at R=", bvo.resolution(), " -> ",
                              options.output == "-" ? "standard output" : options.output));
  }
  progress.Stage("writing");
  if (const Status committed = CommitOutputs(staged); !committed.ok()) return fail(committed);
  progress.Done();
  std::fputs(report.c_str(), stdout);
  if (!options.quiet) {
    for (const std::string& w : warnings) ReportWarning(kTool, w);
  }
  if (!options.quiet) {
    for (const std::string& m : messages) std::fprintf(stderr, "%s\n", m.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{
      "Decodes an MPEG-4 AFX OctreeImage bitstream (.oic): writes the voxel centres in model coordinates "
      "as PLY, renders the object (PNG or EXR), writes the reference images and cameras, or reports what the "
      "stream holds.",
      kTool};
  app.add_option("input", options.input, "Input .oic file; '-' reads standard input")->required();
  CLI::Option* output = app.add_option(
      "-o,--output", options.output,
      "Output PLY (.ply) of voxel centres, coloured from the reference images; '-' writes standard "
      "output");
  app.add_option("--images", options.images_dir, "Write the decoded reference images as DIR/image_NNN.png");
  app.add_option("--cameras-json", options.cameras_json,
                 "Write the reference cameras as JSON (docs/dibr-rig.md); '-' writes standard output");
  app.add_flag(
         "--index-property", options.index_property,
         "Add each voxel's image index (TBVO, or the best camera) to the PLY as property int image_index "
         "(also with --no-colour)")
      ->needs(output);
  app.add_flag("--no-colour", options.no_colour, "Write voxel centres only, without colours")->needs(output);
  app.add_flag("--info", options.info,
               "Print the header, each chunk with its size, nodes per level and voxels (on standard output; "
               "with other "
               "outputs, before they are written)");
  app.add_option("--level", options.level, "Decode the level-of-detail cut at this octree level")
      ->check(oic::IntegerIn(0, 16));
  app.add_option("--compare", options.compare,
                 "Compare the decoded voxels (of the --level cut) with a reference point cloud (PLY, model "
                 "coordinates) as MPEG's pc_error does: missing and extra voxels, D1 PSNR, Y'CbCr colour "
                 "PSNR, exact colours (docs/quality-metrics.md); the lines go to standard output")
      ->type_name("REF.ply");
  app.add_flag("--ascii", options.ascii, "Write ASCII PLY (default: binary little endian)")->needs(output);
  app.add_flag("--double", options.double_precision, "Write double-precision coordinates (default: float)")
      ->needs(output);
  CLI::Option* render =
      app.add_option(
             "--render", options.render,
             "Render the object to this image, its format from the name: .png (8-bit RGBA; also a name "
             "without extension), .jpg/.jpeg (RGB over the background colour, quality 95) or .exr (float "
             "RGBA, colour premultiplied); '-' writes PNG to standard output (docs/rendering.md)")
          ->type_name("IMAGE");
  auto needs_render = [&](CLI::Option* option) { option->needs(render)->group("Rendering (with --render)"); };
  needs_render(
      app.add_option("--view", options.view,
                     "Viewing camera: orbit:AZ,EL[,DIST] (degrees about the up axis, +Y from +Z towards +X "
                     "by default (--up); EL above the plane across it; DIST in bounding radii from the "
                     "centre, > 1), camera:PX,PY,PZ,AX,AY,AZ,ANGLE "
                     "(VRML position and orientation axis + angle in radians), or FILE.json[#K] (camera K, "
                     "default 0, of a camera file as --cameras-json writes it, resized to --size)")
          ->type_name("SPEC")
          ->capture_default_str());
  CLI::Option* up =
      app.add_option("--up", options.up,
                     "Up axis of orbit views: +x, -x, +y, -y, +z or -z (a Z-up scan: +z; a Kinect scene: -y)")
          ->type_name("AXIS")
          ->capture_default_str();
  needs_render(up);
  CLI::Option* projection = app.add_option("--projection", options.projection,
                                           "perspective or orthographic (orbit and camera: views)")
                                ->check(oic::OneOf({"perspective", "orthographic"}))
                                ->type_name("KIND")
                                ->capture_default_str();
  needs_render(projection);
  CLI::Option* fov =
      app.add_option("--fov", options.fov,
                     "Perspective field of view in degrees across the smaller image side (camera: "
                     "views; orbit views fit the object unless --fov is given)")
          ->type_name("DEG")
          ->check(oic::NumberIn(0, 180, true, true))
          ->capture_default_str();
  needs_render(fov);
  needs_render(
      app.add_option("--mode", options.mode,
                     "Comma-separated: diffuse (view-independent colour), view (view-dependent colour, the "
                     "Implicit Light Field), transparent (alpha composited back to front), lit (Phong with "
                     "the preprocessed normals); e.g. view,lit. Default: diffuse, or lit for a stream "
                     "without reference images")
          ->type_name("LIST"));
  const oic::Light default_light;
  const oic::Material default_material;
  needs_render(
      app.add_option("--light", options.lights,
                     oic::StrCat("A light (repeatable): dir:X,Y,Z[,R,G,B] (towards the light) or "
                                 "point:X,Y,Z[,R,G,B] (its position, model coordinates); colour 1,1,1 is "
                                 "white. Default: one white directional light towards ",
                                 Numbers(default_light.vector)))
          ->type_name("SPEC")
          ->expected(1)
          ->take_all());
  needs_render(
      app.add_option("--material", options.material,
                     oic::StrCat("Phong material for lit: KA,KD,KS,SHININESS (ambient, diffuse, specular, "
                                 "exponent; default ",
                                 Numbers({default_material.ambient, default_material.diffuse,
                                          default_material.specular, default_material.shininess}),
                                 ")"))
          ->type_name("K,K,K,N"));
  needs_render(
      app.add_option("--kernel", options.kernel,
                     "Direction kernel of view: A,B,C of 1 / (angle^A + B)^C, angle in radians (default: "
                     "chosen from the number of reference cameras, sharper with more)")
          ->type_name("A,B,C"));
  needs_render(app.add_option("--size", options.size, "Frame size WIDTHxHEIGHT, or N for NxN")
                   ->type_name("WxH")
                   ->capture_default_str());
  needs_render(app.add_option("--background", options.background,
                              "Background R,G,B[,A] (0..255, A 255 when left out) or #rrggbb[aa]; default "
                              "transparent black")
                   ->type_name("RGBA")
                   ->capture_default_str());
  needs_render(
      app.add_option("--turntable", options.turntable,
                     "Render N frames, the orbit's azimuth stepping by 360/N; names from a %d or %0Nd in the "
                     "output name, else _0000, _0001, ... before its extension")
          ->type_name("N")
          ->check(oic::IntegerIn(1, 3600)));
  needs_render(app.add_flag("--depth", options.depth,
                            "Add a Z channel (depth along the viewing axis) to .exr output"));
  needs_render(
      app.add_option("--threads", options.threads, "Threads for preprocessing and rendering; 0: all cores")
          ->type_name("N")
          ->check(oic::IntegerIn(0, 256))
          ->capture_default_str());
  oic::AddMemoryLimitOption(app, &options.memory_limit, "The most memory the run may hold, outputs included");
  oic::AddCommonFlags(app, kTool, OIC_VERSION, &options.quiet);
  if (const auto exit_code = oic::ParseCommandLine(app, argc, argv, kTool)) return *exit_code;
  oic::InstallOutputCleanup();
  options.memory_limit_bytes = oic::ParseMemorySize(options.memory_limit).value_or(0);
  options.fov_given = fov->count() > 0;
  options.up_given = up->count() > 0;
  options.projection_given = projection->count() > 0;
  return oic::RunReportingExceptions(kTool, [&] { return Run(options); });
}
