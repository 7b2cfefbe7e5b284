// The volume step's two exact searches (filters/src) against brute force: the k nearest in 3D with the
// same squared distances and order, ties by index, and the nearest in the plane, ties by position.

#include "grid_neighbours.h"
#include "nearest_in_plane.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <random>

namespace volchange::detail {
namespace {

/// A wavy surface sampled at ~0.15 m, a few exact duplicates (ties) and far outliers (the rings give up).
std::vector<Eigen::Vector3f> surfacePoints(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 6000; ++i) {
    const float x = 12.0f * u(rng), y = 10.0f * u(rng);
    pts.emplace_back(x, y, 0.5f * std::sin(x) + (x > 6.0f ? 3.0f * u(rng) : 0.0f));  // a wall-like band too
  }
  for (int i = 0; i < 50; ++i) pts.push_back(pts[static_cast<std::size_t>(i) * 37]);
  for (int i = 0; i < 10; ++i) pts.emplace_back(40.0f * u(rng) - 20.0f, 40.0f * u(rng) - 20.0f, 15.0f * u(rng));
  return pts;
}

float squaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  float r = 0.0f;
  for (int i = 0; i < 3; ++i) r += (a[i] - b[i]) * (a[i] - b[i]);
  return r;
}

TEST(GridNeighbours, EveryPointsNearestAreTheBruteForceOnesWhateverTheThreads) {
  const auto pts = surfacePoints(5);
  const int k = 13;
  for (double hint : {0.5, 0.05, 3.0}) {  // the cell adapts to the density whatever the hint
    const GridNeighbours grid(pts, hint);
    // Every seventh point, in a shuffled order: rows follow the queries, the others stay candidates.
    std::vector<std::uint32_t> queries;
    for (std::uint32_t i = 0; i < pts.size(); i += 7) queries.push_back(i);
    std::shuffle(queries.begin(), queries.end(), std::mt19937(3));
    const auto found = grid.nearestOf(queries, k, 1);
    EXPECT_EQ(found.size(), queries.size() * k);
    std::vector<Neighbour> all(pts.size());
    for (std::size_t r = 0; r < queries.size(); ++r) {
      const std::size_t i = queries[r];
      for (std::size_t j = 0; j < pts.size(); ++j) all[j] = {squaredDistance(pts[i], pts[j]), static_cast<std::uint32_t>(j)};
      std::partial_sort(all.begin(), all.begin() + k, all.end());
      for (int a = 0; a < k; ++a) {
        ASSERT_EQ(found[r * k + a].index, all[a].index) << "point " << i << " neighbour " << a << " hint " << hint;
        ASSERT_EQ(found[r * k + a].d2, all[a].d2);
      }
    }
    const auto threaded = grid.nearestOf(queries, k, 3);
    for (std::size_t i = 0; i < found.size(); ++i) ASSERT_EQ(threaded[i].index, found[i].index);
  }
}

TEST(GridNeighbours, FewerPointsThanAsked) {
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {1, 0, 0}, {0, 3, 0}};
  const auto found = GridNeighbours(pts, 1.0).nearestOf({0, 1, 2}, 13, 1);
  ASSERT_EQ(found.size(), 9u);
  EXPECT_EQ(found[0].index, 0u);
  EXPECT_EQ(found[1].index, 1u);
  EXPECT_EQ(found[2].index, 2u);
  EXPECT_EQ(found[2 * 3 + 1].index, 0u);  // (0, 3, 0): (0, 0, 0) at 9 before (1, 0, 0) at 10
}

TEST(GridNeighbours, AGridExtendedByMorePointsFindsWhatAFreshOneFinds) {
  const auto pts = surfacePoints(11);
  const std::vector<Eigen::Vector3f> first(pts.begin(), pts.begin() + 4000);
  const GridNeighbours before(first, 0.15);
  // Points among the first ones' cells (merged into them), then beyond them too (the far outliers: rebuilt).
  for (std::size_t n : {std::size_t{5500}, pts.size()}) {
    const std::vector<Eigen::Vector3f> all(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(n));
    std::vector<std::uint32_t> queries(n);
    for (std::uint32_t i = 0; i < n; ++i) queries[i] = i;
    const auto extended = GridNeighbours(before, all, 0.15).nearestOf(queries, 13, 1);
    const auto fresh = GridNeighbours(all, 0.15).nearestOf(queries, 13, 1);
    ASSERT_EQ(extended.size(), fresh.size());
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      ASSERT_EQ(extended[i].index, fresh[i].index) << "entry " << i << " of " << n << " points";
      ASSERT_EQ(extended[i].d2, fresh[i].d2);
    }
  }
}

/// \p n points spread over the square [0, 3)^2 and 20 exact duplicates of them (ties).
std::vector<Eigen::Vector3d> squarePoints(std::uint32_t seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  for (int i = 0; i < 20; ++i) pts.push_back(pts[static_cast<std::size_t>(i) * (n / 30)]);
  return pts;
}

TEST(NearestInPlane, SameAnswerAsComparingEveryPoint) {
  std::vector<Eigen::Vector3d> pts = squarePoints(7, 400);
  pts.emplace_back(3.0 - 1e-12, 3.0 - 1e-12, 0.0);  // on the far border
  const NearestInPlane nearest(pts, 0.0, 0.0, 3.0);
  for (int b = 0; b < 64; ++b)
    for (int a = 0; a < 64; ++a) {
      const double x = (a + 0.5) * 3.0 / 64, y = (b + 0.5) * 3.0 / 64;
      double best = std::numeric_limits<double>::infinity();
      std::size_t best_i = 0;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const double d2 = (pts[i].x() - x) * (pts[i].x() - x) + (pts[i].y() - y) * (pts[i].y() - y);
        if (d2 < best) best = d2, best_i = i;
      }
      ASSERT_EQ(nearest.nearest(x, y), best_i) << x << " " << y;
    }
}

TEST(NearestInPlane, NearestAcceptedIsTheBruteForceOneWithinReach) {
  const std::vector<Eigen::Vector3d> pts = squarePoints(11, 300);
  const NearestInPlane nearest(pts, 0.0, 0.0, 3.0);
  // Accepts only points right of a line through the square (a wall seen from above).
  const auto right = [&](std::size_t i) { return pts[i].x() + 0.3 * pts[i].y() > 1.6; };
  int none = 0;
  for (double reach : {0.1, 0.4, 5.0})
    for (int b = 0; b < 32; ++b)
      for (int a = 0; a < 32; ++a) {
        const double x = (a + 0.5) * 3.0 / 32, y = (b + 0.5) * 3.0 / 32;
        std::optional<std::size_t> expected;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < pts.size(); ++i) {
          const double d2 = (pts[i].x() - x) * (pts[i].x() - x) + (pts[i].y() - y) * (pts[i].y() - y);
          if (d2 < best && d2 <= reach * reach && right(i)) best = d2, expected = i;
        }
        none += !expected;
        ASSERT_EQ(nearest.nearestAccepted(x, y, reach * reach, right), expected) << x << " " << y << " " << reach;
      }
  EXPECT_GT(none, 0);  // samples left of the line with nothing accepted in reach
}

}  // namespace
}  // namespace volchange::detail
