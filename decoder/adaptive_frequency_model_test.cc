#include "decoder/adaptive_frequency_model.h"
#include "decoder/afx_context_model.h"
#include "decoder/tbvo_model.h"
#include "decoder/test_rng.h"

#include <gtest/gtest.h>

#include <array>

namespace oic {
namespace {

// The slow, obvious model the Fenwick tree must agree with.
struct ReferenceModel {
  explicit ReferenceModel(const FrequencyModelParams& p) : params(p) { counts.fill(p.initial_count); }
  uint32_t Total() const {
    uint32_t t = 0;
    for (uint32_t c : counts) t += c;
    return t;
  }
  uint32_t Cumulative(int s) const {
    uint32_t t = 0;
    for (int i = 0; i < s; ++i) t += counts[i];
    return t;
  }
  void Update(int s) {
    counts[s] += params.increment;
    if (Total() > params.limit) {
      for (uint32_t& c : counts) c = (c + 1) / 2;
    }
  }
  FrequencyModelParams params;
  std::array<uint32_t, 256> counts{};
};

TEST(AdaptiveFrequencyModelTest, InitialState) {
  const AdaptiveFrequencyModel m(FrequencyModelParams{3, 16, 4096});
  EXPECT_EQ(m.total(), 768u);
  for (int s = 0; s < 256; ++s) {
    EXPECT_EQ(m.Frequency(s), 3u);
    EXPECT_EQ(m.CumulativeFrequency(s), 3u * s);
  }
}

TEST(AdaptiveFrequencyModelTest, MatchesReferenceThroughRescales) {
  for (const FrequencyModelParams params :
       {FrequencyModelParams{1, 64, 1u << 14}, FrequencyModelParams{1, 32, 1u << 13},
        FrequencyModelParams{2, 7, 1000}, FrequencyModelParams{1, 1, 1024},
        FrequencyModelParams{1, 255, 65000}}) {
    AdaptiveFrequencyModel m(params);
    ReferenceModel ref(params);
    TestRng rng(params.increment * 7919u + params.limit);
    int rescales = 0;
    for (int step = 0; step < 20000; ++step) {
      // Skewed: a few symbols dominate, as in node bytes.
      const int s = (rng() % 4 == 0) ? static_cast<int>(rng() % 256) : static_cast<int>(rng() % 5) * 37;
      const uint32_t before = m.total();
      m.Update(s);
      ref.Update(s);
      if (m.total() < before) ++rescales;
      ASSERT_EQ(m.total(), ref.Total());
      ASSERT_LE(m.total(), params.limit);
      if (step % 97 == 0) {
        for (int x = 0; x < 256; ++x) {
          ASSERT_EQ(m.Frequency(x), ref.counts[x]);
          ASSERT_GE(m.Frequency(x), 1u);
          ASSERT_EQ(m.CumulativeFrequency(x), ref.Cumulative(x));
        }
        for (uint32_t target = 0; target < m.total(); target += 1 + rng() % 13) {
          uint32_t cum = 0;
          const int found = m.FindSymbol(target, &cum);
          ASSERT_EQ(cum, ref.Cumulative(found));
          ASSERT_LE(cum, target);
          ASSERT_LT(target, cum + ref.counts[found]);
        }
      }
    }
    EXPECT_GT(rescales, 0) << "increment " << params.increment;
  }
}

TEST(AdaptiveFrequencyModelTest, FindSymbolAtEveryBoundary) {
  AdaptiveFrequencyModel m(FrequencyModelParams{1, 50, 1u << 14});
  for (int s = 0; s < 256; s += 3) m.Update(s);
  m.Update(255);
  m.Update(0);
  for (int s = 0; s < 256; ++s) {
    const uint32_t lo = m.CumulativeFrequency(s);
    const uint32_t hi = lo + m.Frequency(s) - 1;
    uint32_t cum = 0;
    EXPECT_EQ(m.FindSymbol(lo, &cum), s);
    EXPECT_EQ(cum, lo);
    EXPECT_EQ(m.FindSymbol(hi, &cum), s);
  }
}

// The rescale rule at its edge (docs/afx-coding.md §2): a table rescales when its total exceeds the limit,
// not when it reaches it, and then every count c becomes (c + 1) / 2. The afx and TBVO index tables reach
// their limits exactly (256 + 252 * 64 = 16384, 256 + 248 * 32 = 8192); the TBVO flag table steps over its
// own.
template <int N>
void ExpectRescaleAtTheLimit(const FrequencyModelParams& params, int updates_to_limit,
                             uint32_t total_at_limit, uint32_t count_after, uint32_t total_after) {
  BasicAdaptiveFrequencyModel<N> m(params);
  for (int k = 0; k < updates_to_limit; ++k) m.Update(0);
  EXPECT_EQ(m.total(), total_at_limit);
  EXPECT_EQ(m.Frequency(0), 1u + static_cast<uint32_t>(updates_to_limit) * params.increment)
      << "not rescaled";
  m.Update(0);
  EXPECT_EQ(m.Frequency(0), count_after);
  EXPECT_EQ(m.Frequency(N - 1), 1u);  // (1 + 1) / 2
  EXPECT_EQ(m.total(), total_after);
}

TEST(AdaptiveFrequencyModelTest, RescalesOnlyWhenTheTotalExceedsTheLimit) {
  ExpectRescaleAtTheLimit<256>(kAfxModelConfig.frequency, 252, 16384, (16193 + 1) / 2, 8097 + 255);
  ExpectRescaleAtTheLimit<256>(kTbvoIndexParams, 248, 8192, (7969 + 1) / 2, 3985 + 255);
  ExpectRescaleAtTheLimit<2>(kTbvoFlagParams, 63, 1010, (1025 + 1) / 2, 513 + 1);
}

}  // namespace
}  // namespace oic
