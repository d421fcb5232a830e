#include "decoder/limits.h"

#include <gtest/gtest.h>

namespace oic {
namespace {

// The defaults docs/bitstream.md §7 states, which the malformed corpus is judged under.
TEST(DecodeLimitsTest, DefaultsAreThoseDocumented) {
  const DecodeLimits limits;
  EXPECT_EQ(limits.max_depth, 16);
  EXPECT_EQ(limits.max_nodes, uint64_t{268435456});    // 2^28
  EXPECT_EQ(limits.max_voxels, uint64_t{1073741824});  // 2^30
  EXPECT_EQ(limits.max_images, 4096u);
  EXPECT_EQ(limits.max_image_pixels, uint64_t{67108864});    // 2^26
  EXPECT_EQ(limits.max_memory_bytes, uint64_t{4294967296});  // 4 GiB
}

}  // namespace
}  // namespace oic
