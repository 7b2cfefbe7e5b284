#pragma once
// A map from ground cells (ix, iy) to small values, for the volume step's per-point lookups: every
// point of both clouds asks which cell it falls in and whether that cell is under the change.

#include "flat_key_table.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace volchange::detail {

template <typename Value>
class CellTable {
 public:
  /// Room for \p expected cells at most half full; more may be inserted (the table grows).
  explicit CellTable(std::size_t expected = 0) : table_(expected) {}

  /// The value of cell (ix, iy), or nullptr.
  const Value* find(int ix, int iy) const { return table_.find(keyOf(ix, iy)); }

  /// find() for the cell of every point of a cloud, most of them in no cell of the table and many inside
  /// the cells' rectangle: those outside it, and those its presence bytes rule out (indexRectangle()),
  /// are rejected without the slot's cache miss. Not find() itself: the tests, inlined at every cell
  /// lookup of the heights, cost them 6% more instructions.
  const Value* findScreened(int ix, int iy) const {
    if (ix < x0_ || ix > x1_ || iy < y0_ || iy > y1_) return nullptr;
    if (!present_.empty() && !present_[static_cast<std::size_t>(iy - y0_) * width_ + (ix - x0_)]) return nullptr;
    return find(ix, iy);
  }

  /// The value of cell (ix, iy), inserted as \p initial when absent; .second tells whether it was.
  std::pair<Value*, bool> emplace(int ix, int iy, const Value& initial) {
    const auto inserted = table_.emplace(keyOf(ix, iy), initial);
    if (inserted.second) {
      cells_.emplace_back(ix, iy);
      const bool inside = ix >= x0_ && ix <= x1_ && iy >= y0_ && iy <= y1_;
      if (inside && !present_.empty()) present_[static_cast<std::size_t>(iy - y0_) * width_ + (ix - x0_)] = 1;
      if (!inside) present_.clear();
      x0_ = std::min(x0_, ix), x1_ = std::max(x1_, ix), y0_ = std::min(y0_, iy), y1_ = std::max(y1_, iy);
    }
    return inserted;
  }

  /// Keeps a byte per cell of the cells' rectangle, set where a cell is present, for findScreened() to reject
  /// most absent cells from that small array: when the table is filled and asked for every point of a
  /// cloud (a quarter of a megabyte for a 5M-point survey's cells, against megabytes of slots). Only
  /// while the rectangle holds at most kMaxRectanglePerCell times the cells (sparse changes over a large
  /// site keep the slots alone); a later cell outside the rectangle drops it.
  void indexRectangle() {
    constexpr std::size_t kMaxRectanglePerCell = 64;
    present_.clear();
    if (cells_.empty()) return;
    width_ = static_cast<std::size_t>(x1_ - x0_) + 1;
    const std::size_t area = width_ * (static_cast<std::size_t>(y1_ - y0_) + 1);
    if (area > kMaxRectanglePerCell * cells_.size()) return;
    present_.assign(area, 0);
    for (const auto& [ix, iy] : cells_) present_[static_cast<std::size_t>(iy - y0_) * width_ + (ix - x0_)] = 1;
  }


 private:
  /// (ix, iy) packed, one to one. The empty key is the cell (INT32_MIN, INT32_MIN): local coordinates
  /// in float over cells of a leaf never reach it.
  static std::uint64_t keyOf(int ix, int iy) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) | static_cast<std::uint32_t>(iy);
  }
  FlatKeyTable<Value, 0x8000000080000000ull, FibonacciSlot> table_;
  std::vector<std::pair<int, int>> cells_;  // (ix, iy), in the order inserted
  // The cells' bounding rectangle [x0, x1] x [y0, y1] (empty: x0 > x1) and its presence bytes, row by row.
  int x0_ = std::numeric_limits<int>::max(), x1_ = std::numeric_limits<int>::min();
  int y0_ = std::numeric_limits<int>::max(), y1_ = std::numeric_limits<int>::min();
  std::size_t width_ = 0;
  std::vector<std::uint8_t> present_;
};

}  // namespace volchange::detail
