// The 48 orthogonal transforms of the cube (6 axis permutations x 8 axis flips) acting on the 8 children of
// an octree node and on node bytes, and the 22 classes of node bytes they induce. The `afx` context model
// (decoder/afx_context_model.h) codes every node in the frame of its parent's class representative.
//
// Transform t = 8 * p + f, p in [0, 6) the axis permutation in lexicographic order of (a0, a1, a2)
// ((0,1,2), (0,2,1), (1,0,2), (1,2,0), (2,0,1), (2,1,0)), f in [0, 8) the flip mask. It maps the octant
// with halves v = (v0, v1, v2) (child index v0 | v1 << 1 | v2 << 2, decoder/bvo.h) to the octant with halves
// w_k = v_{a_k} ^ ((f >> k) & 1). Transform 0 is the identity. A byte maps bit by bit: bit i of b goes to
// bit Child(t, i) of Byte(t, b). The same map applies at every scale, so a node and all its descendants
// transform with the same t.
//
// Classes: the orbit of a byte under the 48 transforms. Its representative is the smallest byte value in the
// orbit; classes are numbered 0..21 in ascending order of their representative (class 0 = byte 0, class 21 =
// byte 255). CanonicalTransform(b) is the lowest-index t with Byte(t, b) == Representative(ClassOf(b)).
//
// Child contexts: for the child at position i of a node with byte b, let t = CanonicalTransform(b),
// r = the representative and j = Child(t, i) the position in r's frame. Positions that the stabiliser of r
// (the transforms that fix r) maps onto each other are equivalent: the canonical position is the smallest in
// j's orbit under the stabiliser, reached by the lowest-index stabiliser element g that achieves it. The
// child frame is then Compose(g, t): class, canonical position and the transform that carries the child's
// byte into that frame. Over occupied positions there are exactly 40 (class, canonical position) pairs,
// numbered in ascending (class, position) order.
#pragma once

#include <array>
#include <cstdint>

namespace oic {

inline constexpr int kCubeTransformCount = 48;
inline constexpr int kNodeClassCount = 22;
inline constexpr int kRotationClassCount = 23;  // classes under the 24 rotations (det +1) alone
inline constexpr int kChildContextCount = 40;   // (class, canonical occupied position) pairs

// Where the child at `position` of a node with a given byte is coded: see the header comment.
struct ChildFrame {
  uint8_t transform = 0;   // carries the child's byte into the frame: symbol = Byte(transform, child byte)
  uint8_t inverse = 0;     // Inverse(transform): child byte = Byte(inverse, symbol)
  uint8_t node_class = 0;  // class of the parent byte, in [0, 22)
  uint8_t position = 0;    // canonical position of the child in the representative's frame
  uint8_t context = 0;     // index of (node_class, position) in [0, 40)
};

struct CubeSymmetryTables {
  std::array<std::array<uint8_t, 8>, kCubeTransformCount> child{};   // [t][i] = image of child i
  std::array<std::array<uint8_t, 256>, kCubeTransformCount> byte{};  // [t][b] = image of byte b
  std::array<std::array<uint8_t, kCubeTransformCount>, kCubeTransformCount> compose{};  // [a][b] = a after b
  std::array<uint8_t, kCubeTransformCount> inverse{};
  std::array<int8_t, kCubeTransformCount> determinant{};  // +1 rotation, -1 reflection
  std::array<uint8_t, 256> class_of{};                    // [b] = class of byte b
  std::array<uint8_t, 256> canonical_transform{};         // [b] = lowest t with byte[t][b] = representative
  std::array<uint8_t, kNodeClassCount> representative{};  // [c] = smallest byte of class c
  std::array<uint8_t, kNodeClassCount> class_size{};      // orbit size
  std::array<std::array<ChildFrame, 8>, 256> child_frame{};    // [b][i], meaningful where bit i of b is set
  std::array<uint8_t, kChildContextCount> context_class{};     // [context] = its class
  std::array<uint8_t, kChildContextCount> context_position{};  // [context] = its canonical position
  int class_count = 0;                                         // 22
  int rotation_class_count = 0;                                // 23
  int context_count = 0;                                       // 40
};

// The tables, computed by code on first use (decoder/cube_symmetry.cc); the counts are checked by the tests.
const CubeSymmetryTables& CubeSymmetry();

}  // namespace oic
