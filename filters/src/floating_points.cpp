#include "floating_points.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace volchange::detail {

namespace {
// A cell of edge `link`, packed in 21 bits an axis (offset so that negative cells stay apart).
std::uint64_t cellKey(const Eigen::Array3i& c) {
  constexpr std::int64_t kOffset = 1 << 20;
  const auto field = [](std::int64_t v) { return static_cast<std::uint64_t>((v + kOffset) & 0x1fffff); };
  return field(c.x()) | (field(c.y()) << 21) | (field(c.z()) << 42);
}
Eigen::Array3i cellFromKey(std::uint64_t key) {
  constexpr std::int64_t kOffset = 1 << 20;
  const auto field = [&](int shift) { return static_cast<int>(static_cast<std::int64_t>((key >> shift) & 0x1fffff) - kOffset); };
  return {field(0), field(21), field(42)};
}
}  // namespace

std::size_t dropFloatingChanges(const std::vector<Eigen::Vector3f>& points, std::vector<std::uint8_t>& changed, float link,
                                float min_extent) {
  if (!(link > 0.0f) || !(min_extent > 0.0f) || points.empty()) return 0;
  if (std::none_of(changed.begin(), changed.end(), [](std::uint8_t f) { return f != 0; })) return 0;
  const auto cellOf = [&](const Eigen::Vector3f& p) { return Eigen::Array3i((p / link).array().floor().cast<int>()); };
  // An exploration stops once it spans min_extent, so every point it looks at lies within min_extent +
  // link of its seed along each axis, in the blocks of that edge by the seed's: only the points of the
  // blocks by a changed point's are indexed.
  const float block = min_extent + link;
  const auto blockOf = [&](const Eigen::Vector3f& p) { return Eigen::Array3i((p / block).array().floor().cast<int>()); };
  std::vector<std::uint64_t> changed_blocks;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (changed[i]) changed_blocks.push_back(cellKey(blockOf(points[i])));
  std::sort(changed_blocks.begin(), changed_blocks.end());
  changed_blocks.erase(std::unique(changed_blocks.begin(), changed_blocks.end()), changed_blocks.end());
  std::unordered_set<std::uint64_t> near_change;
  for (const std::uint64_t key : changed_blocks) {
    const Eigen::Array3i b = cellFromKey(key);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) near_change.insert(cellKey(b + Eigen::Array3i(dx, dy, dz)));
  }
  // Those points by cell: a sorted order and each cell's range in it.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_cell;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (near_change.count(cellKey(blockOf(points[i]))))
      by_cell.emplace_back(cellKey(cellOf(points[i])), static_cast<std::uint32_t>(i));
  std::sort(by_cell.begin(), by_cell.end());
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells;
  for (std::size_t b = 0; b < by_cell.size();) {
    std::size_t e = b + 1;
    while (e < by_cell.size() && by_cell[e].first == by_cell[b].first) ++e;
    cells.emplace(by_cell[b].first, std::pair{static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(e)});
    b = e;
  }
  enum : std::uint8_t { kUnknown = 0, kSurface = 1, kFloating = 2, kQueued = 3 };
  std::vector<std::uint8_t> state(points.size(), kUnknown);
  std::vector<std::uint32_t> reached;
  const float link2 = link * link;
  std::size_t cleared = 0;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (!changed[seed] || state[seed] != kUnknown) continue;
    // Breadth first from the seed; `reached` is the queue and, at the end, the component explored.
    reached.assign(1, static_cast<std::uint32_t>(seed));
    state[seed] = kQueued;
    Eigen::Vector3f lo = points[seed], hi = points[seed];
    bool surface = false;
    for (std::size_t q = 0; q < reached.size() && !surface; ++q) {
      const Eigen::Vector3f& p = points[reached[q]];
      const Eigen::Array3i c = cellOf(p);
      for (int dx = -1; dx <= 1 && !surface; ++dx)
        for (int dy = -1; dy <= 1 && !surface; ++dy)
          for (int dz = -1; dz <= 1 && !surface; ++dz) {
            const auto it = cells.find(cellKey(c + Eigen::Array3i(dx, dy, dz)));
            if (it == cells.end()) continue;
            for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
              const std::uint32_t n = by_cell[k].second;
              if (state[n] == kQueued || (points[n] - p).squaredNorm() >= link2) continue;
              if (state[n] == kSurface) {
                surface = true;
                break;
              }
              state[n] = kQueued;  // kFloating cannot be reached: it would have joined that component
              reached.push_back(n);
              lo = lo.cwiseMin(points[n]);
              hi = hi.cwiseMax(points[n]);
              if ((hi - lo).maxCoeff() >= min_extent) {
                surface = true;
                break;
              }
            }
          }
    }
    for (const std::uint32_t i : reached) {
      state[i] = surface ? kSurface : kFloating;
      if (!surface && changed[i]) changed[i] = 0, ++cleared;
    }
  }
  return cleared;
}

}  // namespace volchange::detail
