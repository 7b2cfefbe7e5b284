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
      wall_[index(i, j)] = 1;
      any_ = true;
    }
  }
  bool empty() const { return !any_; }

  /// Whether (x, y) lies in a square that holds wall points: on a wall's line, seen from above.
  bool onWall(double x, double y) const {
    if (!any_) return false;
    const int i = square(x, x0_), j = square(y, y0_);
    return i >= 0 && j >= 0 && i < n_ && j < n_ && wall_[index(i, j)];
  }

  /// Labels the 8-connected regions of the squares free of walls, once every wall point is in: crosses()
  /// then answers a way that ends in a region its start does not touch without walking it.
  void prepare() {
    region_.assign(wall_.size(), kNone);
    std::vector<std::uint32_t> open;
    std::uint32_t regions = 0;
    for (std::size_t seed = 0; seed < wall_.size(); ++seed) {
      if (wall_[seed] || region_[seed] != kNone) continue;
      region_[seed] = regions;
      open.assign(1, static_cast<std::uint32_t>(seed));
      while (!open.empty()) {
        const int i = static_cast<int>(open.back() % n_), j = static_cast<int>(open.back() / n_);
        open.pop_back();
        for (int y = std::max(0, j - 1); y <= std::min(n_ - 1, j + 1); ++y)
          for (int x = std::max(0, i - 1); x <= std::min(n_ - 1, i + 1); ++x) {
            const std::size_t q = index(x, y);
            if (!wall_[q] && region_[q] == kNone) region_[q] = regions, open.push_back(static_cast<std::uint32_t>(q));
          }
      }
      ++regions;
    }
  }
  bool prepared() const { return !region_.empty(); }

  /// What the ways from one place share: its square and, once prepared, the regions that square
  /// touches (its own, or those around a wall square). A sample tries many ways from where it is.
  struct Start {
    double x = 0.0, y = 0.0;
    int i = 0, j = 0;
    int regions = -1;  // how many of touched are set; -1: no shortcut (not prepared, or on the border)
    std::uint32_t touched[9] = {};
  };
  Start start(double ax, double ay) const {
    Start a;
    a.x = ax, a.y = ay;
    if (!any_) return a;  // crosses() needs nothing more
    a.i = square(ax, x0_), a.j = square(ay, y0_);
    if (!prepared() || !interior(a.i, a.j)) return a;
    a.regions = 0;
    for (int y = a.j - 1; y <= a.j + 1; ++y)
      for (int x = a.i - 1; x <= a.i + 1; ++x) {
        const std::size_t q = index(x, y);
        // A free start touches its own region only (its free neighbours are in it).
        const bool counts = wall_[index(a.i, a.j)] ? !wall_[q] : (x == a.i && y == a.j);
        if (counts && std::find(a.touched, a.touched + a.regions, region_[q]) == a.touched + a.regions)
          a.touched[a.regions++] = region_[q];
      }
    return a;
  }

  /// Whether the way from \p a to (bx, by) passes over a wall square; the square of a itself does not
  /// count (a sample on the wall's line belongs to either side). Walked in half squares, so that no
  /// square it passes over is stepped across.
  bool crosses(const Start& a, double bx, double by) const {
    if (!any_) return false;
    const double ax = a.x, ay = a.y;
    if (a.regions >= 0) {
      // The walk's squares follow one another 8-connected (at most half a square per step), inside the
      // grid when both ends are inside its border, and on no wall square but the start's until it meets
      // one: a way that ends on a wall square, or in a region of the free squares that the start's
      // square does not touch, meets a wall.
      const int ei = square(ax + (bx - ax), x0_), ej = square(ay + (by - ay), y0_);  // the last step's (t = 1)
      if (interior(ei, ej) && (ei != a.i || ej != a.j)) {
        const std::size_t e = index(ei, ej);
        if (wall_[e] || std::find(a.touched, a.touched + a.regions, region_[e]) == a.touched + a.regions) return true;
      }
    }
    const double length = std::sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));  // no overflow to guard
    const int steps = static_cast<int>(std::ceil(2.0 * length / step_));
    for (int k = 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      const int i = square(ax + t * (bx - ax), x0_), j = square(ay + t * (by - ay), y0_);
      if ((i == a.i && j == a.j) || i < 0 || j < 0 || i >= n_ || j >= n_) continue;
      if (wall_[index(i, j)]) return true;
    }
    return false;
  }
  bool crosses(double ax, double ay, double bx, double by) const { return crosses(start(ax, ay), bx, by); }

 private:
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};

  int square(double v, double v0) const { return floorToInt((v - v0) / step_); }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * n_ + i; }
  bool interior(int i, int j) const { return i > 0 && j > 0 && i < n_ - 1 && j < n_ - 1; }

  double x0_, y0_, step_;
  int n_;
  std::vector<std::uint8_t> wall_;
  std::vector<std::uint32_t> region_;  // of each free square, once prepared
  bool any_ = false;
};

}  // namespace volchange::detail
