#pragma once
// Distances in a plane: the (rho, z) half-plane of a solid of revolution, and ground footprints.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace volchange::scene::detail {

inline double distanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Distance from p to the rectangle [x0, x1] x [y0, y1] (0 inside).
inline double distanceToRectangle(double px, double py, double x0, double y0, double x1, double y1) {
  const double dx = std::max({x0 - px, 0.0, px - x1});
  const double dy = std::max({y0 - py, 0.0, py - y1});
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace volchange::scene::detail
