// Real assets -> voxel set: the encoder's first stage. Point clouds (PLY without faces, PCD) are quantized;
// meshes (OBJ by codec/ingest/obj_reader.h; PLY with faces, glTF/GLB through assimp) are surface-voxelized;
// procedural models are built in.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "codec/encoders/voxel_set.h"
#include "codec/ingest/mesh.h"
#include "codec/ingest/point_cloud.h"
#include "codec/ingest/point_quantizer.h"
#include "decoder/status.h"

namespace oic {

enum class InputFormat { kAuto, kPly, kPcd, kObj, kGltf, kGlb };
StatusOr<InputFormat> ParseInputFormat(const std::string& name);
const char* InputFormatName(InputFormat format);

// From the file name's extension; kAuto when it says nothing.
InputFormat FormatFromPath(const std::string& path);
// From the first bytes: "ply" line, "glTF" magic, a PCD header (LooksLikePcd), a JSON object, else OBJ text.
InputFormat SniffFormat(std::span<const uint8_t> bytes);

struct IngestOptions {
  uint32_t resolution = 1024;
  Placement placement = Placement::kFit;
  InputFormat format = InputFormat::kAuto;
  uint64_t max_memory_bytes = 0;  // the voxelizer's limit (VoxelizeOptions); 0: none
};

struct IngestReport {
  std::string kind;                 // "point cloud", "mesh" or "procedural mesh"
  uint64_t input_elements = 0;      // points, or triangles
  uint64_t nan_points_skipped = 0;  // input points left out for a NaN coordinate (organized PCD clouds)
  // What the input lacked that ingest went on without (a missing material library:
  // codec/ingest/mesh_import.h), one line each without a tool prefix; the tools print them as warnings.
  std::vector<std::string> warnings = {};
};

// What ingest read, kept for rendering the reference views: the voxels and the surface they came from.
struct Scene {
  VoxelSet voxels;
  Mesh mesh;         // the input surface when it was a mesh; empty otherwise
  PointCloud cloud;  // the input points when it was a point cloud; empty otherwise
};

// A file on disk (mesh side files such as .mtl and textures are found next to it).
StatusOr<Scene> LoadSceneFile(const std::string& path, const IngestOptions& options,
                              IngestReport* report = nullptr);
// Bytes already in memory (standard input); the format comes from options or is sniffed.
StatusOr<Scene> LoadSceneBytes(std::span<const uint8_t> bytes, const IngestOptions& options,
                               IngestReport* report = nullptr);
// One of ProceduralModelNames().
StatusOr<Scene> LoadProceduralScene(const std::string& name, const IngestOptions& options,
                                    IngestReport* report = nullptr);

}  // namespace oic
