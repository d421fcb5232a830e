#include "decoder/cube_symmetry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <set>
#include <utility>

namespace oic {
namespace {

const CubeSymmetryTables& T() { return CubeSymmetry(); }

TEST(CubeSymmetryTest, FortyEightDistinctPermutations) {
  std::set<std::array<uint8_t, 8>> seen;
  for (int t = 0; t < kCubeTransformCount; ++t) {
    std::array<uint8_t, 8> sorted = T().child[t];
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < 8; ++i) EXPECT_EQ(sorted[i], i) << "transform " << t << " is not a permutation";
    seen.insert(T().child[t]);
  }
  EXPECT_EQ(seen.size(), 48u);
}

TEST(CubeSymmetryTest, IdentityIsTransformZero) {
  for (int i = 0; i < 8; ++i) EXPECT_EQ(T().child[0][i], i);
  for (int b = 0; b < 256; ++b) EXPECT_EQ(T().byte[0][b], b);
  EXPECT_EQ(T().determinant[0], 1);
}

TEST(CubeSymmetryTest, TransformsAreCubeIsometries) {
  // Each permutation keeps face adjacency: children differing in one axis still differ in one axis.
  for (int t = 0; t < kCubeTransformCount; ++t) {
    for (int a = 0; a < 8; ++a) {
      for (int b = 0; b < 8; ++b) {
        EXPECT_EQ(std::popcount(static_cast<unsigned>(a ^ b)),
                  std::popcount(static_cast<unsigned>(T().child[t][a] ^ T().child[t][b])));
      }
    }
  }
}

TEST(CubeSymmetryTest, GroupClosesUnderCompositionAndInverse) {
  for (int a = 0; a < kCubeTransformCount; ++a) {
    const int inv = T().inverse[a];
    EXPECT_EQ(T().compose[a][inv], 0);
    EXPECT_EQ(T().compose[inv][a], 0);
    for (int b = 0; b < kCubeTransformCount; ++b) {
      const int ab = T().compose[a][b];
      ASSERT_LT(ab, kCubeTransformCount);
      for (int v = 0; v < 8; ++v) EXPECT_EQ(T().child[ab][v], T().child[a][T().child[b][v]]);
      EXPECT_EQ(T().determinant[ab], T().determinant[a] * T().determinant[b]);
    }
  }
}

TEST(CubeSymmetryTest, ByteMapFollowsChildMap) {
  for (int t = 0; t < kCubeTransformCount; ++t) {
    for (int i = 0; i < 8; ++i) EXPECT_EQ(T().byte[t][1 << i], 1 << T().child[t][i]);
    for (int b = 0; b < 256; ++b) EXPECT_EQ(T().byte[T().inverse[t]][T().byte[t][b]], b);
  }
}

TEST(CubeSymmetryTest, TwentyFourRotations) {
  int rotations = 0;
  for (int t = 0; t < kCubeTransformCount; ++t) rotations += T().determinant[t] == 1;
  EXPECT_EQ(rotations, 24);
  // The point reflection (all three flips) is not a rotation.
  EXPECT_EQ(T().determinant[7], -1);
}

TEST(CubeSymmetryTest, TwentyTwoClasses) {
  EXPECT_EQ(T().class_count, kNodeClassCount);
  std::set<std::set<int>> orbits;
  for (int b = 0; b < 256; ++b) {
    std::set<int> orbit;
    for (int t = 0; t < kCubeTransformCount; ++t) orbit.insert(T().byte[t][b]);
    orbits.insert(orbit);
  }
  EXPECT_EQ(orbits.size(), 22u);
  int total = 0;
  for (int c = 0; c < kNodeClassCount; ++c) total += T().class_size[c];
  EXPECT_EQ(total, 256);
}

TEST(CubeSymmetryTest, TwentyThreeClassesUnderRotations) {
  EXPECT_EQ(T().rotation_class_count, kRotationClassCount);
  std::set<std::set<int>> orbits;
  for (int b = 0; b < 256; ++b) {
    std::set<int> orbit;
    for (int t = 0; t < kCubeTransformCount; ++t) {
      if (T().determinant[t] == 1) orbit.insert(T().byte[t][b]);
    }
    orbits.insert(orbit);
  }
  EXPECT_EQ(orbits.size(), 23u);
}

TEST(CubeSymmetryTest, RepresentativeIsSmallestAndUnique) {
  std::set<int> reps;
  for (int c = 0; c < kNodeClassCount; ++c) {
    reps.insert(T().representative[c]);
    EXPECT_EQ(T().class_of[T().representative[c]], c);
    if (c > 0) {
      EXPECT_LT(T().representative[c - 1], T().representative[c]);
    }
  }
  EXPECT_EQ(reps.size(), 22u);
  EXPECT_EQ(T().representative[0], 0);
  EXPECT_EQ(T().representative[21], 255);
  for (int b = 0; b < 256; ++b) {
    const int rep = T().representative[T().class_of[b]];
    for (int t = 0; t < kCubeTransformCount; ++t) {
      EXPECT_GE(T().byte[t][b], rep);
      EXPECT_EQ(T().class_of[T().byte[t][b]], T().class_of[b]);
    }
  }
}

TEST(CubeSymmetryTest, CanonicalTransformIsLowestThatReachesRepresentative) {
  for (int b = 0; b < 256; ++b) {
    const int t = T().canonical_transform[b];
    EXPECT_EQ(T().byte[t][b], T().representative[T().class_of[b]]);
    for (int x = 0; x < t; ++x) EXPECT_NE(T().byte[x][b], T().representative[T().class_of[b]]);
  }
}

TEST(CubeSymmetryTest, FortyChildContexts) {
  EXPECT_EQ(T().context_count, kChildContextCount);
  // Independently: orbits of (byte, occupied position) pairs under the group.
  std::set<std::pair<int, int>> canonical_pairs;
  for (int b = 1; b < 256; ++b) {
    for (int i = 0; i < 8; ++i) {
      if (!(b & (1 << i))) continue;
      std::pair<int, int> best{256, 8};
      for (int t = 0; t < kCubeTransformCount; ++t) best = std::min(best, {T().byte[t][b], T().child[t][i]});
      canonical_pairs.insert(best);
    }
  }
  EXPECT_EQ(canonical_pairs.size(), 40u);

  std::set<int> reached;
  for (int b = 1; b < 256; ++b) {
    for (int i = 0; i < 8; ++i) {
      if (!(b & (1 << i))) continue;
      const ChildFrame& f = T().child_frame[b][i];
      ASSERT_LT(f.context, kChildContextCount);
      reached.insert(f.context);
      EXPECT_EQ(f.node_class, T().class_of[b]);
      EXPECT_EQ(T().context_class[f.context], f.node_class);
      EXPECT_EQ(T().context_position[f.context], f.position);
      // The frame transform carries the parent to its representative and the child to the canonical position.
      EXPECT_EQ(T().byte[f.transform][b], T().representative[f.node_class]);
      EXPECT_EQ(T().child[f.transform][i], f.position);
      EXPECT_EQ(T().inverse[f.transform], f.inverse);
      EXPECT_TRUE(T().representative[f.node_class] & (1 << f.position));
    }
  }
  EXPECT_EQ(reached.size(), 40u);
}

TEST(CubeSymmetryTest, EquivalentChildrenShareTheirContext) {
  // (g b, g i) is coded in the same context as (b, i), and the child's symbol only differs by an element of
  // the joint stabiliser of the representative and the canonical position (the frame must stay invertible).
  for (int b = 1; b < 256; ++b) {
    for (int i = 0; i < 8; ++i) {
      if (!(b & (1 << i))) continue;
      const ChildFrame& f = T().child_frame[b][i];
      const int rep = T().representative[f.node_class];
      for (int g = 0; g < kCubeTransformCount; ++g) {
        const ChildFrame& h = T().child_frame[T().byte[g][b]][T().child[g][i]];
        ASSERT_EQ(h.context, f.context);
        const int k = T().compose[h.transform][T().compose[g][f.inverse]];  // h g f^-1
        EXPECT_EQ(T().byte[k][rep], rep);
        EXPECT_EQ(T().child[k][f.position], f.position);
      }
    }
  }
}

}  // namespace
}  // namespace oic
