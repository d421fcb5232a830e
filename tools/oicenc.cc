// oicenc: a mesh, point cloud or built-in model -> an OctreeImage bitstream (.oic).
#include <cstdio>

#include "codec/ingest.h"
#include "codec/octree_image_encoder.h"
#include "tools/command_line.h"
#include "tools/tool_support.h"

namespace {

constexpr const char* kTool = "oicenc";

struct Options {
  std::string input;
  std::string output;
  uint32_t resolution = 1024;
  bool integer_grid = false;
  std::string profile = "afx";
  std::string input_format = "auto";
  std::string example;
  bool quiet = false;
};

int Run(const Options& options) {
  using namespace oic;
  auto profile = ParseProfileName(options.profile);
  if (!profile.ok()) return ReportError(kTool, profile.status());
  auto format = ParseInputFormat(options.input_format);
  if (!format.ok()) return ReportError(kTool, format.status());
  if (options.example.empty() == options.input.empty()) {
    return ReportError(kTool, InvalidArgument("give either an INPUT file or --example NAME (see --help)"));
  }

  IngestOptions ingest;
  ingest.resolution = options.resolution;
  ingest.placement = options.integer_grid ? Placement::kIntegerGrid : Placement::kFit;
  ingest.format = *format;

  ProgressBar progress(options.input == "-" ? 4 : 3, options.quiet);  // stdin reads as a stage of its own
  // Errors are reported after the bar is gone, so the one line stands alone.
  auto fail = [&](const Status& status) {
    progress.Done();
    return ReportError(kTool, status);
  };
  IngestReport report;
  StatusOr<VoxelSet> voxels = Status::Ok();
  if (!options.example.empty()) {
    progress.Stage("building " + options.example);
    voxels = IngestProceduralModel(options.example, ingest, &report);
  } else if (options.input == "-") {
    progress.Stage("reading standard input");
    auto bytes = ReadInput("-");
    if (!bytes.ok()) return fail(bytes.status());
    progress.Stage("voxelizing");
    voxels = IngestBytes(*bytes, ingest, &report);
  } else {
    progress.Stage("reading and voxelizing");
    voxels = IngestFile(options.input, ingest, &report);
  }
  if (!voxels.ok()) return fail(voxels.status());

  progress.Stage("building the octree");
  auto bvo = Bvo::FromMortonCodes(voxels->resolution, std::move(voxels->codes));
  if (!bvo.ok()) return fail(bvo.status());
  bvo->set_mapping(voxels->mapping);

  progress.Stage("encoding");
  auto stream = EncodeOctreeImage(*bvo, EncodeOptions{*profile});
  if (!stream.ok()) return fail(stream.status());
  const Status written = WriteOutputAtomically(options.output, *stream);
  progress.Done();
  if (!written.ok()) return fail(written);

  if (!options.quiet) {
    const double bpov = bvo->voxel_count() ? 8.0 * static_cast<double>(stream->size()) / static_cast<double>(bvo->voxel_count()) : 0.0;
    std::fprintf(stderr, "%s: %s, %s %s -> %s voxels at R=%u (%s nodes); %s bytes, profile %s, %.3f bits/voxel\n",
                 kTool, options.example.empty() ? options.input.c_str() : options.example.c_str(),
                 WithThousands(report.input_elements).c_str(),
                 report.kind == "point cloud" ? "points" : "triangles", WithThousands(bvo->voxel_count()).c_str(),
                 bvo->resolution(), WithThousands(bvo->node_count()).c_str(), WithThousands(stream->size()).c_str(),
                 ProfileName(*profile), bpov);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{"Encodes a mesh (OBJ, PLY, glTF/GLB), a point cloud (PLY) or a built-in model into an MPEG-4 AFX "
               "OctreeImage bitstream (.oic).",
               kTool};
  app.add_option("input", options.input,
                 "Mesh (.obj, .ply with faces, .gltf, .glb) or point cloud (.ply); '-' reads standard input");
  app.add_option("-o,--output", options.output, "Output .oic file; '-' writes standard output")->required();
  app.add_option("-r,--resolution", options.resolution, "octreeResolution R: voxels along the cube's side")
      ->check(CLI::Range(1u, 65536u))
      ->capture_default_str();
  app.add_flag("--integer-grid", options.integer_grid,
               "Input coordinates already are voxel indices in [0, R): no fitting, lossless for integer input");
  app.add_option("--profile", options.profile, "BVO coding: afx (context-modelled range coding) or raw")
      ->check(CLI::IsMember({"afx", "raw"}))
      ->capture_default_str();
  app.add_option("--input-format", options.input_format, "Input format when the name or content can't tell")
      ->check(CLI::IsMember({"auto", "ply", "obj", "gltf", "glb"}))
      ->capture_default_str();
  app.add_option("--example", options.example, "Encode a built-in procedural model instead of INPUT")
      ->check(CLI::IsMember({"sphere", "torus", "box"}));
  oic::AddCommonFlags(app, kTool, OIC_VERSION, &options.quiet);
  if (const auto exit_code = oic::ParseCommandLine(app, argc, argv, kTool)) return *exit_code;
  return oic::RunReportingExceptions(kTool, [&] { return Run(options); });
}
