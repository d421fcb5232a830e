// Mesh import through assimp: OBJ (+ MTL), PLY, glTF / GLB, and whatever else assimp reads, into one Mesh.
//
// All submeshes are merged, node transforms applied. Colour (see codec/ingest/mesh.h for the model):
// - vertex colours: the first colour set of each submesh;
// - material colour: the base colour factor (glTF), else the diffuse colour with the opacity as alpha (OBJ
// Kd/d);
//   assimp's stand-in "DefaultMaterial" of files without materials counts as white. When all submeshes share
//   one material colour it becomes Mesh::base_colour, otherwise it is baked into the vertex colours;
// - texture: the material's base-colour texture, else its diffuse texture, one Mesh::textures entry per
// distinct
//   image, sampled with the submesh's first uv set. Embedded images (GLB, data URIs) are decoded from memory,
//   external ones read relative to the model's folder; both through OpenImageIO. A texture that cannot be
//   read is an error (naming the file), not a silent white.
// Points and lines are dropped. Errors: IoError (file missing or unreadable, texture unreadable), Unsupported
// (format assimp does not know), Corrupt (assimp's parse error, quoted; a non-finite vertex), InvalidArgument
// (no triangles). Nothing throws.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "codec/ingest/mesh.h"
#include "decoder/status.h"

namespace oic {

StatusOr<Mesh> ImportMeshFile(const std::string& path);

// format_hint is the file extension the bytes would have: "obj", "ply", "gltf", "glb", ... External files
// (MTL libraries, glTF buffers, texture images) cannot be resolved from memory; embedded data works.
StatusOr<Mesh> ImportMeshFromMemory(std::span<const uint8_t> bytes, const std::string& format_hint);

}  // namespace oic
