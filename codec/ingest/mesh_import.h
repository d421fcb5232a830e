// Mesh import: OBJ (+ MTL) by oic's own reader (codec/ingest/obj_reader.h), PLY, glTF / GLB and whatever else
// assimp reads through assimp, into one Mesh.
//
// All submeshes are merged, node transforms applied. Colour (see codec/ingest/mesh.h for the model):
// - vertex colours: the first colour set of each submesh (OBJ: the `v x y z r g b` extension);
// - material colour: the base colour factor (glTF), else the diffuse colour with the opacity as alpha (OBJ
//   Kd with d, or 1 - Tr). A file without materials is white, and so is an OBJ material that no material
//   library defines (its .mtl named but absent, or not openable because the OBJ came from memory): the one
//   default colour, with a warning. When all submeshes share one material colour it becomes
//   Mesh::base_colour, otherwise it is baked into the vertex colours;
// - texture: the material's base-colour texture, else its diffuse texture (OBJ: map_Kd), one Mesh::textures
// entry
//   per distinct image, sampled with the submesh's first uv set. Embedded images (GLB, data URIs) are decoded
//   from memory, external ones read relative to the model's folder (OBJ: the MTL's); both through
//   codec/ingest/image_reader.h (PNG, JPEG and OpenEXR natively, other formats through OpenImageIO's run-time
//   module). A texture that cannot be read is an error (naming the file), not a silent white.
// An import from memory opens no side file at all (not even from the working folder).
// Points and lines are dropped. Errors: IoError (file missing or unreadable, texture unreadable), Unsupported
// (format assimp does not know, a texture format that needs OpenImageIO when its module cannot be loaded),
// Corrupt (assimp's parse error, quoted; the OBJ reader's, naming the line; a non-finite vertex),
// InvalidArgument (no triangles). Nothing throws.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "codec/ingest/mesh.h"
#include "decoder/status.h"

namespace oic {

// warnings, when given, receives one line (no tool prefix) per thing the file lacks that import went on
// without: an OBJ's material library that cannot be found or opened, materials no library defines.
StatusOr<Mesh> ImportMeshFile(const std::string& path, std::vector<std::string>* warnings = nullptr);

// format_hint is the file extension the bytes would have: "obj", "ply", "gltf", "glb", ... External files
// (MTL libraries, glTF buffers, texture images) cannot be resolved from memory; embedded data works.
StatusOr<Mesh> ImportMeshFromMemory(std::span<const uint8_t> bytes, const std::string& format_hint,
                                    std::vector<std::string>* warnings = nullptr);

// Assimp for every format, OBJ included: what ImportMeshFile did with OBJ before oic read it itself, kept for
// the tests that compare the two (codec/ingest/obj_reader_test.cc). Its OBJ materials that no library defines
// are assimp's 0.6 grey, without a warning.
StatusOr<Mesh> ImportMeshFileWithAssimp(const std::string& path);

}  // namespace oic
