#include "decoder/afx_context_model.h"

#include <algorithm>

namespace oic {

AfxContextModel::AfxContextModel(const AfxModelConfig& config)
    : symmetry_(CubeSymmetry()),
      config_(config),
      single_(config.frequency),
      classes_(Copies<kNodeClassCount>(single_, std::make_index_sequence<kNodeClassCount>())),
      contexts_(Copies<kChildContextCount>(single_, std::make_index_sequence<kChildContextCount>())) {
  config_.stage1_end = std::max<uint64_t>(config_.stage1_end, 1);  // the root is always a stage-1 symbol
  config_.stage2_end = std::max(config_.stage2_end, config_.stage1_end);
}

void AfxContextModel::EnterStage2() { classes_.fill(single_); }

void AfxContextModel::EnterStage3() {
  if (config_.stage2_end == config_.stage1_end) EnterStage2();  // an empty stage 2 still hands stage 1 on
  for (int k = 0; k < kChildContextCount; ++k) contexts_[k] = classes_[symmetry_.context_class[k]];
}

}  // namespace oic
