#include "decoder/cm_octree_coder.h"

namespace oic {
namespace {

using cm_internal::Reflect4;

// Face cells of the 3x3x3 neighbourhood (x + 3 y + 9 z) around the child at 13: -x, +x, -y, +y, -z, +z.
constexpr std::array<int, 6> kFaceCells = {12, 14, 10, 16, 4, 22};

uint32_t FaceBits(uint32_t cells) {
  uint32_t f = 0;
  for (size_t i = 0; i < kFaceCells.size(); ++i) f |= ((cells >> kFaceCells[i]) & 1u) << i;
  return f;
}

// The 6 permutations of the axes: permutation q moves cell (c0, c1, c2) to (c[q0], c[q1], c[q2]).
constexpr int kAxisPermutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

// Each permutation as three tables, one per z slab of 9 cells, so a 27-cell mask permutes in three lookups.
struct PermutationTables {
  std::array<std::array<std::array<uint32_t, 512>, 3>, 6> slab;
};
const PermutationTables& Permutations() {
  static const PermutationTables tables = [] {
    PermutationTables t{};
    for (size_t q = 0; q < 6; ++q) {
      for (int z = 0; z < 3; ++z) {
        for (int m = 0; m < 512; ++m) {
          uint32_t out = 0;
          for (int i = 0; i < 9; ++i) {
            if (!((m >> i) & 1)) continue;
            const int c[3] = {i % 3, i / 3, z};
            out |= 1u << (c[kAxisPermutations[q][0]] + 3 * c[kAxisPermutations[q][1]] +
                          9 * c[kAxisPermutations[q][2]]);
          }
          t.slab[q][static_cast<size_t>(z)][static_cast<size_t>(m)] = out;
        }
      }
    }
    return t;
  }();
  return tables;
}
inline uint32_t Permute(const PermutationTables& t, size_t q, uint32_t m) {
  const auto& s = t.slab[q];
  return s[0][m & 511] | s[1][(m >> 9) & 511] | s[2][m >> 18];
}

// A model's table slot for a context value: a multiplicative hash, keyed by the model's number.
inline size_t Slot(uint64_t context, uint64_t model, int bits) {
  return static_cast<size_t>(((context + model * kCmModelKey) * kCmHashMultiplier) >> (64 - bits));
}

// How much a model's slot has seen: 0 (never), 1 (1-3 times), 2 (4-15), 3 (16 or more).
inline int Confidence(uint32_t entry) {
  const uint32_t count = CmBitModels::Count(entry);
  return count == 0 ? 0 : (count < 4 ? 1 : (count < 16 ? 2 : 3));
}

}  // namespace

namespace cm_internal {
const SpreadTable& Spreads() {
  static const SpreadTable table = [] {
    SpreadTable t{};
    for (int k = 0; k < 27; ++k) {
      for (int b = 0; b < 256; ++b) {
        uint64_t cells = 0;
        for (int co = 0; co < 8; ++co) {
          const int lx = 2 * (Dx(k) + 1) + (co & 1) - 1, ly = 2 * (Dy(k) + 1) + ((co >> 1) & 1) - 1,
                    lz = 2 * (Dz(k) + 1) + (co >> 2) - 1;
          if (lx < 0 || lx > 3 || ly < 0 || ly > 3 || lz < 0 || lz > 3) continue;
          const uint64_t cell = uint64_t{1} << (lx + 4 * ly + 16 * lz);
          if (b == 255) t.all[static_cast<size_t>(k)] |= cell;
          if ((b >> co) & 1) cells |= cell;
        }
        t.cells[static_cast<size_t>(k)][static_cast<size_t>(b)] = cells;
      }
    }
    return t;
  }();
  return table;
}
}  // namespace cm_internal

uint64_t CmScratchBytes(uint64_t level_nodes, uint64_t parent_nodes) {
  return 4 * (27 * level_nodes + 28 * parent_nodes);
}

std::array<int, kCmModels> ModelBits(uint64_t node_count) {
  int log2 = 0;
  while (log2 < 63 && (uint64_t{1} << log2) < node_count) ++log2;
  std::array<int, kCmModels> bits{};
  for (size_t i = 0; i < kCmModels; ++i) {
    const int wanted = log2 + 5 < kCmMinModelBits ? kCmMinModelBits : log2 + 5;
    bits[i] = wanted < kCmModelBits[i] ? wanted : kCmModelBits[i];
  }
  return bits;
}

uint64_t CmModelBytes(uint64_t node_count) {
  uint64_t bytes = 0;
  for (int bits : ModelBits(node_count)) bytes += sizeof(uint32_t) << bits;
  bytes += sizeof(int32_t) * CmMixer::kInputs * (kCmMixerASets + kCmMixerBSets);
  bytes += sizeof(uint16_t) * 33 * uint64_t{kCmApmContexts};
  return bytes;
}

CmModel::CmModel(uint64_t node_count)
    : logistic_(CmTables()),
      bits_(ModelBits(node_count)),
      tables_{CmBitModels(bits_[0], kCmCountLimit), CmBitModels(bits_[1], kCmCountLimit),
              CmBitModels(bits_[2], kCmCountLimit), CmBitModels(bits_[3], kCmCountLimit),
              CmBitModels(bits_[4], kCmCountLimit), CmBitModels(bits_[5], kCmCountLimit),
              CmBitModels(bits_[6], kCmCountLimit), CmBitModels(bits_[7], kCmCountLimit),
              CmBitModels(bits_[8], kCmCountLimit)},
      mixer_a_(kCmMixerASets, kCmInitialWeight, kCmMixerRate),
      mixer_b_(kCmMixerBSets, kCmInitialWeight, kCmMixerRate),
      apm_(kCmApmContexts, kCmApmRate) {}

CmChildNeighbourhood CmModel::Canonical(const CmChildNeighbourhood& n) {
  // The axis permutation that makes (known_occupied, unknown, nodes) smallest, the first on a tie.
  const PermutationTables& t = Permutations();
  uint64_t best = ~uint64_t{0};
  uint32_t best_nodes = ~0u;
  for (size_t q = 0; q < 6; ++q) {
    const uint64_t key = (uint64_t{Permute(t, q, n.known_occupied)} << 27) | Permute(t, q, n.unknown);
    if (key > best) continue;
    const uint32_t nodes = Permute(t, q, n.nodes);
    if (key < best || nodes < best_nodes) {
      best = key;
      best_nodes = nodes;
    }
  }
  CmChildNeighbourhood canonical = n;
  canonical.known_occupied = static_cast<uint32_t>(best >> 27);
  canonical.unknown = static_cast<uint32_t>(best & 0x7FFFFFFu);
  canonical.nodes = best_nodes;
  return canonical;
}

int CmModel::Predict(const CmChildNeighbourhood& hood, int partial, int levels_below) {
  const CmChildNeighbourhood n = Canonical(hood);
  const uint64_t known = n.known_occupied, unknown = n.unknown, nodes = n.nodes;
  const uint64_t lb = static_cast<uint64_t>(levels_below);
  // Model 1 first: where it is sure, its probability is the prediction and nothing else is computed.
  slots_[1] = &tables_[1].at(Slot(known | (unknown << 27) | (lb << 54), 1, bits_[1]));
  const int p1 = CmBitModels::P12(*slots_[1]);
  sure_ = CmBitModels::Count(*slots_[1]) >= kCmSureCount && (p1 < kCmSure || p1 > 4095 - kCmSure);
  if (sure_) return p1 < 1 ? 1 : p1;  // P12 is at most 4095

  const uint32_t fk = FaceBits(n.known_occupied);
  const uint32_t fu = FaceBits(n.unknown);
  const uint64_t faces = fk | (fu << 6);
  const uint64_t coded = static_cast<uint64_t>(partial) | (static_cast<uint64_t>(n.child) << 8);
  const std::array<uint64_t, kCmModels> contexts = {
      faces | (lb << 12),
      0,  // model 1's slot is already found
      nodes | (faces << 27) | (lb << 39),
      coded | (lb << 11) | (static_cast<uint64_t>(CmPopcount(n.nodes)) << 13),
      (known & 0x1FF) | ((unknown & 0x1FF) << 9) | (uint64_t{fk} << 18) | (lb << 24),
      ((known | (unknown << 27)) * kCmBlockMultiplier) ^ (nodes & kCmOutwardNodes),
      nodes | (coded << 27) | (lb << 38),
      known | (unknown << 27) | ((nodes & kCmMiddleNodes) << 50),
      (Reflect4(n.known_block, n.child) * kCmBlockMultiplier) ^ Reflect4(n.unknown_block, n.child),
  };
  for (size_t i = 0; i < kCmModels; ++i) {
    if (i != 1) slots_[i] = &tables_[i].at(Slot(contexts[i], i, bits_[i]));
    inputs_[i] = logistic_.Stretch(CmBitModels::P12(*slots_[i]));
  }
  inputs_[kCmModels] = kCmBiasInput;
  const int fk_count = CmPopcount(fk);
  const int set_a = Confidence(*slots_[5]) + 4 * Confidence(*slots_[2]) + 16 * (fk_count < 3 ? fk_count : 3) +
                    64 * levels_below;
  const int set_b = CmPopcount(fu) + 7 * (Confidence(*slots_[1]) + 4 * levels_below);
  const int mixed =
      (mixer_a_.Mix(inputs_.data(), set_a, logistic_) + mixer_b_.Mix(inputs_.data(), set_b, logistic_)) >> 1;
  const int refined = apm_.Refine(mixed, static_cast<int>(faces | (lb << 12)));
  const int p = (logistic_.Squash(mixed) + 3 * refined + 2) >> 2;
  return p < 1 ? 1 : (p > 4095 ? 4095 : p);
}

void CmModel::Update(int bit) {
  if (sure_) {
    tables_[1].Update(*slots_[1], bit);
    return;
  }
  for (size_t i = 0; i < kCmModels; ++i) tables_[i].Update(*slots_[i], bit);
  mixer_a_.Update(bit);
  mixer_b_.Update(bit);
  apm_.Update(bit);
}

}  // namespace oic
