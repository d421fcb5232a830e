#include "decoder/afx_context_model.h"
#include "decoder/test_rng.h"

#include <gtest/gtest.h>

#include <set>

namespace oic {
namespace {

TEST(AfxContextModelTest, ConstantsAreThoseDocumented) {
  EXPECT_EQ(kAfxStage1End, 512u);
  EXPECT_EQ(kAfxStage2End, 2560u);
  EXPECT_EQ(kAfxInitialCount, 1);
  EXPECT_EQ(kAfxIncrement, 64);
  EXPECT_EQ(kAfxRescaleLimit, 16384);
}

TEST(AfxContextModelTest, SymbolMapInvertsForEveryFrame) {
  const AfxContextModel model;
  for (int p = 1; p < 256; ++p) {
    for (int i = 0; i < 8; ++i) {
      if (!(p & (1 << i))) continue;
      const ChildFrame& f = model.Frame(static_cast<uint8_t>(p), i);
      for (int c = 0; c < 256; ++c) {
        const uint8_t s = model.ToSymbol(f, static_cast<uint8_t>(c));
        ASSERT_EQ(model.FromSymbol(f, s), c);
        ASSERT_EQ(s == 0, c == 0);
      }
    }
  }
}

// Drives a model with random frames and checks which table codes each symbol and how the stages hand over.
TEST(AfxContextModelTest, StagesSelectAndCopyTables) {
  const AfxModelConfig config{40, 100, {1, 64, 1u << 14}};
  AfxContextModel model(config);
  TestRng rng(5);

  AdaptiveFrequencyModel* single = &model.RootTable();
  single->Update(0x17);
  std::set<AdaptiveFrequencyModel*> class_tables, context_tables;
  AdaptiveFrequencyModel stage1_state(config.frequency);
  for (uint64_t k = 1; k < 400; ++k) {
    int parent = 0;
    while (parent == 0) parent = static_cast<int>(rng() % 256);
    int position = static_cast<int>(rng() % 8);
    while (!(parent & (1 << position))) position = (position + 1) % 8;
    const ChildFrame& frame = model.Frame(static_cast<uint8_t>(parent), position);
    if (k == config.stage1_end) stage1_state = *single;
    AdaptiveFrequencyModel& table = model.NextTable(frame);
    if (k < config.stage1_end) {
      EXPECT_EQ(&table, single);
    } else if (k < config.stage2_end) {
      EXPECT_NE(&table, single);
      if (class_tables.insert(&table).second) {
        EXPECT_EQ(table, stage1_state) << "class table not a stage-1 copy";
      }
    } else {
      EXPECT_EQ(class_tables.count(&table), 0u);
      context_tables.insert(&table);
    }
    table.Update(model.ToSymbol(frame, static_cast<uint8_t>(1 + rng() % 255)));
  }
  EXPECT_GT(class_tables.size(), 5u);
  EXPECT_GT(context_tables.size(), 20u);
  EXPECT_EQ(model.symbols_coded(), 400u);
}

TEST(AfxContextModelTest, ContextTablesStartAsCopiesOfTheirClassTable) {
  const AfxModelConfig config{1, 200, {1, 64, 1u << 14}};
  AfxContextModel model(config);
  model.RootTable().Update(0xFF);
  const CubeSymmetryTables& sym = CubeSymmetry();
  // Stage 2: code one symbol per step under parent byte 0xFF (class 21), so only that class table learns.
  const ChildFrame& full = model.Frame(0xFF, 0);
  for (uint64_t k = 1; k < config.stage2_end; ++k) model.NextTable(full).Update(0x0F);
  AdaptiveFrequencyModel class21 = model.NextTable(full);  // k = stage2_end: stage 3, the copy of class 21
  EXPECT_EQ(sym.context_class[full.context], 21);
  EXPECT_GT(class21.Frequency(0x0F), 1000u);
  // Another context of another class starts from its own (untouched, stage-1 copy) class table.
  const ChildFrame& single_child = model.Frame(0x01, 0);
  AdaptiveFrequencyModel& other = model.NextTable(single_child);
  EXPECT_EQ(other.Frequency(0x0F), 1u);
  EXPECT_EQ(other.Frequency(0xFF), 1u + 64u);  // the root's update, carried through both copies
}

}  // namespace
}  // namespace oic
