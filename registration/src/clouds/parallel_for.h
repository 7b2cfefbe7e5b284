#pragma once
// A static split of [0, n) over the machine's cores. Each index writes only its own output slot, so
// results are identical whatever the thread count.

#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace volchange::registration::detail {

template <typename Fn>
void parallelFor(std::size_t n, Fn&& fn) {
  const std::size_t threads =
      std::max<std::size_t>(1, std::min<std::size_t>(std::thread::hardware_concurrency(), n / 512 + 1));
  if (threads == 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::vector<std::thread> pool;
  const std::size_t chunk = (n + threads - 1) / threads;
  for (std::size_t t = 0; t < threads; ++t) {
    const std::size_t begin = t * chunk, end = std::min(n, begin + chunk);
    pool.emplace_back([begin, end, &fn] {
      for (std::size_t i = begin; i < end; ++i) fn(i);
    });
  }
  for (auto& th : pool) th.join();
}

}  // namespace volchange::registration::detail
