// The `cm` BVO profile's model and traversal, shared by the encoder (codec/encoders/cm_bvo_encoder.h) and
// the decoder (decoder/cm_bvo_decoder.h), so the two halves cannot drift apart: both run CodeCmOctree, the
// encoder with a bit coder that writes the bits it is given, the decoder with one that returns the bits it
// reads. The scheme, to the bit: docs/bitstream.md §3, "Profile `cm` node data".
//
// Level by level, node by node in breadth-first (= Morton) order, each node's eight child bits in child
// order 0..7 are coded as binary decisions; the last bit of a node whose first seven are 0 is implied. Every
// bit is predicted from the node's neighbourhood in the frame that reflects the child to the node's minimum
// corner: the occupancy of the 3x3x3 nodes around the node at its own level (all known), and the 3x3x3 cells
// around the child one level down, each known (a bit coded before: of a node earlier in the order, or a
// sibling with a lower index) or not yet.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "decoder/cm_logistic.h"
#include "decoder/limits.h"
#include "decoder/status.h"

namespace oic {

// The neighbourhood of the child being coded, in its reflected frame (cell k = x + 3 y + 9 z, the child at
// cell 13; coordinate 0 is outward, across the node's face, 2 is inward, a sibling).
struct CmChildNeighbourhood {
  uint32_t known_occupied = 0;  // cells one level down known to be occupied
  uint32_t unknown = 0;      // cells one level down not yet coded (in an occupied node), the child's own not
  uint32_t nodes = 0;        // the node's level: the 27 nodes around it that are occupied (13 = itself)
  uint64_t known_block = 0;  // the 4x4x4 block one level down, not reflected: known occupied cells
  uint64_t unknown_block = 0;  // and the cells not yet coded, the child's own included
  int child = 0;               // the child's index: the reflection
};

// The profile's constants (docs/bitstream.md §3, "Profile `cm` node data", lists them with their contexts).
inline constexpr size_t kCmModels = 9;
inline constexpr std::array<int, kCmModels> kCmModelBits = {16, 20, 20, 18, 16,
                                                            20, 20, 20, 20};  // log2 slots
inline constexpr int kCmMinModelBits = 12;
inline constexpr int kCmCountLimit = 127;             // bit models' hit count stops here
inline constexpr int32_t kCmInitialWeight = 1 << 14;  // 1/4 in 16.16
inline constexpr int kCmMixerRate = 12;
inline constexpr int kCmMixerASets = 256;
inline constexpr int kCmMixerBSets = 7 * 16;
inline constexpr int kCmApmContexts = 4096 * 4;
inline constexpr int kCmApmRate = 7;
inline constexpr int kCmBiasInput = 256;
// A bit whose model-1 slot has seen kCmSureCount bits or more and gives p < kCmSure / 4096 (or p > 1 - that)
// takes that probability directly: the other models and the mixers neither predict nor learn it.
inline constexpr uint32_t kCmSureCount = 16;
inline constexpr int kCmSure = 32;
inline constexpr uint64_t kCmHashMultiplier = 0x9E3779B97F4A7C15ull;
inline constexpr uint64_t kCmModelKey = 0xD6E8FEB86659FD93ull;
inline constexpr uint64_t kCmBlockMultiplier = 0x2545F4914F6CDD1Dull;
inline constexpr uint32_t kCmOutwardNodes = 0x361B;  // cells 0 1 3 4 9 10 12 13: the node and its 7 outward
inline constexpr uint32_t kCmMiddleNodes = 0x3E0;    // cells 5..9

// Everything the model adapts; one per coded octree.
class CmModel {
 public:
  // Each model's table has min(kCmModelBits[i], max(kCmMinModelBits, ceil(log2(node_count)) + 5)) index bits:
  // a small octree gets small tables.
  explicit CmModel(uint64_t node_count);
  // The probability (of a 1, in [1, 4095] / 4096) of child n.child's bit; `partial` holds the node's bits
  // coded so far, `levels_below` min(3, depth - 1 - level).
  int Predict(const CmChildNeighbourhood& n, int partial, int levels_below);
  void Update(int bit);

 private:
  // Pools the 6 axis permutations: rewrites the masks by the permutation that makes them smallest.
  static CmChildNeighbourhood Canonical(const CmChildNeighbourhood& n);

