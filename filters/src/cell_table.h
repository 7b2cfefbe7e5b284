#pragma once
// A map from ground cells (ix, iy) to small values, for the volume step's per-point lookups: every
// point of both clouds asks which cell it falls in and whether that cell is under the change. A node
// per entry (std::unordered_map) cost a cache miss and a modulo per point; one flat array probed
// linearly costs one memory access.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace volchange::detail {

template <typename Value>
class CellTable {
 public:
  /// Room for \p expected cells at most half full; more may be inserted (the table grows).
  explicit CellTable(std::size_t expected = 0) { rehash(slotsFor(expected)); }

  /// The value of cell (ix, iy), or nullptr.
  const Value* find(int ix, int iy) const {
    const std::uint64_t key = keyOf(ix, iy);
    for (std::size_t s = slotOf(key);; s = (s + 1) & mask_) {
      if (slots_[s].key == key) return &slots_[s].value;
      if (slots_[s].key == kEmpty) return nullptr;
    }
  }

  /// The value of cell (ix, iy), inserted as \p initial when absent; .second tells whether it was.
  std::pair<Value*, bool> emplace(int ix, int iy, const Value& initial) {
    if (2 * (size_ + 1) > slots_.size()) rehash(2 * slots_.size());
    const std::uint64_t key = keyOf(ix, iy);
    std::size_t s = slotOf(key);
    for (; slots_[s].key != kEmpty; s = (s + 1) & mask_)
      if (slots_[s].key == key) return {&slots_[s].value, false};
    slots_[s] = {key, initial};
    ++size_;
    return {&slots_[s].value, true};
  }

 private:
  /// (ix, iy) packed, one to one. kEmpty is the cell (INT32_MIN, INT32_MIN): local coordinates in
  /// float over cells of a leaf never reach it.
  static std::uint64_t keyOf(int ix, int iy) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) | static_cast<std::uint32_t>(iy);
  }
  static constexpr std::uint64_t kEmpty = 0x8000000080000000ull;
  struct Slot {
    std::uint64_t key;
    Value value;
  };
  static std::size_t slotsFor(std::size_t n) {
    std::size_t slots = 16;
    while (slots < 2 * n) slots *= 2;
    return slots;
  }
  std::size_t slotOf(std::uint64_t key) const { return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_); }
  void rehash(std::size_t slots) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(slots, Slot{kEmpty, Value{}});
    mask_ = slots - 1;
    shift_ = 64;
    for (std::size_t n = slots; n > 1; n >>= 1) --shift_;
    size_ = 0;
    for (const Slot& slot : old)
      if (slot.key != kEmpty) {
        std::size_t s = slotOf(slot.key);
        while (slots_[s].key != kEmpty) s = (s + 1) & mask_;
        slots_[s] = slot;
        ++size_;
      }
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  int shift_ = 64;
  std::size_t size_ = 0;
};

}  // namespace volchange::detail
