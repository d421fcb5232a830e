// oicdec: an OctreeImage bitstream (.oic) -> voxel centres in model coordinates (PLY), or a report (--info).
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "codec/camera_json.h"
#include "codec/image_encoder.h"
#include "codec/ply_writer.h"
#include "codec/png_encoder.h"
#include "codec/tbvo_encoder.h"
#include "decoder/voxel_views.h"
#include "decoder/container.h"
#include "decoder/octree_image_decoder.h"
#include "renderer/preview_renderer.h"
#include "tools/command_line.h"
#include "tools/tool_support.h"

namespace {

constexpr const char* kTool = "oicdec";

struct Options {
  std::string input;
  std::string output;
  bool info = false;
  int level = -1;
  bool ascii = false;
  bool double_precision = false;
  bool quiet = false;
  std::string render;
  int size = 512;
  std::vector<double> view = {-0.55, -0.45, -0.70};
  std::string images_dir;
  std::string cameras_json;
  bool index_property = false;
  bool no_colour = false;
};

// Which image colours each voxel of `bvo` (the octree, or its cut at `level`): the TBVO's choice when the
// stream has one (at a cut, each node's own index), else the best view (decoder/voxel_views.h).
std::vector<int32_t> ImagePerVoxel(const oic::OctreeImage& image, std::span<const oic::Voxel> voxels,
                                   const oic::CubeMapping& mapping, int level) {
  using namespace oic;
  if (!image.voxel_image_index.empty()) {
    std::vector<uint8_t> chosen = image.voxel_image_index;
    if (level >= 0 && level < image.bvo.depth()) {
      chosen = LabelTbvoNodes(image.bvo, image.voxel_image_index).index[static_cast<size_t>(level)];
    }
    return std::vector<int32_t>(chosen.begin(), chosen.end());
  }
  std::vector<int32_t> best = FindBestViews(voxels, mapping, image.cameras, image.images).best_camera;
  FillUnseenFromNeighbours(best);
  return best;
}

// Every decoded reference image as DIR/image_NNN.png (RGBA when it has alpha), appended to `outputs`.
oic::Status EncodeImages(const std::string& dir, const oic::OctreeImage& image,
                         std::vector<std::pair<std::string, std::vector<uint8_t>>>& outputs) {
  using namespace oic;
  for (size_t i = 0; i < image.images.size(); ++i) {
    const ReferenceImage& r = image.images[i];
    std::vector<uint8_t> rgb;
    if (!r.has_alpha) {
      rgb.reserve(r.pixels.pixel_count() * 3);
      for (size_t p = 0; p < r.pixels.pixel_count(); ++p) rgb.insert(rgb.end(), &r.pixels.rgba[4 * p], &r.pixels.rgba[4 * p + 3]);
    }
    OIC_ASSIGN_OR_RETURN(std::vector<uint8_t> png,
                         EncodePng(r.pixels.width, r.pixels.height, r.has_alpha ? 4 : 3,
                                   r.has_alpha ? std::span<const uint8_t>(r.pixels.rgba) : std::span<const uint8_t>(rgb)));
    char name[32];
    std::snprintf(name, sizeof name, "image_%03zu.png", i);
    outputs.emplace_back((std::filesystem::path(dir) / name).string(), std::move(png));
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
  std::printf("images: %u%s\n", h.image_count, image.voxel_image_index.empty() ? "" : " (with TBVO voxelImageIndex)");
  for (size_t i = 0; i < image.cameras.size(); ++i) {
    const Camera& c = image.cameras[i];
    const ReferenceImage& r = image.images[i];
    std::printf("  %zu: %s %ux%u, position (%.6g, %.6g, %.6g), orientation (%.6g, %.6g, %.6g, %.6g), "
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
                  std::to_string(chunk.payload.size() - 16).c_str(), stream_bits / static_cast<double>(bvo.voxel_count()));
    }
    std::printf("\n");
  }
  std::printf("nodes per level:\n");
  for (int level = 0; level < bvo.depth(); ++level) {
    std::printf("  %2d: %s\n", level, std::to_string(bvo.LevelNodeCount(level)).c_str());
  }
  std::printf("nodes: %s\n", std::to_string(bvo.node_count()).c_str());
  std::printf("voxels: %s\n", std::to_string(bvo.voxel_count()).c_str());
  if (bvo.voxel_count() > 0) {
    std::printf("bpov: %.4f (whole file), %.4f (raw node bytes)\n",
                8.0 * static_cast<double>(file.size()) / static_cast<double>(bvo.voxel_count()),
                8.0 * static_cast<double>(bvo.node_count()) / static_cast<double>(bvo.voxel_count()));
  }
}

int Run(const Options& options) {
  using namespace oic;
  if (!options.info && options.output.empty() && options.render.empty() && options.images_dir.empty() &&
      options.cameras_json.empty()) {
    return ReportError(kTool, InvalidArgument("give -o OUTPUT.ply, --render IMAGE.png, --images DIR, --cameras-json "
                                              "FILE or --info (see --help)"));
  }
  if (options.output == "-" && options.cameras_json == "-") {
    return ReportError(kTool, InvalidArgument("-o - and --cameras-json - would both write standard output"));
  }
  if (options.output == "-" && options.render == "-") {
    return ReportError(kTool, InvalidArgument("-o - and --render - would both write standard output"));
  }
  ProgressBar progress(3, options.quiet || options.info);
  // Errors are reported after the bar is gone, so the one line stands alone.
  auto fail = [&](const Status& status) {
    progress.Done();
    return ReportError(kTool, status);
  };
  progress.Stage("reading");
  auto file = ReadInput(options.input);
  if (!file.ok()) return fail(file.status());
  progress.Stage("decoding");
  auto image = DecodeOctreeImage(*file);
  if (!image.ok()) return fail(image.status().WithContext(StrCat("'", options.input, "': ")));
  if (options.info) {
    progress.Done();
    auto container = ParseContainer(*file, DecodeLimits{});
    PrintInfo(options.input, *file, *container, *image);
    return 0;
  }

  // Every output is produced in memory first and written only when all of them are ready, so an error (a
  // work limit, a level too deep) leaves no output behind; each file is then written atomically.
  std::vector<std::pair<std::string, std::vector<uint8_t>>> outputs;
  std::vector<std::string> messages;
  Bvo bvo = image->bvo;
  if (options.level >= 0) {
    if (options.level > bvo.depth()) {
      return fail(InvalidArgument("--level ", options.level, " is deeper than the octree (depth ",
                                                bvo.depth(), ")"));
    }
    bvo = bvo.CutToLevel(options.level);
  }
  if (!options.images_dir.empty()) {
    const Status encoded = EncodeImages(options.images_dir, *image, outputs);
    if (!encoded.ok()) return fail(encoded);
  }
  if (!options.cameras_json.empty()) {
    const std::string json = CamerasToJson(image->cameras);
    outputs.emplace_back(options.cameras_json, std::vector<uint8_t>(json.begin(), json.end()));
  }
  progress.Stage("writing");
  if (!options.render.empty()) {
    PreviewOptions preview;
    preview.width = preview.height = options.size;
    preview.view_direction = {options.view[0], options.view[1], options.view[2]};
    PreviewStats stats;
    const RgbaImage picture = RenderPreview(bvo, preview, &stats);
    auto png = EncodePng(picture.width, picture.height, 4, picture.rgba);
    if (!png.ok()) return fail(png.status());
    outputs.emplace_back(options.render, std::move(png).value());
    messages.push_back(StrCat(kTool, ": rendered ", picture.width, "x", picture.height, " preview (",
                              WithThousands(stats.splats), " splats, ", WithThousands(stats.covered_pixels),
                              " pixels covered) -> ", options.render));
  }
  if (!options.output.empty()) {
    const std::vector<Voxel> voxels = bvo.ToVoxels();
    std::vector<std::array<double, 3>> centres(voxels.size());
    for (size_t i = 0; i < voxels.size(); ++i) centres[i] = bvo.mapping().VoxelCentre(voxels[i]);
    PlyWriteOptions ply;
    ply.ascii = options.ascii;
    ply.coords = options.double_precision ? PlyCoordType::kDouble : PlyCoordType::kFloat;
    ply.comment = "voxel centres decoded by oicdec " OIC_VERSION;
    std::vector<Rgba8> colours;
    std::vector<int32_t> chosen;
    if (!image->cameras.empty() && !options.no_colour) {
      if (image->voxel_image_index.empty() && voxels.size() > kMaxViewPairs / image->cameras.size()) {
        return fail(InvalidArgument("colouring ", voxels.size(), " voxels from ", image->cameras.size(),
                                    " cameras without a TBVO is over the limit of ", kMaxViewPairs,
                                    " (voxel, camera) pairs; use --no-colour, or --level to colour a coarser cut"));
      }
      chosen = ImagePerVoxel(*image, voxels, bvo.mapping(), options.level);
      const std::vector<uint8_t> rgba = ColourVoxelsFromImages(voxels, bvo.mapping(), image->cameras, image->images, chosen);
      colours.resize(voxels.size());
      for (size_t i = 0; i < voxels.size(); ++i) colours[i] = {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]};
      ply.write_alpha = std::any_of(image->images.begin(), image->images.end(),
                                    [](const ReferenceImage& r) { return r.has_alpha; });
      if (options.index_property) ply.image_index = chosen;
    }
    outputs.emplace_back(options.output, WritePly(centres, colours, ply));
    messages.push_back(StrCat(kTool, ": ", WithThousands(voxels.size()), " voxels at R=", bvo.resolution(), " -> ",
                              options.output == "-" ? "standard output" : options.output));
  }

