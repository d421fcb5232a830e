// The integer logistic arithmetic of the `cm` profile (docs/bitstream.md §3, "Profile `cm` node data"):
// squash and stretch, the adaptive bit models, the mixer and the adaptive probability map. Probabilities are
// of a 1, in units of 2^-12 (bit models keep 22 bits); the logistic domain ("stretch") is ln(p / (1 - p)) in
// units of 1/256, clamped to [-2047, 2047]. Every operation is on integers, so every build computes the same
// bits.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace oic {

// 4096 / (1 + e^(-x / 256)) for x in [-2047, 2047], interpolated between 33 fixed knots (x = -2048 + 128 j).
int CmSquash(int x);
// The inverse of CmSquash on [0, 4095]: the smallest x in [-2047, 2047] whose squash reaches p.
int CmStretch(int p);

// Both as tables, built once: the hot loop's form of CmSquash and CmStretch.
struct CmLogisticTables {
  std::array<int16_t, 4095> squash;   // squash[x + 2047]
  std::array<int16_t, 4096> stretch;  // stretch[p]
  int Squash(int x) const { return squash[static_cast<size_t>(x + 2047)]; }
  int Stretch(int p) const { return stretch[static_cast<size_t>(p)]; }
};
const CmLogisticTables& CmTables();

// Population count without a library call on CPUs that lack the instruction (x86-64's baseline).
inline int CmPopcount(uint32_t v) {
  v = v - ((v >> 1) & 0x55555555u);
  v = (v & 0x33333333u) + ((v >> 2) & 0x33333333u);
  return static_cast<int>((((v + (v >> 4)) & 0x0F0F0F0Fu) * 0x01010101u) >> 24);
}

// A table of `count` zero-initialised T from calloc: fresh large blocks come as zero pages the system maps
// when first touched (a decode that stops early pays only for the entries it reaches), and blocks the
// allocator reuses are cleared without a page fault.
template <class T>
class CmZeroTable {
 public:
  explicit CmZeroTable(size_t count) : count_(count), data_(static_cast<T*>(Allocate(count * sizeof(T)))) {}
  ~CmZeroTable() { Release(data_, count_ * sizeof(T)); }
  CmZeroTable(const CmZeroTable&) = delete;
  CmZeroTable& operator=(const CmZeroTable&) = delete;
  CmZeroTable(CmZeroTable&& other) noexcept : count_(other.count_), data_(other.data_) {
    other.data_ = nullptr;
    other.count_ = 0;
  }
  CmZeroTable& operator=(CmZeroTable&&) = delete;
  T& operator[](size_t i) { return data_[i]; }
  const T& operator[](size_t i) const { return data_[i]; }

 private:
  static void* Allocate(size_t bytes);  // throws std::bad_alloc
  static void Release(void* p, size_t bytes);
  size_t count_;
  T* data_;
};

// An adaptive probability with a hit count in one word: the probability (22 bits, of a 1) XOR 2^21 over a
// 10-bit count, so that the zero word is the initial state (p = 1/2, count 0) and a table starts as zero
// pages. Each update moves the probability towards the bit by 1 / (count + 1.5) (the first updates average,
// later ones track), the count stopping at `limit`.
class CmBitModels {
 public:
  CmBitModels(int index_bits, int count_limit)
      : entries_(size_t{1} << index_bits), limit_(static_cast<uint32_t>(count_limit)) {}
  uint32_t& at(size_t index) { return entries_[index]; }
  static uint32_t P22(uint32_t entry) { return (entry >> 10) ^ kHalf; }
  static int P12(uint32_t entry) { return static_cast<int>(P22(entry) >> 10); }
  static uint32_t Count(uint32_t entry) { return entry & 1023u; }
  void Update(uint32_t& entry, int bit) const {
    const uint32_t count = Count(entry);
    const int64_t p22 = P22(entry);
    const int64_t target = bit ? (int64_t{1} << 22) - 1 : 0;
    const int64_t moved = p22 + (((target - p22) * kRate[count]) >> 16);
    entry = ((static_cast<uint32_t>(moved) ^ kHalf) << 10) | (count < limit_ ? count + 1 : count);
  }

  static constexpr uint32_t kHalf = uint32_t{1} << 21;
  static const std::array<int32_t, 1024> kRate;  // floor(2^17 / (2 n + 3))

 private:
  CmZeroTable<uint32_t> entries_;
  uint32_t limit_;
};

// Logistic mixing: p = squash(sum_i w_i s_i / 2^16) with weights chosen by a small context and trained
// online towards the coded bit.
class CmMixer {
 public:
  static constexpr int kInputs = 10;
  CmMixer(int weight_sets, int32_t initial_weight, int learning_rate)
      : weights_(static_cast<size_t>(weight_sets) * kInputs, initial_weight), rate_(learning_rate) {}

  // inputs[kInputs] in [-2047, 2047]; returns the mixed stretch, clamped, and remembers the set.
  int Mix(const int* inputs, int set, const CmLogisticTables& tables) {
    int32_t* w = &weights_[static_cast<size_t>(set) * kInputs];
    int64_t dot = 0;
    for (int i = 0; i < kInputs; ++i) dot += int64_t{w[i]} * inputs[i];
    int x = static_cast<int>(dot >> 16);
    x = x < -2047 ? -2047 : (x > 2047 ? 2047 : x);
    set_ = set;
    inputs_ = inputs;
    p_ = tables.Squash(x);
    return x;
  }
  int p() const { return p_; }
  void Update(int bit) {
    int32_t* w = &weights_[static_cast<size_t>(set_) * kInputs];
    const int64_t error = int64_t{(bit << 12) - p_} * rate_;
    for (int i = 0; i < kInputs; ++i) {
      int64_t v = w[i] + ((inputs_[i] * error + (1 << 13)) >> 14);
      v = v < -kWeightLimit ? -kWeightLimit : (v > kWeightLimit ? kWeightLimit : v);
      w[i] = static_cast<int32_t>(v);
    }
  }

  static constexpr int64_t kWeightLimit = int64_t{1} << 22;

 private:
  std::vector<int32_t> weights_;
  int rate_;
  int set_ = 0;
  const int* inputs_ = nullptr;
  int p_ = 2048;
};

// An adaptive probability map (secondary estimation): 33 knots per context over the stretch domain, knot j
// starting at 16 squash(128 (j - 16)); the output interpolates the two knots around the input, and the nearer
// knot learns the bit. Knots are kept XOR their initial value, so the table starts as zero pages.
class CmApm {
 public:
  CmApm(int contexts, int rate);
  int Refine(int stretch, int context) {
    const int s = stretch + 2048;  // [1, 4095]
    const int weight = s & 127;
    const size_t j = static_cast<size_t>(s >> 7);
    index_ = static_cast<size_t>(context) * 33 + j;
    const int p = (Knot(index_, j) * (128 - weight) + Knot(index_ + 1, j + 1) * weight) >> 11;
    if (weight >= 64) {
      ++index_;
      knot_ = j + 1;
    } else {
      knot_ = j;
    }
    return p;
  }
  void Update(int bit) {
    const int target = bit ? 65535 : 0;
    const int knot = Knot(index_, knot_);
    knots_[index_] = static_cast<uint16_t>((knot + ((target - knot) >> rate_)) ^ initial_[knot_]);
  }

 private:
  int Knot(size_t index, size_t j) const { return knots_[index] ^ initial_[j]; }
  std::array<uint16_t, 33> initial_{};
  CmZeroTable<uint16_t> knots_;
  int rate_;
  size_t index_ = 0;
  size_t knot_ = 0;
};

}  // namespace oic
