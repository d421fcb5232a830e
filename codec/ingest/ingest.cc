#include "codec/ingest/ingest.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>

#include "codec/ingest/file_io.h"
#include "codec/ingest/mesh.h"
#include "codec/ingest/mesh_import.h"
#include "codec/ingest/obj_reader.h"
#include "codec/ingest/pcd_reader.h"
#include "codec/ingest/ply_reader.h"
#include "codec/ingest/procedural.h"
#include "codec/ingest/voxelizer.h"
#include "decoder/enum_names.h"

namespace oic {
namespace {

CubeMapping MappingFor(const std::array<std::array<double, 3>, 2>& bounds, const IngestOptions& options) {
  return options.placement == Placement::kIntegerGrid ? CubeMapping::IntegerGrid()
                                                      : FitCubeMapping(bounds, options.resolution);
}

StatusOr<Scene> FromPointCloud(PointCloud cloud, const IngestOptions& options, IngestReport* report) {
  if (report) *report = {"point cloud", cloud.positions.size(), cloud.nan_points_skipped};
  Scene scene;
  OIC_ASSIGN_OR_RETURN(
      scene.voxels,
      QuantizePointCloud(cloud, options.resolution, MappingFor(Bounds(cloud), options), options.placement));
  scene.cloud = std::move(cloud);
  return scene;
}

StatusOr<Scene> FromMesh(Mesh mesh, const IngestOptions& options, const char* kind, IngestReport* report,
                         std::vector<std::string> warnings = {}) {
  if (report) *report = {kind, mesh.triangles.size(), 0, std::move(warnings)};
  Scene scene;
  VoxelizeOptions voxelize;
  voxelize.max_memory_bytes = options.max_memory_bytes;
  OIC_ASSIGN_OR_RETURN(scene.voxels, VoxelizeMesh(mesh, options.resolution, MappingFor(Bounds(mesh), options),
                                                  voxelize, nullptr));
  scene.mesh = std::move(mesh);
  return scene;
}

}  // namespace

StatusOr<InputFormat> ParseInputFormat(const std::string& name) {
  if (name == "auto") return InputFormat::kAuto;
  if (name == "ply") return InputFormat::kPly;
  if (name == "pcd") return InputFormat::kPcd;
  if (name == "obj") return InputFormat::kObj;
  if (name == "gltf") return InputFormat::kGltf;
  if (name == "glb") return InputFormat::kGlb;
  return InvalidArgument("unknown input format '", name, "' (expected auto, ply, pcd, obj, gltf or glb)");
}

const char* InputFormatName(InputFormat format) {
  static constexpr std::array<const char*, 6> kNames = {"auto", "ply", "pcd", "obj", "gltf", "glb"};
  static_assert(kNames.size() == static_cast<size_t>(InputFormat::kGlb) + 1);
  return EnumName(format, kNames, "auto");
}

InputFormat FormatFromPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".ply") return InputFormat::kPly;
  if (ext == ".pcd") return InputFormat::kPcd;
  if (ext == ".obj") return InputFormat::kObj;
  if (ext == ".gltf") return InputFormat::kGltf;
  if (ext == ".glb") return InputFormat::kGlb;
  return InputFormat::kAuto;
}

InputFormat SniffFormat(std::span<const uint8_t> bytes) {
  auto starts_with = [&](std::string_view s) {
    return bytes.size() >= s.size() && std::equal(s.begin(), s.end(), bytes.begin());
  };
  if (starts_with("ply\n") || starts_with("ply\r\n")) return InputFormat::kPly;
  if (starts_with("glTF")) return InputFormat::kGlb;
  if (LooksLikePcd(bytes)) return InputFormat::kPcd;
  for (uint8_t c : bytes) {
    if (std::isspace(c)) continue;
    return c == '{' ? InputFormat::kGltf : InputFormat::kObj;
  }
  return InputFormat::kObj;
}

