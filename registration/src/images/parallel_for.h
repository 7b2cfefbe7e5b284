#pragma once
// Runs fn(i) for i in [0, n) on up to `threads` threads. Each index is independent, so results do not
// depend on the thread count. Progress is reported from the calling thread only (callbacks need not be
// thread-safe); a Cancelled or any other exception stops the workers and is rethrown once they joined.

#include <volchange/common/progress.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace volchange::registration::detail {

inline void parallelFor(int n, int threads, const std::function<void(int)>& fn, const ProgressCallback& progress,
                        const std::string& stage) {
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](bool report) {
    for (;;) {
      const int i = next++;
      if (i >= n || stop) return;
      try {
        fn(i);
        ++done;
        if (report) reportProgress(progress, stage, static_cast<double>(done) / n);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, n); ++t) pool.emplace_back(work, false);
  work(true);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  reportProgress(progress, stage, 1.0);
}

}  // namespace volchange::registration::detail
