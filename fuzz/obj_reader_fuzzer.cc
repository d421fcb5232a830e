// libFuzzer target: the OBJ reader (codec/ingest/obj_reader.h) with its MTL libraries and textures.
// Input: OBJ text, then optionally a NUL byte and the text of the material library that every mtllib line
// opens (the OBJ is /fuzz/model.obj; every texture it names reads as a 2x2 image). Seeds: fuzz/make_seeds
// writes triangles, quads and concave polygons, every corner form with negative and forward indices, vertex
// colours, w coordinates, continuation lines, CRLF, comments, several materials, textures with options, a
// procedural torus. Limits: at most 2^16 vertices and 2^17 triangles, ear clipping up to 64 corners
// (ObjLimits), so runs stay small. Checks: a mesh that reads has triangles whose indices are in range, finite
// positions and uvs, colours and uvs one per vertex or none (uvs whenever there are textures), a texture
// index per triangle within the textures or none (then at most one texture); the same text read from memory
// (no library, no texture) reads too, with the same triangles; limits one below the mesh's vertices or
// triangles are refused with LimitExceeded; the mesh written out again as OBJ (positions in their shortest
// exact decimals) reads as the same triangles. Build: see fuzz/decode_fuzzer.cc or scripts/fuzz. Run:
//   build-fuzz/fuzz/obj_reader_fuzzer -max_total_time=60 -timeout=5 -malloc_limit_mb=128
//   -dict=fuzz/dict/obj.dict CORPUS_DIR
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "codec/ingest/obj_reader.h"
#include "fuzz/fuzz_common.h"

namespace {

oic::ObjLimits Limits() {
  oic::ObjLimits limits;
  limits.max_vertices = uint64_t{1} << 16;
  limits.max_triangles = uint64_t{1} << 17;
  limits.max_ear_clipped_corners = 64;
  return limits;
}

bool Finite(std::span<const float> values) {
  return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

void CheckMesh(const oic::Mesh& mesh, const oic::ObjLimits& limits) {
  OIC_FUZZ_CHECK(!mesh.triangles.empty() && mesh.triangles.size() <= limits.max_triangles);
  OIC_FUZZ_CHECK(mesh.positions.size() <= limits.max_vertices);
  for (const auto& t : mesh.triangles) {
    OIC_FUZZ_CHECK(t[0] < mesh.positions.size() && t[1] < mesh.positions.size() &&
                   t[2] < mesh.positions.size());
  }
  for (const auto& p : mesh.positions) OIC_FUZZ_CHECK(Finite(p));
  OIC_FUZZ_CHECK(mesh.vertex_colours.empty() || mesh.vertex_colours.size() == mesh.positions.size());
  OIC_FUZZ_CHECK(mesh.uvs.empty() || mesh.uvs.size() == mesh.positions.size());
  OIC_FUZZ_CHECK(mesh.textures.empty() == mesh.uvs.empty());
  for (const auto& uv : mesh.uvs) OIC_FUZZ_CHECK(Finite(uv));
  if (mesh.triangle_textures.empty()) {
    OIC_FUZZ_CHECK(mesh.textures.size() <= 1);
  } else {
    OIC_FUZZ_CHECK(mesh.triangle_textures.size() == mesh.triangles.size());
    for (const int32_t t : mesh.triangle_textures) {
      OIC_FUZZ_CHECK(t >= -1 && t < static_cast<int32_t>(mesh.textures.size()));
    }
  }
}

// Each triangle as its corners' positions, in order.
std::vector<std::array<std::array<float, 3>, 3>> Triangles(const oic::Mesh& mesh) {
  std::vector<std::array<std::array<float, 3>, 3>> out;
  for (const auto& t : mesh.triangles)
    out.push_back({mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]});
  return out;
}

// The mesh's geometry as OBJ text, every float in its shortest decimal that reads back the same.
std::string WriteObj(const oic::Mesh& mesh) {
  std::string text;
  char number[32];
  for (const auto& p : mesh.positions) {
    text += "v";
    for (const float c : p) {
      const auto [end, ec] = std::to_chars(number, number + sizeof number, c);
      text += ' ';
      text.append(number, end);
    }
    text += '\n';
  }
  for (const auto& t : mesh.triangles) {
    text += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
            std::to_string(t[2] + 1) + "\n";
  }
  return text;
}

std::span<const uint8_t> AsBytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> input(data, size);
  const uint8_t* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  const std::span<const uint8_t> obj = nul == nullptr ? input : input.first(static_cast<size_t>(nul - data));
  const bool has_library = nul != nullptr;
  const std::vector<uint8_t> library(has_library ? nul + 1 : data, data + size);

  oic::ObjSideFiles files;
  files.read_library = [&](const std::string&) -> oic::StatusOr<std::vector<uint8_t>> {
    if (!has_library) return oic::IoError("no library");
    return library;
  };
  files.read_texture = [](const std::vector<std::string>& candidates) -> oic::StatusOr<oic::Texture> {
    OIC_FUZZ_CHECK(!candidates.empty());
    oic::Texture texture;
    texture.width = texture.height = 2;
    const uint8_t shade = static_cast<uint8_t>(candidates.front().size() * 37);
    texture.pixels = {{shade, 0, 0, 255}, {0, shade, 0, 255}, {0, 0, shade, 128}, {255, 255, 255, shade}};
    return texture;
  };

  const oic::ObjLimits limits = Limits();
  std::vector<std::string> warnings;
  const oic::StatusOr<oic::Mesh> mesh = oic::ReadObj(obj, "/fuzz/model.obj", files, &warnings, limits);
  if (!mesh.ok()) {
    const std::string message = mesh.status().message();  // one line
    OIC_FUZZ_CHECK(!message.empty() && message.find('\n') == std::string::npos);
    return 0;
  }
  CheckMesh(*mesh, limits);

  // Without side files: no colour from libraries, no texture, but the same triangles.
  const oic::StatusOr<oic::Mesh> bare = oic::ReadObjFromMemory(obj, nullptr, limits);
  OIC_FUZZ_CHECK(bare.ok());
  CheckMesh(*bare, limits);
  OIC_FUZZ_CHECK(bare->textures.empty());
  OIC_FUZZ_CHECK(Triangles(*bare) == Triangles(*mesh));

  oic::ObjLimits tighter = limits;
  tighter.max_triangles = mesh->triangles.size() - 1;
  const auto fewer_triangles = oic::ReadObj(obj, "/fuzz/model.obj", files, nullptr, tighter);
  OIC_FUZZ_CHECK(!fewer_triangles.ok() && fewer_triangles.status().code() == oic::StatusCode::kLimitExceeded);
  tighter = limits;
  tighter.max_vertices = mesh->positions.size() - 1;
  const auto fewer_vertices = oic::ReadObj(obj, "/fuzz/model.obj", files, nullptr, tighter);
  OIC_FUZZ_CHECK(!fewer_vertices.ok() && fewer_vertices.status().code() == oic::StatusCode::kLimitExceeded);

  const std::string again_text = WriteObj(*mesh);
  const oic::StatusOr<oic::Mesh> again = oic::ReadObjFromMemory(AsBytes(again_text), nullptr, limits);
  if (!again.ok()) std::fprintf(stderr, "%s\n", again.status().ToString().c_str());
  OIC_FUZZ_CHECK(again.ok() && Triangles(*again) == Triangles(*mesh));
  return 0;
}
