// Round trips, the golden stream and malformed-stream behaviour of the `cm` BVO pair
// (codec/encoders/cm_bvo_encoder.h, decoder/cm_bvo_decoder.h).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "codec/encoders/afx_bvo_encoder.h"
#include "codec/encoders/cm_bvo_encoder.h"
#include "decoder/bvo.h"
#include "decoder/cm_bvo_decoder.h"
#include "decoder/cm_octree_coder.h"
#include "decoder/test_rng.h"
#include "testing/bvo_test_helpers.h"
#include "testing/test_shapes.h"

namespace oic {
namespace {

// Decodes the first `length` bytes from an allocation of exactly that size (ExactCopy).
StatusOr<std::vector<uint8_t>> DecodeCopy(const std::vector<uint8_t>& stream, size_t length, int depth,
                                          uint64_t node_count, const DecodeLimits& limits = {},
                                          uint64_t voxel_count = UINT64_MAX) {
  const ExactCopy copy(stream, length);
  return DecodeCmBvo(copy.span(), depth, node_count, limits, voxel_count);
}

void ExpectRoundTrip(const Bvo& bvo) {
  const std::vector<uint8_t> nodes = NodeBytesOf(bvo);
  const std::vector<uint8_t> stream = EncodeCmBvo(nodes, bvo.depth());
  StatusOr<std::vector<uint8_t>> decoded =
      DecodeCopy(stream, stream.size(), bvo.depth(), nodes.size(), {}, bvo.voxel_count());
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString() << " (R " << bvo.resolution() << ", "
                            << nodes.size() << " nodes)";
  ASSERT_EQ(*decoded, nodes) << "R " << bvo.resolution();
}

TEST(CmBvoTest, RandomVoxelSets) {
  uint32_t seed = 1;
  for (uint32_t resolution : {2u, 3u, 5u, 8u, 17u, 64u, 100u, 256u, 1000u}) {
    for (size_t count : {size_t{1}, size_t{10}, size_t{1000}, size_t{20000}}) {
      ExpectRoundTrip(BuildBvo(resolution, RandomVoxels(resolution, count, seed++)));
    }
  }
}

TEST(CmBvoTest, SphereShells) {
  for (uint32_t resolution : {4u, 16u, 32u, 64u, 128u, 256u}) {
    ExpectRoundTrip(BuildBvo(resolution, IntegerSphereShellVoxels(resolution, resolution * 45 / 100)));
  }
}

TEST(CmBvoTest, SingleVoxelAtEveryDepth) {
  TestRng rng(9);
  for (int depth = 1; depth <= kMaxDepth; ++depth) {
    const uint32_t r = 1u << depth;
    for (const Voxel& v :
         {Voxel{0, 0, 0}, Voxel{r - 1, r - 1, r - 1}, Voxel{rng() % r, rng() % r, rng() % r}}) {
      const Bvo bvo = BuildBvo(r, {v});
      ASSERT_EQ(bvo.node_count(), static_cast<uint64_t>(depth));
      ExpectRoundTrip(bvo);
    }
  }
}

TEST(CmBvoTest, FullCubesCostAlmostNothing) {
  for (uint32_t resolution : {2u, 16u, 32u}) {
    std::vector<Voxel> all;
    for (uint32_t x = 0; x < resolution; ++x) {
      for (uint32_t y = 0; y < resolution; ++y) {
        for (uint32_t z = 0; z < resolution; ++z) all.push_back({x, y, z});
      }
    }
    const Bvo bvo = BuildBvo(resolution, all);
    ExpectRoundTrip(bvo);
    // 4681 node bytes of 0xFF at R = 32: the models learn "all occupied" within a few hundred bits.
    EXPECT_LT(EncodeCmBvo(NodeBytesOf(bvo), bvo.depth()).size(), 4 + bvo.node_count() / 16 + 64);
  }
}

TEST(CmBvoTest, LinesAlongEachAxis) {
  const uint32_t r = 1024;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<Voxel> line;
    for (uint32_t i = 0; i < r; ++i) {
      uint32_t c[3] = {r / 3, 2 * r / 3 + 1, 17};
      c[axis] = i;
      line.push_back({c[0], c[1], c[2]});
    }
    ExpectRoundTrip(BuildBvo(r, line));
  }
}

TEST(CmBvoTest, EmptyOctreesAndDepthZero) {
  for (int depth : {0, 1, 7, 16}) {
    const std::vector<uint8_t> stream = EncodeCmBvo({}, depth);
    EXPECT_EQ(stream.size(), 4u);
    StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(stream, stream.size(), depth, 0);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_TRUE(decoded->empty());
  }
  EXPECT_EQ(DecodeCmBvo(std::vector<uint8_t>(3, 0), 4, 0, {}).status().code(), StatusCode::kTruncated);
  EXPECT_EQ(DecodeCmBvo(std::vector<uint8_t>(5, 0), 4, 0, {}).status().code(), StatusCode::kCorrupt);
  // A depth-0 octree has no node bytes.
  EXPECT_EQ(DecodeCmBvo(std::vector<uint8_t>(4, 0), 0, 1, {}).status().code(), StatusCode::kCorrupt);
}

// The same octree through every profile yields the same node bytes, and cm is the smallest on surfaces.
TEST(CmBvoTest, SmallerThanAfxOnSurfaces) {
  for (uint32_t resolution : {64u, 256u}) {
    const Bvo bvo = BuildBvo(resolution, IntegerSphereShellVoxels(resolution, resolution * 45 / 100));
    const size_t cm = EncodeCmBvo(NodeBytesOf(bvo), bvo.depth()).size();
    const size_t afx = EncodeAfxBvo(NodeBytesOf(bvo), bvo.depth()).size();
    std::printf("sphere shell R=%u: %llu voxels, afx %zu bytes, cm %zu bytes (%.3f)\n", resolution,
                static_cast<unsigned long long>(bvo.voxel_count()), afx, cm,
                static_cast<double>(cm) / static_cast<double>(afx));
    EXPECT_LT(cm * 10, afx * 7);
  }
}

// The golden stream: a sphere shell at R = 64, radius 28. Its bytes pin the whole model (every constant, hash
// and update rule): any change to them is a new profile. Regenerate only with a deliberate format change (a
// new file name for a new version) with OIC_REGENERATE_GOLDEN=1.
constexpr uint32_t kGoldenResolution = 64;
constexpr uint32_t kGoldenRadius = 28;
constexpr uint64_t kGoldenNodeHash = 0x4dd34f6074363451ull;  // FNV-1a 64 of the node bytes
constexpr uint64_t kGoldenNodeCount = 4185;

std::string GoldenPath() { return std::string(OIC_SOURCE_DIR) + "/bitstreams/golden/cm_bvo_v1_sphere.bin"; }

TEST(CmBvoTest, GoldenStream) {
  const Bvo bvo = BuildBvo(kGoldenResolution, IntegerSphereShellVoxels(kGoldenResolution, kGoldenRadius));
  const std::vector<uint8_t> nodes = NodeBytesOf(bvo);
  const std::vector<uint8_t> encoded = EncodeCmBvo(nodes, bvo.depth());
  const char* regenerate = std::getenv("OIC_REGENERATE_GOLDEN");
  if (regenerate != nullptr && std::string(regenerate) == "1") {
    std::ofstream out(GoldenPath(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(encoded.data()), static_cast<std::streamsize>(encoded.size()));
    ASSERT_TRUE(out.good()) << "cannot write " << GoldenPath();
    std::printf("wrote %s: %zu bytes; nodes %zu, FNV-1a 64 0x%016llx\n", GoldenPath().c_str(), encoded.size(),
                nodes.size(), static_cast<unsigned long long>(Fnv1a64(nodes)));
  }
  EXPECT_EQ(nodes.size(), kGoldenNodeCount);
  EXPECT_EQ(Fnv1a64(nodes), kGoldenNodeHash) << "the procedural definition changed";

  std::ifstream in(GoldenPath(), std::ios::binary);
  ASSERT_TRUE(in.good()) << "missing " << GoldenPath();
  const std::vector<uint8_t> golden((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(encoded, golden) << "the encoder no longer produces the committed cm v1 stream";

  StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(golden, golden.size(), bvo.depth(), kGoldenNodeCount);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(Fnv1a64(*decoded), kGoldenNodeHash);
  EXPECT_EQ(*decoded, nodes);
}

// Every proper prefix is truncated (the decoder reads in step with the encoder's writes, so it reaches the
// cut before it can finish); every extra byte is corrupt.
void ExpectTruncationSweep(const Bvo& bvo, size_t stride) {
  const std::vector<uint8_t> nodes = NodeBytesOf(bvo);
  const std::vector<uint8_t> stream = EncodeCmBvo(nodes, bvo.depth());
  for (size_t len = 0; len < stream.size(); len += (len + stride + 16 < stream.size()) ? stride : 1) {
    StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(stream, len, bvo.depth(), nodes.size());
    ASSERT_FALSE(decoded.ok()) << "prefix of " << len << " of " << stream.size() << " bytes decoded";
    EXPECT_EQ(decoded.status().code(), StatusCode::kTruncated) << len << ": " << decoded.status().ToString();
  }
  StatusOr<std::vector<uint8_t>> full = DecodeCopy(stream, stream.size(), bvo.depth(), nodes.size());
  ASSERT_TRUE(full.ok()) << full.status().ToString();
  EXPECT_EQ(*full, nodes);
  for (uint8_t extra : {uint8_t{0}, uint8_t{1}, uint8_t{0xFF}}) {
    std::vector<uint8_t> longer = stream;
    longer.push_back(extra);
    StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(longer, longer.size(), bvo.depth(), nodes.size());
    ASSERT_FALSE(decoded.ok());
    EXPECT_EQ(decoded.status().code(), StatusCode::kCorrupt) << decoded.status().ToString();
    EXPECT_NE(decoded.status().message().find("trailing"), std::string::npos) << decoded.status().message();
  }
}

TEST(CmBvoTest, TruncationSweep) {
  ExpectTruncationSweep(BuildBvo(32, IntegerSphereShellVoxels(32, 14)), 1);
  ExpectTruncationSweep(BuildBvo(2, {Voxel{1, 0, 1}}), 1);
  ExpectTruncationSweep(BuildBvo(100, RandomVoxels(100, 1000, 77)), 13);
  ExpectTruncationSweep(BuildBvo(64, IntegerSphereShellVoxels(64, 28)), 5);
}

TEST(CmBvoTest, CorruptStreamsFailOrDecodeToValidOctrees) {
  const Bvo bvo = BuildBvo(32, IntegerSphereShellVoxels(32, 14));
  const std::vector<uint8_t> nodes = NodeBytesOf(bvo);
  const std::vector<uint8_t> stream = EncodeCmBvo(nodes, bvo.depth());
  int failures = 0, decodes = 0;
  for (size_t pos = 0; pos < stream.size(); ++pos) {
    {
      std::vector<uint8_t> bad = stream;
      bad[pos] ^= static_cast<uint8_t>(pos % 3 == 0 ? 0x01 : (pos % 3 == 1 ? 0x80 : 0xFF));
      StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(bad, bad.size(), bvo.depth(), nodes.size());
      if (decoded.ok()) {
        ++decodes;
        EXPECT_TRUE(IsValidOctree(*decoded, bvo.depth(), nodes.size())) << "flip at " << pos;
      } else {
        ++failures;
      }
    }
  }
  EXPECT_GT(failures, 0);
  std::printf("flipped streams: %d rejected, %d decoded to a valid octree\n", failures, decodes);

  // Random garbage of every small size, with plausible node counts: no crash, and what decodes is valid.
  TestRng rng(12);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> garbage(rng() % 200);
    for (uint8_t& b : garbage) b = static_cast<uint8_t>(rng());
    const int depth = 1 + static_cast<int>(rng() % 10);
    const uint64_t count = rng() % 3000;
    StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(garbage, garbage.size(), depth, count);
    if (decoded.ok()) {
      EXPECT_TRUE(IsValidOctree(*decoded, depth, count));
    }
  }
}

TEST(CmBvoTest, WrongCountsOrDepthFail) {
  const Bvo bvo = BuildBvo(64, IntegerSphereShellVoxels(64, 28));
  const std::vector<uint8_t> nodes = NodeBytesOf(bvo);
  const std::vector<uint8_t> stream = EncodeCmBvo(nodes, bvo.depth());
  // One node short: the last level does not fit in what is left.
  const auto short_count = DecodeCopy(stream, stream.size(), bvo.depth(), nodes.size() - 1);
  EXPECT_EQ(short_count.status().code(), StatusCode::kCorrupt) << short_count.status().ToString();
  EXPECT_FALSE(DecodeCopy(stream, stream.size(), bvo.depth(), nodes.size() + 1).ok());
  EXPECT_FALSE(DecodeCopy(stream, stream.size(), bvo.depth() - 1, nodes.size()).ok());
  EXPECT_FALSE(DecodeCopy(stream, stream.size(), bvo.depth() + 1, nodes.size()).ok());
  EXPECT_EQ(DecodeCmBvo(stream, -1, nodes.size(), {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeCmBvo(stream, 17, nodes.size(), {}).status().code(), StatusCode::kInvalidArgument);
  // More nodes than a tree of the depth holds: corrupt before anything is decoded.
  EXPECT_EQ(DecodeCmBvo(stream, 2, 10, {}).status().code(), StatusCode::kCorrupt);

  // A level with more nodes than the declared voxels is corrupt at its boundary.
  const auto lying = DecodeCopy(stream, stream.size(), bvo.depth(), nodes.size(), {}, bvo.voxel_count() / 8);
  ASSERT_EQ(lying.status().code(), StatusCode::kCorrupt) << lying.status().ToString();
  EXPECT_NE(lying.status().message().find("voxels the stream declares"), std::string::npos)
      << lying.status().message();
}

TEST(CmBvoTest, NodeAndMemoryLimits) {
  const Bvo bvo = BuildBvo(64, IntegerSphereShellVoxels(64, 28));
  const std::vector<uint8_t> nodes = NodeBytesOf(bvo);
  const std::vector<uint8_t> stream = EncodeCmBvo(nodes, bvo.depth());
  DecodeLimits tight;
  tight.max_nodes = nodes.size() - 1;
  EXPECT_EQ(DecodeCmBvo(stream, bvo.depth(), nodes.size(), tight).status().code(),
            StatusCode::kLimitExceeded);
  tight.max_nodes = nodes.size();
  EXPECT_TRUE(DecodeCmBvo(stream, bvo.depth(), nodes.size(), tight).ok());
  // The model's tables do not fit in 64 KiB; with room for them, the neighbour tables of the widest level do
  // not fit in the 1000 bytes left.
  tight.max_memory_bytes = 64 << 10;
  const auto model = DecodeCmBvo(stream, bvo.depth(), nodes.size(), tight);
  EXPECT_EQ(model.status().code(), StatusCode::kLimitExceeded) << model.status().ToString();
  EXPECT_NE(model.status().message().find("the model's"), std::string::npos) << model.status().message();
  tight.max_memory_bytes = CmModelBytes(nodes.size()) + 1000;
  const auto scratch = DecodeCmBvo(stream, bvo.depth(), nodes.size(), tight);
  EXPECT_EQ(scratch.status().code(), StatusCode::kLimitExceeded) << scratch.status().ToString();
  EXPECT_NE(scratch.status().message().find("scratch memory"), std::string::npos)
      << scratch.status().message();
  // 2^16 and 2^18-slot tables of 4 bytes, 3680 mixer weights, 16384 x 33 APM knots.
  EXPECT_EQ(CmModelBytes(nodes.size()), 4 * ((2u << 16) + (7u << 18)) + 4 * 3680 + 2 * 33 * 16384);
}

// A binary coder can decode many bits from few bytes: a tiny stream declaring a huge octree stops at the end
// of its bytes, Truncated, without allocating for the declared count.
TEST(CmBvoTest, NodeBoundPerByteHoldsForTheMostCompressibleOctree) {
  // The full cube: every decision as sure as the model gets.
  std::vector<uint8_t> nodes;
  for (int level = 0; level < 7; ++level) nodes.insert(nodes.end(), size_t{1} << (3 * level), 0xFF);
  const std::vector<uint8_t> stream = EncodeCmBvo(nodes, 7);
  std::printf("full cube R=128: %zu nodes in %zu bytes (%.0f nodes/byte; bound %llu)\n", nodes.size(),
              stream.size(), static_cast<double>(nodes.size()) / static_cast<double>(stream.size()),
              static_cast<unsigned long long>(CmMaxNodesForStreamBytes(stream.size())));
  EXPECT_LE(nodes.size(), CmMaxNodesForStreamBytes(stream.size()));
  StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(stream, stream.size(), 7, nodes.size());
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(*decoded, nodes);
  // One node past the bound for a stream's size is truncated before anything is decoded.
  const std::vector<uint8_t> ten(10, 0x55);
  const auto past = DecodeCmBvo(ten, 16, CmMaxNodesForStreamBytes(10) + 1, {});
  EXPECT_EQ(past.status().code(), StatusCode::kTruncated);
  EXPECT_NE(past.status().message().find("33001 nodes cannot be coded in 10 bytes"), std::string::npos)
      << past.status().message();
}

TEST(CmBvoTest, HugeDeclaredCountsInTinyStreamsStopAtTheirEnd) {
  DecodeLimits unlimited;
  unlimited.max_nodes = UINT64_MAX;
  for (uint8_t fill : {uint8_t{0x00}, uint8_t{0x55}, uint8_t{0xFF}}) {
    const std::vector<uint8_t> tiny(10, fill);
    const auto decoded = DecodeCmBvo(tiny, 16, 40'000'000'000'000ull, unlimited);
    EXPECT_FALSE(decoded.ok());
    const StatusCode code = decoded.status().code();
    EXPECT_TRUE(code == StatusCode::kTruncated || code == StatusCode::kCorrupt ||
                code == StatusCode::kLimitExceeded)
        << decoded.status().ToString();
  }
}

// The implied bit: a node's last child is not coded when its first seven are empty, so no node byte is zero
// and a zero byte cannot be encoded faithfully.
TEST(CmBvoTest, TheLastChildOfAnOtherwiseEmptyNodeIsImplied) {
  // Voxel (1, 1, 1) at R = 2: the root byte is 0x80, the one case where bit 7 is implied.
  const Bvo corner = BuildBvo(2, {Voxel{1, 1, 1}});
  ASSERT_EQ(NodeBytesOf(corner), std::vector<uint8_t>{0x80});
  ExpectRoundTrip(corner);
  // Root 0x80 at R = 2 codes seven decisions; root 0x01 codes eight. Both fit in the 4 flushed bytes.
  EXPECT_EQ(EncodeCmBvo(NodeBytesOf(corner), 1).size(), 4u);
}

}  // namespace
}  // namespace oic
