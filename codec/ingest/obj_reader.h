// Wavefront OBJ meshes and their MTL material libraries, read by oic itself. (Assimp's OBJ importer allocates
// and fills a 16 MiB line buffer for every file, most of a small encode's start-up: docs/performance.md,
// Start-up.) The result is the Mesh that codec/ingest/mesh_import.h describes, by the same colour rules.
//
// OBJ statements:
// - `v x y z [w]` (divided by w), or `v x y z r g b`: the common vertex-colour extension, channels in [0, 1]
//   (clamped). In a file where some v lines carry a colour the others are white.
// - `vt u [v [w]]`: u and v. `vn` lines are counted, for the indices that name them, but not read (a Mesh has
// no
//   normals).
// - `f` with corners v, v/vt, v/vt/vn or v//vn, all of one face in one form; a negative index counts back
// from
//   the last line of its kind so far, a positive one may point forward. Triangulation as assimp's: a quad is
//   fanned from its concave corner (else from its first), a larger polygon ear-clipped in the plane of its
//   Newell normal, which for a convex one is the fan from its last corner (above
//   ObjLimits::max_ear_clipped_corners a polygon must be convex, and is fanned so). A polygon that is not
//   simple, where no ear is found, has its rest fanned.
// - `usemtl NAME`, `mtllib NAMES`: materials, below.
// - `p` and `l` (points, lines) are dropped; `o`, `g`, `s`, `mg`, comments (`#`, also after the values of v,
// vt
//   and f), the free-form geometry statements and any statement not named here are ignored. A line ending in
//   `\` continues on the next one; line ends may be CRLF.
//
// Materials. `mtllib` names a library relative to the OBJ's folder: the rest of the line, else each of its
// words when it has several. When a named library cannot be opened, <the OBJ's name>.mtl is read instead if
// it exists, as assimp does, and a warning names the library either way. Of the MTL statements `newmtl NAME`,
// `Kd r [g b]` (the diffuse colour; a newmtl without one is assimp's 0.6 grey), `d a` (alpha) or `Tr t`
// (alpha 1 - t) and `map_Kd [options] FILE` (the texture; FILE may contain spaces) are read, the rest
// ignored. Texture options and their values are skipped: -blendu -blendv -bm -boost -cc -clamp -imfchan -mm
// -o -s -t -texres -type; any other is refused by name. The faces before the first usemtl are white, and so
// are those of a material that no library read defines (with a warning naming it). One material colour for
// every face becomes Mesh::base_colour; several are baked into the vertex colours (times the vertex colour,
// when the file has them). A face with vt indices whose material has a texture samples it: the file relative
// to the MTL's folder (else the OBJ's, where assimp looked), read through codec/ingest/image_reader.h
// (codec/ingest/mesh_texture.h), one Mesh::textures entry per file.
//
// From memory (standard input) no side file is opened: each mtllib gets a warning and every material is
// white. Memory is proportional to the input: nothing is allocated from a count the bytes do not hold.
//
// Errors are one line, starting "'<path>': OBJ: " ("OBJ: " from memory), then the line and what was
// expected: "line 7: 'x' is not a number (v takes x y z, x y z w or x y z r g b)"; a library's name its file
// ("material library <path>: line 3: ..."), a texture's "texture <path>: ...". Codes: Corrupt (malformed
// numbers or corners; a non-finite value; w = 0; an index 0 or past the lines of its kind; a face of fewer
// than three corners), IoError (the OBJ or a texture cannot be read), Unsupported (Kd spectral / xyz, an
// unknown texture option, a texture format that needs OpenImageIO when its module cannot be loaded),
// LimitExceeded (ObjLimits), InvalidArgument (no triangles).
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "codec/ingest/mesh.h"
#include "decoder/status.h"

namespace oic {

// Caller-settable limits; the fuzzer sets small ones.
struct ObjLimits {
  uint64_t max_vertices = uint64_t{1} << 31;  // of the Mesh: distinct (v, vt) corners
  uint64_t max_triangles = uint64_t{1} << 31;
  // Ear clipping a concave polygon costs up to the cube of its corners; a larger polygon must be convex.
  uint32_t max_ear_clipped_corners = 1024;
};

// How the reader reaches the files an OBJ names; ObjFilesOnDisk() opens them on disk.
struct ObjSideFiles {
  // The bytes of the material library at path; an error makes a warning, not a failure.
  std::function<StatusOr<std::vector<uint8_t>>(const std::string& path)> read_library;
  // The texture at the first of the candidate paths that exists, else at the first; errors name the path.
  std::function<StatusOr<Texture>(const std::vector<std::string>& candidates)> read_texture;
};

ObjSideFiles ObjFilesOnDisk();

// The OBJ file at path, with the side files next to it.
StatusOr<Mesh> ReadObjFile(const std::string& path, std::vector<std::string>* warnings = nullptr,
                           const ObjLimits& limits = {});

// OBJ text from standard input or memory: no side file is opened.
StatusOr<Mesh> ReadObjFromMemory(std::span<const uint8_t> bytes, std::vector<std::string>* warnings = nullptr,
                                 const ObjLimits& limits = {});

// The OBJ text of the file at path (which is not read again: ingest has the bytes already, tests and the
// fuzzer have none), its side files resolved against path's folder and opened through files.
StatusOr<Mesh> ReadObj(std::span<const uint8_t> bytes, const std::string& path, const ObjSideFiles& files,
                       std::vector<std::string>* warnings = nullptr, const ObjLimits& limits = {});

}  // namespace oic