  if (!options.images_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(options.images_dir, error);
    if (error) return fail(IoError("cannot create folder '", options.images_dir, "': ", error.message()));
  }
  for (const auto& [path, bytes] : outputs) {
    const Status written = WriteOutputAtomically(path, bytes);
    if (!written.ok()) return fail(written);
  }
  progress.Done();
  if (!options.quiet) {
    for (const std::string& m : messages) std::fprintf(stderr, "%s\n", m.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{"Decodes an MPEG-4 AFX OctreeImage bitstream (.oic): writes the voxel centres in model coordinates "
               "as PLY, or reports what the stream holds.",
               kTool};
  app.add_option("input", options.input, "Input .oic file; '-' reads standard input")->required();
  app.add_option("-o,--output", options.output,
                 "Output PLY of voxel centres, coloured from the reference images; '-' writes standard output");
  app.add_option("--images", options.images_dir, "Write the decoded reference images as DIR/image_NNN.png");
  app.add_option("--cameras-json", options.cameras_json,
                 "Write the reference cameras as JSON (docs/dibr-rig.md); '-' writes standard output");
  app.add_flag("--index-property", options.index_property,
               "Add each voxel's image index (TBVO, or the best camera) to the PLY as property int image_index");
  app.add_flag("--no-colour", options.no_colour, "Write voxel centres only, without colours");
  app.add_flag("--info", options.info, "Print the header, each chunk with its size, nodes per level and voxels");
  app.add_option("--level", options.level, "Decode the level-of-detail cut at this octree level")
      ->check(CLI::Range(0, 16));
  app.add_flag("--ascii", options.ascii, "Write ASCII PLY (default: binary little endian)");
  app.add_flag("--double", options.double_precision, "Write double-precision coordinates (default: float)");
  app.add_option("--render", options.render,
                 "Also render a depth-shaded orthographic preview to this PNG ('-' writes standard output)");
  app.add_option("--size", options.size, "Preview width and height in pixels")
      ->check(CLI::Range(1, 8192))
      ->capture_default_str();
  app.add_option("--view", options.view, "Preview view direction x y z, from the eye into the scene")
      ->expected(3)
      ->capture_default_str();
  oic::AddCommonFlags(app, kTool, OIC_VERSION, &options.quiet);
  if (const auto exit_code = oic::ParseCommandLine(app, argc, argv, kTool)) return *exit_code;
  return oic::RunReportingExceptions(kTool, [&] { return Run(options); });
}
