// oicenc: a mesh, point cloud or built-in model -> an OctreeImage bitstream (.oic), and on request the voxels
// that stream decodes to (--reconstructed, oicdec's PLY).
#include <algorithm>
#include <cstdio>
#include <initializer_list>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "codec/encoders/av1_encoder.h"
#include "codec/encoders/octree_image_encoder.h"
#include "codec/ingest/camera_json.h"
#include "codec/ingest/ingest.h"
#include "codec/views/octree_image_builder.h"
#include "decoder/octree_image_decoder.h"
#include "tools/command_line.h"
#include "tools/tool_support.h"
#include "tools/voxel_ply.h"

namespace {

constexpr const char* kTool = "oicenc";
// Fewer voxels than this from a fitted model: warn that the resolution is too coarse for its shape.
constexpr uint64_t kFewVoxels = 64;

struct Options {
  std::string input;
  std::string output;
  std::string reconstructed;  // --reconstructed OUT.ply
  uint32_t resolution = 1024;
  bool integer_grid = false;
  std::string profile = "afx";
  std::string input_format = "auto";
  std::string example;
  std::string dibr;
  std::string cameras = "auto";
  uint32_t image_size = 0;  // ViewOptions: automatic
  std::string image_format = "jpeg";
  int quality = 90;
  int av1_speed = 4;
  bool specular = false;
  bool tbvo = false;
  bool no_images = false;
  double opacity = 1;
  std::string jpeg_tables = "auto";
  std::string memory_limit = oic::kDefaultMemoryLimit;
  bool quiet = false;
  std::set<std::string> given;  // the options on the command line, by their long names
};

// "--a does not apply", "--a, --b and --c do not apply" of those of `names` that were given; "" when none
// was.
std::string GivenAmong(const Options& options, std::initializer_list<const char*> names) {
  std::vector<std::string> found;
  for (const char* name : names) {
    if (options.given.count(name) > 0) found.push_back(name);
  }
  std::string list;
  for (size_t i = 0; i < found.size(); ++i)
    list += (i == 0 ? "" : i + 1 == found.size() ? " and " : ", ") + found[i];
  return found.empty() ? "" : list + (found.size() == 1 ? " does not apply" : " do not apply");
}

// Options that cannot apply to what else was asked are refused rather than ignored.
oic::Status CheckCombinations(const Options& options) {
  using namespace oic;
  const int sources = !options.example.empty() + !options.input.empty() + !options.dibr.empty();
  if (sources != 1) {
    return InvalidArgument(
        "give exactly one of an INPUT file, --example NAME or --dibr RIG.json (see --help)");
  }
  if (!options.dibr.empty()) {
    if (const std::string list =
            GivenAmong(options, {"--cameras", "--image-size", "--specular", "--no-images", "--integer-grid",
                                 "--opacity", "--input-format"});
        !list.empty()) {
      return InvalidArgument("--dibr takes its cameras and images from the rig: ", list);
    }
  }
  if (options.no_images) {
    if (const std::string list =
            GivenAmong(options, {"--cameras", "--image-size", "--image-format", "--quality", "--specular",
                                 "--tbvo", "--opacity", "--jpeg-tables", "--av1-speed"});
        !list.empty()) {
      return InvalidArgument("--no-images writes no reference images: ", list);
    }
  }
  if (options.image_format == "png" && options.given.count("--quality") > 0) {
    return InvalidArgument("--quality sets JPEG's or AV1's quality; --image-format png is lossless");
  }
  if (options.image_format != "jpeg" && options.given.count("--jpeg-tables") > 0) {
    return InvalidArgument("--jpeg-tables sets JPEG's quantization, not ", options.image_format, "'s");
  }
  if (options.image_format != "av1" && options.given.count("--av1-speed") > 0) {
    return InvalidArgument("--av1-speed sets the AV1 encoder's effort; the images are ",
                           options.image_format);
  }
  if (options.image_format == "av1" && !oic::Av1EncodingAvailable()) {
    return Unsupported("--image-format av1: this build of oic has no AV1 encoder (OIC_WITH_AV1=OFF)");
  }
  if (!options.example.empty() && options.given.count("--input-format") > 0) {
    return InvalidArgument("--input-format names the format of an INPUT file; --example builds its model");
  }
  if (options.output != "-") {
    OIC_RETURN_IF_ERROR(CheckOutputName("-o", options.output, {".oic"}, "oicenc writes .oic bitstreams"));
  }
  if (!options.reconstructed.empty()) {
    OIC_RETURN_IF_ERROR(CheckOutputName("--reconstructed", options.reconstructed, {".ply"},
                                        "the decoded voxels are written as PLY"));
    if (options.output == "-" && options.reconstructed == "-") {
      return InvalidArgument("-o - and --reconstructed - would both write standard output");
    }
  }
  return Status::Ok();
}

oic::ImageCodec ImageCodecOf(const std::string& format) {
  if (format == "png") return oic::ImageCodec::kPng;
  return format == "av1" ? oic::ImageCodec::kAv1 : oic::ImageCodec::kJpeg;
}

// The reference views the options ask for: a rig spec, and the cameras of a camera file.
oic::StatusOr<oic::ViewOptions> ViewOptionsFor(const Options& options) {
  using namespace oic;
  ViewOptions views;
  OIC_ASSIGN_OR_RETURN(views.rig, ParseRigSpec(options.cameras));
  if (views.rig.kind == RigSpec::Kind::kFile) {
    OIC_ASSIGN_OR_RETURN(views.cameras, ReadCameraFile(views.rig.path));
  }
  views.image_size = options.image_size;
  views.shading.specular = options.specular;
  views.tbvo = options.tbvo;
  views.image_codec = ImageCodecOf(options.image_format);
  views.quality = options.quality;
  views.images = !options.no_images;
  views.opacity = options.opacity;
  return views;
}

// --reconstructed: the stream just made, decoded by the decoder library, and its voxels as oicdec -o writes
// them (coloured from the reference images when there are some), staged beside the stream.
oic::StatusOr<oic::StagedOutput> StageReconstruction(std::span<const uint8_t> stream, const Options& options,
                                                     uint64_t* voxels) {
  using namespace oic;
  DecodeLimits limits;
  limits.max_memory_bytes = ParseMemorySize(options.memory_limit).value_or(0);
  auto decoded = DecodeOctreeImage(stream, limits);
  if (!decoded.ok()) return decoded.status().WithContext("--reconstructed: decoding the stream: ");
  const VoxelPlyOptions ply;
  std::optional<VoxelColouring> colouring;
  if (VoxelPlyNeedsColouring(*decoded, ply)) {
    auto coloured = ColourCut(*decoded, decoded->bvo, decoded->bvo.depth());
    if (!coloured.ok()) return coloured.status().WithContext("--reconstructed: ");
    colouring = std::move(coloured).value();
  }
  *voxels = decoded->bvo.voxel_count();
  return WriteVoxelPly(options.reconstructed, *decoded, decoded->bvo, colouring ? &*colouring : nullptr, ply);
}

int Run(const Options& options) {
  using namespace oic;
  auto profile = ParseProfileName(options.profile);
  if (!profile.ok()) return ReportError(kTool, profile.status());
  auto format = ParseInputFormat(options.input_format);
  if (!format.ok()) return ReportError(kTool, format.status());
  if (const Status combination = CheckCombinations(options); !combination.ok()) {
    return ReportError(kTool, combination);
  }
  if (const Status destination = CheckOutputDestination("-o", options.output); !destination.ok()) {
    return ReportError(kTool, destination);
  }
  if (!options.reconstructed.empty()) {
    if (const Status destination = CheckOutputDestination("--reconstructed", options.reconstructed);
        !destination.ok()) {
      return ReportError(kTool, destination);
    }
  }
  auto views = ViewOptionsFor(options);
  if (!views.ok()) return ReportError(kTool, views.status());
  EncodeOptions encode;
  encode.profile = *profile;
  encode.image_codec = ImageCodecOf(options.image_format);
  encode.jpeg_quality = options.quality;
  encode.av1_speed = options.av1_speed;
  encode.jpeg_quantization = options.jpeg_tables == "flat"  ? JpegQuantization::kFlat
                             : options.jpeg_tables == "ijg" ? JpegQuantization::kIjg
                                                            : JpegQuantization::kAuto;

  IngestOptions ingest;
  ingest.resolution = options.resolution;
  ingest.placement = options.integer_grid ? Placement::kIntegerGrid : Placement::kFit;
  ingest.format = *format;
  ingest.max_memory_bytes = ParseMemorySize(options.memory_limit).value_or(0);

  // stdin reads as a stage of its own, and so does --reconstructed's decoding
  ProgressBar progress((options.input == "-" ? 5 : 4) + (options.reconstructed.empty() ? 0 : 1),
                       options.quiet);
  // Errors are reported after the bar is gone, so the one line stands alone.
  auto fail = [&](const Status& status) {
    progress.Done();
    return ReportError(kTool, status);
  };
  IngestReport report;
  StatusOr<OctreeImage> image = Status::Ok();
  if (!options.dibr.empty()) {
    progress.Stage("reading the DIBR rig");
    auto rig = LoadDibrRig(options.dibr);
    if (!rig.ok()) return fail(rig.status());
    report = {"DIBR rig", rig->cameras.size()};
    progress.Stage("back-projecting");
    image = BuildOctreeImageFromDibr(*rig, options.resolution, options.tbvo);
  } else {
    StatusOr<Scene> scene = Status::Ok();
    if (!options.example.empty()) {
      progress.Stage("building " + options.example);
      scene = LoadProceduralScene(options.example, ingest, &report);
    } else if (options.input == "-") {
      progress.Stage("reading standard input");
      auto bytes = ReadInput("-");
      if (!bytes.ok()) return fail(bytes.status());
      progress.Stage("voxelizing");
      scene = LoadSceneBytes(*bytes, ingest, &report);
    } else {
      progress.Stage("reading and voxelizing");
      scene = LoadSceneFile(options.input, ingest, &report);
    }
    if (!scene.ok()) return fail(scene.status());
    if (!options.quiet) {
      for (const std::string& warning : report.warnings)
        progress.Print(StrCat(kTool, ": warning: ", warning));
    }
    progress.Stage(views->images ? "rendering the reference views" : "building the octree");
    image = BuildOctreeImage(*scene, *views);
  }
  if (!image.ok()) return fail(image.status());

  progress.Stage("encoding");
  EncodeStats stats;
  auto stream = EncodeOctreeImage(*image, encode, &stats);
  if (!stream.ok()) return fail(stream.status());
  // The stream and its reconstruction are committed together, so a failing run writes neither.
  std::vector<StagedOutput> staged;
  auto stream_output = StagedOutput::Create(options.output);
  if (!stream_output.ok()) return fail(stream_output.status());
  staged.push_back(std::move(stream_output).value());
  if (const Status written = staged.back().Write(*stream); !written.ok()) return fail(written);
  uint64_t reconstructed_voxels = 0;
  if (!options.reconstructed.empty()) {
    progress.Stage("decoding the stream for --reconstructed");
    auto reconstruction = StageReconstruction(*stream, options, &reconstructed_voxels);
    if (!reconstruction.ok()) return fail(reconstruction.status());
    staged.push_back(std::move(reconstruction).value());
  }
  const Status written = CommitOutputs(staged);
  progress.Done();
  if (!written.ok()) return fail(written);

  const Bvo& bvo = image->bvo;
  if (bvo.voxel_count() < kFewVoxels && options.dibr.empty() && !options.integer_grid && !options.quiet) {
    ReportWarning(kTool,
                  StrCat("--resolution ", options.resolution, " leaves ", bvo.voxel_count(), " voxel",
                         bvo.voxel_count() == 1 ? "" : "s", ": too few to show the shape (try 256 or more)"));
  }
  if (!options.quiet) {
    const double voxels = static_cast<double>(std::max<uint64_t>(bvo.voxel_count(), 1));
    const char* unit = report.kind == "point cloud" ? "points"
                       : report.kind == "DIBR rig"  ? "cameras"
                                                    : "triangles";
    const std::string nan =
        report.nan_points_skipped ? " (" + WithThousands(report.nan_points_skipped) + " NaN skipped)" : "";
    const std::string source = !options.example.empty() ? options.example
                               : !options.dibr.empty()  ? options.dibr
                                                        : options.input;
    // The rate per voxel is the geometry's: with images the file's bytes say little about the octree.
    std::fprintf(stderr,
                 "%s: %s, %s %s%s -> %s voxel%s at R=%u (%s nodes); %s bytes, profile %s, geometry %.3f "
                 "bits/voxel\n",
                 kTool, source.c_str(), WithThousands(report.input_elements).c_str(), unit, nan.c_str(),
                 WithThousands(bvo.voxel_count()).c_str(), bvo.voxel_count() == 1 ? "" : "s",
                 bvo.resolution(), WithThousands(bvo.node_count()).c_str(),
                 WithThousands(stream->size()).c_str(), ProfileName(*profile),
                 8.0 * static_cast<double>(stats.bvo_bytes) / voxels);
    if (!image->cameras.empty()) {
      std::fprintf(stderr, "%s: BVO %s bytes, TBVO %s, %zu %s images %s (alpha %s), other %s\n", kTool,
                   WithThousands(stats.bvo_bytes).c_str(), WithThousands(stats.tbvo_bytes).c_str(),
                   image->cameras.size(), ImageCodecName(encode.image_codec),
                   WithThousands(stats.image_bytes).c_str(), WithThousands(stats.alpha_bytes).c_str(),
                   WithThousands(stats.header_bytes).c_str());
    }
    if (!options.reconstructed.empty()) {
      std::fprintf(stderr, "%s: reconstructed %s voxel%s, as oicdec decodes them -> %s\n", kTool,
                   WithThousands(reconstructed_voxels).c_str(), reconstructed_voxels == 1 ? "" : "s",
                   options.reconstructed == "-" ? "standard output" : options.reconstructed.c_str());
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{
      "Encodes a mesh (OBJ, PLY, glTF/GLB), a point cloud (PLY, PCD) or a built-in model into an MPEG-4 AFX "
      "OctreeImage bitstream (.oic).",
      kTool};
  app.add_option(
      "input", options.input,
      "Mesh (.obj, .ply with faces, .gltf, .glb) or point cloud (.ply, .pcd); '-' reads standard input");
  app.add_option("-o,--output", options.output,
                 "Output .oic file (.oic, or a name without extension); '-' writes "
                 "standard output")
      ->required();
  app.add_option("--reconstructed", options.reconstructed,
                 "Also decode the stream just written and write its voxels as PLY, byte for byte what "
                 "oicdec OUT.oic -o OUT.ply writes (colours from the reference images); '-' writes standard "
                 "output")
      ->type_name("OUT.ply");
  app.add_option("-r,--resolution", options.resolution, "octreeResolution R: voxels along the cube's side")
      ->check(oic::IntegerIn(1, 65536))
      ->capture_default_str();
  app.add_flag(
      "--integer-grid", options.integer_grid,
      "Input coordinates already are voxel indices in [0, R): no fitting, lossless for integer input");
  app.add_option("--profile", options.profile,
                 "BVO coding: afx (the AFX scheme), cm (oic's context-mixing extension, smallest) or raw")
      ->check(oic::OneOf({"afx", "cm", "raw"}))
      ->capture_default_str();
  app.add_option("--input-format", options.input_format, "Input format when the name or content can't tell")
      ->check(oic::OneOf({"auto", "ply", "pcd", "obj", "gltf", "glb"}))
      ->capture_default_str();
  app.add_option("--example", options.example, "Encode a built-in procedural model instead of INPUT")
      ->check(oic::OneOf({"sphere", "torus", "box"}));
  app.add_option(
      "--dibr", options.dibr,
      "Encode a DIBR rig instead of INPUT: cameras with colour and depth images (docs/dibr-rig.md)");
  app.add_option(
         "--cameras", options.cameras,
         "Reference cameras: auto (layers for a point cloud, box6 for a mesh), layers (orthographic views "
         "from the cube's faces, near planes cutting into the object until nearly every voxel is seen; "
         "docs/bitstream.md, voxel views), box6 (the 6 orthographic faces of the cube), sphere:N (N "
         "perspective cameras around it) or a FILE.json of cameras (docs/dibr-rig.md)")
      ->capture_default_str();
  app.add_option(
         "--image-size", options.image_size,
         "Width and height of each rendered reference view (default: R, clamped to 64..512, about a pixel "
         "per voxel)")
      ->check(oic::IntegerIn(1, 8192));
  app.add_option(
         "--image-format", options.image_format,
         "Reference image colour coding: jpeg or png (the AFX codecs), or av1 (oic's extension: about "
         "half JPEG's bits at equal PSNR, but only oic's decoder reads it; docs/bitstream.md §5); alpha "
         "is always lossless PNG")
      ->check(oic::OneOf({"jpeg", "png", "av1"}))
      ->capture_default_str();
  app.add_option("--jpeg-tables", options.jpeg_tables,
                 "JPEG quantization: ijg (IJG's perceptual tables), flat (one luma step for every frequency, "
                 "for PSNR), auto (flat for a point cloud's voxel views, ijg for a mesh's rendered views)")
      ->check(oic::OneOf({"auto", "ijg", "flat"}))
      ->capture_default_str();
  app.add_option("--quality", options.quality,
                 "JPEG quality (IJG scale), or AV1's: quantizer round((100 - Q) * 63 / 100)")
      ->check(oic::IntegerIn(1, 100))
      ->capture_default_str();
  app.add_option("--av1-speed", options.av1_speed,
                 "AV1 encoder effort: libaom's cpu-used, 0 (slowest, smallest) to 9")
      ->check(oic::IntegerIn(0, 9))
      ->capture_default_str();
  app.add_flag("--specular", options.specular,
               "Render the reference views with Phong highlights from a fixed light (view-dependent colour)");
  app.add_flag("--tbvo", options.tbvo,
               "Also code voxelImageIndex: the reference image that colours each voxel");
  app.add_flag("--no-images", options.no_images, "Geometry only: no cameras, no reference images");
  app.add_option(
         "--opacity", options.opacity,
         "Multiply the alpha of every rendered reference view by A, 0 < A <= 1: a semi-transparent object "
         "(for oicdec --render --mode transparent)")
      ->type_name("A")
      ->check(oic::NumberIn(0, 1, true, false))
      ->capture_default_str();
  oic::AddMemoryLimitOption(app, &options.memory_limit, "The most memory the voxelizer may take");
  oic::AddCommonFlags(app, kTool, OIC_VERSION, &options.quiet);
  if (const auto exit_code = oic::ParseCommandLine(app, argc, argv, kTool)) return *exit_code;
  oic::InstallOutputCleanup();
  for (const CLI::Option* option : app.get_options()) {
    if (option->count() > 0) options.given.insert(option->get_name());
  }
  return oic::RunReportingExceptions(kTool, [&] { return Run(options); });
}
