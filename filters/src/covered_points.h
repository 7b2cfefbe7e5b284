#pragma once
// Which of one date's surface points lie under another surface of the same date: a canopy, a roof
// slab or an overhang over ground that the date also saw. A 2.5D height takes one surface per place;
// taking the nearest point in plane mixes the two by the points' order and spacing.
//
// A point is surrounded when points higher by more than a gap surround it in plane: at least one in
// each quadrant around it within a radius, a spacing off both axes. A footprint's edge, where ground
// beside a wall meets the roof's edge in plane, has the roof on one side only; a slope has its higher
// points on one side only. The margin off the axes keeps a wall's foot point that passed for surface
// (its noise put it just inside the footprint) from counting the roof's edge row on its far side.

#include "floor_to_int.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace volchange::detail {

/// Flags (1 = covered) parallel to \p points (x, y, z): see above. \p spacing > 0 (the points' spacing
/// in plane), \p gap > 0; \p apart(p, q) tells whether a wall of the date stands between two points.
/// Only the points inside \p judge (x0, y0, x1, y1) are judged (the others are left 0): all the
/// points are their neighbours, but only those near a cell's samples can be their nearest.
template <typename Apart>
std::vector<std::uint8_t> coveredPoints(const std::vector<Eigen::Vector3d>& points, double spacing, double gap,
                                        const Eigen::Vector4d& judge, Apart&& apart) {
  const auto judged = [&](const Eigen::Vector3d& p) {
    return p.x() >= judge[0] && p.y() >= judge[1] && p.x() <= judge[2] && p.y() <= judge[3];
  };
  std::vector<std::uint8_t> covered(points.size(), 0);
  if (points.size() < 5) return covered;
  double x0 = points[0].x(), y0 = points[0].y(), x1 = x0, y1 = y0, z0 = points[0].z(), z1 = z0;
  for (const Eigen::Vector3d& p : points) {
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    z0 = std::min(z0, p.z()), z1 = std::max(z1, p.z());
  }
  if (z1 - z0 <= gap) return covered;  // one surface (most cells): nothing is under anything
  const double radius = 4.0 * spacing;
  // Squares of the radius: a point's candidates are in its square and the eight around it.
  const int nx = std::max(1, floorToInt((x1 - x0) / radius) + 1), ny = std::max(1, floorToInt((y1 - y0) / radius) + 1);
  const auto column = [&](double v, double origin, int n) { return std::min(n - 1, floorToInt((v - origin) / radius)); };
  const auto square = [&](const Eigen::Vector3d& p) { return column(p.y(), y0, ny) * nx + column(p.x(), x0, nx); };
  std::vector<std::uint32_t> starts(static_cast<std::size_t>(nx) * ny + 1, 0), order(points.size());
  for (const Eigen::Vector3d& p : points) ++starts[static_cast<std::size_t>(square(p)) + 1];
  for (std::size_t b = 1; b < starts.size(); ++b) starts[b] += starts[b - 1];
  std::vector<std::uint32_t> fill(starts.begin(), starts.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) order[fill[static_cast<std::size_t>(square(points[i]))]++] = static_cast<std::uint32_t>(i);
  const auto around = [&](const Eigen::Vector3d& p, auto&& visit) {  // visit(j) until it returns false
    const int sx = column(p.x(), x0, nx), sy = column(p.y(), y0, ny);
    for (int by = std::max(0, sy - 1); by <= std::min(ny - 1, sy + 1); ++by)
      for (int bx = std::max(0, sx - 1); bx <= std::min(nx - 1, sx + 1); ++bx) {
        const std::size_t b = static_cast<std::size_t>(by) * nx + bx;
        for (std::uint32_t k = starts[b]; k < starts[b + 1]; ++k)
          if (!visit(order[k])) return;
      }
  };
  // Surrounded: a higher point in each quadrant within four spacings, a spacing off both axes.
  std::vector<std::uint8_t> surrounded(points.size(), 0);
  const double r2 = radius * radius;
  // Every point a judged one may take its cover from is tested: those within four spacings of them.
  const Eigen::Vector4d reach = judge + Eigen::Vector4d(-radius, -radius, radius, radius);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!(p.x() >= reach[0] && p.y() >= reach[1] && p.x() <= reach[2] && p.y() <= reach[3])) continue;
    unsigned quadrants = 0;
    around(p, [&](std::uint32_t j) {
      const Eigen::Vector3d& q = points[j];
      const double dx = q.x() - p.x(), dy = q.y() - p.y();
      if (q.z() > p.z() + gap && dx * dx + dy * dy <= r2 && std::abs(dx) >= spacing && std::abs(dy) >= spacing)
        quadrants |= 1u << ((dx > 0.0 ? 1 : 0) + (dy > 0.0 ? 2 : 0));
      return quadrants != 15u;
    });
    surrounded[i] = quadrants == 15u;
  }
  // Covered: surrounded, or within four spacings of a surrounded point with a higher point over it
  // (within two spacings, not across a wall). The quadrants miss some points under a canopy, and all
  // near its edge; a footprint's edge has no surrounded point to start from. (On a 4 x 4 m canopy
  // three spacings and 1.5 left 12% of its column uncounted, four and two 2.4%.)
  const double over2 = 4.0 * spacing * spacing;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!judged(p)) continue;
    if (surrounded[i]) {
      covered[i] = 1;
      continue;
    }
    bool near_surrounded = false, under = false;
    around(p, [&](std::uint32_t j) {
      const Eigen::Vector3d& q = points[j];
      const double d2 = (q.x() - p.x()) * (q.x() - p.x()) + (q.y() - p.y()) * (q.y() - p.y());
      if (surrounded[j] && d2 <= r2) near_surrounded = true;
      if (!under && q.z() > p.z() + gap && d2 <= over2 && !apart(p, q)) under = true;
      return !(near_surrounded && under);
    });
    covered[i] = near_surrounded && under;
  }
  return covered;
}

}  // namespace volchange::detail
