#include "decoder/cm_logistic.h"

#include <algorithm>
#include <cstdlib>
#include <new>

namespace oic {
namespace {

// 4096 / (1 + e^(-x / 256)) at x = -2048 + 128 j, rounded (the knots of CmSquash; docs/bitstream.md §3,
// "Profile `cm` node data").
constexpr std::array<int, 33> kSquashKnots = {
    1,    2,    3,    6,    10,   16,   27,   45,   73,   120,  194,  310,  488,  747,  1101, 1546, 2047,
    2549, 2994, 3348, 3607, 3785, 3901, 3975, 4022, 4050, 4068, 4079, 4085, 4089, 4092, 4093, 4094};

constexpr int SquashOf(int x) {
  if (x > 2047) return 4095;
  if (x < -2047) return 1;
  const int w = x & 127;
  const int j = (x >> 7) + 16;
  return (kSquashKnots[static_cast<size_t>(j)] * (128 - w) + kSquashKnots[static_cast<size_t>(j) + 1] * w +
          64) >>
         7;
}

constexpr std::array<int32_t, 1024> MakeRates() {
  std::array<int32_t, 1024> rates{};
  for (int n = 0; n < 1024; ++n) rates[static_cast<size_t>(n)] = (1 << 17) / (2 * n + 3);
  return rates;
}

}  // namespace

int CmSquash(int x) { return SquashOf(x); }

const CmLogisticTables& CmTables() {
  // stretch(p) = the smallest x in [-2047, 2047] with squash(x) >= p, else 2047: squash is monotone, so one
  // sweep fills the table.
  static const CmLogisticTables tables = [] {
    CmLogisticTables t{};
    for (int x = -2047; x <= 2047; ++x)
      t.squash[static_cast<size_t>(x + 2047)] = static_cast<int16_t>(SquashOf(x));
    int x = -2047;
    for (int p = 0; p < 4096; ++p) {
      while (x < 2047 && SquashOf(x) < p) ++x;
      t.stretch[static_cast<size_t>(p)] = static_cast<int16_t>(x);
    }
    return t;
  }();
  return tables;
}

int CmStretch(int p) { return CmTables().Stretch(p < 0 ? 0 : (p > 4095 ? 4095 : p)); }

const std::array<int32_t, 1024> CmBitModels::kRate = MakeRates();

template <class T>
void* CmZeroTable<T>::Allocate(size_t bytes) {
  void* memory = std::calloc(bytes > 0 ? bytes : 1, 1);
  if (memory == nullptr) throw std::bad_alloc();
  return memory;
}

template <class T>
void CmZeroTable<T>::Release(void* p, size_t /*bytes*/) {
  std::free(p);
}

template class CmZeroTable<uint16_t>;
template class CmZeroTable<uint32_t>;

CmApm::CmApm(int contexts, int rate) : knots_(static_cast<size_t>(contexts) * 33), rate_(rate) {
  for (size_t j = 0; j < 33; ++j)
    initial_[j] = static_cast<uint16_t>(SquashOf((static_cast<int>(j) - 16) * 128) * 16);
}

}  // namespace oic
