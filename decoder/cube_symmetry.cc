#include "decoder/cube_symmetry.h"

namespace oic {
namespace {

constexpr std::array<std::array<uint8_t, 3>, 6> kAxisPermutations = {{
    {0, 1, 2},
    {0, 2, 1},
    {1, 0, 2},
    {1, 2, 0},
    {2, 0, 1},
    {2, 1, 0},
}};

uint8_t MapByte(const std::array<uint8_t, 8>& child, int b) {
  int out = 0;
  for (int i = 0; i < 8; ++i) {
    if (b & (1 << i)) out |= 1 << child[i];
  }
  return static_cast<uint8_t>(out);
}

CubeSymmetryTables BuildTables() {
  CubeSymmetryTables t{};
  for (int p = 0; p < 6; ++p) {
    const auto& a = kAxisPermutations[p];
    // Sign of the permutation: even for the identity and the two 3-cycles.
    const int perm_sign = (p == 0 || p == 3 || p == 4) ? 1 : -1;
    for (int f = 0; f < 8; ++f) {
      const int index = 8 * p + f;
      for (int v = 0; v < 8; ++v) {
        int w = 0;
        for (int k = 0; k < 3; ++k) w |= (((v >> a[k]) & 1) ^ ((f >> k) & 1)) << k;
        t.child[index][v] = static_cast<uint8_t>(w);
      }
      const int flips = (f & 1) + ((f >> 1) & 1) + ((f >> 2) & 1);
      t.determinant[index] = static_cast<int8_t>(flips % 2 == 0 ? perm_sign : -perm_sign);
      for (int b = 0; b < 256; ++b) t.byte[index][b] = MapByte(t.child[index], b);
    }
  }

  // Composition (a after b) and inverse, found by matching child permutations.
  for (int a = 0; a < kCubeTransformCount; ++a) {
    for (int b = 0; b < kCubeTransformCount; ++b) {
      std::array<uint8_t, 8> ab{};
      for (int v = 0; v < 8; ++v) ab[v] = t.child[a][t.child[b][v]];
      for (int c = 0; c < kCubeTransformCount; ++c) {
        if (t.child[c] == ab) {
          t.compose[a][b] = static_cast<uint8_t>(c);
          break;
        }
      }
      if (t.compose[a][b] == 0) t.inverse[a] = static_cast<uint8_t>(b);
    }
  }

  // Classes: representative = smallest byte of the orbit; classes in ascending order of representative.
  std::array<int, 256> rep_of{};
  for (int b = 0; b < 256; ++b) {
    int rep = 255;
    for (int x = 0; x < kCubeTransformCount; ++x) rep = t.byte[x][b] < rep ? t.byte[x][b] : rep;
    rep_of[b] = rep;
    for (int x = 0; x < kCubeTransformCount; ++x) {
      if (t.byte[x][b] == rep) {
        t.canonical_transform[b] = static_cast<uint8_t>(x);
        break;
      }
    }
  }
  std::array<int, 256> class_of_rep{};
  for (int b = 0; b < 256; ++b) {
    if (rep_of[b] == b) {
      t.representative[t.class_count] = static_cast<uint8_t>(b);
      class_of_rep[b] = t.class_count++;
    }
  }
  for (int b = 0; b < 256; ++b) {
    t.class_of[b] = static_cast<uint8_t>(class_of_rep[rep_of[b]]);
    ++t.class_size[t.class_of[b]];
  }

  // Classes under the rotations alone: count the bytes that are the smallest of their rotation orbit.
  for (int b = 0; b < 256; ++b) {
    bool smallest = true;
    for (int x = 0; x < kCubeTransformCount; ++x) {
      if (t.determinant[x] == 1 && t.byte[x][b] < b) smallest = false;
    }
    if (smallest) ++t.rotation_class_count;
  }

  // Child contexts: orbits of the occupied positions of each representative under its stabiliser.
  // stabiliser_move[c][j] = lowest-index stabiliser element taking j to the smallest position of its orbit.
  std::array<std::array<uint8_t, 8>, kNodeClassCount> stabiliser_move{};
  std::array<std::array<int, 8>, kNodeClassCount> context_of{};
  for (int c = 0; c < t.class_count; ++c) {
    const int rep = t.representative[c];
    for (int j = 0; j < 8; ++j) {
      int best = 8;
      for (int x = 0; x < kCubeTransformCount; ++x) {
        if (t.byte[x][rep] != rep) continue;
        if (t.child[x][j] < best) {
          best = t.child[x][j];
          stabiliser_move[c][j] = static_cast<uint8_t>(x);
        }
      }
    }
    for (int j = 0; j < 8; ++j) {
      context_of[c][j] = -1;
      const bool canonical = t.child[stabiliser_move[c][j]][j] == j;
      if (canonical && (rep & (1 << j))) {
        t.context_class[t.context_count] = static_cast<uint8_t>(c);
        t.context_position[t.context_count] = static_cast<uint8_t>(j);
        context_of[c][j] = t.context_count++;
      }
    }
  }
  for (int b = 0; b < 256; ++b) {
    const int c = t.class_of[b];
    const int x = t.canonical_transform[b];
    for (int i = 0; i < 8; ++i) {
      if (!(b & (1 << i))) continue;
      const int j = t.child[x][i];
      const int g = stabiliser_move[c][j];
      ChildFrame& frame = t.child_frame[b][i];
      frame.transform = t.compose[g][x];
      frame.inverse = t.inverse[frame.transform];
      frame.node_class = static_cast<uint8_t>(c);
      frame.position = t.child[g][j];
      frame.context = static_cast<uint8_t>(context_of[c][frame.position]);
    }
  }
  return t;
}

}  // namespace

const CubeSymmetryTables& CubeSymmetry() {
  // Built once, on first use (thread-safe static initialisation); about 10^6 simple steps.
  static const CubeSymmetryTables tables = BuildTables();
  return tables;
}

}  // namespace oic
