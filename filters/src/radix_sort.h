#pragma once
// Stable LSD radix sort of (key, index) records: the octree build sorts millions of voxel codes, where
// std::sort's comparisons cost several times more. Stable, so equal keys keep their input order and
// the result is the same on every run.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace volchange::detail {

struct KeyedIndex {
  std::uint64_t key;
  std::uint32_t index;
};

/// Sorts \p records by key; only the low \p key_bits bits of the keys may be non-zero.
inline void radixSort(std::vector<KeyedIndex>& records, int key_bits) {
  constexpr int kDigitBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
  std::vector<KeyedIndex> buffer(records.size());
  for (int shift = 0; shift < key_bits; shift += kDigitBits) {
    std::array<std::size_t, kBuckets> offsets{};
    for (const auto& r : records) ++offsets[(r.key >> shift) & (kBuckets - 1)];
    if (offsets[(records.empty() ? 0 : (records.front().key >> shift) & (kBuckets - 1))] == records.size())
      continue;  // every key has the same digit here: the pass would copy in order
    std::size_t sum = 0;
    for (auto& o : offsets) {
      const std::size_t count = o;
      o = sum;
      sum += count;
    }
    for (const auto& r : records) buffer[offsets[(r.key >> shift) & (kBuckets - 1)]++] = r;
    records.swap(buffer);
  }
}

}  // namespace volchange::detail
