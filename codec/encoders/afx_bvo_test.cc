// Round trips, the golden stream and malformed-stream behaviour of the `afx` BVO pair
// (codec/encoders/afx_bvo_encoder.h, decoder/afx_bvo_decoder.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "codec/encoders/afx_bvo_encoder.h"
#include "decoder/afx_bvo_decoder.h"
#include "decoder/bvo.h"
#include "decoder/test_rng.h"
#include "testing/bvo_test_helpers.h"
#include "testing/test_shapes.h"

namespace oic {
namespace {

// Decodes the first `length` bytes from an allocation of exactly that size (ExactCopy).
StatusOr<std::vector<uint8_t>> DecodeCopy(const std::vector<uint8_t>& stream, size_t length, int depth,
                                          uint64_t node_count, const DecodeLimits& limits = {}) {
  const ExactCopy copy(stream, length);
  return DecodeAfxBvo(copy.span(), depth, node_count, limits);
}

void ExpectRoundTrip(const Bvo& bvo) {
  const std::vector<uint8_t> nodes(bvo.nodes().begin(), bvo.nodes().end());
  const std::vector<uint8_t> stream = EncodeAfxBvo(nodes, bvo.depth());
  StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(stream, stream.size(), bvo.depth(), nodes.size());
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString() << " (R " << bvo.resolution() << ", "
                            << nodes.size() << " nodes)";
  ASSERT_EQ(*decoded, nodes) << "R " << bvo.resolution();
  EXPECT_LE(nodes.size(), AfxMaxSymbolsForStreamBytes(stream.size()));
}

TEST(AfxBvoTest, RandomVoxelSets) {
  uint32_t seed = 1;
  for (uint32_t resolution : {2u, 3u, 5u, 8u, 17u, 64u, 100u, 256u, 1000u}) {
    for (size_t count : {size_t{1}, size_t{10}, size_t{1000}, size_t{20000}}) {
      ExpectRoundTrip(BuildBvo(resolution, RandomVoxels(resolution, count, seed++)));
    }
  }
}

TEST(AfxBvoTest, SphereShells) {
  for (uint32_t resolution : {4u, 16u, 32u, 64u, 128u, 256u}) {
    ExpectRoundTrip(BuildBvo(resolution, IntegerSphereShellVoxels(resolution, resolution * 45 / 100)));
  }
}

TEST(AfxBvoTest, SingleVoxelAtEveryDepth) {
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

TEST(AfxBvoTest, FullCubes) {
  for (uint32_t resolution : {2u, 16u, 32u}) {
    std::vector<Voxel> all;
    for (uint32_t x = 0; x < resolution; ++x) {
      for (uint32_t y = 0; y < resolution; ++y) {
        for (uint32_t z = 0; z < resolution; ++z) all.push_back({x, y, z});
      }
    }
    const Bvo bvo = BuildBvo(resolution, all);
    ExpectRoundTrip(bvo);
  }
}

TEST(AfxBvoTest, LinesAlongEachAxis) {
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

TEST(AfxBvoTest, EmptyOctrees) {
  for (int depth : {0, 1, 7, 16}) {
    const std::vector<uint8_t> stream = EncodeAfxBvo({}, depth);
    EXPECT_EQ(stream.size(), 4u);
    StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(stream, stream.size(), depth, 0);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_TRUE(decoded->empty());
  }
  // A depth-0 octree has no node bytes.
  EXPECT_FALSE(DecodeAfxBvo(std::vector<uint8_t>(4, 0), 0, 1, DecodeLimits{}).ok());
}

// The golden stream: a sphere shell at R = 32, radius 14. Regenerate (after a deliberate format change, with
// a new file name for a new version) with OIC_REGENERATE_GOLDEN=1.
constexpr uint32_t kGoldenResolution = 32;
constexpr uint32_t kGoldenRadius = 14;
constexpr uint64_t kGoldenNodeHash = 0xb7cae6502a34ccedull;  // FNV-1a 64 of the node bytes
constexpr uint64_t kGoldenNodeCount = 945;

std::string GoldenPath() { return std::string(OIC_SOURCE_DIR) + "/bitstreams/golden/afx_bvo_v1_sphere.bin"; }

TEST(AfxBvoTest, GoldenStream) {
  const Bvo bvo = BuildBvo(kGoldenResolution, IntegerSphereShellVoxels(kGoldenResolution, kGoldenRadius));
  const std::vector<uint8_t> nodes(bvo.nodes().begin(), bvo.nodes().end());
  const std::vector<uint8_t> encoded = EncodeAfxBvo(nodes, bvo.depth());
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
  EXPECT_EQ(encoded, golden) << "the encoder no longer produces the committed afx v1 stream";

  StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(golden, golden.size(), bvo.depth(), kGoldenNodeCount);
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(Fnv1a64(*decoded), kGoldenNodeHash);
  EXPECT_EQ(*decoded, nodes);
}

void ExpectTruncationSweep(const Bvo& bvo, size_t stride) {
  const std::vector<uint8_t> nodes(bvo.nodes().begin(), bvo.nodes().end());
  const std::vector<uint8_t> stream = EncodeAfxBvo(nodes, bvo.depth());
  for (size_t len = 0; len < stream.size(); len += (len + stride < stream.size() - 16) ? stride : 1) {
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
  }
}

TEST(AfxBvoTest, TruncationSweep) {
  ExpectTruncationSweep(BuildBvo(32, IntegerSphereShellVoxels(32, 14)), 1);
  ExpectTruncationSweep(BuildBvo(2, {Voxel{1, 0, 1}}), 1);
  ExpectTruncationSweep(BuildBvo(100, RandomVoxels(100, 3000, 77)), 1);
  ExpectTruncationSweep(BuildBvo(256, IntegerSphereShellVoxels(256, 115)), 31);
}

TEST(AfxBvoTest, CorruptStreamsFailOrDecodeToValidOctrees) {
  const Bvo bvo = BuildBvo(64, IntegerSphereShellVoxels(64, 28));
  const std::vector<uint8_t> nodes(bvo.nodes().begin(), bvo.nodes().end());
  const std::vector<uint8_t> stream = EncodeAfxBvo(nodes, bvo.depth());
  int failures = 0, decodes = 0;
  for (size_t pos = 0; pos < stream.size(); ++pos) {
    for (uint8_t mask : {uint8_t{0x01}, uint8_t{0x10}, uint8_t{0x80}, uint8_t{0xFF}}) {
      std::vector<uint8_t> bad = stream;
      bad[pos] ^= mask;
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

  // Random garbage of every small size, with plausible node counts.
  TestRng rng(12);
  for (int trial = 0; trial < 2000; ++trial) {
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

TEST(AfxBvoTest, WrongNodeCountOrDepthFails) {
  const Bvo bvo = BuildBvo(64, IntegerSphereShellVoxels(64, 28));
  const std::vector<uint8_t> nodes(bvo.nodes().begin(), bvo.nodes().end());
  const std::vector<uint8_t> stream = EncodeAfxBvo(nodes, bvo.depth());
  EXPECT_EQ(DecodeCopy(stream, stream.size(), bvo.depth(), nodes.size() - 1).status().code(),
            StatusCode::kCorrupt);
  EXPECT_FALSE(DecodeCopy(stream, stream.size(), bvo.depth(), nodes.size() + 1).ok());
  EXPECT_FALSE(DecodeCopy(stream, stream.size(), bvo.depth() - 1, nodes.size()).ok());
  EXPECT_FALSE(DecodeCopy(stream, stream.size(), bvo.depth() + 1, nodes.size()).ok());
  EXPECT_EQ(DecodeAfxBvo(stream, -1, nodes.size(), {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeAfxBvo(stream, 17, nodes.size(), {}).status().code(), StatusCode::kInvalidArgument);
}

TEST(AfxBvoTest, ZeroNodeBytesAreRejectedWithTheirIndex) {
  // The encoder codes what it is given; a zero byte must not decode.
  const std::vector<uint8_t> zero_child = {0x81, 0x04, 0x00};
  StatusOr<std::vector<uint8_t>> decoded = DecodeAfxBvo(EncodeAfxBvo(zero_child, 2), 2, 3, {});
  ASSERT_EQ(decoded.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(decoded.status().message().find("node byte 2"), std::string::npos) << decoded.status().message();
  const std::vector<uint8_t> zero_root = {0x00};
  decoded = DecodeAfxBvo(EncodeAfxBvo(zero_root, 1), 1, 1, {});
  ASSERT_EQ(decoded.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(decoded.status().message().find("root"), std::string::npos) << decoded.status().message();
}

TEST(AfxBvoTest, NodeCountLimits) {
  const Bvo bvo = BuildBvo(64, IntegerSphereShellVoxels(64, 28));
  const std::vector<uint8_t> nodes(bvo.nodes().begin(), bvo.nodes().end());
  const std::vector<uint8_t> stream = EncodeAfxBvo(nodes, bvo.depth());
  DecodeLimits tight;
  tight.max_nodes = nodes.size() - 1;
  EXPECT_EQ(DecodeAfxBvo(stream, bvo.depth(), nodes.size(), tight).status().code(),
            StatusCode::kLimitExceeded);
  tight.max_nodes = nodes.size();
  EXPECT_TRUE(DecodeAfxBvo(stream, bvo.depth(), nodes.size(), tight).ok());
  // More nodes than an octree of the depth can hold.
  EXPECT_EQ(DecodeAfxBvo(stream, 2, 10, {}).status().code(), StatusCode::kCorrupt);
}

TEST(AfxBvoTest, AbsurdNodeCountForStreamSizeFailsWithoutAllocating) {
  DecodeLimits unlimited;
  unlimited.max_nodes = UINT64_MAX;
  // ~4 * 10^13 nodes would be ~40 TB: allocating it would abort the test.
  const uint64_t huge = 40'000'000'000'000ull;
  const std::vector<uint8_t> tiny(10, 0x55);
  StatusOr<std::vector<uint8_t>> decoded = DecodeAfxBvo(tiny, 16, huge, unlimited);
  EXPECT_EQ(decoded.status().code(), StatusCode::kTruncated) << decoded.status().ToString();
  // Just above the bound for this size, and at the bound (which then fails on the content instead).
  const uint64_t bound = AfxMaxSymbolsForStreamBytes(tiny.size());
  EXPECT_EQ(bound, 8 * 7 * uint64_t{kAfxRescaleLimit} / 255);
  EXPECT_EQ(DecodeAfxBvo(tiny, 16, bound + 1, unlimited).status().code(), StatusCode::kTruncated);
  EXPECT_FALSE(DecodeAfxBvo(tiny, 16, bound, unlimited).ok());
  EXPECT_EQ(AfxMaxSymbolsForStreamBytes(3), 0u);
  EXPECT_EQ(DecodeAfxBvo(std::vector<uint8_t>(3, 0), 4, 1, {}).status().code(), StatusCode::kTruncated);
}

TEST(AfxBvoTest, SymbolBoundHoldsForTheMostCompressibleOctree) {
  // The full cube: every node byte 0xFF, the cheapest symbols the model can code.
  std::vector<uint8_t> nodes;
  for (int level = 0; level < 7; ++level) nodes.insert(nodes.end(), size_t{1} << (3 * level), 0xFF);
  const std::vector<uint8_t> stream = EncodeAfxBvo(nodes, 7);
  EXPECT_LE(nodes.size(), AfxMaxSymbolsForStreamBytes(stream.size()));
  std::printf("full cube R=128: %zu nodes in %zu bytes (%.0f nodes/byte; bound %llu)\n", nodes.size(),
              stream.size(), static_cast<double>(nodes.size()) / static_cast<double>(stream.size()),
              static_cast<unsigned long long>(AfxMaxSymbolsForStreamBytes(stream.size())));
  StatusOr<std::vector<uint8_t>> decoded = DecodeCopy(stream, stream.size(), 7, nodes.size());
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  EXPECT_EQ(*decoded, nodes);
}

TEST(AfxBvoTest, IdealCodeLengths) {
  // One root symbol in a fresh KT context over 256 symbols costs exactly 8 bits.
  const std::vector<uint8_t> root = {0x5A};
  EXPECT_NEAR(AfxIdealCodeLengthBits(root, 1), 8.0, 1e-9);
  // The same root symbol twice in one context: 8 + log2((128 + 1) / 1.5) bits. Two depth-2 children of 0x03
  // share a context (positions 0 and 1 are equivalent under 0x03's stabiliser) and, for the symmetric child
  // pair 0x01 / 0x02 (each the other's mirror image), the same canonical symbol.
  const std::vector<uint8_t> pair = {0x03, 0x01, 0x02};
  EXPECT_NEAR(AfxIdealCodeLengthBits(pair, 2), 8.0 + 8.0 + std::log2(129.0 / 1.5), 1e-9);

  const Bvo bvo = BuildBvo(128, IntegerSphereShellVoxels(128, 57));
  const std::vector<uint8_t> stream = EncodeAfxBvo(bvo.nodes(), bvo.depth());
  const double coded_bits = 8.0 * static_cast<double>(stream.size());
  const double model_bits = AfxModelCodeLengthBits(bvo.nodes(), bvo.depth());
  const double kt_bits = AfxIdealCodeLengthBits(bvo.nodes(), bvo.depth());
  // The range coder adds the 4 flush bytes and well under 0.1 %.
  EXPECT_LT(coded_bits, model_bits * 1.001 + 40);
  EXPECT_GT(coded_bits, model_bits);
  EXPECT_LT(coded_bits, kt_bits * 1.10);
  const double voxels = static_cast<double>(bvo.voxel_count());
  std::printf("shell R=128: %.4f bpov coded, %.4f model, %.4f KT\n", coded_bits / voxels, model_bits / voxels,
              kt_bits / voxels);
}

}  // namespace
}  // namespace oic
