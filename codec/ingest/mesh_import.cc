#include "codec/ingest/mesh_import.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <assimp/DefaultIOSystem.h>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#pragma GCC diagnostic pop

#include "codec/ingest/image_reader.h"
#include "codec/ingest/mesh_texture.h"
#include "codec/ingest/obj_reader.h"

namespace oic {
namespace {

namespace fs = std::filesystem;

constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices | aiProcess_SortByPType |
                                  aiProcess_ValidateDataStructure;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The file extension compressed embedded image bytes would have (it matters only for formats OpenImageIO
// reads).
std::string EmbeddedExtension(const aiTexture& texture) {
  std::string hint =
      Lower(std::string(texture.achFormatHint, strnlen(texture.achFormatHint, HINTMAXTEXTURELEN)));
  if (!hint.empty() && std::all_of(hint.begin(), hint.end(), [](char c) { return std::isalnum(c) != 0; })) {
    return hint == "jpeg" ? "jpg" : hint;
  }
  const auto* bytes = reinterpret_cast<const uint8_t*>(texture.pcData);
  if (texture.mWidth >= 4 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G')
    return "png";
  if (texture.mWidth >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) return "jpg";
  return "png";
}

StatusOr<Texture> DecodeEmbedded(const aiTexture& texture, const std::string& what) {
  if (texture.pcData == nullptr || texture.mWidth == 0)
    return Corrupt(what, ": embedded texture has no data");
  if (texture.mHeight == 0) {
    // Compressed (PNG, JPEG, ...): mWidth is the byte count.
    const std::span<const uint8_t> bytes(reinterpret_cast<const uint8_t*>(texture.pcData), texture.mWidth);
    StatusOr<SampleImage> image = ReadImageFromMemory(bytes, EmbeddedExtension(texture), kMaxTexturePixels);
    if (!image.ok()) return image.status().WithContext(what + ": ");
    return ToTexture(*image);
  }
  if (uint64_t{texture.mWidth} * texture.mHeight > kMaxTexturePixels) {
    return LimitExceeded(what, ": embedded texture of ", texture.mWidth, "x", texture.mHeight,
                         " is too large");
  }
  Texture out;
  out.width = static_cast<int>(texture.mWidth);
  out.height = static_cast<int>(texture.mHeight);
  out.pixels.resize(size_t{texture.mWidth} * texture.mHeight);
  for (size_t i = 0; i < out.pixels.size(); ++i) {
    const aiTexel& t = texture.pcData[i];
    out.pixels[i] = {t.r, t.g, t.b, t.a};
  }
  return out;
}

struct Submesh {
  const aiMesh* mesh;
  std::array<double, 4> colour;  // material colour, RGBA in [0, 1]
  int32_t texture;               // index into Mesh::textures, -1 for none
};

std::string MaterialName(const aiMaterial& material) {
  aiString name;
  return material.Get(AI_MATKEY_NAME, name) == AI_SUCCESS ? std::string(name.C_Str()) : std::string();
}

std::array<double, 4> MaterialColour(const aiMaterial& material) {
  // assimp's stand-in (0.6 grey) for "no material": the default colour.
  if (MaterialName(material) == AI_DEFAULT_MATERIAL_NAME) return {1, 1, 1, 1};
  aiColor4D c(1, 1, 1, 1);
  if (material.Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS) return {c.r, c.g, c.b, c.a};
  if (material.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) {
    ai_real opacity = 1;
    if (material.Get(AI_MATKEY_OPACITY, opacity) != AI_SUCCESS) opacity = 1;
    return {c.r, c.g, c.b, opacity};
  }
  return {1, 1, 1, 1};
}

class SceneConverter {
 public:
  // folder: where external textures are looked up; nullopt when importing from memory.
  SceneConverter(const aiScene& scene, std::optional<fs::path> folder)
      : scene_(scene), folder_(std::move(folder)) {}

  StatusOr<Mesh> Convert() {
    std::vector<Submesh> parts;
    size_t vertex_total = 0;
    for (unsigned m = 0; m < scene_.mNumMeshes; ++m) {
      const aiMesh* mesh = scene_.mMeshes[m];
      if (mesh == nullptr || mesh->mNumVertices == 0 ||
          (mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) {
        continue;
      }
      Submesh part{mesh, {1, 1, 1, 1}, -1};
      if (mesh->mMaterialIndex < scene_.mNumMaterials && scene_.mMaterials[mesh->mMaterialIndex] != nullptr) {
        const aiMaterial& material = *scene_.mMaterials[mesh->mMaterialIndex];
        part.colour = MaterialColour(material);
        if (mesh->HasTextureCoords(0)) {
          OIC_ASSIGN_OR_RETURN(part.texture, TextureOf(material));
        }
      }
      parts.push_back(part);
      vertex_total += mesh->mNumVertices;
    }
    if (vertex_total > std::numeric_limits<uint32_t>::max()) {
      return LimitExceeded("mesh has ", vertex_total, " vertices, more than 32-bit indices can address");
    }

    bool same_colour = true, any_vertex_colours = false;
    for (const Submesh& part : parts) {
      same_colour = same_colour && part.colour == parts.front().colour;
      any_vertex_colours = any_vertex_colours || part.mesh->HasVertexColors(0);
    }
    const bool any_texture = !mesh_.textures.empty();
    const bool bake = !same_colour || any_vertex_colours;
    if (!parts.empty() && same_colour) {
      for (int k = 0; k < 4; ++k) mesh_.base_colour[k] = UnitToByte(parts.front().colour[k]);
    }

    std::vector<int32_t> triangle_textures;
    for (const Submesh& part : parts) {
      const aiMesh& m = *part.mesh;
      const uint32_t first = static_cast<uint32_t>(mesh_.positions.size());
      for (unsigned i = 0; i < m.mNumVertices; ++i) {
        const aiVector3D& p = m.mVertices[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          return Corrupt("vertex ", first + i, " has a non-finite coordinate (", p.x, ", ", p.y, ", ", p.z,
                         ")");
        }
        mesh_.positions.push_back({p.x, p.y, p.z});
        if (bake) {
          // Vertex colour times material colour when the submeshes disagree; base_colour then stays white.
          std::array<double, 4> c = {1, 1, 1, 1};
          if (m.HasVertexColors(0)) {
            const aiColor4D& v = m.mColors[0][i];
            c = {v.r, v.g, v.b, v.a};
          }
          Rgba8 out;
          for (int k = 0; k < 4; ++k) out[k] = UnitToByte(c[k] * (same_colour ? 1.0 : part.colour[k]));
          mesh_.vertex_colours.push_back(out);
        }
        if (any_texture) {
          if (part.texture >= 0) {
            mesh_.uvs.push_back({m.mTextureCoords[0][i].x, m.mTextureCoords[0][i].y});
          } else {
            mesh_.uvs.push_back({0.0f, 0.0f});
          }
        }
      }
      for (unsigned f = 0; f < m.mNumFaces; ++f) {
        const aiFace& face = m.mFaces[f];
        if (face.mNumIndices != 3) continue;
        bool valid = true;
        for (int k = 0; k < 3; ++k) valid = valid && face.mIndices[k] < m.mNumVertices;
        if (!valid)
          return Corrupt("face ", f, " of a submesh indexes past its ", m.mNumVertices, " vertices");
        mesh_.triangles.push_back(
            {first + face.mIndices[0], first + face.mIndices[1], first + face.mIndices[2]});
        triangle_textures.push_back(part.texture);
      }
    }
    if (!same_colour) mesh_.base_colour = {255, 255, 255, 255};
    if (mesh_.triangles.empty()) return InvalidArgument("contains no triangles");
    // One texture used by every triangle needs no per-triangle index (see Mesh::triangle_textures).
    const bool all_first =
        std::all_of(triangle_textures.begin(), triangle_textures.end(), [](int32_t t) { return t == 0; });
    if (any_texture && !(mesh_.textures.size() == 1 && all_first))
      mesh_.triangle_textures = std::move(triangle_textures);
    return std::move(mesh_);
  }

 private:
  // The index in mesh_.textures of the material's base-colour (else diffuse) texture, loading it the first
  // time; -1 when the material has none.
  StatusOr<int32_t> TextureOf(const aiMaterial& material) {
    aiString path;
    bool found = false;
    for (const aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}) {
      if (material.GetTextureCount(type) > 0 && material.GetTexture(type, 0, &path) == AI_SUCCESS &&
          path.length > 0) {
        found = true;
        break;
      }
    }
    if (!found) return -1;
    const std::string name = path.C_Str();
    const auto [embedded, embedded_index] = scene_.GetEmbeddedTextureAndIndex(name.c_str());
    std::string key;
    fs::path file;
    if (embedded != nullptr) {
      key = StrCat("*", embedded_index);
    } else {
      if (!folder_) {
        return Unsupported("texture '", name,
                           "' is an external file, which an import from memory cannot open");
      }
      std::string portable = name;
      std::replace(portable.begin(), portable.end(), '\\', '/');
      file = fs::path(portable).is_absolute() ? fs::path(portable) : *folder_ / portable;
      key = file.lexically_normal().string();
    }
    if (const auto it = textures_.find(key); it != textures_.end()) return it->second;

    Texture texture;
    if (embedded != nullptr) {
      OIC_ASSIGN_OR_RETURN(texture, DecodeEmbedded(*embedded, StrCat("embedded texture '", name, "'")));
    } else {
      OIC_ASSIGN_OR_RETURN(texture, ReadTextureFile(file.string()));
    }
    const int32_t index = static_cast<int32_t>(mesh_.textures.size());
    mesh_.textures.push_back(std::move(texture));
    textures_.emplace(key, index);
    return index;
  }

  const aiScene& scene_;
  std::optional<fs::path> folder_;
  Mesh mesh_;
  std::map<std::string, int32_t> textures_;
};

// Opens the side files assimp asks for as its default IOSystem does; for an import from memory none at all,
// not even from the working folder.
class SideFiles : public Assimp::DefaultIOSystem {
 public:
  explicit SideFiles(bool from_disk) : from_disk_(from_disk) {}

  bool Exists(const char* file) const override { return from_disk_ && DefaultIOSystem::Exists(file); }
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override {
    return from_disk_ ? DefaultIOSystem::Open(file, mode) : nullptr;
  }

 private:
  const bool from_disk_;
};

void ConfigureImporter(Assimp::Importer& importer) {
  // SortByPType then drops the point and line primitives entirely.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
}

StatusOr<Mesh> ConvertImported(const aiScene* scene, Assimp::Importer& importer,
                               std::optional<fs::path> folder) {
  if (scene == nullptr) {
    const std::string error = importer.GetErrorString();
    return Corrupt("assimp cannot import it: ", error.empty() ? "unknown error" : error);
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    return Corrupt("assimp imported an incomplete scene (no meshes?)");
  }
  return SceneConverter(*scene, std::move(folder)).Convert();
}

StatusOr<Mesh> ImportFileUnguarded(const std::string& path) {
  const std::string extension = Lower(fs::path(path).extension().string());
  Assimp::Importer importer;
  ConfigureImporter(importer);
  if (extension.empty() || !importer.IsExtensionSupported(extension)) {
    return Unsupported("no mesh importer for extension '", extension, "'");
  }
  importer.SetIOHandler(new SideFiles(true));  // the importer owns it
  const aiScene* scene = importer.ReadFile(path, kImportFlags);
  fs::path folder = fs::path(path).parent_path();
  if (folder.empty()) folder = ".";
  return ConvertImported(scene, importer, folder);
}

StatusOr<Mesh> ImportMemoryUnguarded(std::span<const uint8_t> bytes, const std::string& format_hint) {
  if (bytes.empty()) return Corrupt("no bytes");
  Assimp::Importer importer;
  ConfigureImporter(importer);
  const std::string hint = Lower(format_hint);
  if (!hint.empty() && !importer.IsExtensionSupported(StrCat(".", hint))) {
    return Unsupported("no mesh importer for format '", format_hint, "'");
  }
  importer.SetIOHandler(new SideFiles(false));  // the importer owns it
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), kImportFlags, hint.c_str());
  return ConvertImported(scene, importer, std::nullopt);
}

// Assimp reports errors by return value but may still throw (bad_alloc, its own exceptions).
template <class F>
StatusOr<Mesh> Guarded(F&& f, const std::string& context) {
  try {
    StatusOr<Mesh> result = f();
    if (!result.ok()) return result.status().WithContext(context);
    return result;
  } catch (const std::exception& e) {
    return Corrupt(context, "import failed: ", e.what());
  } catch (...) {
    return Corrupt(context, "import failed with an unknown exception");
  }
}

}  // namespace

StatusOr<Mesh> ImportMeshFile(const std::string& path, std::vector<std::string>* warnings) {
  if (Lower(fs::path(path).extension().string()) == ".obj") return ReadObjFile(path, warnings);
  return ImportMeshFileWithAssimp(path);
}

StatusOr<Mesh> ImportMeshFromMemory(std::span<const uint8_t> bytes, const std::string& format_hint,
                                    std::vector<std::string>* warnings) {
  if (Lower(format_hint) == "obj") return ReadObjFromMemory(bytes, warnings);
  return Guarded([&] { return ImportMemoryUnguarded(bytes, format_hint); },
                 StrCat("mesh (", format_hint.empty() ? "unknown format" : format_hint, ", ", bytes.size(),
                        " bytes in memory): "));
}

StatusOr<Mesh> ImportMeshFileWithAssimp(const std::string& path) {
  // Worded as every other file the tools cannot open: "cannot open 'PATH': the system's reason".
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return IoError("cannot open '", path, "': ", std::strerror(errno));
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return IoError("cannot open '", path, "': not a regular file");
  file.reset();
  return Guarded([&] { return ImportFileUnguarded(path); }, StrCat("'", path, "': "));
}

}  // namespace oic
