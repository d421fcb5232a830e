#include "decoder/ycbcr.h"

#include <algorithm>
#include <optional>
#include <vector>

namespace oic {
namespace {

// Each matrix's coefficients times 2^16, rounded (docs/bitstream.md §5 lists them): y scales Y - y0, the
// others multiply Cb - 128 and Cr - 128. Studio range folds 255/219 (luma) and 255/224 (chroma) in.
struct Coefficients {
  int32_t y, y0, cr_r, cb_g, cr_g, cb_b;
};
constexpr Coefficients kBt709Full{65536, 0, 103206, 12276, 30679, 121609};
constexpr Coefficients kBt709Studio{76309, 16, 117489, 13975, 34925, 138438};
constexpr Coefficients kBt601Full{65536, 0, 91881, 22553, 46802, 116130};
constexpr Coefficients kBt601Studio{76309, 16, 104597, 25675, 53279, 132201};

uint8_t Clamp(int32_t fixed) {
  // fixed + 2^15, then floor division by 2^16 (an arithmetic shift): round half up.
  return static_cast<uint8_t>(std::clamp((fixed + 32768) >> 16, 0, 255));
}

// One chroma plane brought to full resolution, row by row into `out` (width samples).
class ChromaRow {
 public:
  ChromaRow(const YcbcrPlanes& p, int index)
      : plane_(p.plane[index]),
        stride_(p.stride[index]),
        shift_x_(p.shift_x),
        shift_y_(p.shift_y),
        width_(p.width),
        chroma_width_((p.width + static_cast<uint32_t>(p.shift_x)) >> p.shift_x),
        chroma_height_((p.height + static_cast<uint32_t>(p.shift_y)) >> p.shift_y),
        vertical_(chroma_width_) {}

  // Row y of the full-resolution plane.
  void Fill(uint32_t y, std::span<uint8_t> out) {
    // Vertically: the sample row and its nearer neighbour, 3:1 (the same row twice at the edges).
    const uint32_t cy = y >> shift_y_;
    const uint8_t* row = plane_ + static_cast<ptrdiff_t>(cy) * stride_;
    if (shift_y_ == 0) {
      for (uint32_t x = 0; x < chroma_width_; ++x) vertical_[x] = 4 * row[x];
    } else {
      const uint32_t ny = Neighbour(y, cy, chroma_height_);
      const uint8_t* other = plane_ + static_cast<ptrdiff_t>(ny) * stride_;
      for (uint32_t x = 0; x < chroma_width_; ++x) vertical_[x] = 3 * row[x] + other[x];
    }
    // Horizontally the same, then the sum of weights (16) divided out with rounding.
    for (uint32_t x = 0; x < width_; ++x) {
      const uint32_t cx = x >> shift_x_;
      int32_t sum;
      if (shift_x_ == 0) {
        sum = 4 * vertical_[cx];
      } else {
        sum = 3 * vertical_[cx] + vertical_[Neighbour(x, cx, chroma_width_)];
      }
      out[x] = static_cast<uint8_t>((sum + 8) >> 4);
    }
  }

 private:
  // The chroma sample next nearest to full-resolution position i (whose own sample is c): the next one for an
  // odd i, the previous one for an even i, clamped to the plane.
  static uint32_t Neighbour(uint32_t i, uint32_t c, uint32_t count) {
    if (i & 1) return std::min(c + 1, count - 1);
    return c == 0 ? 0 : c - 1;
  }

  const uint8_t* plane_;
  ptrdiff_t stride_;
  int shift_x_, shift_y_;
  uint32_t width_, chroma_width_, chroma_height_;
  std::vector<int32_t> vertical_;
};

}  // namespace

void YcbcrToRgb(const YcbcrPlanes& p, std::span<uint8_t> rgb) {
  const Coefficients k = p.matrix == YcbcrMatrix::kBt601 ? (p.full_range ? kBt601Full : kBt601Studio)
                                                         : (p.full_range ? kBt709Full : kBt709Studio);
  std::vector<uint8_t> cb(p.width, 128), cr(p.width, 128);
  std::optional<ChromaRow> cb_rows, cr_rows;
  if (!p.monochrome) {
    cb_rows.emplace(p, 1);
    cr_rows.emplace(p, 2);
  }
  for (uint32_t y = 0; y < p.height; ++y) {
    const uint8_t* luma = p.plane[0] + static_cast<ptrdiff_t>(y) * p.stride[0];
    if (cb_rows) {
      cb_rows->Fill(y, cb);
      cr_rows->Fill(y, cr);
    }
    uint8_t* out = rgb.data() + size_t{3} * p.width * y;
    for (uint32_t x = 0; x < p.width; ++x, out += 3) {
      if (p.matrix == YcbcrMatrix::kIdentity) {
        // G B R in the Y Cb Cr planes; studio range is scaled as luma.
        out[0] = Clamp(k.y * (cr[x] - k.y0));
        out[1] = Clamp(k.y * (luma[x] - k.y0));
        out[2] = Clamp(k.y * (cb[x] - k.y0));
        continue;
      }
      const int32_t yy = k.y * (luma[x] - k.y0);
      const int32_t u = cb[x] - 128, v = cr[x] - 128;
      out[0] = Clamp(yy + k.cr_r * v);
      out[1] = Clamp(yy - k.cb_g * u - k.cr_g * v);
      out[2] = Clamp(yy + k.cb_b * u);
    }
  }
}

}  // namespace oic
