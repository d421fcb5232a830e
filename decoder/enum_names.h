// Names of an enum's values from one table in the enum's order: a name function is a line, not a switch.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace oic {

// names[i] names the value first + i; any other value gets `unknown`. Each caller static_asserts that its
// table covers the enum (a switch would have warned about a missing case).
template <class E, size_t N>
constexpr const char* EnumName(E value, const std::array<const char*, N>& names, const char* unknown,
                               int64_t first = 0) {
  const int64_t i = static_cast<int64_t>(value) - first;
  return i >= 0 && i < static_cast<int64_t>(N) ? names[static_cast<size_t>(i)] : unknown;
}

}  // namespace oic
