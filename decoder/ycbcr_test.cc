// decoder/ycbcr.h: the normative Y'CbCr -> RGB step of AV1 reference images (docs/bitstream.md §5).
#include "decoder/ycbcr.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

namespace oic {
namespace {

// One pixel of a 1x1 4:4:4 picture.
std::array<uint8_t, 3> Convert(uint8_t y, uint8_t cb, uint8_t cr, YcbcrMatrix matrix,
                               bool full_range = true) {
  YcbcrPlanes p;
  p.width = p.height = 1;
  p.matrix = matrix;
  p.full_range = full_range;
  const uint8_t planes[3] = {y, cb, cr};
  for (int i = 0; i < 3; ++i) {
    p.plane[i] = &planes[i];
    p.stride[i] = 1;
  }
  std::array<uint8_t, 3> rgb{};
  YcbcrToRgb(p, rgb);
  return rgb;
}

TEST(YcbcrTest, NeutralChromaIsGrey) {
  for (const YcbcrMatrix m : {YcbcrMatrix::kBt709, YcbcrMatrix::kBt601}) {
    for (int y = 0; y < 256; y += 15) {
      const auto rgb = Convert(static_cast<uint8_t>(y), 128, 128, m);
      EXPECT_EQ(rgb, (std::array<uint8_t, 3>{uint8_t(y), uint8_t(y), uint8_t(y)})) << y;
    }
  }
  // Studio range: 16 is black, 235 white, and what lies outside is clamped.
  EXPECT_EQ(Convert(16, 128, 128, YcbcrMatrix::kBt709, false), (std::array<uint8_t, 3>{0, 0, 0}));
  EXPECT_EQ(Convert(235, 128, 128, YcbcrMatrix::kBt709, false), (std::array<uint8_t, 3>{255, 255, 255}));
  EXPECT_EQ(Convert(250, 128, 128, YcbcrMatrix::kBt709, false), (std::array<uint8_t, 3>{255, 255, 255}));
}

// The fixed-point result is the real-valued BT.709 / BT.601 inverse, rounded, for every colour of a lattice.
TEST(YcbcrTest, MatchesTheRealValuedInverseWithinRounding) {
  struct Case {
    YcbcrMatrix matrix;
    double kr, kb;
  };
  for (const Case c : {Case{YcbcrMatrix::kBt709, 0.2126, 0.0722}, Case{YcbcrMatrix::kBt601, 0.299, 0.114}}) {
    const double kg = 1 - c.kr - c.kb;
    int worst = 0;
    for (int y = 0; y < 256; y += 5) {
      for (int cb = 0; cb < 256; cb += 7) {
        for (int cr = 0; cr < 256; cr += 7) {
          const double u = cb - 128, v = cr - 128;
          const double r = y + 2 * (1 - c.kr) * v, b = y + 2 * (1 - c.kb) * u;
          const double g = y - 2 * c.kb * (1 - c.kb) / kg * u - 2 * c.kr * (1 - c.kr) / kg * v;
          const auto out = Convert(uint8_t(y), uint8_t(cb), uint8_t(cr), c.matrix);
          const double want[3] = {r, g, b};
          for (int i = 0; i < 3; ++i) {
            const int expected = static_cast<int>(std::clamp(std::lround(want[i]), 0L, 255L));
            worst = std::max(worst, std::abs(expected - out[i]));
          }
        }
      }
    }
    EXPECT_LE(worst, 1);  // only where the real value lies within 2^-16 of a half
  }
}

TEST(YcbcrTest, IdentityMatrixIsGbr) {
  EXPECT_EQ(Convert(10, 20, 30, YcbcrMatrix::kIdentity), (std::array<uint8_t, 3>{30, 10, 20}));
}

// The blue channel of a picture whose Cb plane is `cb` (identity matrix: blue is Cb), Y and Cr 0.
std::vector<int> BlueOf(uint32_t width, uint32_t height, int shift_x, int shift_y,
                        const std::vector<uint8_t>& cb) {
  YcbcrPlanes p;
  p.width = width;
  p.height = height;
  p.shift_x = shift_x;
  p.shift_y = shift_y;
  p.matrix = YcbcrMatrix::kIdentity;
  const std::vector<uint8_t> y(size_t{width} * height, 0), cr(cb.size(), 0);
  p.plane[0] = y.data();
  p.plane[1] = cb.data();
  p.plane[2] = cr.data();
  p.stride[0] = width;
  p.stride[1] = p.stride[2] = (width + static_cast<uint32_t>(shift_x)) >> shift_x;
  std::vector<uint8_t> rgb(3 * y.size());
  YcbcrToRgb(p, rgb);
  std::vector<int> blue;
  for (size_t i = 0; i < y.size(); ++i) blue.push_back(rgb[3 * i + 2]);
  return blue;
}

// The triangle filter: each chroma sample centred on the two (four) pixels it covers, 3:1 towards the nearer
// neighbour, edges repeated.
TEST(YcbcrTest, SubsampledChromaIsTriangleFiltered) {
  // 4:2:2, width 4: Cb samples 0 and 255 under pixels 0-1 and 2-3.
  EXPECT_EQ(BlueOf(4, 1, 1, 0, {0, 255}), (std::vector<int>{0, 64, 191, 255}));  // (3 a + b + 2) / 4

  // 4:2:0, 3x3 (odd: a 2x2 chroma plane), the same filter in both directions.
  const std::vector<int> blue = BlueOf(3, 3, 1, 1, {0, 0, 0, 160});
  auto at = [&](int x, int y) { return blue[static_cast<size_t>(3 * y + x)]; };
  EXPECT_EQ(at(0, 0), 0);
  EXPECT_EQ(at(1, 1), (160 + 8) / 16);      // 1/16 of the diagonal sample
  EXPECT_EQ(at(2, 1), (3 * 160 + 8) / 16);  // 3/16: beside it
  EXPECT_EQ(at(2, 2), (9 * 160 + 8) / 16);  // its own, 3/4 in each direction
}

TEST(YcbcrTest, MonochromeHasNeutralChroma) {
  YcbcrPlanes p;
  p.width = 2;
  p.height = 1;
  p.monochrome = true;
  const std::vector<uint8_t> y{40, 200};
  p.plane[0] = y.data();
  p.stride[0] = 2;
  std::vector<uint8_t> rgb(6);
  YcbcrToRgb(p, rgb);
  EXPECT_EQ(rgb, (std::vector<uint8_t>{40, 40, 40, 200, 200, 200}));
}

}  // namespace
}  // namespace oic
