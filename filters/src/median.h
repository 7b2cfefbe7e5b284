#pragma once
// The median the robust statistics of the filters use: the upper middle of an even count, by a
// partial sort of the caller's copy.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace volchange::detail {

/// The value at position size / 2 of \p v sorted; 0 when \p v is empty.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace volchange::detail
