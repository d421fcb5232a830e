#include "decoder/bvo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <random>
#include <set>

#include "decoder/morton.h"
#include "testing/test_shapes.h"

namespace oic {
namespace {

std::vector<Voxel> RandomVoxels(uint32_t resolution, size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> coord(0, resolution - 1);
  std::vector<Voxel> voxels(count);
  for (Voxel& v : voxels) v = {coord(rng), coord(rng), coord(rng)};
  return voxels;
}

// The voxel set as a sorted, duplicate-free list of Morton codes: the reference the octree must reproduce.
std::vector<uint64_t> ReferenceCodes(const std::vector<Voxel>& voxels) {
  std::set<uint64_t> codes;
  for (const Voxel& v : voxels) codes.insert(MortonEncode(v.x, v.y, v.z));
  return {codes.begin(), codes.end()};
}

void ExpectRoundTrip(uint32_t resolution, const std::vector<Voxel>& voxels) {
  SCOPED_TRACE(testing::Message() << "R=" << resolution << " voxels=" << voxels.size());
  auto bvo = Bvo::FromVoxels(resolution, voxels);
  ASSERT_TRUE(bvo.ok()) << bvo.status().ToString();
  const std::vector<uint64_t> expected = ReferenceCodes(voxels);
  EXPECT_EQ(bvo->voxel_count(), expected.size());
  EXPECT_EQ(bvo->ToMortonCodes(), expected);
  EXPECT_EQ(bvo->depth(), DepthForResolution(resolution));
  // The node bytes alone rebuild the same octree.
  std::vector<uint8_t> nodes(bvo->nodes().begin(), bvo->nodes().end());
  auto again = Bvo::FromNodeBytes(resolution, nodes, bvo->voxel_count());
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ(*again, *bvo);
  const std::vector<Voxel> decoded = bvo->ToVoxels();
  ASSERT_EQ(decoded.size(), expected.size());
  for (size_t i = 0; i < decoded.size(); ++i) {
    EXPECT_EQ(MortonEncode(decoded[i].x, decoded[i].y, decoded[i].z), expected[i]);
  }
  // In chunks: the same voxels in the same order, no chunk over its bound (at least 8).
  for (size_t chunk : {size_t{1}, size_t{8}, size_t{13}, size_t{1000}}) {
    std::vector<Voxel> chunked;
    bvo->ForEachVoxelChunk(chunk, [&](std::span<const Voxel> part) {
      EXPECT_FALSE(part.empty());
      EXPECT_LE(part.size(), std::max<size_t>(chunk, 8));
      chunked.insert(chunked.end(), part.begin(), part.end());
    });
    EXPECT_EQ(chunked, decoded) << "chunk " << chunk;
  }
}

TEST(BvoDepth, CeilLog2OfResolution) {
  EXPECT_EQ(DepthForResolution(1), 0);
  EXPECT_EQ(DepthForResolution(2), 1);
  EXPECT_EQ(DepthForResolution(3), 2);
  EXPECT_EQ(DepthForResolution(4), 2);
  EXPECT_EQ(DepthForResolution(5), 3);
  EXPECT_EQ(DepthForResolution(1000), 10);
  EXPECT_EQ(DepthForResolution(1024), 10);
  EXPECT_EQ(DepthForResolution(1025), 11);
  EXPECT_EQ(DepthForResolution(65536), 16);
  EXPECT_FALSE(CheckResolution(0).ok());
  EXPECT_FALSE(CheckResolution(65537).ok());
  EXPECT_TRUE(CheckResolution(65536).ok());
}

TEST(Morton, RoundTripAndChildIndex) {
  std::mt19937 rng(7);
  for (int i = 0; i < 10000; ++i) {
    const uint32_t x = rng() & 0xFFFF, y = rng() & 0xFFFF, z = rng() & 0xFFFF;
    uint32_t a, b, c;
    MortonDecode(MortonEncode(x, y, z), a, b, c);
    EXPECT_EQ(a, x);
    EXPECT_EQ(b, y);
    EXPECT_EQ(c, z);
  }
  // The low three bits of a code are the child index of the voxel in its parent.
  EXPECT_EQ(MortonEncode(1, 0, 0), uint64_t(ChildIndex(1, 0, 0)));
  EXPECT_EQ(MortonEncode(0, 1, 0), uint64_t(ChildIndex(0, 1, 0)));
  EXPECT_EQ(MortonEncode(0, 0, 1), uint64_t(ChildIndex(0, 0, 1)));
  EXPECT_EQ(MortonEncode(65535, 65535, 65535), (uint64_t{1} << 48) - 1);
}

TEST(RadixSort, MatchesStdSort) {
  std::mt19937_64 rng(3);
  for (int bits : {3, 12, 30, 48}) {
    std::vector<uint64_t> keys(5000);
    for (auto& k : keys) k = rng() & ((uint64_t{1} << bits) - 1);
    std::vector<uint64_t> expected = keys;
    std::sort(expected.begin(), expected.end());
    RadixSortKeys(keys, bits);
    EXPECT_EQ(keys, expected) << bits;
  }
}

// Worked by hand. R = 4, L = 2; voxels (0,0,0), (1,0,0), (0,2,0), (3,3,3).
// Root: (0,0,0) and (1,0,0) lie in octant (0,0,0) = child 0; (0,2,0) in octant (0,1,0) = child 2;
// (3,3,3) in octant (1,1,1) = child 7. Root byte = bits 0, 2, 7 = 0x85.
// Level 1, in child order: node 0 holds local (0,0,0) -> child 0 and (1,0,0) -> child 1: 0x03;
// node 2 holds local (0,0,0): 0x01; node 7 holds local (1,1,1) -> child 7: 0x80.
TEST(Bvo, NodeBytesOfAHandWorkedExample) {
  const std::vector<Voxel> voxels = {{3, 3, 3}, {0, 2, 0}, {1, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  auto bvo = Bvo::FromVoxels(4, voxels);
  ASSERT_TRUE(bvo.ok());
  const std::vector<uint8_t> expected = {0x85, 0x03, 0x01, 0x80};
  EXPECT_EQ(std::vector<uint8_t>(bvo->nodes().begin(), bvo->nodes().end()), expected);
  EXPECT_EQ(bvo->voxel_count(), 4u);
  EXPECT_EQ(bvo->LevelNodeCount(0), 1u);
  EXPECT_EQ(bvo->LevelNodeCount(1), 3u);
  EXPECT_EQ(bvo->LevelNodeCount(2), 4u);
  const std::vector<uint8_t> level1 = {0x03, 0x01, 0x80};
  EXPECT_EQ(std::vector<uint8_t>(bvo->LevelBytes(1).begin(), bvo->LevelBytes(1).end()), level1);
  const std::vector<Voxel> in_order = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {3, 3, 3}};
  EXPECT_EQ(bvo->ToVoxels(), in_order);
}

TEST(Bvo, EmptyOctree) {
  for (uint32_t r : {1u, 2u, 7u, 1024u}) {
    auto bvo = Bvo::FromVoxels(r, {});
    ASSERT_TRUE(bvo.ok());
    EXPECT_TRUE(bvo->empty());
    EXPECT_EQ(bvo->node_count(), 0u);
    EXPECT_TRUE(bvo->ToVoxels().empty());
    auto again = Bvo::FromNodeBytes(r, {}, 0);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(*again, *bvo);
  }
}

TEST(Bvo, ResolutionOneHoldsOneVoxel) {
  auto bvo = Bvo::FromVoxels(1, std::vector<Voxel>{{0, 0, 0}});
  ASSERT_TRUE(bvo.ok());
  EXPECT_EQ(bvo->depth(), 0);
  EXPECT_EQ(bvo->node_count(), 0u);
  EXPECT_EQ(bvo->voxel_count(), 1u);
  EXPECT_EQ(bvo->ToVoxels(), (std::vector<Voxel>{{0, 0, 0}}));
  auto again = Bvo::FromNodeBytes(1, {}, 1);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, *bvo);
  EXPECT_FALSE(Bvo::FromNodeBytes(1, {}, 2).ok());
  EXPECT_FALSE(Bvo::FromVoxels(1, std::vector<Voxel>{{1, 0, 0}}).ok());
}

TEST(Bvo, OneVoxelAtEveryDepth) {
  for (int depth = 1; depth <= kMaxDepth; ++depth) {
    const uint32_t r = 1u << depth;
    const Voxel v{r - 1, r / 3, 1};
    auto bvo = Bvo::FromVoxels(r, std::vector<Voxel>{v});
    ASSERT_TRUE(bvo.ok());
    EXPECT_EQ(bvo->node_count(), static_cast<uint64_t>(depth));  // one node per level
    for (uint8_t b : bvo->nodes()) EXPECT_EQ(std::popcount(b), 1);
    ExpectRoundTrip(r, {v});
  }
}

TEST(Bvo, FullCube) {
  const std::vector<Voxel> all = SolidCubeVoxels(8);
  auto bvo = Bvo::FromVoxels(8, all);
  ASSERT_TRUE(bvo.ok());
  EXPECT_EQ(bvo->node_count(), 1u + 8u + 64u);
  for (uint8_t b : bvo->nodes()) EXPECT_EQ(b, 0xFF);
  ExpectRoundTrip(8, all);
}

TEST(Bvo, SphereShellsAndRandomSets) {
  ExpectRoundTrip(64, SphereShellVoxels(64, 31, 0.87));
  ExpectRoundTrip(50, SphereShellVoxels(50, 24, 0.87));  // R not a power of two
  for (uint32_t r : {2u, 3u, 5u, 100u, 1000u, 1024u, 4097u}) ExpectRoundTrip(r, RandomVoxels(r, 3000, r));
  ExpectRoundTrip(65536, RandomVoxels(65536, 2000, 11));  // sparse at the maximum depth
  // Corners of a clipped cube are kept; the cube's far corner at R = 65536.
  ExpectRoundTrip(65536, {{0, 0, 0}, {65535, 65535, 65535}, {65535, 0, 32768}});
}

TEST(Bvo, RejectsVoxelsOutsideTheCube) {
  auto bvo = Bvo::FromVoxels(100, std::vector<Voxel>{{0, 0, 0}, {99, 100, 5}});
  ASSERT_FALSE(bvo.ok());
  EXPECT_EQ(bvo.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bvo.status().message().find("voxel 1 (99, 100, 5)"), std::string::npos) << bvo.status().message();
  EXPECT_FALSE(Bvo::FromVoxels(0, {}).ok());
  EXPECT_FALSE(Bvo::FromVoxels(65537, {}).ok());
}

TEST(ValidateNodeBytes, ReportsEachInconsistency) {
  auto expect_corrupt = [](uint32_t r, std::vector<uint8_t> nodes, const std::string& fragment) {
    auto counts = ValidateNodeBytes(r, nodes);
    ASSERT_FALSE(counts.ok()) << fragment;
    EXPECT_EQ(counts.status().code(), StatusCode::kCorrupt);
    EXPECT_NE(counts.status().message().find(fragment), std::string::npos) << counts.status().message();
  };
  expect_corrupt(4, {0x85, 0x03, 0x00, 0x80}, "node byte 2 (level 1) is zero");
  expect_corrupt(4, {0x85, 0x03, 0x01}, "node bytes end inside level 1");
  expect_corrupt(4, {0x85, 0x03, 0x01, 0x80, 0x01}, "1 node bytes follow the last level");
  expect_corrupt(1, {0x01}, "depth-0 octree");
  // R = 3: the root's +x octant covers x in [2, 4); its +x child is x = 3, outside [0, 3).
  expect_corrupt(3, {0x02, 0x02}, "outside the cube of side 3");
  auto ok = ValidateNodeBytes(3, std::vector<uint8_t>{0x02, 0x01});
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(*ok, (std::vector<uint64_t>{1, 1, 1}));
  auto mismatch = Bvo::FromNodeBytes(4, {0x85, 0x03, 0x01, 0x80}, 5);
  ASSERT_FALSE(mismatch.ok());
  EXPECT_NE(mismatch.status().message().find("mark 4 voxels"), std::string::npos);
}

TEST(Bvo, LevelOfDetailCut) {
  const uint32_t r = 200;  // L = 8
  const std::vector<Voxel> voxels = RandomVoxels(r, 4000, 5);
  auto bvo = Bvo::FromVoxels(r, voxels);
  ASSERT_TRUE(bvo.ok());
  bvo->set_mapping(CubeMapping{{1.0, 2.0, 3.0}, 0.25});
  EXPECT_EQ(bvo->CutToLevel(8), *bvo);
  for (int level = 0; level < 8; ++level) {
    const int shift = 8 - level;
    const Bvo cut = bvo->CutToLevel(level);
    EXPECT_EQ(cut.depth(), level);
    EXPECT_EQ(cut.resolution(), (r + (1u << shift) - 1) >> shift);
    EXPECT_DOUBLE_EQ(cut.mapping().scale, 0.25 * (1 << shift));
    EXPECT_EQ(cut.mapping().origin, bvo->mapping().origin);  // the cut covers the same space
    std::vector<Voxel> coarse;
    for (const Voxel& v : voxels) coarse.push_back({v.x >> shift, v.y >> shift, v.z >> shift});
    EXPECT_EQ(cut.ToMortonCodes(), ReferenceCodes(coarse)) << level;
    EXPECT_EQ(cut.voxel_count(), bvo->LevelNodeCount(level));
  }
}

TEST(CubeMapping, VoxelCentres) {
  const CubeMapping m{{10.0, -2.0, 0.0}, 0.5};
  const auto c = m.VoxelCentre({0, 3, 7});
  EXPECT_DOUBLE_EQ(c[0], 10.25);
  EXPECT_DOUBLE_EQ(c[1], -0.25);
  EXPECT_DOUBLE_EQ(c[2], 3.75);
  const auto i = CubeMapping::IntegerGrid().VoxelCentre({5, 0, 65535});
  EXPECT_DOUBLE_EQ(i[0], 5.0);
  EXPECT_DOUBLE_EQ(i[2], 65535.0);
}

TEST(ChildOrder, EightBackToFrontOrders) {
  std::set<std::array<uint8_t, 8>> distinct;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double d[3] = {u(rng), u(rng), u(rng)};
    const int mask = FarChildMask(d[0], d[1], d[2]);
    const auto order = BackToFrontChildOrder(mask);
    distinct.insert(order);
    // A permutation of 0..7 whose first child is the farthest along d and last the nearest.
    std::array<uint8_t, 8> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < 8; ++i) ASSERT_EQ(sorted[i], i);
    auto depth_of = [&](int c) { return (c & 1) * d[0] + ((c >> 1) & 1) * d[1] + ((c >> 2) & 1) * d[2]; };
    for (int i = 0; i < 8; ++i) {
      for (int j = i + 1; j < 8; ++j) {
        // A child drawn later must never be farther on every axis where the two differ.
        const int a = order[i], b = order[j], diff = a ^ b;
        bool b_farther_everywhere = true;
        for (int axis = 0; axis < 3; ++axis) {
          if (!(diff & (1 << axis))) continue;
          const bool b_far = ((b >> axis) & 1) == ((mask >> axis) & 1);
          b_farther_everywhere = b_farther_everywhere && b_far;
        }
        EXPECT_FALSE(b_farther_everywhere) << "mask " << mask << ": " << a << " before " << b;
      }
    }
    EXPECT_GE(depth_of(order[0]), depth_of(order[7]));
    const auto front = FrontToBackChildOrder(mask);
    EXPECT_TRUE(std::equal(front.begin(), front.end(), order.rbegin()));
  }
  EXPECT_EQ(distinct.size(), 8u);
}

}  // namespace
}  // namespace oic
