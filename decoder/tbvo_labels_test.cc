#include "decoder/tbvo_labels.h"

#include <gtest/gtest.h>

namespace oic {
namespace {

TEST(TbvoLabelsTest, LabelsAreMajorityAndUniformity) {
  // Two voxels in one level-1 node of an R = 2 cube... plus a third: voxel order is Morton order.
  const Bvo bvo = Bvo::FromVoxels(2, std::vector<Voxel>{{0, 0, 0}, {1, 0, 0}, {1, 1, 1}}).value();
  const TbvoLabels labels = LabelTbvoNodes(bvo, std::vector<uint8_t>{3, 1, 1});
  ASSERT_EQ(labels.index.size(), 2u);
  EXPECT_EQ(labels.index[0], (std::vector<uint8_t>{1}));  // two voxels say 1, one says 3
  EXPECT_EQ(labels.uniform[0], (std::vector<uint8_t>{0}));
  const TbvoLabels tie = LabelTbvoNodes(bvo, std::vector<uint8_t>{3, 3, 2});
  EXPECT_EQ(tie.index[0][0], 3);
  const TbvoLabels same = LabelTbvoNodes(bvo, std::vector<uint8_t>{2, 2, 2});
  EXPECT_EQ(same.uniform[0][0], 1);
}

}  // namespace
}  // namespace oic
