// LSD radix sort by an unsigned key of at most `significant_bits` bits: the octree builder's sort of Morton
// codes (O(n) per 11-bit digit, stable). Digits every item shares are skipped.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace oic {

template <class T, class KeyOf>
void RadixSortBy(std::vector<T>& items, int significant_bits, KeyOf key_of) {
  constexpr int kDigitBits = 11;  // 2048 buckets: 5 passes for 48 bits, each histogram stays in L1
  constexpr size_t kBuckets = size_t{1} << kDigitBits;
  if (items.size() < 2 || significant_bits <= 0) return;
  std::vector<T> scratch(items.size());
  std::vector<size_t> histogram(kBuckets);
  for (int shift = 0; shift < significant_bits; shift += kDigitBits) {
    std::fill(histogram.begin(), histogram.end(), 0);
    for (const T& item : items) ++histogram[(key_of(item) >> shift) & (kBuckets - 1)];
    if (std::find(histogram.begin(), histogram.end(), items.size()) != histogram.end()) continue;
    size_t sum = 0;
    for (size_t& h : histogram) {
      const size_t count = h;
      h = sum;
      sum += count;
    }
    for (const T& item : items) scratch[histogram[(key_of(item) >> shift) & (kBuckets - 1)]++] = item;
    items.swap(scratch);
  }
}

}  // namespace oic
