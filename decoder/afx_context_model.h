// The staged context model of the `afx` BVO profile, shared by the encoder (codec/encoders/afx_bvo_encoder.h)
// and the decoder (decoder/afx_bvo_decoder.h). Every constant of the profile is in this file;
// docs/afx-coding.md gives the reason for each value and the measurements behind it.
//
// Node bytes are coded breadth first. A node other than the root is coded in the frame of its parent
// (decoder/cube_symmetry.h): its symbol is Byte(frame.transform, node byte), where the frame comes from the
// parent's byte and the node's position in it. Which adaptive table codes symbol number k (0-based):
//   stage 1, k <  stage1_end:               one table for every node;
//   stage 2, stage1_end <= k < stage2_end:  one table per class of the parent byte (22);
//   stage 3, k >= stage2_end:               one table per (parent class, canonical position) context (40).
// On entering stage 2 every class table becomes a copy of the stage-1 table; on entering stage 3 every
// context table becomes a copy of its class's stage-2 table, so statistics carry over.
// The root (k = 0, no parent) is coded untransformed (transform 0) with the stage-1 table.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "decoder/adaptive_frequency_model.h"
#include "decoder/cube_symmetry.h"

namespace oic {

struct AfxModelConfig {
  uint64_t stage1_end;  // symbols [0, stage1_end) use the single table; >= 1 (the root's)
  uint64_t stage2_end;  // symbols [stage1_end, stage2_end) the class tables; >= stage1_end
  FrequencyModelParams frequency;
};

// The `afx` profile's constants (bitstream version 1).
inline constexpr uint64_t kAfxStage1End = 512;
inline constexpr uint64_t kAfxStage2End = 2560;
inline constexpr uint16_t kAfxInitialCount = 1;
inline constexpr uint16_t kAfxIncrement = 64;
inline constexpr uint16_t kAfxRescaleLimit = 1u << 14;
inline constexpr AfxModelConfig kAfxModelConfig = {
    kAfxStage1End, kAfxStage2End, {kAfxInitialCount, kAfxIncrement, kAfxRescaleLimit}};

static_assert(kAfxStage1End >= 1 && kAfxStage2End >= kAfxStage1End);
// Halving keeps the total under the limit, every count >= 1, and totals within the range coder's 2^16.
static_assert(kAfxRescaleLimit > 2 * (256 + kAfxIncrement) &&
              uint32_t{kAfxRescaleLimit} + kAfxIncrement < (1u << 16));
static_assert(uint32_t{kAfxInitialCount} * 256 <= kAfxRescaleLimit && kAfxInitialCount >= 1);

class AfxContextModel {
 public:
  explicit AfxContextModel(const AfxModelConfig& config = kAfxModelConfig);

  // The frame of the child at `position` (bit `position` of `parent` set) of a node whose byte is `parent`.
  const ChildFrame& Frame(uint8_t parent, int position) const {
    return symmetry_.child_frame[parent][position];
  }
  uint8_t ToSymbol(const ChildFrame& frame, uint8_t byte) const {
    return symmetry_.byte[frame.transform][byte];
  }
  uint8_t FromSymbol(const ChildFrame& frame, uint8_t symbol) const {
    return symmetry_.byte[frame.inverse][symbol];
  }

  // The table for the root, the first symbol; call once, before any NextTable.
  AdaptiveFrequencyModel& RootTable() {
    ++coded_;
    return single_;
  }

  // The table for the next symbol, a child coded in `frame`; enters the next stage at its boundary.
  AdaptiveFrequencyModel& NextTable(const ChildFrame& frame) {
    const uint64_t k = coded_++;
    if (k >= config_.stage2_end) {
      if (k == config_.stage2_end) EnterStage3();
      return contexts_[frame.context];
    }
    if (k >= config_.stage1_end) {
      if (k == config_.stage1_end) EnterStage2();
      return classes_[frame.node_class];
    }
    return single_;
  }

  uint64_t symbols_coded() const { return coded_; }

 private:
  void EnterStage2();
  void EnterStage3();

  template <size_t N, size_t... I>
  static std::array<AdaptiveFrequencyModel, N> Copies(const AdaptiveFrequencyModel& m,
                                                      std::index_sequence<I...>) {
    return {{((void)I, m)...}};
  }

  const CubeSymmetryTables& symmetry_;
  AfxModelConfig config_;
  uint64_t coded_ = 0;
  AdaptiveFrequencyModel single_;
  std::array<AdaptiveFrequencyModel, kNodeClassCount> classes_;
  std::array<AdaptiveFrequencyModel, kChildContextCount> contexts_;
};

}  // namespace oic
