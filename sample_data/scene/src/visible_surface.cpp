#include "visible_surface.h"

#include "plane_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace volchange::scene::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

double distanceToBox(const Eigen::Vector3d& p, const Box& b) {
  return (b.min - p).cwiseMax(p - b.max).cwiseMax(0.0).norm();
}

std::vector<double> gridLines(const std::vector<Box>& boxes, int axis) {
  std::vector<double> v{-kInf, kInf};
  for (const Box& b : boxes) {
    v.push_back(b.min[axis]);
    v.push_back(b.max[axis]);
  }
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// Index range [first, last] of the grid cells (between consecutive lines) that meet [lo, hi].
std::pair<std::size_t, std::size_t> cellRange(const std::vector<double>& lines, double lo, double hi) {
  const auto first = std::upper_bound(lines.begin(), lines.end(), lo) - lines.begin() - 1;
  const auto last = std::lower_bound(lines.begin(), lines.end(), hi) - lines.begin() - 1;
  const auto max_cell = static_cast<std::ptrdiff_t>(lines.size()) - 2;
  return {static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(first, 0, max_cell)),
          static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(last, 0, max_cell))};
}
}  // namespace

VisibleSurface::VisibleSurface(const Terrain& terrain, SiteState state)
    : terrain_(terrain), state_(std::move(state)) {
  xs_ = gridLines(state_.boxes, 0);
  ys_ = gridLines(state_.boxes, 1);
  const std::size_t nx = xs_.size() - 1, ny = ys_.size() - 1;
  cell_top_.assign(nx * ny, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 1; i + 1 < nx; ++i) {
    for (std::size_t j = 1; j + 1 < ny; ++j) {
      const double cx = 0.5 * (xs_[i] + xs_[i + 1]), cy = 0.5 * (ys_[j] + ys_[j + 1]);
      double top = -kInf;
      for (const Box& b : state_.boxes)
        if (b.containsXY(cx, cy)) top = std::max(top, b.max.z());
      if (top > -kInf) cell_top_[i * ny + j] = top;
    }
  }
}

double VisibleSurface::topHeight(double x, double y, double ground) const {
  double h = ground;
  for (const Box& b : state_.boxes)
    if (b.max.z() > h && b.containsXY(x, y)) h = b.max.z();
  for (const Heap& heap : state_.heaps) {
    const double ex = x - heap.centre.x(), ey = y - heap.centre.y();
    h = std::max(h, heap.heightAt(std::sqrt(ex * ex + ey * ey)));
  }
  return h;
}

double VisibleSurface::distance(const Eigen::Vector3d& p, double cap) const {
  const double ground = terrain_.height(p.x(), p.y());
  return p.z() < topHeight(p.x(), p.y(), ground) ? distanceFromInside(p, cap) : distanceFromOutside(p, ground, cap);
}

double VisibleSurface::distanceFromOutside(const Eigen::Vector3d& p, double ground, double cap) const {
  // On the ground (the most common case) the answer is 0; the slope only matters for a small gap.
  double best = std::max(0.0, p.z() - ground);
  if (best == 0.0) return 0.0;
  if (best < cap * std::sqrt(1.0 + terrain_.maxSlope() * terrain_.maxSlope()))
    best /= std::sqrt(1.0 + terrain_.gradient(p.x(), p.y()).squaredNorm());
  for (const Box& b : state_.boxes) best = std::min(best, distanceToBox(p, b));
  for (const Heap& h : state_.heaps)
    best = std::min(best, h.distanceToSolid(std::hypot(p.x() - h.centre.x(), p.y() - h.centre.y()), p.z()));
  return std::min(best, cap);
}

double VisibleSurface::distanceFromInside(const Eigen::Vector3d& p, double cap) const {
  double best = cap;
  // Inside a heap's base disc the ground is covered: the ground air is at least this far sideways.
  double heap_cover = 0.0;
  for (const Heap& h : state_.heaps) {
    const double ex = p.x() - h.centre.x(), ey = p.y() - h.centre.y();
    const double rho = std::sqrt(ex * ex + ey * ey);
    if (rho < h.base_radius) {
      // Nothing overlaps a heap, so a point inside the union over its disc is under its surface (or on
      // it, one rounding below: no test of the height here, it could disagree with topHeight's).
      heap_cover = std::max(heap_cover, h.base_radius - rho);
      best = std::min(best, h.distanceToSurfaceFromInside(rho, p.z()));
    }
  }
  const std::size_t ny = ys_.size() - 1;
  const auto [i0, i1] = cellRange(xs_, p.x() - cap, p.x() + cap);
  const auto [j0, j1] = cellRange(ys_, p.y() - cap, p.y() + cap);
  for (std::size_t i = i0; i <= i1; ++i) {
    for (std::size_t j = j0; j <= j1; ++j) {
      const double x0 = xs_[i], x1 = xs_[i + 1], y0 = ys_[j], y1 = ys_[j + 1];
      const double sideways = distanceToRectangle(p.x(), p.y(), x0, y0, x1, y1);
      if (sideways >= best) continue;
      const double top = cell_top_[i * ny + j];
      double d;
      if (std::isnan(top)) {
        const double nx = std::clamp(p.x(), x0, x1), ny_ = std::clamp(p.y(), y0, y1);
        const double ground = terrain_.height(nx, ny_);
        d = std::hypot(std::max(sideways, heap_cover), std::max(0.0, ground - p.z()));
      } else {
        d = std::hypot(sideways, std::max(0.0, top - p.z()));
      }
      best = std::min(best, d);
    }
  }
  return best;
}

}  // namespace volchange::scene::detail