  const CmLogisticTables& logistic_;
  std::array<int, kCmModels> bits_{};
  std::array<CmBitModels, kCmModels> tables_;
  std::array<uint32_t*, kCmModels> slots_{};
  bool sure_ = false;
  std::array<int, CmMixer::kInputs> inputs_{};
  CmMixer mixer_a_;
  CmMixer mixer_b_;
  CmApm apm_;
};

// Scratch memory CodeCmOctree needs for a level of n nodes under a parent level of m: 4 (27 n + 28 m) bytes.
uint64_t CmScratchBytes(uint64_t level_nodes, uint64_t parent_nodes);
// The model's tables for an octree of node_count nodes: the bit models, both mixers and the APM.
uint64_t CmModelBytes(uint64_t node_count);

namespace cm_internal {

// The 27 neighbour directions d = (dx, dy, dz) in {-1, 0, 1}^3, direction k = (dx+1) + 3 (dy+1) + 9 (dz+1).
constexpr int Dx(int k) { return k % 3 - 1; }
constexpr int Dy(int k) { return (k / 3) % 3 - 1; }
constexpr int Dz(int k) { return k / 9 - 1; }

// Where neighbour k of the child at `offset` lies: in the parent's neighbour q, at child index co.
struct NeighbourStep {
  uint8_t q;
  uint8_t co;
};
constexpr std::array<std::array<NeighbourStep, 27>, 8> MakeNeighbourSteps() {
  std::array<std::array<NeighbourStep, 27>, 8> steps{};
  for (int offset = 0; offset < 8; ++offset) {
    for (int k = 0; k < 27; ++k) {
      const int tx = (offset & 1) + Dx(k), ty = ((offset >> 1) & 1) + Dy(k), tz = (offset >> 2) + Dz(k);
      const int q = ((tx >> 1) + 1) + 3 * ((ty >> 1) + 1) + 9 * ((tz >> 1) + 1);
      const int co = (tx & 1) | ((ty & 1) << 1) | ((tz & 1) << 2);
      steps[static_cast<size_t>(offset)][static_cast<size_t>(k)] = {static_cast<uint8_t>(q),
                                                                    static_cast<uint8_t>(co)};
    }
  }
  return steps;
}
inline constexpr std::array<std::array<NeighbourStep, 27>, 8> kNeighbourSteps = MakeNeighbourSteps();

// The cells of the 4x4x4 block one level down around a node's children (cell x + 4 y + 16 z, the node's own
// children at 1..2 on each axis) that the children of neighbour k with the occupancy byte b fill.
struct SpreadTable {
  std::array<std::array<uint64_t, 256>, 27> cells;
  std::array<uint64_t, 27> all;  // every cell neighbour k contributes
};
const SpreadTable& Spreads();

// Reflections of the 4x4x4 block and of the 3x3x3 block on one axis.
constexpr uint64_t Reflect4X(uint64_t m) {
  return ((m & 0x1111111111111111ull) << 3) | ((m & 0x2222222222222222ull) << 1) |
         ((m & 0x4444444444444444ull) >> 1) | ((m & 0x8888888888888888ull) >> 3);
}
constexpr uint64_t Reflect4Y(uint64_t m) {
  return ((m & 0x000F000F000F000Full) << 12) | ((m & 0x00F000F000F000F0ull) << 4) |
         ((m & 0x0F000F000F000F00ull) >> 4) | ((m & 0xF000F000F000F000ull) >> 12);
}
constexpr uint64_t Reflect4Z(uint64_t m) {
  return (m << 48) | ((m & 0x00000000FFFF0000ull) << 16) | ((m >> 16) & 0x00000000FFFF0000ull) | (m >> 48);
}
constexpr uint32_t Reflect3X(uint32_t m) {
  return ((m & 0x1249249u) << 2) | (m & 0x2492492u) | ((m >> 2) & 0x1249249u);
}
constexpr uint32_t Reflect3Y(uint32_t m) {
  return ((m & 0x1C0E07u) << 6) | (m & (0x1C0E07u << 3)) | ((m >> 6) & 0x1C0E07u);
}
constexpr uint32_t Reflect3Z(uint32_t m) { return ((m & 0x1FFu) << 18) | (m & (0x1FFu << 9)) | (m >> 18); }

constexpr uint64_t Reflect4(uint64_t m, int child) {
  if (child & 1) m = Reflect4X(m);
  if (child & 2) m = Reflect4Y(m);
  if (child & 4) m = Reflect4Z(m);
  return m;
}
constexpr uint32_t Reflect3(uint32_t m, int child) {
  if (child & 1) m = Reflect3X(m);
  if (child & 2) m = Reflect3Y(m);
  if (child & 4) m = Reflect3Z(m);
  return m;
}
// The 3x3x3 cells at 0..2 of a 4x4x4 block, as cell x + 3 y + 9 z.
constexpr uint32_t Inner27(uint64_t m) {
  uint64_t u = m & 0x0000077707770777ull;
  u = (u & 0x0000000700070007ull) | ((u >> 1) & 0x0000003800380038ull) | ((u >> 2) & 0x000001C001C001C0ull);
  return static_cast<uint32_t>((u & 0x1FF) | (((u >> 16) & 0x1FF) << 9) | (((u >> 32) & 0x1FF) << 18));
}

}  // namespace cm_internal

// Codes (Io::kDecoding false: reads `nodes`, all node_count of them) or decodes (true: appends to `nodes`)
// the node bytes of an octree of `depth` levels. Io has int Code(int bit, int p): the encoder codes `bit`
// and returns it, the decoder returns the bit it decodes; and bool Failed(): the stream has run out (checked
// once per parent node, so garbage stops early). The decoder's level checks: a level has no more nodes than
// voxel_count nor than the nodes left of node_count (Corrupt), the scratch memory fits limits
// (LimitExceeded), the levels hold exactly node_count nodes (Corrupt).
template <class Io>
Status CodeCmOctree(Io& io, std::vector<uint8_t>& nodes, int depth, uint64_t node_count, uint64_t voxel_count,
                    const DecodeLimits& limits) {
  using namespace cm_internal;
  if (node_count == 0 || depth == 0) return Status::Ok();
  const SpreadTable& spreads = Spreads();
  const uint64_t model_bytes = CmModelBytes(node_count);
  if (model_bytes > limits.max_memory_bytes) {
    return LimitExceeded("cm BVO: the model's ", model_bytes, " bytes of tables exceed the memory limit of ",
                         limits.max_memory_bytes, " bytes");
  }
  CmModel model(node_count);
  // The neighbour indices (27 per node, -1 for none) of the level above and of this level, and the index of
  // each node of the level above's first child (filled at the level boundary).
  std::vector<int32_t> parent_neighbours(27, -1);
  parent_neighbours[13] = 0;
  std::vector<int32_t> neighbours;
  std::vector<uint32_t> first_child;
  uint64_t parent_begin = 0;  // the level above's first node byte
  uint64_t parent_count = 0;
  uint64_t level_begin = 0;
  uint64_t level_count = 1;
  for (int level = 0; level < depth; ++level) {
    const bool keep_neighbours = level + 1 < depth;
    const int levels_below = depth - 1 - level < 3 ? depth - 1 - level : 3;
    if (level_count >= (uint64_t{1} << 31) ||
        CmScratchBytes(keep_neighbours ? level_count : 0, parent_count) >
            limits.max_memory_bytes - model_bytes) {
      return LimitExceeded("cm BVO: level ", level, " of ", level_count,
                           " nodes needs more scratch memory than is left of the limit of ",
                           limits.max_memory_bytes, " bytes");
    }
    neighbours.assign(keep_neighbours ? static_cast<size_t>(level_count) * 27 : 0, -1);
    const uint8_t* level_bytes = nullptr;
    uint64_t node = 0;  // index within the level
    // Each node of the level, grouped under its parent (the root has none).
    const uint64_t parents = level == 0 ? 1 : parent_count;
    for (uint64_t p = 0; p < parents; ++p) {
      if (io.Failed()) return Status::Ok();  // the caller reports the truncation
      const uint8_t parent_byte = level == 0 ? 1 : nodes[parent_begin + p];
      const int32_t* pn = &parent_neighbours[static_cast<size_t>(p) * 27];
      for (unsigned bits = parent_byte; bits != 0; bits &= bits - 1, ++node) {
        const int offset = std::countr_zero(bits);
        // The node's 27 neighbours at its level, from its parent's.
        std::array<int32_t, 27> nb;
        uint32_t occupied = 0;
        const std::array<NeighbourStep, 27>& steps = kNeighbourSteps[static_cast<size_t>(offset)];
        for (int k = 0; k < 27; ++k) {
          int32_t index = -1;
          if (level == 0) {
            index = k == 13 ? 0 : -1;
          } else {
            const int32_t np = pn[steps[static_cast<size_t>(k)].q];
            if (np >= 0) {
              const unsigned b = nodes[parent_begin + static_cast<uint64_t>(np)];
              const unsigned co = steps[static_cast<size_t>(k)].co;
              if ((b >> co) & 1u) {
                index = static_cast<int32_t>(first_child[static_cast<size_t>(np)] +
                                             static_cast<uint32_t>(CmPopcount(b & ((1u << co) - 1u))));
              }
            }
          }
          nb[static_cast<size_t>(k)] = index;
          if (index >= 0) occupied |= 1u << k;
        }
        if (keep_neighbours) {
          std::copy(nb.begin(), nb.end(), neighbours.begin() + static_cast<std::ptrdiff_t>(node * 27));
        }
        // The cells one level down: known where the neighbour's byte is coded, unknown where it is not.
        level_bytes = nodes.data() + level_begin;  // the decoder's vector may have moved
        uint64_t known = 0, unknown = spreads.all[13];
        for (int k = 0; k < 27; ++k) {
          if (k == 13) continue;
          const int32_t j = nb[static_cast<size_t>(k)];
          if (j < 0) continue;
          if (static_cast<uint64_t>(j) < node) {
            known |= spreads.cells[static_cast<size_t>(k)][level_bytes[j]];
          } else {
            unknown |= spreads.all[static_cast<size_t>(k)];
          }
        }
        const uint8_t actual = Io::kDecoding ? 0 : nodes[level_begin + node];
        int byte = 0;
        for (int c = 0; c < 8; ++c) {
          int bit;
          if (c == 7 && byte == 0) {
            bit = 1;  // implied: a node has a child
          } else {
            CmChildNeighbourhood hood;
            // The child's 3x3x3 starts at its offset in the block; reflected, the child is at its centre.
            const int shift = (c & 1) + 4 * ((c >> 1) & 1) + 16 * (c >> 2);
            hood.known_block = known;
            hood.unknown_block = unknown;
            hood.child = c;
            hood.known_occupied = Reflect3(Inner27(known >> shift), c);
            hood.unknown = Reflect3(Inner27(unknown >> shift), c) & ~(1u << 13);
            hood.nodes = Reflect3(occupied, c);
            const int probability = model.Predict(hood, byte, levels_below);
            bit = io.Code((actual >> c) & 1, probability);
            model.Update(bit);
          }
          byte |= bit << c;
          // The child's cell (x + 4 y + 16 z at 1 + offset) is now known.
          const uint64_t cell = uint64_t{1}
                                << ((1 + (c & 1)) + 4 * (1 + ((c >> 1) & 1)) + 16 * (1 + (c >> 2)));
          unknown &= ~cell;
          if (bit) known |= cell;
        }
        if constexpr (Io::kDecoding) nodes.push_back(static_cast<uint8_t>(byte));
      }
    }
    // The level boundary: the next level's size, checked before any of it is coded, and where each of this
    // level's nodes has its first child there.
    first_child.resize(static_cast<size_t>(level_count));
    uint64_t next = 0;
    for (uint64_t j = 0; j < level_count; ++j) {
      first_child[j] = static_cast<uint32_t>(next);
      next += static_cast<uint64_t>(CmPopcount(nodes[level_begin + j]));
    }
    if (level + 1 < depth) {
      if (next > voxel_count) {
        return Corrupt("cm BVO: level ", level + 1, " has ", next, " nodes, more than the ", voxel_count,
                       " voxels the stream declares");
      }
      const uint64_t done = level_begin + level_count;
      if (next > node_count - done) {
        return Corrupt("cm BVO: level ", level + 1, " has ", next, " nodes, more than the ",
                       node_count - done, " left of the ", node_count, " the stream holds");
      }
    }
    parent_neighbours.swap(neighbours);
    parent_begin = level_begin;
    parent_count = level_count;
    level_begin += level_count;
    level_count = next;
  }
  if (level_begin != node_count) {
    return Corrupt("cm BVO: the levels hold ", level_begin, " nodes, the stream says ", node_count);
  }
  return Status::Ok();
}

}  // namespace oic
