// The volume step's wall test (filters/src/wall_crossing.h) against the plain walk it shortcuts: the
// same answer for every way, prepared or not, on walls with gaps, ends and corners; which places lie on a
// wall's line.

#include "wall_crossing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

namespace volchange::detail {
namespace {

/// The walk in half squares, one step at a time with its divisions: what crosses() must answer.
bool walkedCrosses(const std::vector<std::pair<double, double>>& walls, double x0, double y0, double side, double step,
                   double ax, double ay, double bx, double by) {
  const int n = std::max(1, static_cast<int>(std::ceil(side / step)));
  std::vector<std::uint8_t> wall(static_cast<std::size_t>(n) * n, 0);
  const auto square = [&](double v, double v0) { return static_cast<int>(std::floor((v - v0) / step)); };
  for (const auto& [x, y] : walls) {
    const int i = square(x, x0), j = square(y, y0);
    if (i >= 0 && j >= 0 && i < n && j < n) wall[static_cast<std::size_t>(j) * n + i] = 1;
  }
  const int ai = square(ax, x0), aj = square(ay, y0);
  const double length = std::sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
  const int steps = static_cast<int>(std::ceil(2.0 * length / step));
  for (int k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    const int i = square(ax + t * (bx - ax), x0), j = square(ay + t * (by - ay), y0);
    if ((i == ai && j == aj) || i < 0 || j < 0 || i >= n || j >= n) continue;
    if (wall[static_cast<std::size_t>(j) * n + i]) return true;
  }
  return false;
}

/// Wall points along an L (a corner), a line with a gap, and scattered specks, over [x0, x0 + side)^2.
std::vector<std::pair<double, double>> wallPoints(std::mt19937& rng, double x0, double y0, double side) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<double, double>> pts;
  for (int k = 0; k < 400; ++k) {
    const double t = u(rng);
    pts.emplace_back(x0 + side * (0.2 + 0.5 * t), y0 + side * 0.3);  // the L's foot
    pts.emplace_back(x0 + side * 0.7, y0 + side * (0.3 + 0.6 * t));  // the L's leg
    if (t < 0.45 || t > 0.55) pts.emplace_back(x0 + side * t, y0 + side * (0.1 + 0.8 * t));  // a diagonal, gap in the middle
  }
  for (int k = 0; k < 6; ++k) pts.emplace_back(x0 + side * u(rng), y0 + side * u(rng));
  return pts;
}

TEST(WallCrossing, SameAnswerAsTheWalkPreparedOrNot) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.05, 1.05);  // some ways end just outside the grid
  int crossing = 0, clear = 0;
  for (const double step : {0.01, 0.037, 0.1}) {
    const double x0 = 1234.5, y0 = -87.25, side = 3.0;
    const auto walls = wallPoints(rng, x0, y0, side);
    WallCrossing plain(x0, y0, side, step), prepared(x0, y0, side, step);
    for (const auto& [x, y] : walls) plain.addWallPoint(x, y), prepared.addWallPoint(x, y);
    prepared.prepare();
    for (int k = 0; k < 20000; ++k) {
      double ax = x0 + side * u(rng), ay = y0 + side * u(rng), bx = x0 + side * u(rng), by = y0 + side * u(rng);
      if (k % 4 == 0) ax = x0 + step * std::round((ax - x0) / step);  // on a square's edge
      if (k % 8 == 1) bx = ax, by = ay + 0.25 * step;                  // a short way
      const bool expected = walkedCrosses(walls, x0, y0, side, step, ax, ay, bx, by);
      (expected ? crossing : clear) += 1;
      ASSERT_EQ(plain.crosses(ax, ay, bx, by), expected) << ax << " " << ay << " " << bx << " " << by << " " << step;
      ASSERT_EQ(prepared.crosses(ax, ay, bx, by), expected) << ax << " " << ay << " " << bx << " " << by << " " << step;
    }
  }
  EXPECT_GT(crossing, 10000);  // both answers well represented
  EXPECT_GT(clear, 10000);
}

TEST(WallCrossing, NoWallNoCrossing) {
  WallCrossing walls(0.0, 0.0, 1.0, 0.1);
  walls.addWallPoint(5.0, 5.0);  // outside: ignored
  EXPECT_TRUE(walls.empty());
  EXPECT_FALSE(walls.crosses(0.05, 0.05, 0.95, 0.95));
}

TEST(WallCrossing, OnWallIsTheSquaresThatHoldWallPoints) {
  // A wall along x = 0.52: its squares are [0.5, 0.6) in x; the samples there take the points off it.
  WallCrossing walls(0.0, 0.0, 1.0, 0.1);
  for (int k = 0; k < 10; ++k) walls.addWallPoint(0.52, 0.05 + 0.1 * k);
  for (int k = 0; k < 10; ++k) {
    const double y = 0.05 + 0.1 * k;
    EXPECT_TRUE(walls.onWall(0.5, y));
    EXPECT_TRUE(walls.onWall(0.59, y));
    EXPECT_FALSE(walls.onWall(0.49, y));
    EXPECT_FALSE(walls.onWall(0.61, y));
  }
  EXPECT_FALSE(walls.onWall(0.55, -0.05));  // outside the grid
  EXPECT_FALSE(walls.onWall(0.55, 1.05));
  EXPECT_FALSE(WallCrossing(0.0, 0.0, 1.0, 0.1).onWall(0.5, 0.5));  // no wall at all
}

}  // namespace
}  // namespace volchange::detail
