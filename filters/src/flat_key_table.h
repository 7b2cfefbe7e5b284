#pragma once
// An open-addressing map from 64-bit keys to small values, one flat array probed linearly: the cell
// indexes of the volume step and of the neighbour searches, looked up once or more per point. A node
// per entry (std::unordered_map) costs a cache miss and a modulo per lookup; a slot here costs one
// memory access.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace volchange::detail {

/// \p kEmpty is a key that is never inserted.
template <typename Value, std::uint64_t kEmpty>
class FlatKeyTable {
 public:
  /// Room for \p expected keys at most half full; more may be inserted (the table grows).
  explicit FlatKeyTable(std::size_t expected = 0) { rehash(slotsFor(expected)); }

  /// The value of \p key, or nullptr.
  const Value* find(std::uint64_t key) const {
    for (std::size_t s = slotOf(key);; s = (s + 1) & mask_) {
      if (slots_[s].key == key) return &slots_[s].value;
      if (slots_[s].key == kEmpty) return nullptr;
    }
  }

  /// The value of \p key, inserted as \p initial when absent; .second tells whether it was.
  std::pair<Value*, bool> emplace(std::uint64_t key, const Value& initial) {
    if (2 * (size_ + 1) > slots_.size()) rehash(2 * slots_.size());
    std::size_t s = slotOf(key);
    for (; slots_[s].key != kEmpty; s = (s + 1) & mask_)
      if (slots_[s].key == key) return {&slots_[s].value, false};
    slots_[s] = {key, initial};
    ++size_;
    return {&slots_[s].value, true};
  }

  std::size_t size() const { return size_; }

 private:
  struct Slot {
    std::uint64_t key;
    Value value;
  };
  static std::size_t slotsFor(std::size_t n) {
    std::size_t slots = 16;
    while (slots < 2 * n) slots *= 2;
    return slots;
  }
  /// MurmurHash3's finalizer, its low bits: every bit of the key reaches them (a product shifted by a
  /// fixed amount once left a packed key's high field out, and a row of cells probed hundreds of slots).
  std::size_t slotOf(std::uint64_t key) const {
    key ^= key >> 33;
    key *= 0xff51afd7ed558ccdull;
    key ^= key >> 33;
    key *= 0xc4ceb9fe1a85ec53ull;
    return static_cast<std::size_t>(key ^ (key >> 33)) & mask_;
  }
  void rehash(std::size_t slots) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(slots, Slot{kEmpty, Value{}});
    mask_ = slots - 1;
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
  std::size_t size_ = 0;
};

}  // namespace volchange::detail
