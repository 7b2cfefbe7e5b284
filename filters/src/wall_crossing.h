#pragma once
// Whether the straight way between two places of a ground cell crosses a wall of one date: the volume
// step gives each sample of a cell the height of its nearest surface point, and where that date has a
// hole on the sample's side of a wall (the ground at a facade's foot, the slab by a removed storey's
// wall), the nearest point is on the other side of the wall: the roof for a ground sample, the ground
// for a slab sample. A wall, seen from above, is a line of its points: a fine grid of the squares that
// hold wall points tells whether a way passes over one.

#include "floor_to_int.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace volchange::detail {

class WallCrossing {
 public:
  /// A grid of squares of edge \p step over [x0, x0 + side) x [y0, y0 + side).
  WallCrossing(double x0, double y0, double side, double step)
      : x0_(x0), y0_(y0), step_(step), n_(std::max(1, static_cast<int>(std::ceil(side / step)))),
        wall_(static_cast<std::size_t>(n_) * n_, 0) {}

  void addWallPoint(double x, double y) {
    const int i = square(x, x0_), j = square(y, y0_);
    if (i >= 0 && j >= 0 && i < n_ && j < n_) {
      wall_[static_cast<std::size_t>(j) * n_ + i] = 1;
      any_ = true;
    }
  }
  bool empty() const { return !any_; }

  /// Whether the way from (ax, ay) to (bx, by) passes over a wall square; the square of (ax, ay) itself
  /// does not count (a sample on the wall's line belongs to either side). Walked in half squares, so
  /// that no square it passes over is stepped across.
  bool crosses(double ax, double ay, double bx, double by) const {
    if (!any_) return false;
    const int ai = square(ax, x0_), aj = square(ay, y0_);
    const double length = std::sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));  // no overflow to guard
    const int steps = static_cast<int>(std::ceil(2.0 * length / step_));
    for (int k = 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      const int i = square(ax + t * (bx - ax), x0_), j = square(ay + t * (by - ay), y0_);
      if ((i == ai && j == aj) || i < 0 || j < 0 || i >= n_ || j >= n_) continue;
      if (wall_[static_cast<std::size_t>(j) * n_ + i]) return true;
    }
    return false;
  }

 private:
  int square(double v, double v0) const { return floorToInt((v - v0) / step_); }

  double x0_, y0_, step_;
  int n_;
  std::vector<std::uint8_t> wall_;
  bool any_ = false;
};

}  // namespace volchange::detail
