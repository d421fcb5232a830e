// The suite's canonical forms (docs/bitstream.md §8) against hand-worked values, and its definitions' own
// invariants: deterministic, distinct, small.
#include "conformance/conformance_streams.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdlib>
#include <set>

#include "conformance/sha256.h"
#include "decoder/octree_image_decoder.h"

namespace oic::conformance {
namespace {

TEST(CanonicalForms, FloatsArePercentNineG) {
  EXPECT_EQ(CanonicalFloat(0.5f), "0.5");
  EXPECT_EQ(CanonicalFloat(0.1f), "0.100000001");
  EXPECT_EQ(CanonicalFloat(-0.0f), "-0");
  EXPECT_EQ(CanonicalFloat(0.0f), "0");
  EXPECT_EQ(CanonicalFloat(16777216.0f), "16777216");
  EXPECT_EQ(CanonicalFloat(1e-7f), "1.00000001e-07");
  EXPECT_EQ(CanonicalFloat(3.4028235e38f), "3.40282347e+38");
  EXPECT_EQ(CanonicalFloat(1.57079637f), "1.57079637");
}

// %.9g keeps every float: reading the text back gives the same bits.
TEST(CanonicalForms, FloatsReadBackExactly) {
  for (uint64_t bits = 0; bits < (uint64_t{1} << 32); bits += 999983) {
    const float f = std::bit_cast<float>(static_cast<uint32_t>(bits));
    if (!std::isfinite(f)) continue;
    const std::string text = CanonicalFloat(f);
    EXPECT_EQ(std::bit_cast<uint32_t>(std::strtof(text.c_str(), nullptr)), static_cast<uint32_t>(bits))
        << text;
  }
}

TEST(CanonicalForms, CamerasJson) {
  EXPECT_EQ(CanonicalCamerasJson({}), "[]");
  Camera a;  // the DepthImage defaults
  Camera b;
  b.position = {1.25f, -0.0f, 3};
  b.orientation = {0, 1, 0, 1.57079637f};
  b.field_of_view = {0.75f, 0.5f};
  b.near_plane = 0.25f;
  b.far_plane = 1e6f;
  b.orthographic = false;
  b.width = 40;
  b.height = 24;
  const std::vector<Camera> cameras = {a, b};
  EXPECT_EQ(
      CanonicalCamerasJson(cameras),
      "[{\"farPlane\":100,\"fieldOfView\":[0.785398006,0.785398006],\"height\":256,\"nearPlane\":10,"
      "\"orientation\":[0,0,1,0],\"orthographic\":true,\"position\":[0,0,10],\"width\":256},"
      "{\"farPlane\":1000000,\"fieldOfView\":[0.75,0.5],\"height\":24,\"nearPlane\":0.25,"
      "\"orientation\":[0,1,0,1.57079637],\"orthographic\":false,\"position\":[1.25,-0,3],\"width\":40}]");
  // It is JSON and holds the floats exactly.
  const nlohmann::json parsed = nlohmann::json::parse(CanonicalCamerasJson(cameras), nullptr, false);
  ASSERT_TRUE(parsed.is_array());
  ASSERT_EQ(parsed.size(), 2u);
  EXPECT_EQ(parsed[0]["fieldOfView"][0].get<float>(), a.field_of_view[0]);
  EXPECT_EQ(parsed[1]["orientation"][3].get<float>(), b.orientation[3]);
  EXPECT_EQ(parsed[1]["width"].get<uint32_t>(), 40u);
}

TEST(CanonicalForms, VoxelsAreLittleEndianTriples) {
  const std::vector<Voxel> voxels = {{1, 2, 3}, {0x01020304, 0, 65535}};
  const std::vector<uint8_t> want = {1, 0, 0, 0, 2, 0, 0, 0, 3,    0,    0, 0,
                                     4, 3, 2, 1, 0, 0, 0, 0, 0xFF, 0xFF, 0, 0};
  EXPECT_EQ(CanonicalVoxels(voxels), want);
  const std::vector<uint32_t> xyz = {1, 2, 3, 0x01020304, 0, 65535};
  EXPECT_EQ(CanonicalVoxelsFromXyz(xyz), want);
  EXPECT_EQ(Sha256Hex(CanonicalVoxels({})), Sha256Hex(std::string_view("")));
}

TEST(Definitions, AreDeterministicDistinctAndSmall) {
  const auto first = DefineValidStreams();
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  const auto second = DefineValidStreams();
  ASSERT_TRUE(second.ok());
  ASSERT_EQ(first->size(), second->size());
  std::set<std::string> names, hashes;
  for (size_t i = 0; i < first->size(); ++i) {
    const ValidStream& s = (*first)[i];
    EXPECT_EQ(s.bytes, (*second)[i].bytes) << s.name;
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    EXPECT_TRUE(hashes.insert(Sha256Hex(s.bytes)).second) << s.name << " repeats another stream";
    EXPECT_LE(s.bytes.size(), kMaxStreamBytes) << s.name;
  }
  const auto malformed = DefineMalformedStreams(*first);
  ASSERT_TRUE(malformed.ok()) << malformed.status().ToString();
  for (const MalformedStream& s : *malformed) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    EXPECT_TRUE(hashes.insert(Sha256Hex(s.bytes)).second) << s.name << " repeats another stream";
    EXPECT_LE(s.bytes.size(), kMaxStreamBytes) << s.name;
    EXPECT_NE(s.expect, StatusCode::kOk) << s.name;
    EXPECT_FALSE(s.message.empty()) << s.name;
  }
}

// Each cm stream codes its afx namesake's content (NAME_cm.oic: NAME_afx.oic, or NAME.oic when that is an afx
// stream): the same octree, cameras, images and TBVO, only the profile differs.
TEST(Definitions, CmStreamsMirrorTheirAfxNamesakes) {
  const auto streams = DefineValidStreams();
  ASSERT_TRUE(streams.ok()) << streams.status().ToString();
  auto find = [&](const std::string& name) -> const ValidStream* {
    for (const ValidStream& s : *streams) {
      if (s.name == name) return &s;
    }
    return nullptr;
  };
  int mirrored = 0;
  for (const ValidStream& s : *streams) {
    const std::string suffix = "_cm.oic";
    if (s.name.size() <= suffix.size() ||
        s.name.compare(s.name.size() - suffix.size(), suffix.size(), suffix)) {
      continue;
    }
    SCOPED_TRACE(s.name);
    const std::string stem = s.name.substr(0, s.name.size() - suffix.size());
    const ValidStream* afx = find(stem + "_afx.oic");
    if (afx == nullptr) afx = find(stem + ".oic");
    ASSERT_NE(afx, nullptr) << "no afx namesake";
    const auto cm = DecodeOctreeImage(s.bytes);
    const auto other = DecodeOctreeImage(afx->bytes);
    ASSERT_TRUE(cm.ok()) << cm.status().ToString();
    ASSERT_TRUE(other.ok()) << other.status().ToString();
    EXPECT_EQ(cm->profile, Profile::kCm);
    EXPECT_EQ(other->profile, Profile::kAfx) << afx->name;
    EXPECT_TRUE(cm->bvo == other->bvo);
    EXPECT_TRUE(cm->cameras == other->cameras);
    EXPECT_EQ(cm->voxel_image_index, other->voxel_image_index);
    ASSERT_EQ(cm->images.size(), other->images.size());
    for (size_t i = 0; i < cm->images.size(); ++i) {
      EXPECT_TRUE(cm->images[i].pixels == other->images[i].pixels) << i;
      EXPECT_EQ(cm->images[i].has_alpha, other->images[i].has_alpha) << i;
    }
    ++mirrored;
  }
  EXPECT_GE(mirrored, 8);
}

}  // namespace
}  // namespace oic::conformance
