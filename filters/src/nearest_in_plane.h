#pragma once
// The nearest of a few hundred points in x, y to each of many sample positions: the volume step
// samples every cell on a lattice of up to 32 x 32 positions, each taking the height of its nearest
// surface point. Comparing every sample with every point cost most of the volume step; points bucketed
// on a square grid are searched ring by ring instead, with the same answer: the smallest squared
// distance, computed the same way, and among equal distances the point given first.

#include "floor_to_int.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace volchange::detail {

class NearestInPlane {
 public:
  /// \p points (x, y used) must lie in the square [x0, x0 + side) x [y0, y0 + side); kept by reference.
  NearestInPlane(const std::vector<Eigen::Vector3d>& points, double x0, double y0, double side)
      : points_(points), x0_(x0), y0_(y0) {
    // About two points per bucket: a sample then compares a few tens of points, not all of them.
    n_ = std::max(1, static_cast<int>(std::sqrt(points.size() / 2.0)));
    bucket_ = side / n_;
    starts_.assign(static_cast<std::size_t>(n_) * n_ + 1, 0);
    std::vector<std::uint32_t> bucket_of(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      bucket_of[i] = static_cast<std::uint32_t>(index(column(points[i].x(), x0_), column(points[i].y(), y0_)));
      ++starts_[bucket_of[i] + 1];
    }
    for (std::size_t b = 1; b < starts_.size(); ++b) starts_[b] += starts_[b - 1];
    order_.resize(points.size());
    std::vector<std::uint32_t> fill(starts_.begin(), starts_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) order_[fill[bucket_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  /// The position in the points of the nearest to (x, y); the points must not be empty.
  std::size_t nearest(double x, double y) const {
    return *nearestAccepted(x, y, std::numeric_limits<double>::infinity(), [](std::size_t) { return true; });
  }

  /// The nearest to (x, y) of the points within squared distance \p max_d2 that \p accept(position)
  /// takes, or none. \p accept is asked only about a point nearer than the best taken so far: a costly
  /// test (does the way there cross a wall?) runs for a few points, not for every one in reach.
  template <typename Accept>
  std::optional<std::size_t> nearestAccepted(double x, double y, double max_d2, Accept&& accept) const {
    const int cx = column(x, x0_), cy = column(y, y0_);
    double best = std::numeric_limits<double>::infinity();
    std::optional<std::size_t> best_index;
    const auto offer = [&](int bx, int by) {
      if (bx < 0 || by < 0 || bx >= n_ || by >= n_) return;
      const std::size_t b = index(bx, by);
      for (std::uint32_t k = starts_[b]; k < starts_[b + 1]; ++k) {
        const std::uint32_t i = order_[k];
        const Eigen::Vector3d& q = points_[i];
        const double d2 = (q.x() - x) * (q.x() - x) + (q.y() - y) * (q.y() - y);
        if ((d2 < best || (d2 == best && i < *best_index)) && d2 <= max_d2 && accept(i)) best = d2, best_index = i;
      }
    };
    // Points on a bucket's border may have been rounded into the next one: the bound is kept short by
    // a margin far above that rounding.
    const double margin = 1e-6 * bucket_;
    for (int r = 0;; ++r) {
      for (int by = cy - r; by <= cy + r; ++by)
        for (int bx = cx - r; bx <= cx + r; bx += (by == cy - r || by == cy + r) ? 1 : 2 * r) {
          offer(bx, by);
          if (r == 0) break;
        }
      if (cx - r <= 0 && cy - r <= 0 && cx + r >= n_ - 1 && cy + r >= n_ - 1) break;  // every bucket seen
      const double bound = std::min({x - (x0_ + (cx - r) * bucket_), x0_ + (cx + r + 1) * bucket_ - x,
                                     y - (y0_ + (cy - r) * bucket_), y0_ + (cy + r + 1) * bucket_ - y}) -
                           margin;
      if (bound > 0.0 && std::min(best, max_d2) < bound * bound) break;
    }
    return best_index;
  }

 private:
  /// The bucket column of \p v along an axis starting at \p origin, clamped into the grid.
  int column(double v, double origin) const {
    return std::clamp(floorToInt((v - origin) / bucket_), 0, n_ - 1);
  }
  std::size_t index(int bx, int by) const { return static_cast<std::size_t>(by) * n_ + bx; }

  const std::vector<Eigen::Vector3d>& points_;
  double x0_, y0_;
  int n_ = 1;
  double bucket_ = 1.0;
  std::vector<std::uint32_t> starts_, order_;
};

}  // namespace volchange::detail
