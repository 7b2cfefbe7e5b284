#pragma once
/// \file
/// The one loop every stage runs on several threads.
///
/// [0, n) is cut into chunks of a fixed size that does not depend on the thread count, the threads take
/// chunks in turn, and each body writes only its own elements: results are identical whatever the number
/// of threads. Progress is reported from the calling thread only (callbacks need not be thread-safe); an
/// exception in any chunk (volchange::Cancelled included) stops the others and is rethrown once they joined.

#include <volchange/common/progress.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace volchange {

/// \p requested threads, or the machine's cores when \p requested <= 0.
inline int resolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

/// Calls body(begin, end) on chunks of \p chunk indices of [0, n), on up to resolveThreads(threads)
/// threads. With \p progress, reports the fraction of chunks done under \p stage.
template <typename Body>
void parallelFor(std::size_t n, std::size_t chunk, int threads, const Body& body,
                 const ProgressCallback& progress = {}, const std::string& stage = {}) {
  if (n == 0) return;
  chunk = std::max<std::size_t>(chunk, 1);
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const int workers = static_cast<int>(std::min<std::size_t>(chunks, static_cast<std::size_t>(resolveThreads(threads))));
  std::atomic<std::size_t> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&](bool report) {
    for (std::size_t c; (c = next.fetch_add(1)) < chunks;) {
      try {
        body(c * chunk, std::min(n, (c + 1) * chunk));
        const std::size_t finished = ++done;
        if (report && progress) reportProgress(progress, stage, static_cast<double>(finished) / chunks);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = chunks;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(work, false);
  work(true);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (progress) reportProgress(progress, stage, 1.0);
}

/// Calls fn(i) for every i in [0, n), \p chunk indices at a time (see parallelFor).
template <typename Fn>
void parallelForEach(std::size_t n, std::size_t chunk, int threads, const Fn& fn, const ProgressCallback& progress = {},
                     const std::string& stage = {}) {
  parallelFor(
      n, chunk, threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) fn(i);
      },
      progress, stage);
}

}  // namespace volchange
