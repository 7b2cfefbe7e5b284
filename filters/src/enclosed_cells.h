#pragma once
// The holes of the change's ground footprint. Where one date saw nothing of a surface that went (an
// occlusion hole in a removed roof), the detector has no changed point there, and the cells under the
// change have a hole although the change all around says the roof went. The volume step measures such
// cells like any cell under the change: a date with no surface there takes its height from the rings
// around, one with a surface of its own measures it (an unchanged pillar in a cleared area adds nothing).

#include <utility>
#include <vector>

namespace volchange::detail {

/// The empty cells that \p cells enclose: each 4-connected region of cells not in \p cells that fits in
/// a square of \p max_width cells (a region reaching farther, the outside included, is not a hole).
/// \p cells and the result are (iy, ix) pairs; the result is sorted.
std::vector<std::pair<int, int>> enclosedCells(const std::vector<std::pair<int, int>>& cells, int max_width);

}  // namespace volchange::detail
