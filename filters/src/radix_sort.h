#pragma once
// Stable LSD radix sort of (key, index) records: the octree build sorts millions of voxel codes, where
// std::sort's comparisons cost several times more. Stable, so equal keys keep their input order and
// the result is the same on every run.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace volchange::detail {

struct KeyedIndex {
  std::uint64_t key;
  std::uint32_t index;
};

/// Sorts \p records by key(record), of which only the low \p key_bits bits may be non-zero.
template <typename Record, typename Key>
void radixSortBy(std::vector<Record>& records, int key_bits, Key key) {
  // As few passes as digits of at most 12 bits allow (45-bit voxel codes: 4, not 5 of 11 bits), the
  // bits shared evenly among them; 4096 counters still sit in the first-level cache.
  constexpr int kMaxDigitBits = 12;
  const int passes = std::max(1, (key_bits + kMaxDigitBits - 1) / kMaxDigitBits);
  const int digit_bits = (key_bits + passes - 1) / passes;
  const std::size_t buckets = std::size_t{1} << digit_bits;
  std::vector<Record> buffer;
  for (int shift = 0; shift < key_bits; shift += digit_bits) {
    std::array<std::size_t, std::size_t{1} << kMaxDigitBits> counts;
    const auto offsets = counts.begin();
    std::fill(offsets, offsets + buckets, std::size_t{0});
    for (const auto& r : records) ++offsets[(key(r) >> shift) & (buckets - 1)];
    if (offsets[(records.empty() ? 0 : (key(records.front()) >> shift) & (buckets - 1))] == records.size())
      continue;  // every key has the same digit here: the pass would copy in order
    std::size_t sum = 0;
    for (auto o = offsets; o != offsets + buckets; ++o) {
      const std::size_t count = *o;
      *o = sum;
      sum += count;
    }
    // Allocated on the first pass that moves anything: a fresh buffer costs a page fault every 4 kB.
    buffer.resize(records.size());
    for (const auto& r : records) buffer[offsets[(key(r) >> shift) & (buckets - 1)]++] = r;
    records.swap(buffer);
  }
}

/// Sorts \p records by key; only the low \p key_bits bits of the keys may be non-zero.
inline void radixSort(std::vector<KeyedIndex>& records, int key_bits) {
  radixSortBy(records, key_bits, [](const KeyedIndex& r) { return r.key; });
}

}  // namespace volchange::detail
