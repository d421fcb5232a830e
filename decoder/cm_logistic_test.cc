// The integer logistic arithmetic of the `cm` profile (decoder/cm_logistic.h) against what docs/bitstream.md
// §3 ("Profile `cm` node data") states of it: the squash knots, stretch as squash's inverse, the bit models'
// update rule, the mixer's and the APM's learning.
#include "decoder/cm_logistic.h"

#include <gtest/gtest.h>

namespace oic {
namespace {

TEST(CmLogisticTest, SquashPassesThroughItsKnotsAndIsMonotone) {
  EXPECT_EQ(CmSquash(0), 2047);
  EXPECT_EQ(CmSquash(-2048 + 128), 2);
  EXPECT_EQ(CmSquash(1024), 4022);                             // knot 24
  EXPECT_EQ(CmSquash(-1024), 73);                              // knot 8
  EXPECT_EQ(CmSquash(64), (2047 * 64 + 2549 * 64 + 64) >> 7);  // halfway between knots 16 and 17
  EXPECT_EQ(CmSquash(2047), 4094);
  EXPECT_EQ(CmSquash(5000), 4095);
  EXPECT_EQ(CmSquash(-5000), 1);
  for (int x = -2047; x < 2047; ++x) EXPECT_LE(CmSquash(x), CmSquash(x + 1)) << x;
  const CmLogisticTables& t = CmTables();
  for (int x = -2047; x <= 2047; ++x) ASSERT_EQ(t.Squash(x), CmSquash(x));
}

TEST(CmLogisticTest, StretchIsTheSmallestArgumentThatSquashesToAtLeastP) {
  for (int p = 0; p < 4096; ++p) {
    const int x = CmStretch(p);
    ASSERT_GE(x, -2047);
    ASSERT_LE(x, 2047);
    if (x < 2047) {
      EXPECT_GE(CmSquash(x), p) << p;
    }
    if (x > -2047) {
      EXPECT_LT(CmSquash(x - 1), p) << p;
    }
  }
  EXPECT_EQ(CmStretch(2047), 0);
  EXPECT_EQ(CmStretch(4095), 2047);  // squash never reaches 4095 inside the domain
}

TEST(CmLogisticTest, BitModelsAverageFirstAndTrackLater) {
  CmBitModels models(4, 127);
  uint32_t& e = models.at(3);
  EXPECT_EQ(e, 0u);  // zero is the initial state
  EXPECT_EQ(CmBitModels::P12(e), 2048);
  EXPECT_EQ(CmBitModels::kRate[0], 43690);  // floor(2^17 / 3): the first bit moves p two thirds of the way
  models.Update(e, 1);
  EXPECT_EQ(e & 1023u, 1u);
  // p22 = 2^21 + floor((2^22 - 1 - 2^21) * 43690 / 2^16) = 2097152 + 1398079
  EXPECT_EQ(CmBitModels::P22(e), 2097152u + 1398079u);
  for (int i = 0; i < 500; ++i) models.Update(e, 1);
  EXPECT_EQ(e & 1023u, 127u);  // the count stops at its limit
  EXPECT_GT(CmBitModels::P12(e), 4080);
  for (int i = 0; i < 2000; ++i) models.Update(e, 0);
  EXPECT_LT(CmBitModels::P12(e), 16);
}

TEST(CmLogisticTest, MixerLearnsToTrustTheInputThatPredicts) {
  CmMixer mixer(1, 1 << 14, 12);
  const CmLogisticTables& t = CmTables();
  int inputs[CmMixer::kInputs] = {};
  for (int i = 0; i < 2000; ++i) {
    const int bit = i % 3 != 0;
    inputs[0] = bit ? 600 : -600;      // a good predictor
    inputs[1] = (i % 2) ? 600 : -600;  // noise
    mixer.Mix(inputs, 0, t);
    mixer.Update(bit);
  }
  inputs[0] = 600;
  inputs[1] = -600;
  mixer.Mix(inputs, 0, t);
  EXPECT_GT(mixer.p(), 3500);
}

TEST(CmLogisticTest, ApmKnotsStartOnSquashAndLearn) {
  CmApm apm(2, 7);
  EXPECT_EQ(apm.Refine(0, 1), CmSquash(0) * 16 >> 4);
  for (int i = 0; i < 2000; ++i) {
    apm.Refine(0, 1);
    apm.Update(1);
  }
  EXPECT_GT(apm.Refine(0, 1), 3900);
  EXPECT_EQ(apm.Refine(0, 0), 2047);  // the other context is untouched
}

}  // namespace
}  // namespace oic
