#pragma once
// std::floor to an int for the volume step's lattices (ground cells, sample buckets, wall squares):
// without SSE4.1 (the default x86-64 target) std::floor is a library call, and every point and every
// area sample asks for two.

namespace volchange::detail {

/// floor(v) for |v| < 2^31 (as static_cast<int>(std::floor(v))).
inline int floorToInt(double v) {
  const int t = static_cast<int>(v);
  return t - (v < t);
}

}  // namespace volchange::detail
