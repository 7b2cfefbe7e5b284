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

/// A key's slot among 2^bits: the product by 2^64 / phi, its top bits (Fibonacci hashing). Every bit of
/// the key reaches them in one multiplication: the ground cells' table, looked up several times per point
/// of both clouds (the finalizer below cost the volume stage 3% more instructions).
struct FibonacciSlot {
  static std::size_t of(std::uint64_t key, int bits) {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
  }
};

/// MurmurHash3's finalizer, its low bits: the 3-D cells' keys, whose fields are bit ranges far apart (a
/// product shifted by a fixed amount once left a packed key's high field out, and a row of cells probed
/// hundreds of slots).
struct MurmurSlot {
  static std::size_t of(std::uint64_t key, int bits) {
    key ^= key >> 33;
    key *= 0xff51afd7ed558ccdull;
    key ^= key >> 33;
    key *= 0xc4ceb9fe1a85ec53ull;
    return static_cast<std::size_t>(key ^ (key >> 33)) & ((std::size_t{1} << bits) - 1);
  }
};

/// \p kEmpty is a key that is never inserted; \p SlotOf maps a key to its first slot (FibonacciSlot, MurmurSlot).
template <typename Value, std::uint64_t kEmpty, typename SlotOf>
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
  std::size_t slotOf(std::uint64_t key) const { return SlotOf::of(key, bits_); }
  void rehash(std::size_t slots) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(slots, Slot{kEmpty, Value{}});
    mask_ = slots - 1;
    bits_ = 0;
    while ((std::size_t{1} << bits_) < slots) ++bits_;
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
  int bits_ = 0;  // slots = 2^bits_
  std::size_t size_ = 0;
};

}  // namespace volchange::detail