StatusOr<Scene> LoadSceneFile(const std::string& path, const IngestOptions& options, IngestReport* report) {
  const InputFormat by_name = FormatFromPath(path);
  InputFormat format = options.format != InputFormat::kAuto ? options.format : by_name;
  std::vector<uint8_t> bytes;
  bool read = false;
  if (format == InputFormat::kAuto || format == InputFormat::kPly || format == InputFormat::kPcd) {
    OIC_ASSIGN_OR_RETURN(bytes, ReadFileBytes(path));
    read = true;
    if (format == InputFormat::kAuto) format = SniffFormat(bytes);
    if (format == InputFormat::kPcd) {
      auto cloud = ReadPcdPointCloud(bytes);
      if (!cloud.ok()) return cloud.status().WithContext(StrCat("'", path, "': "));
      return FromPointCloud(std::move(cloud).value(), options, report);
    }
    if (format == InputFormat::kPly) {
      auto header = ParsePlyHeader(bytes);
      if (!header.ok()) return header.status().WithContext(StrCat("'", path, "': "));
      if (!header->HasFaces()) {
        auto cloud = ReadPlyPointCloud(bytes);
        if (!cloud.ok()) return cloud.status().WithContext(StrCat("'", path, "': "));
        return FromPointCloud(std::move(cloud).value(), options, report);
      }
    }
  }
  std::vector<std::string> warnings;
  if (format == InputFormat::kObj) {
    // By path whatever its name, so that its material libraries and textures are found beside it.
    OIC_ASSIGN_OR_RETURN(
        Mesh mesh, read ? ReadObj(bytes, path, ObjFilesOnDisk(), &warnings) : ReadObjFile(path, &warnings));
    return FromMesh(std::move(mesh), options, "mesh", report, std::move(warnings));
  }
  if (format == by_name) {
    // By path, so side files (textures, .bin buffers) resolve; its errors name the file.
    OIC_ASSIGN_OR_RETURN(Mesh mesh, ImportMeshFile(path, &warnings));
    return FromMesh(std::move(mesh), options, "mesh", report, std::move(warnings));
  }
  // The name does not say the format (or says another): import the bytes with the format as a hint.
  if (!read) {
    OIC_ASSIGN_OR_RETURN(bytes, ReadFileBytes(path));
  }
  auto mesh = ImportMeshFromMemory(bytes, InputFormatName(format), &warnings);
  if (!mesh.ok()) return mesh.status().WithContext(StrCat("'", path, "': "));
  return FromMesh(std::move(mesh).value(), options, "mesh", report, std::move(warnings));
}

StatusOr<Scene> LoadSceneBytes(std::span<const uint8_t> bytes, const IngestOptions& options,
                               IngestReport* report) {
  const InputFormat format = options.format != InputFormat::kAuto ? options.format : SniffFormat(bytes);
  if (format == InputFormat::kPcd) {
    OIC_ASSIGN_OR_RETURN(PointCloud cloud, ReadPcdPointCloud(bytes));
    return FromPointCloud(std::move(cloud), options, report);
  }
  if (format == InputFormat::kPly) {
    OIC_ASSIGN_OR_RETURN(const PlyHeader header, ParsePlyHeader(bytes));
    if (!header.HasFaces()) {
      OIC_ASSIGN_OR_RETURN(PointCloud cloud, ReadPlyPointCloud(bytes));
      return FromPointCloud(std::move(cloud), options, report);
    }
  }
  std::vector<std::string> warnings;
  OIC_ASSIGN_OR_RETURN(Mesh mesh, ImportMeshFromMemory(bytes, InputFormatName(format), &warnings));
  return FromMesh(std::move(mesh), options, "mesh", report, std::move(warnings));
}

StatusOr<Scene> LoadProceduralScene(const std::string& name, const IngestOptions& options,
                                    IngestReport* report) {
  OIC_ASSIGN_OR_RETURN(Mesh mesh, MakeProceduralModel(name));
  return FromMesh(std::move(mesh), options, "procedural mesh", report);
}

}  // namespace oic
