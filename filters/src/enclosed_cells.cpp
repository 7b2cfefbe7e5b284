#include "enclosed_cells.h"

#include "cell_table.h"

#include <algorithm>
#include <cstdint>

namespace volchange::detail {

std::vector<std::pair<int, int>> enclosedCells(const std::vector<std::pair<int, int>>& cells, int max_width) {
  std::vector<std::pair<int, int>> enclosed;
  if (cells.empty() || max_width < 1) return enclosed;
  enum : std::uint8_t { kFootprint, kOutside, kEnclosed };
  CellTable<std::uint8_t> state(cells.size() * 2);
  for (const auto& [iy, ix] : cells) state.emplace(ix, iy, kFootprint);

  constexpr int kSteps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  std::vector<std::pair<int, int>> region, frontier;  // (ix, iy)
  for (const auto& [iy, ix] : cells)
    for (const auto& step : kSteps) {
      const int sx = ix + step[0], sy = iy + step[1];
      if (state.find(sx, sy)) continue;
      // The empty region through (sx, sy), grown until it is closed or no longer fits the square; a
      // region that escapes is marked outside as far as it was grown, which later growths stop at.
      region.assign(1, {sx, sy});
      frontier.assign(1, {sx, sy});
      state.emplace(sx, sy, kEnclosed);
      int x0 = sx, x1 = sx, y0 = sy, y1 = sy;
      bool escaped = false;
      while (!frontier.empty() && !escaped) {
        const auto [x, y] = frontier.back();
        frontier.pop_back();
        for (const auto& s : kSteps) {
          const int nx = x + s[0], ny = y + s[1];
          const auto [value, fresh] = state.emplace(nx, ny, kEnclosed);
          if (!fresh) {
            if (*value == kOutside) escaped = true;
            continue;
          }
          region.emplace_back(nx, ny);
          frontier.emplace_back(nx, ny);
          x0 = std::min(x0, nx), x1 = std::max(x1, nx), y0 = std::min(y0, ny), y1 = std::max(y1, ny);
          if (x1 - x0 >= max_width || y1 - y0 >= max_width) escaped = true;
        }
      }
      if (escaped)
        for (const auto& [x, y] : region) *state.emplace(x, y, kOutside).first = kOutside;
      else
        for (const auto& [x, y] : region) enclosed.emplace_back(y, x);
    }
  std::sort(enclosed.begin(), enclosed.end());
  return enclosed;
}

}  // namespace volchange::detail
