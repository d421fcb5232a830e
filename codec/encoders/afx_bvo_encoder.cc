#include "codec/encoders/afx_bvo_encoder.h"

#include <array>
#include <bit>
#include <cmath>

#include "codec/encoders/range_encoder.h"

namespace oic {
namespace {

// Calls code_root() for node 0, then code_child(index, parent byte, position) for every other node reached by
// the level structure, in breadth-first order.
template <class Root, class Child>
void WalkNodes(std::span<const uint8_t> nodes, int depth, Root&& code_root, Child&& code_child) {
  if (nodes.empty()) return;
  code_root();
  size_t next = 1;
  size_t level_begin = 0;
  size_t level_end = 1;
  for (int level = 0; level + 1 < depth; ++level) {
    for (size_t j = level_begin; j < level_end; ++j) {
      const uint8_t parent = nodes[j];
      for (unsigned bits = parent; bits != 0; bits &= bits - 1) {
        if (next >= nodes.size()) return;  // invalid input: the levels promise more nodes than there are
        code_child(next++, parent, std::countr_zero(bits));
      }
    }
    level_begin = level_end;
    level_end = next;
  }
}

}  // namespace

std::vector<uint8_t> EncodeAfxBvo(std::span<const uint8_t> node_bytes, int depth) {
  RangeEncoder encoder;
  AfxContextModel model;
  WalkNodes(
      node_bytes, depth,
      [&] {
        AdaptiveFrequencyModel& table = model.RootTable();
        encoder.EncodeSymbol(table, node_bytes[0]);
        table.Update(node_bytes[0]);
      },
      [&](size_t index, uint8_t parent, int position) {
        const ChildFrame& frame = model.Frame(parent, position);
        AdaptiveFrequencyModel& table = model.NextTable(frame);
        const uint8_t symbol = model.ToSymbol(frame, node_bytes[index]);
        encoder.EncodeSymbol(table, symbol);
        table.Update(symbol);
      });
  return encoder.Finish();
}

double AfxIdealCodeLengthBits(std::span<const uint8_t> node_bytes, int depth) {
  constexpr int kRootContext = kChildContextCount;
  std::vector<std::array<uint64_t, 256>> counts(kChildContextCount + 1, std::array<uint64_t, 256>{});
  const CubeSymmetryTables& symmetry = CubeSymmetry();
  WalkNodes(
      node_bytes, depth, [&] { ++counts[kRootContext][node_bytes[0]]; },
      [&](size_t index, uint8_t parent, int position) {
        const ChildFrame& frame = symmetry.child_frame[parent][position];
        ++counts[frame.context][symmetry.byte[frame.transform][node_bytes[index]]];
      });
  const double half_lgamma = std::lgamma(0.5);
  double nats = 0.0;
  for (const auto& context : counts) {
    uint64_t n = 0;
    for (uint64_t c : context) {
      n += c;
      if (c > 0) nats -= std::lgamma(static_cast<double>(c) + 0.5) - half_lgamma;
    }
    if (n > 0) nats += std::lgamma(static_cast<double>(n) + 128.0) - std::lgamma(128.0);
  }
  return nats / std::log(2.0);
}

double AfxModelCodeLengthBits(std::span<const uint8_t> node_bytes, int depth, const AfxModelConfig& config) {
  AfxContextModel model(config);
  double bits = 0.0;
  auto cost = [&](AdaptiveFrequencyModel& table, uint8_t symbol) {
    bits -= std::log2(static_cast<double>(table.Frequency(symbol)) / static_cast<double>(table.total()));
    table.Update(symbol);
  };
  WalkNodes(
      node_bytes, depth, [&] { cost(model.RootTable(), node_bytes[0]); },
      [&](size_t index, uint8_t parent, int position) {
        const ChildFrame& frame = model.Frame(parent, position);
        cost(model.NextTable(frame), model.ToSymbol(frame, node_bytes[index]));
      });
  return bits;
}

}  // namespace oic
