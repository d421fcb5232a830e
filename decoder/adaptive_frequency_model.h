// An adaptive frequency table over N symbols (256 byte values for the octree; fewer for TBVO), for the range
// coder (decoder/range_decoder.h, codec/encoders/range_encoder.h). Integer only, so encoder and decoder stay
// bit-exact on every build.
//
// Every count starts at `initial_count`; coding symbol s adds `increment` to its count. When the total then
// exceeds `limit`, every count c becomes (c + 1) / 2, so no count ever drops below 1 and every symbol stays
// codable. The counts live in a Fenwick tree: the cumulative frequency of a symbol (encoder) and the symbol
// holding a cumulative target (decoder, by binary descent) both take 8 steps instead of a 256-entry scan.
#pragma once

#include <array>
#include <cstdint>

namespace oic {

// No defaults here: the `afx` profile's values live with its other constants in decoder/afx_context_model.h.
struct FrequencyModelParams {
  uint16_t initial_count;  // >= 1, and N * initial_count <= limit
  uint16_t increment;
  uint16_t limit;  // the total stays <= limit at coding time; 2 * (N + increment) < limit < 2^16 - increment
};

// N is a power of two, so the Fenwick descent in FindSymbol halves its step cleanly.
template <int N>
class BasicAdaptiveFrequencyModel {
 public:
  static_assert(N >= 2 && N <= 256 && (N & (N - 1)) == 0);
  static constexpr int kSymbols = N;

  explicit BasicAdaptiveFrequencyModel(const FrequencyModelParams& params)
      : increment_(params.increment), limit_(params.limit) {
    counts_.fill(params.initial_count);
    total_ = uint32_t{params.initial_count} * kSymbols;
    RebuildTree();
  }

  uint32_t total() const { return total_; }
  uint32_t Frequency(int symbol) const { return counts_[symbol]; }

  // Sum of the counts of the symbols below `symbol`, in [0, total).
  uint32_t CumulativeFrequency(int symbol) const {
    uint32_t sum = 0;
    for (int i = symbol; i > 0; i &= i - 1) sum += tree_[i];
    return sum;
  }

  // The symbol s with CumulativeFrequency(s) <= target < CumulativeFrequency(s) + Frequency(s); target must
  // be below total(). Stores CumulativeFrequency(s) in *cumulative.
  int FindSymbol(uint32_t target, uint32_t* cumulative) const {
    int pos = 0;
    uint32_t remaining = target;
    for (int step = kSymbols / 2; step > 0; step >>= 1) {
      const uint32_t sum = tree_[pos + step];
      if (sum <= remaining) {
        pos += step;
        remaining -= sum;
      }
    }
    *cumulative = target - remaining;
    return pos;
  }

  void Update(int symbol) {
    counts_[symbol] = static_cast<uint16_t>(counts_[symbol] + increment_);
    total_ += increment_;
    for (int i = symbol + 1; i <= kSymbols; i += i & -i)
      tree_[i] = static_cast<uint16_t>(tree_[i] + increment_);
    if (total_ > limit_) Rescale();
  }

  friend bool operator==(const BasicAdaptiveFrequencyModel&, const BasicAdaptiveFrequencyModel&) = default;

 private:
  void Rescale() {
    total_ = 0;
    for (uint16_t& c : counts_) {
      c = static_cast<uint16_t>((c + 1) >> 1);
      total_ += c;
    }
    RebuildTree();
  }

  // O(n) Fenwick build: each node passes its sum on to its parent.
  void RebuildTree() {
    tree_[0] = 0;
    for (int i = 1; i <= kSymbols; ++i) tree_[i] = counts_[i - 1];
    for (int i = 1; i <= kSymbols; ++i) {
      const int parent = i + (i & -i);
      if (parent <= kSymbols) tree_[parent] = static_cast<uint16_t>(tree_[parent] + tree_[i]);
    }
  }

  std::array<uint16_t, kSymbols> counts_{};
  std::array<uint16_t, kSymbols + 1> tree_{};  // 1-based: tree_[i] sums counts_ over (i - (i & -i), i]
  uint32_t total_ = 0;
  uint16_t increment_;
  uint16_t limit_;
};

using AdaptiveFrequencyModel = BasicAdaptiveFrequencyModel<256>;

}  // namespace oic
