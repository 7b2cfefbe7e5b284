#pragma once
// A map from ground cells (ix, iy) to small values, for the volume step's per-point lookups: every
// point of both clouds asks which cell it falls in and whether that cell is under the change.

#include "flat_key_table.h"

#include <cstddef>
#include <cstdint>
#include <utility>

namespace volchange::detail {

template <typename Value>
class CellTable {
 public:
  /// Room for \p expected cells at most half full; more may be inserted (the table grows).
  explicit CellTable(std::size_t expected = 0) : table_(expected) {}

  /// The value of cell (ix, iy), or nullptr.
  const Value* find(int ix, int iy) const { return table_.find(keyOf(ix, iy)); }

  /// The value of cell (ix, iy), inserted as \p initial when absent; .second tells whether it was.
  std::pair<Value*, bool> emplace(int ix, int iy, const Value& initial) { return table_.emplace(keyOf(ix, iy), initial); }

 private:
  /// (ix, iy) packed, one to one. The empty key is the cell (INT32_MIN, INT32_MIN): local coordinates
  /// in float over cells of a leaf never reach it.
  static std::uint64_t keyOf(int ix, int iy) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) | static_cast<std::uint32_t>(iy);
  }
  FlatKeyTable<Value, 0x8000000080000000ull, FibonacciSlot> table_;
};

}  // namespace volchange::detail
