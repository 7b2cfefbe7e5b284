#pragma once
// The most recently used values of an expensive function of an index (images read and resampled, depth
// maps read back from disk), so that memory stays bounded whatever the number of images. Thread-safe.

#include <cstddef>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <utility>

namespace volchange::dense {

template <typename T>
class LruCache {
 public:
  LruCache(std::size_t capacity, std::function<T(int)> load) : capacity_(capacity), load_(std::move(load)) {}

  std::shared_ptr<const T> get(int key) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto it = entries_.begin(); it != entries_.end(); ++it)
        if (it->first == key) {
          entries_.splice(entries_.begin(), entries_, it);
          return entries_.front().second;
        }
    }
    auto value = std::make_shared<const T>(load_(key));  // loaded outside the lock
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.emplace_front(key, value);
    while (entries_.size() > capacity_) entries_.pop_back();
    return value;
  }

 private:
  std::size_t capacity_;
  std::function<T(int)> load_;
  std::mutex mutex_;
  std::list<std::pair<int, std::shared_ptr<const T>>> entries_;  // most recent first
};

}  // namespace volchange::dense
