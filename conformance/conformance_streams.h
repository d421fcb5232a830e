// The conformance suite's definition (bitstreams/README.md): every valid stream rebuilt from a procedural
// scene, every malformed stream made from a valid one, the canonical forms of decoded output that the
// manifests hash, and the manifests themselves. Shared by the generator (make_conformance) and the tests, so
// what is committed and what is checked come from one place.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "decoder/bvo.h"
#include "decoder/camera.h"
#include "decoder/image_decoder.h"
#include "decoder/octree_image.h"
#include "decoder/status.h"

namespace oic::conformance {

// Where the suite lives, relative to the bitstreams/ folder.
inline constexpr char kValidDir[] = "valid";
inline constexpr char kMalformedDir[] = "malformed";
inline constexpr char kValidManifest[] = "manifest.json";                // bitstreams/manifest.json
inline constexpr char kMalformedManifest[] = "malformed/manifest.json";  // bitstreams/malformed/manifest.json
inline constexpr uint64_t kMaxStreamBytes = 64 * 1024;
// The golden cm stream (bitstreams/README.md): the bare cm payload of CmGoldenOctree(), frozen like a valid
// stream (make_conformance writes it; conformance_suite_test.cc's GoldenCmStream holds its SHA-256).
inline constexpr char kGoldenDir[] = "golden";
inline constexpr char kCmGoldenFile[] = "golden/cm_bvo_v1_shells.bin";

struct ValidStream {
  std::string name;       // file name in valid/
  std::string exercises;  // one line: what a decoder must get right to decode it
  // "encoder": EncodeOctreeImage wrote it; "assembled": the definition put its chunks together by hand (a
  // decoder must accept what the encoder never writes: minor versions, unknown chunks, other orders, grey).
  std::string producer;
  std::vector<uint8_t> bytes;
  // A stream with AV1 images: the encoder that wrote their colour streams ("libaom v3.6.0"; see Av1Source).
  std::string av1_encoder = {};
};

struct MalformedStream {
  std::string name;  // file name in malformed/
  std::string
      category;  // truncation, bad_crc, flipped_bits, lying_count, giant, version, trailing, chunks, bomb
  std::string breaks;                        // one line: what is wrong with it
  StatusCode expect = StatusCode::kCorrupt;  // what a decoder must report
  std::string message;                       // a fragment this decoder's message contains
  // Set when this decoder does not (yet) report `expect`: what it reports instead. The suite then checks that
  // it still reports exactly that, so a fix (or a further change) is noticed and the entry updated.
  std::string known_issue;
  StatusCode current = StatusCode::kOk;
  std::string current_message;
  std::vector<uint8_t> bytes;
};

// Where the AV1 colour streams of the valid streams come from (bitstreams/README.md, "AV1 colour streams").
// libaom's bytes change from one libaom version to the next while AV1 decoding is exact, so the definitions
// hold the streams kAv1FrozenEncoder wrote (kFrozen: the same streams on every machine, whatever its libaom,
// or without one); kEncodeNow codes the same views again with this build's libaom, which gives exactly the
// frozen streams when it is that version.
enum class Av1Source { kFrozen, kEncodeNow };
// The AV1 encoder that wrote the frozen streams, as Av1EncoderVersion() (codec/encoders/av1_encoder.h) names
// it.
inline constexpr char kAv1FrozenEncoder[] = "libaom v3.6.0";

// Deterministic: the same bytes on every run, compiler and optimisation level (integer scenes, double
// projection through decoder/camera.h, the frozen encoders, the frozen AV1 streams). Unsets the TurboJPEG
// environment variables that would change JPEG bytes (TJ_OPTIMIZE, TJ_ARITHMETIC, TJ_RESTART,
// TJ_PROGRESSIVE).
StatusOr<std::vector<ValidStream>> DefineValidStreams(Av1Source av1 = Av1Source::kFrozen);
// The golden cm stream's octree (R = 64, three sphere shells, integer arithmetic) and its payload as
// EncodeCmBvo writes it: no container, no BVO chunk header (node and voxel counts are the octree's).
StatusOr<Bvo> CmGoldenOctree();
StatusOr<std::vector<uint8_t>> CmGoldenStream();
// The colour streams of a stream's AV1 images, in image order (for make_conformance --print-av1).
StatusOr<std::vector<std::vector<uint8_t>>> Av1ColourStreams(std::span<const uint8_t> file);
// RFC 4648 base64 with padding: how the definitions write the frozen AV1 streams down.
std::string Base64(std::span<const uint8_t> bytes);
StatusOr<std::vector<MalformedStream>> DefineMalformedStreams(const std::vector<ValidStream>& valid);

// ---- Canonical forms of decoded output (docs/bitstream.md §8, "Canonical forms") ----

// x, y, z of every voxel in Morton order (the order of Bvo::ToVoxels and oic_voxels), each a u32 little
// endian.
std::vector<uint8_t> CanonicalVoxels(std::span<const Voxel> voxels);
// A decoded stream's voxel colours as a decoder gives them (decoder/voxel_colours.h, at the octree's own
// level): RGBA per voxel in Morton order. The manifest's voxel_colours_sha256 for voxel-view streams.
StatusOr<std::vector<uint8_t>> DecodedVoxelColours(const OctreeImage& image);
std::vector<uint8_t> CanonicalVoxelsFromXyz(std::span<const uint32_t> xyz);
// A float as printf's "%.9g" of its exact value: always reads back to the same float, -0 included.
std::string CanonicalFloat(float value);
// The cameras as one JSON array without whitespace, each an object with its keys in ascending byte order:
// farPlane, fieldOfView, height, nearPlane, orientation, orthographic, position, width.
std::string CanonicalCamerasJson(std::span<const Camera> cameras);
// snake_case names used by the manifests: "ok", "truncated", "corrupt", "limit_exceeded", "unsupported", ...
const char* ExpectName(StatusCode code);
// The manifest's name for an image codec: "png", "jpeg", "av1".
std::string CodecName(ImageCodec codec);
// The C API's enumerator name for a code: "OIC_ERROR_CORRUPT".
const char* CStatusName(StatusCode code);

// ---- Manifests ----

// What decoding `stream` gives, as its manifest entry; the stream must decode.
StatusOr<nlohmann::json> DescribeValidStream(const ValidStream& stream);
StatusOr<nlohmann::json> ValidManifest(const std::vector<ValidStream>& streams);
nlohmann::json MalformedManifest(const std::vector<MalformedStream>& streams);
// The text a manifest is stored as: 2-space indentation and a final newline.
std::string ManifestText(const nlohmann::json& manifest);

// Every file of the suite, path relative to bitstreams/ -> contents.
struct SuiteFile {
  std::string path;
  std::vector<uint8_t> bytes;
};
// The manifests describe every stream decoded, AV1 ones included; without `manifests`, only the streams
// (which a build without AV1, OIC_WITH_AV1=OFF, makes byte for byte too).
StatusOr<std::vector<SuiteFile>> BuildSuite(bool manifests = true);

// Writes the suite under `bitstreams_dir`, each file through a temporary file renamed into place. A valid
// stream that exists with other bytes is refused unless `allow_changed_valid` (a deliberate format change
// only: valid streams must keep decoding in every later version). `log` gets one line per file written or
// unchanged.
Status WriteSuite(const std::filesystem::path& bitstreams_dir, bool allow_changed_valid, std::string* log);

}  // namespace oic::conformance
