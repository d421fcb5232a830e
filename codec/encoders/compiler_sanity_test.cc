// Guards against a wrong-code bug of GCC 12.2 at -O2: the SLP vectorizer fuses a[0] = float(a[0]);
// a[1] = float(a[1]) into a copy and drops the rounding. cmake/oic_target_defaults.cmake turns SLP off for
// GCC < 13; without that flag this test fails in -O2 builds (RelWithDebInfo, the sanitizer build).
#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace oic {
namespace {

__attribute__((noinline)) void RoundToFloat(std::vector<std::array<double, 3>>& points) {
  for (auto& p : points) {
    p[0] = static_cast<float>(p[0]);
    p[1] = static_cast<float>(p[1]);
    p[2] = static_cast<float>(p[2]);
  }
}

TEST(CompilerSanity, AdjacentDoubleToFloatRoundingsAreKept) {
  std::vector<std::array<double, 3>> points(4, {0.1, 0.2, 0.3});
  RoundToFloat(points);
  for (const auto& p : points) {
    EXPECT_EQ(p[0], static_cast<double>(0.1f));
    EXPECT_EQ(p[1], static_cast<double>(0.2f));
    EXPECT_EQ(p[2], static_cast<double>(0.3f));
  }
}

}  // namespace
}  // namespace oic
