#include <volchange/registration/pair_selection.h>

#include <algorithm>
#include <numeric>
#include <set>

namespace volchange::registration {

namespace {
std::vector<int> nearest(const Eigen::Vector3d& c, const std::vector<Eigen::Vector3d>& others, int k, int skip) {
  std::vector<int> idx(others.size());
  std::iota(idx.begin(), idx.end(), 0);
  if (skip >= 0) idx.erase(idx.begin() + skip);
  const std::size_t n = std::min<std::size_t>(idx.size(), static_cast<std::size_t>(std::max(k, 0)));
  std::partial_sort(idx.begin(), idx.begin() + n, idx.end(), [&](int a, int b) {
    const double da = (others[a] - c).squaredNorm(), db = (others[b] - c).squaredNorm();
    return da != db ? da < db : a < b;
  });
  idx.resize(n);
  return idx;
}
}  // namespace

std::vector<std::pair<int, int>> nearestPairsWithin(const std::vector<Eigen::Vector3d>& centres, int neighbours) {
  std::set<std::pair<int, int>> pairs;
  for (int i = 0; i < static_cast<int>(centres.size()); ++i)
    for (int j : nearest(centres[i], centres, neighbours, i)) pairs.emplace(std::min(i, j), std::max(i, j));
  return {pairs.begin(), pairs.end()};
}

std::vector<std::pair<int, int>> nearestPairsAcross(const std::vector<Eigen::Vector3d>& from,
                                                    const std::vector<Eigen::Vector3d>& to, int neighbours) {
  std::set<std::pair<int, int>> pairs;
  for (int i = 0; i < static_cast<int>(from.size()); ++i)
    for (int j : nearest(from[i], to, neighbours, -1)) pairs.emplace(i, j);
  for (int j = 0; j < static_cast<int>(to.size()); ++j)
    for (int i : nearest(to[j], from, std::max(1, neighbours / 2), -1)) pairs.emplace(i, j);
  return {pairs.begin(), pairs.end()};
}

}  // namespace volchange::registration
