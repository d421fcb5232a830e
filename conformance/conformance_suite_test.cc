// The conformance suite: bitstreams/conformance/*.oic and manifest.json, which says what each stream
// exercises and what decoding it must give: the octree's counts and a hash of its node bytes, or the error.
// Valid streams must also come out of the encoder byte for byte (the format and the encoder are frozen per
// version). OIC_REGENERATE_CONFORMANCE=1 rewrites the suite from its procedural definitions; the default
// never writes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "codec/byte_writer.h"
#include "codec/container_writer.h"
#include "codec/ingest.h"
#include "codec/octree_image_encoder.h"
#include "decoder/octree_image_decoder.h"
#include "oic/oic.h"

namespace oic {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSuiteDir = fs::path(OIC_SOURCE_DIR) / "bitstreams" / "conformance";

std::string Fnv1a64(std::span<const uint8_t> bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (uint8_t b : bytes) h = (h ^ b) * 0x100000001b3ull;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

std::vector<uint8_t> ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

const char* CodeName(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
    case StatusCode::kTruncated:
      return "truncated";
    case StatusCode::kCorrupt:
      return "corrupt";
    case StatusCode::kLimitExceeded:
      return "limit_exceeded";
    case StatusCode::kUnsupported:
      return "unsupported";
    case StatusCode::kIoError:
      return "io_error";
  }
  return "?";
}

// ---- The suite's definition (used only to regenerate it) ----

Bvo FromIngest(const std::string& model, uint32_t resolution) {
  IngestOptions options;
  options.resolution = resolution;
  VoxelSet set = IngestProceduralModel(model, options).value();
  Bvo bvo = Bvo::FromMortonCodes(set.resolution, std::move(set.codes)).value();
  bvo.set_mapping(set.mapping);
  return bvo;
}

Bvo FromVoxels(uint32_t resolution, const std::vector<Voxel>& voxels, const CubeMapping& mapping = {}) {
  Bvo bvo = Bvo::FromVoxels(resolution, voxels).value();
  bvo.set_mapping(mapping);
  return bvo;
}

// Rebuilds a file with one chunk's payload changed (CRC recomputed), so the fault reaches the chunk's
// decoder.
std::vector<uint8_t> WithChunk(const std::vector<uint8_t>& file, uint32_t type,
                               const std::function<void(std::vector<uint8_t>&)>& change) {
  const Container c = ParseContainer(file, {}).value();
  ContainerWriter writer(c.header);
  for (const ChunkView& chunk : c.chunks) {
    if (chunk.type == kChunkHeader || chunk.type == kChunkEnd) continue;
    std::vector<uint8_t> payload(chunk.payload.begin(), chunk.payload.end());
    if (chunk.type == type) change(payload);
    writer.AddChunk(chunk.type, payload);
  }
  return writer.Finish();
}

struct Entry {
  std::string file, exercises;
  std::vector<uint8_t> bytes;
  StatusCode expect = StatusCode::kOk;
  std::string message;  // for errors: a fragment the message must contain
};

std::vector<Entry> DefineSuite() {
  std::vector<Entry> suite;
  auto valid = [&](const std::string& file, const std::string& exercises, const Bvo& bvo, Profile profile) {
    suite.push_back({file, exercises, EncodeOctreeImage(bvo, EncodeOptions{profile}).value(), StatusCode::kOk, ""});
  };
  const Bvo torus = FromIngest("torus", 64);
  valid("torus_r64_afx.oic", "a voxelized procedural torus, fit mapping, afx", torus, Profile::kAfx);
  valid("torus_r64_raw.oic", "the same octree in the raw profile", torus, Profile::kRaw);
  valid("sphere_r100_afx.oic", "R not a power of two (clipped cube), afx", FromIngest("sphere", 100),
        Profile::kAfx);
  valid("box_r33_raw.oic", "R = 2^5 + 1: one voxel past a power of two, raw", FromIngest("box", 33),
        Profile::kRaw);
  {
    std::vector<Voxel> full;
    for (uint32_t z = 0; z < 16; ++z)
      for (uint32_t y = 0; y < 16; ++y)
        for (uint32_t x = 0; x < 16; ++x) full.push_back({x, y, z});
    valid("full_r16_afx.oic", "the full cube: every node byte 0xFF", FromVoxels(16, full), Profile::kAfx);
  }
  {
    std::mt19937 rng(65536);
    std::vector<Voxel> sparse = {
        {0, 0, 0}, {65535, 65535, 65535}, {65535, 0, 0}, {0, 65535, 0}, {0, 0, 65535}};
    for (int i = 0; i < 200; ++i)
      sparse.push_back({static_cast<uint32_t>(rng() & 0xFFFF), static_cast<uint32_t>(rng() & 0xFFFF),
                        static_cast<uint32_t>(rng() & 0xFFFF)});
    valid("sparse_r65536_afx.oic", "maximum depth 16, corners and random voxels, integer-grid mapping",
          FromVoxels(65536, sparse, CubeMapping::IntegerGrid()), Profile::kAfx);
  }
  valid("empty_r256_afx.oic", "an empty octree: no node bytes, 4-byte afx stream", FromVoxels(256, {}),
        Profile::kAfx);
  valid("one_voxel_r1_raw.oic", "R = 1, depth 0: the voxel count alone", FromVoxels(1, {{0, 0, 0}}),
        Profile::kRaw);
  valid("one_voxel_r1_afx.oic", "R = 1, depth 0, afx", FromVoxels(1, {{0, 0, 0}}), Profile::kAfx);
  valid(
      "line_r128_afx.oic", "one long line along x",
      [] {
        std::vector<Voxel> line;
        for (uint32_t x = 0; x < 128; ++x) line.push_back({x, 5, 77});
        return FromVoxels(128, line);
      }(),
      Profile::kAfx);

  const std::vector<uint8_t> afx = suite[0].bytes, raw = suite[1].bytes;
  auto bad = [&](const std::string& file, const std::string& exercises, std::vector<uint8_t> bytes,
                 StatusCode code, const std::string& message) {
    suite.push_back({file, exercises, std::move(bytes), code, message});
  };
  bad(
      "bad_magic.oic", "not an .oic file",
      [&] {
        auto b = afx;
        b[2] = 'X';
        return b;
      }(),
      StatusCode::kCorrupt, "bad magic");
  bad("bad_truncated.oic", "the file cut in the middle of the BVO chunk",
      std::vector<uint8_t>(afx.begin(), afx.begin() + static_cast<std::ptrdiff_t>(afx.size() / 2)),
      StatusCode::kTruncated, "declares");
  bad("bad_no_end.oic", "cut at a chunk boundary: OEND missing",
      std::vector<uint8_t>(afx.begin(), afx.end() - static_cast<std::ptrdiff_t>(kChunkOverhead)),
      StatusCode::kTruncated, "without the OEND chunk");
  bad(
      "bad_trailing.oic", "a byte after OEND",
      [&] {
        auto b = afx;
        b.push_back(0);
        return b;
      }(),
      StatusCode::kCorrupt, "follow the OEND chunk");
  bad(
      "bad_crc.oic", "a flipped bit in the BVO chunk",
      [&] {
        auto b = afx;
        b[b.size() - 40] ^= 4;
        return b;
      }(),
      StatusCode::kCorrupt, "CRC-32 mismatch");
  bad(
      "bad_version.oic", "format version 2.0",
      [&] {
        const Container c = ParseContainer(afx, {}).value();
        Header h = c.header;
        h.version_major = 2;
        ContainerWriter w(h);
        w.AddChunk(kChunkBvo, c.Find(kChunkBvo)->payload);
        return w.Finish();
      }(),
      StatusCode::kUnsupported, "format version 2");
  bad("bad_afx_short.oic", "the afx stream one byte short inside a valid chunk",
      WithChunk(afx, kChunkBvo, [](std::vector<uint8_t>& p) { p.pop_back(); }), StatusCode::kTruncated,
      "afx");
  bad("bad_afx_long.oic", "the afx stream with one byte too many inside a valid chunk",
      WithChunk(afx, kChunkBvo, [](std::vector<uint8_t>& p) { p.push_back(0x55); }), StatusCode::kCorrupt,
      "trailing");
  bad("bad_raw_zero_node.oic", "a zero node byte (raw)",
      WithChunk(raw, kChunkBvo, [](std::vector<uint8_t>& p) { p[16 + 5] = 0; }), StatusCode::kCorrupt,
      "is zero");
  bad("bad_node_limit.oic", "a BVO chunk claiming 2^40 nodes",
      WithChunk(raw, kChunkBvo,
                [](std::vector<uint8_t>& p) {
                  ByteWriter w;
                  w.U64(uint64_t{1} << 40);
                  w.U64(uint64_t{1} << 40);
                  std::copy(w.data().begin(), w.data().end(), p.begin());
                }),
      StatusCode::kLimitExceeded, "exceed the limit");
  return suite;
}

void Regenerate() {
  fs::create_directories(kSuiteDir);
  json manifest = {{"version", 1}, {"hash", "FNV-1a 64 of the decoded node bytes / of the file"}};
  for (const Entry& e : DefineSuite()) {
    std::ofstream(kSuiteDir / e.file, std::ios::binary)
        .write(reinterpret_cast<const char*>(e.bytes.data()), static_cast<std::streamsize>(e.bytes.size()));
    json entry = {{"file", e.file}, {"exercises", e.exercises}, {"expect", CodeName(e.expect)}};
    if (e.expect == StatusCode::kOk) {
      const OctreeImage image = DecodeOctreeImage(e.bytes).value();
      entry["profile"] = ProfileName(image.profile);
      entry["resolution"] = image.bvo.resolution();
      entry["voxels"] = image.bvo.voxel_count();
      entry["nodes"] = image.bvo.node_count();
      entry["node_bytes_fnv1a64"] = Fnv1a64(image.bvo.nodes());
      entry["file_fnv1a64"] = Fnv1a64(e.bytes);
    } else {
      entry["message"] = e.message;
    }
    manifest["streams"].push_back(entry);
  }
  std::ofstream(kSuiteDir / "manifest.json") << manifest.dump(2) << "\n";
}

// ---- The suite's check ----

json LoadManifest() {
  std::ifstream in(kSuiteDir / "manifest.json");
  return json::parse(in, nullptr, /*allow_exceptions=*/false);
}

TEST(ConformanceSuite, EveryStreamDecodesAsTheManifestSays) {
  const char* regenerate = std::getenv("OIC_REGENERATE_CONFORMANCE");
  if (regenerate && std::string(regenerate) == "1") {
    Regenerate();
  }
  const json manifest = LoadManifest();
  ASSERT_FALSE(manifest.is_discarded()) << "bitstreams/conformance/manifest.json is missing or not JSON";
  ASSERT_GE(manifest["streams"].size(), 20u);
  for (const json& entry : manifest["streams"]) {
    const std::string file = entry["file"];
    SCOPED_TRACE(file);
    const std::vector<uint8_t> bytes = ReadFile(kSuiteDir / file);
    ASSERT_FALSE(bytes.empty());
    EXPECT_LT(bytes.size(), 64u * 1024) << "conformance streams stay small";
    auto image = DecodeOctreeImage(bytes);
    oic_object* object = nullptr;
    const oic_status c_status = oic_decode(bytes.data(), bytes.size(), nullptr, &object, nullptr, 0);
    if (entry["expect"] == "ok") {
      ASSERT_TRUE(image.ok()) << image.status().ToString();
      EXPECT_EQ(ProfileName(image->profile), entry["profile"].get<std::string>());
      EXPECT_EQ(image->bvo.resolution(), entry["resolution"].get<uint32_t>());
      EXPECT_EQ(image->bvo.voxel_count(), entry["voxels"].get<uint64_t>());
      EXPECT_EQ(image->bvo.node_count(), entry["nodes"].get<uint64_t>());
      EXPECT_EQ(Fnv1a64(image->bvo.nodes()), entry["node_bytes_fnv1a64"].get<std::string>());
      EXPECT_EQ(Fnv1a64(bytes), entry["file_fnv1a64"].get<std::string>());
      // The encoder reproduces the stream exactly from the decoded octree.
      const std::vector<uint8_t> again = EncodeOctreeImage(image->bvo, EncodeOptions{image->profile}).value();
      EXPECT_TRUE(again == bytes) << "re-encoding changed the stream";
      ASSERT_EQ(c_status, OIC_OK);
      EXPECT_EQ(oic_voxel_count(object), image->bvo.voxel_count());
    } else {
      ASSERT_FALSE(image.ok()) << "a malformed stream decoded";
      EXPECT_EQ(CodeName(image.status().code()), entry["expect"].get<std::string>())
          << image.status().ToString();
      EXPECT_NE(image.status().message().find(entry["message"].get<std::string>()), std::string::npos)
          << image.status().ToString();
      EXPECT_NE(c_status, OIC_OK);
      EXPECT_EQ(object, nullptr);
    }
    oic_object_destroy(object);
  }
}

TEST(ConformanceSuite, TheDefinitionStillProducesTheCommittedStreams) {
  // Ingest, voxelizer or encoder drift shows up here first; regenerate only for a deliberate format change.
  const json manifest = LoadManifest();
  ASSERT_FALSE(manifest.is_discarded());
  std::map<std::string, std::string> committed;
  for (const json& entry : manifest["streams"]) {
    committed[entry["file"]] = Fnv1a64(ReadFile(kSuiteDir / entry["file"].get<std::string>()));
  }
  for (const Entry& e : DefineSuite()) {
    ASSERT_TRUE(committed.count(e.file)) << e.file << " is defined but not in the manifest";
    EXPECT_EQ(Fnv1a64(e.bytes), committed[e.file]) << e.file;
  }
}

}  // namespace
}  // namespace oic
